# python/: the hybridnav Python package (pybind11 from Debian's pybind11-dev), built as
# build/python/hybridnav/ (__init__.py and robotarium.py from python/hybridnav/, the extension
# _hybridnav.<abi>.so): `PYTHONPATH=build/python python3 -c "import hybridnav"`.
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
set(HYBRIDNAV_PACKAGE_BUILD_DIR ${CMAKE_CURRENT_BINARY_DIR}/hybridnav)
set_target_properties(hybridnav_python PROPERTIES OUTPUT_NAME _hybridnav LIBRARY_OUTPUT_DIRECTORY ${HYBRIDNAV_PACKAGE_BUILD_DIR})
target_link_libraries(hybridnav_python PRIVATE hybridnav_view hybridnav_pictures hybridnav_campaigns hybridnav_engine hybridnav_render hybridnav_options)
# The package's Python files, copied beside the extension (configure_file: re-copied when edited).
file(GLOB HYBRIDNAV_PACKAGE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/hybridnav/*.py)
foreach(f ${HYBRIDNAV_PACKAGE_SOURCES})
  get_filename_component(name ${f} NAME)
  configure_file(${f} ${HYBRIDNAV_PACKAGE_BUILD_DIR}/${name} COPYONLY)
endforeach()
# For tests/python: where the package is and the interpreter it is built for.
set(HYBRIDNAV_PYTHON_DIR ${CMAKE_CURRENT_BINARY_DIR} PARENT_SCOPE)
set(HYBRIDNAV_PYTHON_EXECUTABLE ${Python_EXECUTABLE} PARENT_SCOPE)

# `cmake --install build --prefix P` puts the package where P's Python finds it: a virtual
# environment's site-packages when P is one (P/pyvenv.cfg), else P/lib/pythonX.Y/dist-packages for
# Debian's interpreter (on its sys.path for P = /usr and /usr/local) or site-packages for another.
# -DHYBRIDNAV_PYTHON_INSTALL_DIR=dir (relative to the prefix) overrides; docs/robotarium.md.
execute_process(COMMAND ${Python_EXECUTABLE} -c
                "import sys, sysconfig; print('dist-packages' if 'deb_system' in sysconfig.get_scheme_names() else 'site-packages', end='')"
                OUTPUT_VARIABLE _site_dir)
set(HYBRIDNAV_PYTHON_INSTALL_DIR "" CACHE STRING "Where the Python package is installed, relative to the prefix (empty: chosen at install time)")
set(_py_version "${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}")
install(CODE "
  set(_dir \"${HYBRIDNAV_PYTHON_INSTALL_DIR}\")
  if(NOT _dir)
    if(EXISTS \"\${CMAKE_INSTALL_PREFIX}/pyvenv.cfg\")
      set(_dir lib/python${_py_version}/site-packages)
    else()
      set(_dir lib/python${_py_version}/${_site_dir})
    endif()
  endif()
  set(HYBRIDNAV_PYTHON_PACKAGE_DIR \"\${CMAKE_INSTALL_PREFIX}/\${_dir}/hybridnav\")
  file(INSTALL \"${HYBRIDNAV_PACKAGE_BUILD_DIR}/\" DESTINATION \"\${HYBRIDNAV_PYTHON_PACKAGE_DIR}\"
       FILES_MATCHING PATTERN \"*.py\" PATTERN \"_hybridnav*.so\" PATTERN \"__pycache__\" EXCLUDE)
  message(STATUS \"Python package: \${HYBRIDNAV_PYTHON_PACKAGE_DIR}\")
")
