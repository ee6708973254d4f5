#include "view/view_server.hpp"

#include "view/live_observer.hpp"
#include "view/served_folder.hpp"
#include "view/view_page.hpp"

#include <httplib.h>

#include <pthread.h>

#include <csignal>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <thread>

namespace hybridnav::view {

namespace fs = std::filesystem;

namespace {

// How often a live page's stream gets the samples made since its last write.
constexpr std::chrono::milliseconds kLiveBatchInterval{100};

std::string content_type(const fs::path& file) {
  const std::string ext = file.extension().string();
  if (ext == ".json") return "application/json";
  if (ext == ".csv" || ext == ".md" || ext == ".txt" || ext == ".yaml") return "text/plain; charset=utf-8";
  if (ext == ".png") return "image/png";
  if (ext == ".mp4") return "video/mp4";
  return "application/octet-stream";
}

void refuse(httplib::Response& res, int status, const std::string& why) {
  res.status = status;
  res.set_content("hybridnav view: " + why + "\n", "text/plain; charset=utf-8");
}

// One text/event-stream reply that follows the feed until it ends.
void serve_live(const std::shared_ptr<LiveFeed>& live, httplib::Response& res) {
  res.set_header("Cache-Control", "no-cache");
  struct Cursor {
    std::size_t next{0};
    std::uint64_t generation{0};
    bool scene_sent{false};
    bool ended{false};
  };
  auto cursor = std::make_shared<Cursor>();
  live->stream_opened();
  res.set_chunked_content_provider(
      "text/event-stream",
      [live, cursor](std::size_t, httplib::DataSink& sink) {
        if (cursor->ended) return false;
        // At most kLiveBatchInterval apart, each write with every sample made since the last
        // (one "samples" event of columns, live_observer.hpp): the run's thread only appends,
        // and the page handles few large events.
        if (cursor->scene_sent) std::this_thread::sleep_for(kLiveBatchInterval);
        const LiveFeed::Batch b = live->read(cursor->next, cursor->generation, std::chrono::milliseconds(100));
        std::string out;
        if (b.restarted || (!cursor->scene_sent && !b.scene.empty())) {
          // The first scene, or the run started again (Simulation.reset()): the page starts over.
          out += "event: scene\ndata: " + b.scene + "\n\n";
          cursor->scene_sent = true;
          cursor->generation = b.generation;
          cursor->next = 0;
        }
        if (cursor->scene_sent) {
          if (!b.samples.empty()) {
            out += "event: samples\ndata: ";
            append_live_batch_json(out, b.samples);
            out += "\n\n";
          }
          cursor->next += b.samples.size();
          if (b.finished) {
            out += std::string("event: end\ndata: {\"data\":") + (b.data_follows ? "true" : "false") + "}\n\n";
            cursor->ended = true;
          }
        }
        if (out.empty()) out = ": waiting\n\n";
        if (!sink.write(out.data(), out.size())) return false;
        if (cursor->ended) sink.done();
        return true;
      },
      [live](bool) { live->stream_closed(); });
}

}  // namespace

struct ViewServer::Impl {
  httplib::Server server;
  std::thread thread;
  ViewContent content;
  std::string page;
};

ViewServer::ViewServer(ViewContent content, ViewServerSettings options) : impl_(std::make_unique<Impl>()) {
  host_ = options.host;
  impl_->content = std::move(content);
  PageSettings config;
  config.served = true;
  config.live = impl_->content.live != nullptr;
  config.title = impl_->content.title;
  impl_->page = page_html(config);
  httplib::Server& s = impl_->server;
  ViewContent* c = &impl_->content;
  const std::string* page = &impl_->page;

  // Safe by default: GET (and HEAD) only; no "..", encoded dots or slashes anywhere in the target.
  s.set_pre_routing_handler([](const httplib::Request& req, httplib::Response& res) {
    if (req.method != "GET" && req.method != "HEAD") {
      refuse(res, 405, "only GET is served (read-only), not " + req.method);
      res.set_header("Allow", "GET, HEAD");
      return httplib::Server::HandlerResponse::Handled;
    }
    if (refused_target(req.target) || refused_target(req.path)) {
      refuse(res, 403, "refused path " + req.target);
      return httplib::Server::HandlerResponse::Handled;
    }
    // No compression: cpp-httplib 0.11 compresses with brotli at its slowest quality (1.2 s for a
    // 360 kB data.json here), which loopback does not need. The request is the server's own
    // non-const object, handed to this handler as const.
    const_cast<httplib::Request&>(req).headers.erase("Accept-Encoding");
    return httplib::Server::HandlerResponse::Unhandled;
  });
  s.Get("/", [page](const httplib::Request&, httplib::Response& res) {
    res.set_content(*page, "text/html; charset=utf-8");
  });
  s.Get("/index.html", [page](const httplib::Request&, httplib::Response& res) {
    res.set_content(*page, "text/html; charset=utf-8");
  });
  s.Get("/data.json", [c](const httplib::Request&, httplib::Response& res) {
    if (!c->data) return refuse(res, 404, "no data yet (the run is still running)");
    try {
      res.set_content(c->data(), "application/json");
    } catch (const std::exception& e) {
      refuse(res, 500, e.what());
    }
  });
  s.Get(R"(/data/cell/(\d{1,9})\.json)", [c](const httplib::Request& req, httplib::Response& res) {
    if (!c->cell_data) return refuse(res, 404, "not a campaign");
    try {
      res.set_content(c->cell_data(std::stoul(req.matches[1].str())), "application/json");
    } catch (const std::out_of_range& e) {
      refuse(res, 404, e.what());
    } catch (const std::exception& e) {
      refuse(res, 500, e.what());
    }
  });
  s.Get("/live", [c](const httplib::Request&, httplib::Response& res) {
    if (!c->live) return refuse(res, 404, "not a live run");
    serve_live(c->live, res);
  });
  s.Get(R"(/files/(\d{1,6})/(.+))", [c](const httplib::Request& req, httplib::Response& res) {
    const std::size_t k = std::stoul(req.matches[1].str());
    if (k >= c->folders.size()) return refuse(res, 404, "no folder " + req.matches[1].str());
    const auto file = served_file(c->folders[k], req.matches[2].str());
    if (!file) return refuse(res, 404, "no such file in the served folder: " + req.matches[2].str());
    std::ifstream in(*file, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    res.set_content(text.str(), content_type(*file));
  });
  // SO_REUSEADDR only: cpp-httplib's default adds SO_REUSEPORT, which lets a second server bind a
  // port in use (and share its requests) instead of failing.
  s.set_socket_options([](socket_t sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, reinterpret_cast<const void*>(&yes), sizeof(yes));
  });
  // Short keep-alive and read waits: stop() then ends within about a second.
  s.set_keep_alive_timeout(1);
  s.set_read_timeout(1, 0);
  s.set_error_handler([](const httplib::Request&, httplib::Response& res) {
    if (res.body.empty()) res.set_content("hybridnav view: " + std::to_string(res.status) + "\n", "text/plain");
  });

  if (options.port == 0) {
    port_ = s.bind_to_any_port(options.host);
    if (port_ < 0)
      throw ViewServerError("cannot listen on " + options.host + " (no free port, or not an address of this machine)");
  } else {
    if (!s.bind_to_port(options.host, options.port)) {
      throw ViewServerError("cannot listen on " + options.host + ":" + std::to_string(options.port) +
                            ": the port is in use (another hybridnav view?) or the address is not this machine's; "
                            "choose another --port, or leave --port out for a free one");
    }
    port_ = options.port;
  }
  impl_->thread = std::thread([this] {
    // The server's threads (this one and cpp-httplib's pool, started from it) take no signal: a
    // Ctrl-C goes to the program's own threads (Python's main thread, the CLI's signal thread).
    sigset_t set;
    sigfillset(&set);
    for (int sync : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) sigdelset(&set, sync);
    pthread_sigmask(SIG_BLOCK, &set, nullptr);
    impl_->server.listen_after_bind();
  });
  // stop() before the loop runs would not end it: wait until it does.
  for (int i = 0; i < 2000 && !impl_->server.is_running(); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

ViewServer::~ViewServer() { stop(); }

void ViewServer::stop() {
  if (!impl_) return;
  impl_->server.stop();
  if (impl_->thread.joinable()) impl_->thread.join();
}

std::string ViewServer::url() const {
  const std::string host = host_.find(':') != std::string::npos ? "[" + host_ + "]" : host_;
  return "http://" + (host == "0.0.0.0" ? std::string("127.0.0.1") : host) + ":" + std::to_string(port_) + "/";
}

void block_interrupts() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
}

void wait_for_interrupt() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  int sig = 0;
  sigwait(&set, &sig);
}

}  // namespace hybridnav::view
