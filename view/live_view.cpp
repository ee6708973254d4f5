#include "view/live_view.hpp"

namespace hybridnav::view {

LiveView::LiveView(const worlds::Scenario& scenario, const std::string& dir, ViewContent content,
                   ViewServerSettings options)
    : scene_(live_scene_json(scenario, dir)), feed_(std::make_shared<LiveFeed>()), observer_(feed_) {
  feed_->set_scene(scene_);
  content.live = feed_;
  server_ = std::make_unique<ViewServer>(std::move(content), options);
  url_ = server_->url();
}

LiveView::~LiveView() { close(false, std::chrono::milliseconds(0)); }

void LiveView::restart() { feed_->restart(scene_); }

void LiveView::close(bool data_follows, std::chrono::milliseconds grace) {
  std::lock_guard lock(close_mutex_);
  if (!server_) return;
  feed_->finish(data_follows);
  if (grace.count() > 0) feed_->wait_for_streams_closed(grace);
  server_->stop();
  server_.reset();
}

}  // namespace hybridnav::view
