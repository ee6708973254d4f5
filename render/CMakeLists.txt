# render/: offscreen OpenGL (OSMesa, core profile) drawing of frame descriptions and plots to PNG.
# Uses no other layer of the project but common/ (checked file output). OSMesa only: linking libGL as well leaves GL_VERSION null.
add_library(hybridnav_render STATIC
  canvas.cpp
  color.cpp
  font_atlas.cpp
  frame_renderer.cpp
  gl_api.cpp
  image.cpp
  offscreen_painter.cpp
  osmesa_context.cpp
  palette.cpp
  plot.cpp
  png_file.cpp
  polygon_triangulation.cpp
  rasterizer.cpp
  view_transform.cpp
)
target_link_libraries(hybridnav_render
  PUBLIC hybridnav_options
  PRIVATE hybridnav_common PkgConfig::OSMESA PkgConfig::FREETYPE PkgConfig::LIBPNG)

# A sample frame and plots written to /tmp (render-sample*.png), for looking at the style.
add_executable(render_sample EXCLUDE_FROM_ALL tools/render_sample.cpp)
target_link_libraries(render_sample PRIVATE hybridnav_render)
