#pragma once
// Runs of one scenario drawn over each other: the first run's overview with the paths of the
// others on top in one colour each (a simulation and the Robotarium run imported from it).

#include "pictures/run_pictures.hpp"
#include "render/frame.hpp"

#include <string>
#include <vector>

namespace hybridnav::pictures {

/// base's overview with the whole paths of every run in others drawn over it (dark, thinner, one
/// colour per run), each named in the legend by its label. The runs must have base's robot count.
/// Throws PictureInputError when a run has another number of robots.
render::Frame overlay_frame(const RunPictures& base, const std::vector<const RunPictures*>& others,
                            const std::vector<std::string>& labels);

}  // namespace hybridnav::pictures
