#include "cli/commands.hpp"
#include "common/file_output.hpp"
#include "engine/run_folder_contents.hpp"
#include "pictures/run_pictures.hpp"
#include "view/view_data.hpp"
#include "view/view_page.hpp"
#include "view/view_server.hpp"

#include <filesystem>
#include <iostream>
#include <memory>
#include <mutex>

namespace hybridnav::cli {

namespace {

struct ViewOptions {
  std::vector<std::string> paths;
  std::string html;
  std::string host{"127.0.0.1"};
  int port{0};
};

// The page data of the named folders: one campaign, or run folders.
struct ViewSource {
  bool campaign{false};
  std::vector<std::filesystem::path> dirs;
  std::string data;  // data.json
};

ViewSource read_source(const std::vector<std::string>& paths) {
  ViewSource s;
  for (const auto& p : paths) s.dirs.emplace_back(p);
  for (const auto& d : s.dirs) {
    if (!std::filesystem::is_directory(d)) throw pictures::PictureInputError(d.string() + ": no such folder");
  }
  if (s.dirs.size() == 1 && view::is_campaign_folder(s.dirs.front())) {
    s.campaign = true;
    s.data = view::campaign_view_json(s.dirs.front());
    return s;
  }
  for (const auto& d : s.dirs) {
    if (view::is_campaign_folder(d)) {
      throw pictures::PictureInputError(d.string() + " is a campaign: view it alone (hybridnav view " + d.string() +
                                        ")");
    }
  }
  s.data = view::runs_view_json(s.dirs);
  return s;
}

}  // namespace

CommandRunner add_view_command(CLI::App& app) {
  auto opts = std::make_shared<ViewOptions>();
  CLI::App* cmd = app.add_subcommand(
      "view",
      "Show runs or a campaign in the browser: serves a page on 127.0.0.1 (the arena as the snapshots\n"
      "draw it, a time slider, the run plots; several runs side by side or overlaid; a campaign's\n"
      "cells) until Ctrl-C. With --html FILE, writes the same page with the data inside instead.");
  cmd->add_option("RUN", opts->paths,
                  "run folders (hybridnav run --out), or one campaign folder (hybridnav sweep --out)")
      ->required();
  cmd->add_option("--html", opts->html, "write one self-contained HTML file (opens offline) instead of serving");
  cmd->add_option("--host", opts->host, "address to listen on (default 127.0.0.1: this machine only)");
  cmd->add_option("--port", opts->port, "port (default: a free one; a port in use is an error)")
      ->check(CLI::Range(1, 65535));
  return [opts, cmd]() {
    ViewSource source;
    try {
      source = read_source(opts->paths);
    } catch (const common::OutputError&) {
      throw;
    } catch (const std::runtime_error& e) {  // RunFolderError, PictureInputError, CampaignMergeError
      std::cerr << "hybridnav view: " << e.what() << "\n";
      return static_cast<int>(kInvalidInput);
    }
    if (!opts->html.empty()) {
      std::string data = source.data;
      if (source.campaign) {
        // Every cell's runs go inside too: the file has no server to ask.
        std::string cells = ",\"cells_data\":{";
        const std::size_t count = nlohmann::json::parse(source.data)["campaign"]["cells"].size();
        for (std::size_t cell = 0; cell < count; ++cell) {
          if (cell) cells += ',';
          cells += "\"" + std::to_string(cell) + "\":" + view::campaign_cell_json(source.dirs.front(), cell);
        }
        data.insert(data.size() - 1, cells + "}");
      }
      view::PageSettings config;
      config.served = false;
      common::write_file_atomically(opts->html, view::page_html(config, data));
      std::cout << "hybridnav view: wrote " << opts->html << " ("
                << (source.campaign ? "a campaign" : std::to_string(source.dirs.size()) + " run(s)")
                << ", self-contained: open it in any browser)\n";
      return static_cast<int>(kOk);
    }
    view::ViewContent content;
    content.folders = source.dirs;
    const auto data = std::make_shared<std::string>(std::move(source.data));
    content.data = [data] { return *data; };
    if (source.campaign) {
      const auto dir = source.dirs.front();
      auto cache = std::make_shared<std::map<std::size_t, std::string>>();
      auto mutex = std::make_shared<std::mutex>();
      content.cell_data = [dir, cache, mutex](std::size_t cell) {
        std::lock_guard lock(*mutex);
        auto it = cache->find(cell);
        if (it == cache->end()) it = cache->emplace(cell, view::campaign_cell_json(dir, cell)).first;
        return it->second;
      };
    }
    view::ViewServerSettings server_options;
    server_options.host = opts->host;
    server_options.port = opts->port;
    view::block_interrupts();
    std::unique_ptr<view::ViewServer> server;
    try {
      server = std::make_unique<view::ViewServer>(std::move(content), server_options);
    } catch (const view::ViewServerError& e) {
      std::cerr << "hybridnav view: " << e.what() << "\n";
      return static_cast<int>(kInvalidInput);
    }
    if (cmd->count("--host") && opts->host != "127.0.0.1" && opts->host != "localhost") {
      std::cerr << "hybridnav view: listening on " << opts->host
                << ", not only 127.0.0.1: whoever reaches this address can read the served folders\n";
    }
    std::cout << "hybridnav view: " << server->url() << " (" << (source.campaign ? "campaign " : "")
              << source.dirs.size() << " folder(s), read-only; Ctrl-C stops)" << std::endl;
    view::wait_for_interrupt();
    server->stop();
    return static_cast<int>(kOk);
  };
}

}  // namespace hybridnav::cli
