#pragma once
// What one top-down picture shows, as plain data. World coordinates are metres in the world frame
// (x right, y up); angles are radians counter-clockwise from +x; widths and sizes marked _px are
// screen pixels, independent of zoom. The renderer knows no polynomials or physics: curves arrive as
// polylines computed elsewhere.

#include "render/color.hpp"
#include "render/text_style.hpp"
#include "render/vec2.hpp"
#include "render/view_transform.hpp"

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace hybridnav::render {

/// A polyline in the world (patrol curve, obstacle zero set, any line).
struct Curve {
  std::vector<Vec2> points_m{};  ///< vertices in order (world frame, m)
  bool closed{false};            ///< join the last vertex back to the first
  Color color{colors::dark_gray};
  double width_px{2.0};  ///< line width (px)
  double dash_px{0.0};   ///< dash length (px); 0 = solid
  double gap_px{0.0};    ///< gap between dashes (px)
};

/// A filled obstacle body with an outline.
struct ObstacleBody {
  enum class Shape { Box, Disc, Ellipse, Polygon };
  Shape shape{Shape::Box};
  Vec2 center_m{};                ///< Box, Disc, Ellipse: centre (world frame, m)
  double size_x_m{0.0};           ///< Box: full extent along its own x (m)
  double size_y_m{0.0};           ///< Box: full extent along its own y (m)
  double radius_m{0.0};           ///< Disc: radius (m)
  double radius_x_m{0.0};         ///< Ellipse: semi-axis along its own x (m)
  double radius_y_m{0.0};         ///< Ellipse: semi-axis along its own y (m)
  double yaw_rad{0.0};            ///< Box, Ellipse: rotation of its own x from world +x (rad, CCW)
  std::vector<Vec2> polygon_m{};  ///< Polygon: vertices in order, any orientation (world frame, m)
  Color fill{Color::rgb8(190, 190, 190)};
  Color outline{Color::rgb8(90, 90, 90)};
  double outline_width_px{1.5};  ///< 0 draws no outline (px)
};

/// One differential-drive robot (GRITSbot geometry by default), drawn to scale.
struct RobotDrawing {
  Vec2 position_m{};                   ///< axle centre (world frame, m); the round body is centred here
  double theta_rad{0.0};               ///< heading: direction of forward travel (rad, CCW from +x)
  double body_radius_m{0.055};         ///< radius of the round body (m)
  double wheel_radius_m{0.016};        ///< drive wheel radius (m): wheels are 2 * this long
  double wheel_width_m{0.012};         ///< drive wheel width (m)
  double axle_length_m{0.105};         ///< distance between the wheel centres (m)
  std::optional<std::string> label{};  ///< text next to the robot; unset: its 1-based index; "": none
  Color body_color{colors::robotarium_orange};
  std::optional<Color> accent_color{};         ///< LED, label, trail colour; unset: robot_color(index)
  std::optional<double> lookahead_m{};         ///< if set, controlled point P = position + lookahead * heading (m)
  std::optional<double> collision_radius_m{};  ///< if set, faint circle of this radius around P (or the centre) (m)
  bool ghost{false};                           ///< faded style without label, e.g. start poses in overview figures
};

/// The path a robot has driven, drawn in that robot's accent colour, below all robots.
struct Trail {
  std::size_t robot{0};          ///< index into Frame::robots (or just a palette index if absent)
  std::vector<Vec2> points_m{};  ///< oldest first (world frame, m)
  double width_px{2.0};          ///< line width (px)
  std::optional<Color> color{};  ///< overrides the robot's accent colour
};

/// A line segment between two robots (formation or communication link).
struct FormationLink {
  std::size_t robot_a{0};                ///< index into Frame::robots
  std::size_t robot_b{0};                ///< index into Frame::robots
  bool between_controlled_points{true};  ///< use P where a robot has lookahead_m, else its centre
  Color color{Color::rgb8(110, 110, 110)};
  double width_px{1.5};  ///< line width (px)
  double dash_px{6.0};   ///< dash length (px); 0 = solid
  double gap_px{4.0};    ///< gap between dashes (px)
};

/// A goal or waypoint marker.
struct GoalMarker {
  enum class Style { Cross, Target, Dot };
  Vec2 position_m{};  ///< world frame (m)
  Style style{Style::Cross};
  double size_px{14.0};                ///< overall size (px)
  std::optional<Color> color{};        ///< unset: robot_color(robot) if robot is set, else black
  std::optional<std::size_t> robot{};  ///< the robot this goal belongs to, for its colour
};

/// Free text at a world position.
struct TextLabel {
  Vec2 position_m{};     ///< anchor point (world frame, m)
  std::string text{};    ///< UTF-8, '\n' starts a new line
  double size_px{14.0};  ///< font size (px)
  FontWeight weight{FontWeight::Regular};
  Color color{colors::black};
  TextAnchor anchor{TextAnchor::Center};
  bool halo{true};  ///< white outline for legibility over lines
};

/// One entry of a frame's legend: a small symbol and its text.
struct LegendItem {
  enum class Symbol {
    Line,    ///< a line sample (width, colour, dashes)
    Robot,   ///< a small robot body with an LED in `color`
    Ghost,   ///< a faded robot body (start poses)
    Circle,  ///< an open circle (collision radius)
    Cross,   ///< a goal cross
    Patch,   ///< a filled square with an outline (obstacle bodies)
  };
  Symbol symbol{Symbol::Line};
  std::string text{};
  Color color{colors::dark_gray};          ///< line, LED, outline colour
  Color fill{Color::rgb8(190, 190, 190)};  ///< Patch fill
  double width_px{2.0};                    ///< Line width (px)
  double dash_px{0.0};                     ///< Line dashes (px); 0: solid
  double gap_px{0.0};
};

/// Which corner of the arena the caption goes in.
enum class Corner { TopLeft, TopRight, BottomLeft, BottomRight };

/// One picture: the arena and everything in it. Drawing order, bottom to top: obstacles, curves,
/// ghost robots, trails, formation links, goals, robots, labels, arena border, caption. With a
/// legend or a scale bar, a band below the arena holds the caption, the scale bar and the legend,
/// so that none of them covers the arena.
struct Frame {
  WorldBounds view{};  ///< the arena (world frame, m), fitted into the image with margins
  std::vector<ObstacleBody> obstacles{};
  std::vector<Curve> curves{};
  std::vector<Trail> trails{};
  std::vector<FormationLink> links{};
  std::vector<GoalMarker> goals{};
  std::vector<RobotDrawing> robots{};
  std::vector<TextLabel> labels{};
  std::string caption{};  ///< e.g. "t = 10.0 s"; empty: none
  Corner caption_corner{Corner::TopLeft};
  std::vector<LegendItem> legend{};  ///< entries in the band below the arena, left to right
  double scale_bar_m{0.0};           ///< length of a scale bar in the band (m); 0: none
  std::string note{};                ///< a smaller second text in the band (e.g. the arena's bounds)
};

}  // namespace hybridnav::render
