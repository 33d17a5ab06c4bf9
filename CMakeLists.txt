cmake_minimum_required(VERSION 3.20)
# C is enabled because find_package(PCL) needs MPI::MPI_C (DESIGN §10).
project(mscale VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# lld links in 0.2 s instead of ~4 s per executable (DESIGN §10). No -march=native: it
# changes Eigen's alignment against Debian's prebuilt PCL and Ceres.
add_link_options(-fuse-ld=lld)
# No FMA contraction anywhere: the AVX2 and baseline builds of a kernel must round alike.
# -fno-math-errno: nothing reads errno after math calls, and with it sqrt vectorises.
add_compile_options(-Wall -Wextra -Wno-unused-parameter -ffp-contract=off -fno-math-errno)

# The sanitizer build (./run test, ./run fuzz) is built with clang-14: every module and its
# tests under ASan and UBSan, and, with clang, the libFuzzer targets of tests/fuzz.
option(MSCALE_SANITIZE "Build everything with ASan and UBSan, and the fuzz targets (clang)" OFF)
option(MSCALE_BENCH "Build the benchmarks" ON)
if(MSCALE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(TBB CONFIG REQUIRED)
# OpenVDB ships a Find module only; its folder also has a FindTBB.cmake, hence after TBB (DESIGN §10).
list(APPEND CMAKE_MODULE_PATH /usr/lib/x86_64-linux-gnu/cmake/OpenVDB)
find_package(OpenVDB REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(GTest REQUIRED)
include(GoogleTest)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)

enable_testing()
set(MSCALE_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH "Real data for tests (../shared/data)")

# --- library: one static library per module, dependencies point downward (DESIGN §1) ---
function(mscale_module name)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/lib/mscale/${name}/*.cpp)
  add_library(mscale_${name} STATIC ${srcs})
  target_include_directories(mscale_${name} PUBLIC ${CMAKE_SOURCE_DIR}/lib)
  target_link_libraries(mscale_${name} PUBLIC ${ARGN})
endfunction()

mscale_module(core Eigen3::Eigen Threads::Threads)
target_compile_definitions(mscale_core PUBLIC MSCALE_VERSION="${PROJECT_VERSION}")
mscale_module(io mscale_core)
# HDF5 stays private to io: no HDF5 type in a public header.
target_include_directories(mscale_io PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(mscale_io PRIVATE ${HDF5_C_LIBRARIES} z deflate TBB::tbb)

function(mscale_test module)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/${module}/*.cpp)
  add_executable(test_${module} ${srcs} ${CMAKE_SOURCE_DIR}/tests/support/test_support.cpp)
  target_include_directories(test_${module} PRIVATE ${CMAKE_SOURCE_DIR}/tests ${HDF5_INCLUDE_DIRS})
  target_link_libraries(test_${module} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main ${HDF5_C_LIBRARIES})
  target_compile_definitions(test_${module} PRIVATE
    MSCALE_DATA_DIR="${MSCALE_DATA_DIR}" MSCALE_BINARY="$<TARGET_FILE:mscale_cli>" MSCALE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  # One ctest entry per GoogleTest case, so that a case that needs ../shared/data and calls
  # GTEST_SKIP is reported as skipped by ctest, not hidden inside a passing executable.
  gtest_discover_tests(test_${module} TEST_PREFIX "${module}." EXTRA_ARGS --gtest_brief=1
                       DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 1200)
endfunction()

mscale_module(spatial mscale_core)
mscale_module(engine mscale_io mscale_spatial TBB::tbb)
mscale_module(fit mscale_engine mscale_spatial TBB::tbb)
# Lets the fixed-point kernels vectorise (the masked weights are computed speculatively); it
# changes no rounding.
target_compile_options(mscale_fit PRIVATE -fno-trapping-math)
mscale_module(synth mscale_io)
# Figures: cairo stays private to plot (no cairo type in a public header).
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
mscale_module(plot mscale_io)
target_link_libraries(mscale_plot PRIVATE PkgConfig::CAIRO)
mscale_module(multiscale mscale_fit mscale_engine mscale_plot TBB::tbb)
mscale_module(mesh mscale_core TBB::tbb)
mscale_module(ricci mscale_mesh TBB::tbb metis)
mscale_module(igss mscale_ricci)
mscale_module(simplify mscale_mesh)
mscale_module(volume mscale_mesh mscale_io mscale_spatial TBB::tbb)
target_link_libraries(mscale_volume PRIVATE OpenVDB::openvdb)
mscale_module(salient mscale_volume mscale_plot TBB::tbb)

add_library(mscale INTERFACE)
target_link_libraries(mscale INTERFACE mscale_core mscale_io mscale_spatial mscale_engine mscale_fit mscale_synth mscale_plot mscale_multiscale
                      mscale_mesh mscale_ricci mscale_igss mscale_simplify mscale_volume mscale_salient)

# --- the CLI: build/mscale ---
# The subcommands are an object library so that the fuzz targets call them as main() does.
file(GLOB tool_srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tools/*.cpp)
list(REMOVE_ITEM tool_srcs ${CMAKE_SOURCE_DIR}/tools/main.cpp)
add_library(mscale_tools OBJECT ${tool_srcs})
target_link_libraries(mscale_tools PUBLIC mscale)
add_executable(mscale_cli tools/main.cpp)
target_link_libraries(mscale_cli PRIVATE mscale_tools)
set_target_properties(mscale_cli PROPERTIES OUTPUT_NAME mscale RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# --- the Python package (python/): not under the sanitizers, which a Python process would
# need preloaded ---
option(MSCALE_PYTHON "Build the Python package mscale (pybind11)" ON)
if(MSCALE_PYTHON AND NOT MSCALE_SANITIZE)
  add_subdirectory(python)
endif()

# --- tests: one executable per module ---
# Reading figures back (PNG through cairo, SVG through libxml2) for the tests that write them.
pkg_check_modules(LIBXML2 REQUIRED IMPORTED_TARGET libxml-2.0)
add_library(mscale_test_figures STATIC ${CMAKE_SOURCE_DIR}/tests/support/figure_check.cpp)
target_include_directories(mscale_test_figures PUBLIC ${CMAKE_SOURCE_DIR}/tests)
target_link_libraries(mscale_test_figures PRIVATE PkgConfig::CAIRO PkgConfig::LIBXML2 mscale_plot GTest::gtest)
mscale_test(core mscale)
mscale_test(io mscale)
mscale_test(spatial mscale)
mscale_test(engine mscale)
mscale_test(fit mscale)
mscale_test(synth mscale)
mscale_test(plot mscale_plot mscale_test_figures)
mscale_test(multiscale mscale mscale_test_figures)
mscale_test(mesh mscale)
mscale_test(ricci mscale)
mscale_test(igss mscale)
mscale_test(simplify mscale)
mscale_test(volume mscale)
mscale_test(salient mscale mscale_test_figures)

# --- fuzz targets (tests/fuzz): built with the sanitizer build when the compiler is clang ---
if(MSCALE_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  add_subdirectory(tests/fuzz)
endif()

# --- benchmarks ---
if(MSCALE_BENCH)
  add_subdirectory(bench)
endif()
