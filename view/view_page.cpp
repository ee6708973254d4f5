#include "view/view_page.hpp"

#include "view/page_assets.hpp"

#include <nlohmann/json.hpp>

namespace hybridnav::view {

namespace {

// Replaces the first @NAME@ in text with value.
void fill(std::string& text, std::string_view name, std::string_view value) {
  const std::string key = "@" + std::string(name) + "@";
  const auto at = text.find(key);
  if (at != std::string::npos) text.replace(at, key.size(), value);
}

std::string escape_script_text(std::string_view json) {
  std::string out;
  out.reserve(json.size() + 64);
  for (char c : json) {
    if (c == '<')
      out += "\\u003c";
    else
      out += c;
  }
  return out;
}

std::string escape_html(std::string_view s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

}  // namespace

std::string page_html(const PageSettings& config, std::string_view data_json) {
  std::string page(assets::index_html);
  const nlohmann::json cfg{{"served", config.served}, {"live", config.live}, {"uplot", assets::uplot_version}};
  // Filled in document order, so a placeholder-like text inside an asset is never replaced.
  fill(page, "TITLE", escape_html(config.title));
  fill(page, "CONFIG", escape_script_text(cfg.dump()));
  fill(page, "UPLOT_CSS", assets::uplot_css);
  fill(page, "VIEW_CSS", assets::view_css);
  const auto at = page.find("@UPLOT_JS@");
  std::string tail = page.substr(at + 10);
  page.resize(at);
  page += assets::uplot_js;
  fill(tail, "DATA", escape_script_text(data_json));
  const auto js = tail.find("@VIEW_JS@");
  tail.replace(js, 9, assets::view_js);
  return page + tail;
}

}  // namespace hybridnav::view
