# view/: the browser view (`hybridnav view`, `hybridnav run --live`, --html): a local HTTP server
# (Debian's cpp-httplib), the page's data made from run and campaign folders with pictures/'s
# scenes and plots, and the page itself (view/web/ and uPlot from npm, built into the program).
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)

set(HYBRIDNAV_WEB ${CMAKE_CURRENT_SOURCE_DIR}/web)
set(HYBRIDNAV_UPLOT ${HYBRIDNAV_WEB}/node_modules/uplot)
if(NOT EXISTS ${HYBRIDNAV_UPLOT}/dist/uPlot.iife.min.js)
  message(FATAL_ERROR "uPlot is missing from ${HYBRIDNAV_UPLOT}: run scripts/install-deps.sh "
                      "(it runs `npm ci` in view/web), then configure again")
endif()
file(READ ${HYBRIDNAV_UPLOT}/package.json HYBRIDNAV_UPLOT_PACKAGE)
string(JSON HYBRIDNAV_UPLOT_VERSION GET "${HYBRIDNAV_UPLOT_PACKAGE}" version)
set(HYBRIDNAV_ASSET_FILES
  index_html=${HYBRIDNAV_WEB}/index.html
  view_js=${HYBRIDNAV_WEB}/view.js
  view_css=${HYBRIDNAV_WEB}/view.css
  uplot_js=${HYBRIDNAV_UPLOT}/dist/uPlot.iife.min.js
  uplot_css=${HYBRIDNAV_UPLOT}/dist/uPlot.min.css)
set(HYBRIDNAV_ASSET_DEPENDS)
foreach(item IN LISTS HYBRIDNAV_ASSET_FILES)
  string(REGEX REPLACE "^[a-z_]+=" "" path "${item}")
  list(APPEND HYBRIDNAV_ASSET_DEPENDS ${path})
endforeach()
string(REPLACE ";" "|" HYBRIDNAV_ASSET_ARG "${HYBRIDNAV_ASSET_FILES}")
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/page_assets.cpp
  COMMAND ${CMAKE_COMMAND} "-DASSETS=${HYBRIDNAV_ASSET_ARG}" -DUPLOT_VERSION=${HYBRIDNAV_UPLOT_VERSION}
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/page_assets.cpp -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  DEPENDS ${HYBRIDNAV_ASSET_DEPENDS} ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  COMMENT "Embedding the view page's files (uPlot ${HYBRIDNAV_UPLOT_VERSION})"
  VERBATIM)

file(GLOB HYBRIDNAV_VIEW_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(hybridnav_view STATIC ${HYBRIDNAV_VIEW_SOURCES} ${CMAKE_CURRENT_BINARY_DIR}/page_assets.cpp)
target_link_libraries(hybridnav_view PUBLIC hybridnav_pictures hybridnav_campaigns hybridnav_engine hybridnav_options
  PRIVATE PkgConfig::HTTPLIB Threads::Threads)
