#include "view/live_feed.hpp"

namespace hybridnav::view {

void LiveFeed::set_scene(std::string scene_json) {
  {
    std::lock_guard lock(mutex_);
    scene_ = std::move(scene_json);
  }
  changed_.notify_all();
}

void LiveFeed::restart(std::string scene_json) {
  {
    std::lock_guard lock(mutex_);
    scene_ = std::move(scene_json);
    samples_.clear();
    finished_ = false;
    ++generation_;
  }
  changed_.notify_all();
}

void LiveFeed::publish(LiveSample sample) {
  std::lock_guard lock(mutex_);
  samples_.push_back(std::move(sample));
  // No wake-up per sample: readers poll (view_server.cpp: 10 times a second) or wait with a timeout.
}

void LiveFeed::finish(bool data_follows) {
  {
    std::lock_guard lock(mutex_);
    if (!finished_) data_follows_ = data_follows;  // the first end counts
    finished_ = true;
  }
  changed_.notify_all();
}

LiveFeed::Batch LiveFeed::read(std::size_t from, std::uint64_t generation, std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  Batch b;
  b.restarted = generation != generation_;
  if (b.restarted) from = 0;
  changed_.wait_for(lock, timeout, [&] { return finished_ || samples_.size() > from || generation_ != generation; });
  if (generation_ != generation) {
    b.restarted = true;
    from = 0;
  }
  b.scene = scene_;
  b.generation = generation_;
  if (from < samples_.size()) b.samples.assign(samples_.begin() + static_cast<std::ptrdiff_t>(from), samples_.end());
  b.finished = finished_ && from + b.samples.size() >= samples_.size();
  b.data_follows = data_follows_;
  return b;
}

void LiveFeed::stream_opened() {
  {
    std::lock_guard lock(mutex_);
    ++open_streams_;
  }
  changed_.notify_all();
}

void LiveFeed::page_ready() {
  {
    std::lock_guard lock(mutex_);
    viewer_ = true;
  }
  changed_.notify_all();
}

void LiveFeed::stream_closed() {
  {
    std::lock_guard lock(mutex_);
    --open_streams_;
  }
  changed_.notify_all();
}

bool LiveFeed::wait_for_viewer(std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  return changed_.wait_for(lock, timeout, [this] { return viewer_; });
}

bool LiveFeed::wait_for_streams_closed(std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  return changed_.wait_for(lock, timeout, [this] { return open_streams_ <= 0; });
}

std::size_t LiveFeed::size() const {
  std::lock_guard lock(mutex_);
  return samples_.size();
}

}  // namespace hybridnav::view
