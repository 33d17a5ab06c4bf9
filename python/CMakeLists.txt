# The Python package `mscale` (pybind11) in <build>/python/mscale: importable with
# PYTHONPATH=<build>/python, for Debian's /usr/bin/python3 and numpy.
# Debian's interpreter, whose numpy (python3-numpy) and dist-packages the package is for; another
# python3 first on PATH would get a module it cannot import.
set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the package is built for")
set(PYBIND11_FINDPYTHON ON)
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)

set(package_dir ${CMAKE_BINARY_DIR}/python/mscale)
# NO_EXTRAS: no -flto, whose GCC bitcode lld (add_link_options above) cannot link.
pybind11_add_module(mscale_python MODULE NO_EXTRAS
  src/module.cpp
  src/run.cpp
  src/points.cpp
  src/scans.cpp
  src/analysis.cpp
  src/meshes.cpp
  src/salient.cpp)
target_link_libraries(mscale_python PRIVATE mscale TBB::tbb)
set_target_properties(mscale_python PROPERTIES OUTPUT_NAME _mscale LIBRARY_OUTPUT_DIRECTORY ${package_dir})

# The pure-Python part of the package beside the extension, copied when it changes.
set(package_files __init__.py __init__.pyi py.typed)
foreach(f ${package_files})
  configure_file(${CMAKE_CURRENT_SOURCE_DIR}/mscale/${f} ${package_dir}/${f} COPYONLY)
endforeach()

# pytest over the package: the Python API against the CLI on real data (python/tests).
add_test(NAME python.pytest
         COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
set_tests_properties(python.pytest PROPERTIES TIMEOUT 1200
  ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;MSCALE_BUILD_DIR=${CMAKE_BINARY_DIR};MSCALE_BINARY=$<TARGET_FILE:mscale_cli>;MSCALE_DATA_DIR=${MSCALE_DATA_DIR};MSCALE_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
