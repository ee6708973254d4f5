#include "engine/sense_stage.hpp"

#include <algorithm>
#include <string>

namespace hybridnav::engine {

SenseStage::SenseStage(std::size_t n, std::uint64_t seed, const worlds::SensingNoise& noise)
    : n_(n),
      noise_(noise),
      ring_(static_cast<std::size_t>(std::max(0, noise.delay_ticks)) + 1, std::vector<double>(3 * n)),
      pos_(2 * n),
      theta_(n) {
  for (std::size_t i = 0; i < n_; ++i) {
    const std::string r = std::to_string(i + 1);
    pose_noise_.emplace_back(common::stream_seed(seed, "pose/" + r));
    heading_noise_.emplace_back(common::stream_seed(seed, "heading/" + r));
  }
}

void SenseStage::sense(const SenseInput& in) {
  std::vector<double>& slot = ring_[ring_head_];
  for (std::size_t i = 0; i < n_; ++i) {
    slot[2 * i] = pose_noise_[i].normal(in.true_positions[2 * i], noise_.pose_sigma_m);
    slot[2 * i + 1] = pose_noise_[i].normal(in.true_positions[2 * i + 1], noise_.pose_sigma_m);
    slot[2 * n_ + i] = heading_noise_[i].normal(in.true_headings[i], noise_.heading_sigma_rad);
  }
  if (in.tick == 0) {
    for (auto& r : ring_) r = slot;
  }
  const std::vector<double>& measured = ring_[(ring_head_ + 1) % ring_.size()];  // delay ticks old
  ring_head_ = (ring_head_ + 1) % ring_.size();
  std::copy(measured.begin(), measured.begin() + static_cast<std::ptrdiff_t>(2 * n_), pos_.begin());
  std::copy(measured.begin() + static_cast<std::ptrdiff_t>(2 * n_), measured.end(), theta_.begin());
  if (estimator_ != nullptr) estimator_->estimate(in, pos_, theta_);
}

}  // namespace hybridnav::engine
