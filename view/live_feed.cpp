#include "view/live_feed.hpp"

namespace hybridnav::view {

void LiveFeed::set_scene(std::string scene_json) {
  {
    std::lock_guard lock(mutex_);
    scene_ = std::move(scene_json);
  }
  changed_.notify_all();
}

void LiveFeed::publish(LiveSample sample) {
  std::lock_guard lock(mutex_);
  samples_.push_back(std::move(sample));
  // No wake-up per sample: readers poll (view_server.cpp: 20 times a second) or wait with a timeout.
}

void LiveFeed::finish() {
  {
    std::lock_guard lock(mutex_);
    finished_ = true;
  }
  changed_.notify_all();
}

LiveFeed::Batch LiveFeed::read(std::size_t from, std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  changed_.wait_for(lock, timeout, [&] { return finished_ || samples_.size() > from; });
  Batch b;
  b.scene = scene_;
  if (from < samples_.size()) b.samples.assign(samples_.begin() + static_cast<std::ptrdiff_t>(from), samples_.end());
  b.finished = finished_;
  return b;
}

void LiveFeed::viewer_connected() {
  {
    std::lock_guard lock(mutex_);
    viewer_ = true;
  }
  changed_.notify_all();
}

bool LiveFeed::wait_for_viewer(std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  return changed_.wait_for(lock, timeout, [this] { return viewer_; });
}

std::size_t LiveFeed::size() const {
  std::lock_guard lock(mutex_);
  return samples_.size();
}

}  // namespace hybridnav::view
