# Tests of render/: pure geometry (no GL) and headless OSMesa rendering checked pixel by pixel.
hybridnav_add_test(test_render
  SOURCES
    test_canvas.cpp
    test_frame_renderer.cpp
    test_png_file.cpp
    test_plot.cpp
    test_rasterizer.cpp
    test_view_transform.cpp
  LIBS hybridnav_render)
