# The Python package `obscura`: the native module _obscura next to obscura/__init__.py,
# assembled in the build tree (${CMAKE_CURRENT_BINARY_DIR}/package/obscura) and installed
# into the prefix's dist-packages for Debian's python3.
# Debian's python3 (where python3-numpy is), not whichever python3 comes first on PATH.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)
pybind11_add_module(_obscura obscura_module.cpp)
target_link_libraries(_obscura PRIVATE obscura_engine obscura_scenes)
# obscura.save's writer, imported on first use (OpenImageIO's start-up cost).
pybind11_add_module(_obscura_io io_module.cpp)
target_link_libraries(_obscura_io PRIVATE obscura_image)
obscura_warnings(_obscura_io)
obscura_warnings(_obscura)
set(OBSCURA_PYTHON_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR}/package CACHE INTERNAL "")
# For the tests' directory: find_package's Python3_EXECUTABLE is this directory's only.
set(OBSCURA_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} CACHE INTERNAL "")
set_target_properties(_obscura _obscura_io PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${OBSCURA_PYTHON_PACKAGE_DIR}/obscura)
# Copied at configure time; an edit re-runs the configure step.
configure_file(obscura/__init__.py ${OBSCURA_PYTHON_PACKAGE_DIR}/obscura/__init__.py COPYONLY)
configure_file(obscura/dask.py ${OBSCURA_PYTHON_PACKAGE_DIR}/obscura/dask.py COPYONLY)
# Relative to the install prefix: /usr/local/lib/python3.X/dist-packages, on Debian's python3 path.
set(OBSCURA_PYTHON_SITE lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages)
install(TARGETS _obscura _obscura_io LIBRARY DESTINATION ${OBSCURA_PYTHON_SITE}/obscura COMPONENT python)
install(FILES obscura/__init__.py obscura/dask.py DESTINATION ${OBSCURA_PYTHON_SITE}/obscura COMPONENT python)
