#include "view/live_run.hpp"

#include "view/view_data.hpp"

#include <pthread.h>

#include <csignal>

namespace hybridnav::view {

LiveRun::LiveRun(const worlds::Scenario& scenario, const std::filesystem::path& out_dir, ViewServerSettings options)
    : out_(out_dir), feed_(std::make_shared<LiveFeed>()), observer_(feed_), data_(std::make_shared<Data>()) {
  feed_->set_scene(live_scene_json(scenario, out_dir.string()));
  block_interrupts();
  sigset_t wake;
  sigemptyset(&wake);
  sigaddset(&wake, SIGUSR1);
  pthread_sigmask(SIG_BLOCK, &wake, nullptr);
  signals_ = std::thread([this] {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    sigaddset(&set, SIGUSR1);  // the destructor's wake-up
    int sig = 0;
    sigwait(&set, &sig);
    {
      std::lock_guard lock(mutex_);
      if (sig != SIGUSR1) interrupted_ = true;
    }
    signalled_.notify_all();
  });
  ViewContent content;
  content.title = "hybridnav run --live: " + scenario.name;
  content.live = feed_;
  content.folders = {out_dir};
  content.data = [data = data_] {
    std::lock_guard lock(data->mutex);
    if (data->json.empty()) throw std::runtime_error("the run is still running");
    return data->json;
  };
  server_ = std::make_unique<ViewServer>(std::move(content), options);
}

LiveRun::~LiveRun() {
  server_->stop();
  pthread_kill(signals_.native_handle(), SIGUSR1);
  signals_.join();
}

void LiveRun::finished() {
  try {
    std::string json = runs_view_json({out_});
    std::lock_guard lock(data_->mutex);
    data_->json = std::move(json);
  } catch (const std::exception&) {
    // A run that left no readable folder: the page keeps what it was sent live.
  }
  feed_->finish();
}

void LiveRun::wait_for_interrupt() {
  std::unique_lock lock(mutex_);
  signalled_.wait(lock, [this] { return interrupted_.load(); });
}

}  // namespace hybridnav::view
