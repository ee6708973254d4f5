// Writes a sample Robotarium-style frame to /tmp/render-sample.png (and plots to /tmp/render-plot-*.png)
// so that the style can be inspected by eye. Usage: render_sample [output.png [width height]]

#include "render/frame_renderer.hpp"
#include "render/palette.hpp"
#include "render/plot.hpp"
#include "render/png_file.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <numbers>

namespace r = hybridnav::render;

namespace {

r::Vec2 lemniscate(double t) {
  const double a = 1.25;
  const double s = std::sin(t);
  const double c = std::cos(t);
  return {a * c / (1.0 + s * s), a * s * c / (1.0 + s * s)};
}

r::Frame sample_frame() {
  r::Frame frame;
  frame.view = {-1.6, 1.6, -1.0, 1.0};
  r::Curve patrol;
  for (int i = 0; i < 400; ++i) patrol.points_m.push_back(lemniscate(2.0 * std::numbers::pi * i / 400.0));
  patrol.closed = true;
  patrol.color = r::Color::rgb8(120, 120, 120);
  patrol.width_px = 2.0;
  frame.curves.push_back(patrol);

  r::ObstacleBody box;
  box.shape = r::ObstacleBody::Shape::Box;
  box.center_m = {0.0, 0.62};
  box.size_x_m = 0.5;
  box.size_y_m = 0.22;
  box.yaw_rad = 0.2;
  frame.obstacles.push_back(box);
  r::Curve zero_set;  // obstacle safety set: an ellipse around the box, dashed
  for (int i = 0; i < 200; ++i) {
    const double t = 2.0 * std::numbers::pi * i / 200.0;
    const r::Vec2 e{0.38 * std::cos(t), 0.2 * std::sin(t)};
    zero_set.points_m.push_back(box.center_m + r::rotated(e, box.yaw_rad));
  }
  zero_set.closed = true;
  zero_set.color = r::Color::rgb8(200, 60, 60);
  zero_set.width_px = 1.5;
  zero_set.dash_px = 7.0;
  zero_set.gap_px = 5.0;
  frame.curves.push_back(zero_set);

  const int n = 4;
  for (int k = 0; k < n; ++k) {
    const double t_now = 2.0 * std::numbers::pi * k / n + 1.0;
    const double t_start = t_now - 1.0;
    r::Trail trail;
    trail.robot = static_cast<std::size_t>(k);
    for (int i = 0; i <= 300; ++i) {
      const double t = t_start + (t_now - t_start) * i / 300.0;
      r::Vec2 p = lemniscate(t);
      p.y += 0.05 * std::sin(9.0 * t) * std::exp(-(t - t_start) * 2.0);  // a little transient
      trail.points_m.push_back(p);
    }
    frame.trails.push_back(trail);
    const r::Vec2 p = lemniscate(t_now);
    const r::Vec2 q = lemniscate(t_now + 1e-3);
    r::RobotDrawing robot;
    robot.position_m = p;
    robot.theta_rad = std::atan2(q.y - p.y, q.x - p.x);
    robot.lookahead_m = 0.05;
    robot.collision_radius_m = 0.13;
    frame.robots.push_back(robot);
    frame.goals.push_back(
        {lemniscate(t_now + 0.5), r::GoalMarker::Style::Cross, 12.0, std::nullopt, static_cast<std::size_t>(k)});
  }
  for (int k = 0; k < n; ++k) {  // ghosts at the start of the trails
    r::RobotDrawing ghost;
    const double t_start = 2.0 * std::numbers::pi * k / n + 1.0 - 1.0;
    const r::Vec2 p = lemniscate(t_start);
    const r::Vec2 q = lemniscate(t_start + 1e-3);
    ghost.position_m = p;
    ghost.theta_rad = std::atan2(q.y - p.y, q.x - p.x);
    ghost.ghost = true;
    ghost.accent_color = r::robot_color(static_cast<std::size_t>(k));
    frame.robots.push_back(ghost);
  }
  frame.links.push_back({0, 1});
  frame.links.push_back({1, 2});
  frame.links.push_back({2, 3});
  frame.labels.push_back({{1.25, -0.85},
                          "obstacle 1 zero set",
                          13.0,
                          r::FontWeight::Regular,
                          r::Color::rgb8(200, 60, 60),
                          r::TextAnchor::Center,
                          true});
  frame.caption = "t = 10.0 s";
  return frame;
}

// Nearest-neighbour enlargement of a region (px) of an image, for looking at details.
r::Image zoom(const r::Image& in, int x0, int y0, int w, int h, int factor) {
  r::Image out = r::Image::filled({w * factor, h * factor}, 255, 0, 255);
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) {
      const int sx = x0 + x / factor;
      const int sy = y0 + y / factor;
      if (!in.contains(sx, sy)) continue;
      for (int c = 0; c < 4; ++c) out.pixel(x, y)[c] = in.pixel(sx, sy)[c];
    }
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::string out = argc > 1 ? argv[1] : "/tmp/render-sample.png";
    const r::ImageSize size = argc > 3 ? r::ImageSize{std::atoi(argv[2]), std::atoi(argv[3])} : r::ImageSize{1280, 800};
    r::FrameRenderer renderer(size);
    std::printf("GL: %s\n", renderer.gl_description().c_str());
    const r::Frame frame = sample_frame();
    const r::Image image = renderer.render(frame);
    r::write_png(out, image);
    std::printf("wrote %s\n", out.c_str());
    // Zoom on robot 1 (index 0), 4x.
    const r::Vec2 c = renderer.view_transform(frame.view).to_pixel(frame.robots[0].position_m);
    r::write_png("/tmp/render-sample-zoom.png",
                 zoom(image, static_cast<int>(c.x) - 70, static_cast<int>(c.y) - 50, 160, 100, 5));

    r::PlotRenderer plots({960, 600});
    r::LinePlot line;
    line.axes.title = "Tracking error vs lookahead";
    line.axes.x_label = "lookahead distance l (m)";
    line.axes.y_label = "RMS tracking error (m)";
    const r::MarkerShape shapes[3] = {r::MarkerShape::Circle, r::MarkerShape::Square, r::MarkerShape::Triangle};
    for (int k = 0; k < 3; ++k) {
      r::PlotSeries s;
      s.name = k == 0 ? "N = 2 robots" : k == 1 ? "N = 4 robots" : "N = 8 robots";
      s.marker = shapes[k];
      for (int i = 0; i <= 10; ++i) {
        const double l = 0.01 + 0.01 * i;
        s.x.push_back(l);
        s.y.push_back(0.004 * (k + 1) + 0.3 * (l - 0.05) * (l - 0.05) * (k + 2));
      }
      line.series.push_back(s);
    }
    r::write_png("/tmp/render-plot-line.png", plots.render(line));
    r::Histogram hist;
    hist.axes.title = "Minimum inter-robot distance";
    hist.axes.x_label = "distance (m)";
    std::uint64_t state = 12345;
    auto uniform = [&state] {  // a small fixed LCG, for a deterministic picture
      state = state * 6364136223846793005ULL + 1442695040888963407ULL;
      return static_cast<double>(state >> 11) / 9007199254740992.0;
    };
    for (int k = 0; k < 2; ++k) {
      r::Distribution d;
      d.name = k == 0 ? "with barrier" : "without barrier";
      for (int i = 0; i < 400; ++i) {
        double sum = 0;
        for (int j = 0; j < 6; ++j) sum += uniform();
        d.values.push_back(0.2 + 0.05 * k * 0 + (sum - 3.0) * 0.03 - 0.06 * k);
      }
      hist.series.push_back(d);
    }
    r::write_png("/tmp/render-plot-hist.png", plots.render(hist));
    r::BoxPlot box;
    box.axes.title = "Completion time per scenario";
    box.axes.y_label = "time (s)";
    box.axes.x_label = "scenario";
    for (int k = 0; k < 4; ++k) {
      r::Distribution d;
      d.name = "sweep " + std::to_string(k + 1);
      for (int i = 0; i < 60; ++i)
        d.values.push_back(20.0 + 3.0 * k + 4.0 * (uniform() + uniform() - 1.0) + (i == 0 ? 9.0 : 0.0));
      box.groups.push_back(d);
    }
    r::write_png("/tmp/render-plot-box.png", plots.render(box));
    std::printf("wrote /tmp/render-plot-{line,hist,box}.png\n");
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "render_sample: %s\n", e.what());
    return 1;
  }
}
