#pragma once
// The local HTTP server of `hybridnav view` and `hybridnav run --live` (cpp-httplib): GET only,
// the page, its data, a live feed, and the named run or campaign folders' files read-only
// (view/served_folder.hpp). Binds 127.0.0.1 unless told otherwise.

#include "view/live_feed.hpp"

#include <filesystem>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace hybridnav::view {

/// A server that cannot start: the port is in use, the host cannot be bound (exit code 2).
class ViewServerError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// What the server serves.
struct ViewContent {
  std::string title{"hybridnav view"};
  /// GET /data.json: the page's data (view_data.hpp); called on each request (cache inside).
  std::function<std::string()> data;
  /// GET /data/cell/N.json (campaigns): the runs of cell N; unset: 404.
  std::function<std::string(std::size_t)> cell_data;
  /// GET /files/K/PATH: PATH inside folders[K], read-only.
  std::vector<std::filesystem::path> folders;
  /// GET /live: server-sent events (scene, sample..., end); nullptr: 404, the page loads data.json.
  std::shared_ptr<LiveFeed> live;
};

/// Where to listen.
struct ViewServerSettings {
  std::string host{"127.0.0.1"};
  int port{0};  ///< 0: a free port chosen by the system
};

class ViewServer {
 public:
  /// Binds (throws ViewServerError naming the host and port when it cannot) and starts serving on
  /// a thread of its own.
  ViewServer(ViewContent content, ViewServerSettings options);
  ~ViewServer();
  ViewServer(const ViewServer&) = delete;
  ViewServer& operator=(const ViewServer&) = delete;

  int port() const { return port_; }
  /// "http://127.0.0.1:PORT/".
  std::string url() const;
  /// Stops listening and joins the thread (also done by the destructor).
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int port_{0};
  std::string host_;
};

/// Blocks until SIGINT or SIGTERM arrives (both are blocked first, so they are taken here and the
/// program ends normally after stop()).
void wait_for_interrupt();

/// Blocks SIGINT and SIGTERM in the calling thread (call before threads start so that they all
/// inherit it; wait_for_interrupt then takes them).
void block_interrupts();

}  // namespace hybridnav::view
