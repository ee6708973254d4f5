# `cmake --install build --prefix P`: the hybridnav executable, the libraries, their public headers
# (P/include/hybridnav/<layer>/*.hpp) and the package files (P/lib/cmake/hybridnav/), so that
# another project can find_package(hybridnav REQUIRED) and link hybridnav::engine, ... .
include(CMakePackageConfigHelpers)

set(HYBRIDNAV_PACKAGE_TARGETS
  hybridnav_options:options hybridnav_common:common hybridnav_controller:controller hybridnav_world_geometry:world_geometry
  hybridnav_worlds:worlds hybridnav_robots:robots
  hybridnav_engine:engine hybridnav_campaigns:campaigns hybridnav_render:render hybridnav_pictures:pictures)
foreach(entry ${HYBRIDNAV_PACKAGE_TARGETS})
  string(REPLACE ":" ";" pair ${entry})
  list(GET pair 0 target)
  list(GET pair 1 short)
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${short})
  add_library(hybridnav::${short} ALIAS ${target})  # the same names inside this build
  list(APPEND HYBRIDNAV_EXPORTED ${target})
endforeach()

install(TARGETS ${HYBRIDNAV_EXPORTED} EXPORT hybridnavTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hybridnav)
install(TARGETS hybridnav RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(layer common controller worlds robots engine render pictures)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${layer}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hybridnav/${layer}
          FILES_MATCHING PATTERN "*.hpp" PATTERN "tools" EXCLUDE)
endforeach()

set(HYBRIDNAV_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/hybridnav)
install(EXPORT hybridnavTargets NAMESPACE hybridnav:: DESTINATION ${HYBRIDNAV_CMAKE_DIR})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/hybridnavConfig.cmake.in
  ${PROJECT_BINARY_DIR}/hybridnavConfig.cmake INSTALL_DESTINATION ${HYBRIDNAV_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/hybridnavConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/hybridnavConfig.cmake ${PROJECT_BINARY_DIR}/hybridnavConfigVersion.cmake
        DESTINATION ${HYBRIDNAV_CMAKE_DIR})
