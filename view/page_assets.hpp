#pragma once
// The page's files, built into the program (view/embed_assets.cmake): uPlot's script and styles
// (npm, installed by scripts/install-deps.sh into view/web/node_modules) and the view's own.

#include <string_view>

namespace hybridnav::view::assets {

extern const std::string_view index_html;     ///< view/web/index.html (with @NAME@ placeholders)
extern const std::string_view view_js;        ///< view/web/view.js
extern const std::string_view view_css;       ///< view/web/view.css
extern const std::string_view uplot_js;       ///< uplot/dist/uPlot.iife.min.js
extern const std::string_view uplot_css;      ///< uplot/dist/uPlot.min.css
extern const std::string_view uplot_version;  ///< uPlot's version, from its package.json

}  // namespace hybridnav::view::assets
