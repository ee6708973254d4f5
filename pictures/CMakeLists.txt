# pictures/: the scenes between the engine's outputs and render/: snapshot frames and videos from
# a run folder, the run and campaign plots, and the zero-set extraction the curves are drawn from.
# A library, so the Python module draws with the same code as the CLI.
file(GLOB HYBRIDNAV_PICTURES_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(hybridnav_pictures STATIC ${HYBRIDNAV_PICTURES_SOURCES})
target_link_libraries(hybridnav_pictures PUBLIC hybridnav_campaigns hybridnav_engine hybridnav_render hybridnav_options)
