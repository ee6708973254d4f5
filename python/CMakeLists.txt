# python/: the hybridnav Python module (pybind11 from Debian's pybind11-dev), built as
# build/python/hybridnav.<abi>.so: `PYTHONPATH=build/python python3 -c "import hybridnav"`.
# Debian's interpreter (/usr/bin/python3) is preferred: python3-numpy and python3-pytest are its
# packages, and a python3 earlier on PATH (pyenv, a venv) may lack them.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3.9 COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  message(STATUS "pybind11 or the Python headers not found: the Python module is skipped (scripts/install-deps.sh)")
  return()
endif()

pybind11_add_module(hybridnav_python NO_EXTRAS hybridnav_module.cpp sensor_bindings.cpp)  # no LTO: the libraries are not LTO objects
set_target_properties(hybridnav_python PROPERTIES OUTPUT_NAME hybridnav LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(hybridnav_python PRIVATE hybridnav_pictures hybridnav_campaigns hybridnav_engine hybridnav_render hybridnav_options)
# For tests/python: where the module is and the interpreter it is built for.
set(HYBRIDNAV_PYTHON_DIR ${CMAKE_CURRENT_BINARY_DIR} PARENT_SCOPE)
set(HYBRIDNAV_PYTHON_EXECUTABLE ${Python_EXECUTABLE} PARENT_SCOPE)

# Installed beside the libraries: PYTHONPATH=<prefix>/lib/python3/dist-packages.
install(TARGETS hybridnav_python LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages)
