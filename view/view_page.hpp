#pragma once
// The page as one HTML text: uPlot's and the view's scripts and styles inlined, so it needs no
// network. Served by `hybridnav view` (which loads data.json) or written with the data inside
// (--html: one self-contained file that opens offline).

#include <string>
#include <string_view>

namespace hybridnav::view {

/// How the page starts.
struct PageSettings {
  bool served{true};  ///< from the server: links to the run's files; false for --html
  bool live{false};   ///< follow /live (server-sent events) instead of loading data.json
  std::string title{"hybridnav view"};
};

/// The page. With data_json (a text from view_data.hpp) the data is embedded (every '<' escaped as
/// \u003c, so no text in it can end the script element); without it the page fetches data.json.
std::string page_html(const PageSettings& config, std::string_view data_json = {});

}  // namespace hybridnav::view
