cmake_minimum_required(VERSION 3.20)
# C is enabled because FindHDF5 compiles a C test and find_package(PCL) needs MPI::MPI_C (DESIGN §10).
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

include(GNUInstallDirs)
# Find modules for the dependencies that ship no CMake package; installed beside mscaleConfig.cmake,
# which finds the dependencies the same way for a program that uses the installed library.
list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(TBB CONFIG REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(ZLIB REQUIRED)  # the io tests decode the store's chunks with a second inflater
find_package(METIS REQUIRED)
# Abseil's flat hash tables (the normals' orientation cells).
find_package(absl CONFIG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(mscale_deflate REQUIRED IMPORTED_TARGET libdeflate)
pkg_check_modules(mscale_cairo REQUIRED IMPORTED_TARGET cairo)
# The HTTP server of `mscale view` (Debian libcpp-httplib-dev): private to the view module.
pkg_check_modules(mscale_httplib REQUIRED IMPORTED_TARGET cpp-httplib)
# OpenVDB ships a Find module only, in its library folder; that folder also has a FindTBB.cmake,
# hence after TBB (DESIGN §10).
include(mscaleOpenVDBModuleDir)
list(APPEND CMAKE_MODULE_PATH ${MSCALE_OPENVDB_MODULE_DIR})
find_package(OpenVDB REQUIRED)
find_package(GTest REQUIRED)
# The CLI's parser (header-only; tools/ only, not part of the installed package).
find_package(CLI11 CONFIG REQUIRED)
include(GoogleTest)
# PCL by path, for the tests of mscale/pcl.h and the benchmarks: find_package(PCL) would pull VTK and Qt.
find_path(PCL_INCLUDE pcl/point_types.h PATH_SUFFIXES pcl-1.13 pcl-1.12 REQUIRED)

enable_testing()
set(MSCALE_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH "Real data for tests (../shared/data)")

# --- library: one static library per module, dependencies point downward (DESIGN §1) ---
# Sources are listed, not globbed: the build says what each library holds, and a file that
# appears in the folder is not compiled in by accident. Each module is installed and exported as
# mscale::<name>.
function(mscale_module name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "SOURCES;PUBLIC;PRIVATE")
  # Modules come after the modules they use: mscale.pc lists them in reverse of this order.
  foreach(dep IN LISTS arg_PUBLIC arg_PRIVATE)
    if(dep MATCHES "^mscale_" AND NOT TARGET ${dep})
      message(FATAL_ERROR "mscale_module(${name}): declare ${dep} before the modules that use it")
    endif()
  endforeach()
  list(TRANSFORM arg_SOURCES PREPEND ${CMAKE_SOURCE_DIR}/lib/mscale/${name}/)
  add_library(mscale_${name} STATIC ${arg_SOURCES})
  target_include_directories(mscale_${name} PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/lib>
                                                   $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(mscale_${name} PUBLIC ${arg_PUBLIC} PRIVATE ${arg_PRIVATE})
  set_target_properties(mscale_${name} PROPERTIES EXPORT_NAME ${name})
  install(TARGETS mscale_${name} EXPORT mscaleTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  set_property(GLOBAL APPEND PROPERTY MSCALE_MODULES ${name})
  # For tests/check_module_includes.cmake (the test build.module_includes).
  string(APPEND MSCALE_DEPS_TEXT "set(MSCALE_PUBLIC_${name} \"${arg_PUBLIC}\")\n"
                                 "set(MSCALE_PRIVATE_${name} \"${arg_PRIVATE}\")\n")
  set(MSCALE_DEPS_TEXT "${MSCALE_DEPS_TEXT}" PARENT_SCOPE)
endfunction()

mscale_module(core
  SOURCES
    config.cpp
    huge_pages.cpp
    json_writer.cpp
    param_text.cpp
    point_set.cpp
    progress.cpp
    raw_file.cpp
    run_context.cpp
    scalar_type.cpp
    signal_cleanup.cpp
    units.cpp
  # TBB: a run context holds its threads as a tbb::task_arena (core/run_context.h).
  PUBLIC Eigen3::Eigen Threads::Threads TBB::tbb)
target_compile_definitions(mscale_core PUBLIC MSCALE_VERSION="${PROJECT_VERSION}")
# The headers need C++17 (std::optional, std::string_view): programs that link mscale get it too.
target_compile_features(mscale_core PUBLIC cxx_std_17)
if(MSCALE_SANITIZE)
  # Instrumented static libraries need the sanitizer runtimes in whatever program links them,
  # the installed package's users included.
  target_link_options(mscale_core INTERFACE -fsanitize=address,undefined)
endif()

# Each module links the modules its own sources include (tests/check_module_includes.cmake checks
# it), PUBLIC when a header includes them.
# HDF5 stays private to io: no HDF5 type in a public header.
mscale_module(io
  SOURCES
    byte_source.cpp
    conf_reader.cpp
    hdf5_store.cpp
    las_reader.cpp
    lzf.cpp
    memory_reader.cpp
    pcd_reader.cpp
    ply_reader.cpp
    scale_label.cpp
    scan_reader.cpp
    scan_writer.cpp
    store_attributes.cpp
    store_layout.cpp
    text_readers.cpp
  PUBLIC mscale_core
  PRIVATE HDF5::HDF5 PkgConfig::mscale_deflate TBB::tbb)

mscale_module(spatial
  SOURCES
    kd_tree.cpp
    radius_block.cpp
    spacing.cpp
  PUBLIC mscale_core)

mscale_module(engine
  SOURCES
    engine.cpp
    rank_plan.cpp
    ranks.cpp
    tile_grid.cpp
    tile_scheduler.cpp
    work_dir.cpp
  PUBLIC mscale_io mscale_spatial TBB::tbb)

mscale_module(fit
  SOURCES
    gls.cpp
    local_points.cpp
    normal_orientation.cpp
    normal_params.cpp
    normals.cpp
    pca_normal.cpp
  PUBLIC mscale_engine mscale_spatial TBB::tbb
  PRIVATE absl::flat_hash_map)
# Lets the fixed-point kernels vectorise (the masked weights are computed speculatively); it
# changes no rounding.
target_compile_options(mscale_fit PRIVATE -fno-trapping-math)

mscale_module(synth
  SOURCES
    shape_params.cpp
    shapes.cpp
  PUBLIC mscale_io
  PRIVATE TBB::tbb)

# Figures: cairo stays private to plot (no cairo type in a public header).
mscale_module(plot
  SOURCES
    figure.cpp
    ticks.cpp
  PUBLIC mscale_io
  PRIVATE PkgConfig::mscale_cairo)

mscale_module(multiscale
  SOURCES
    analysis_arrays.cpp
    analyze.cpp
    analyze_params.cpp
    edit.cpp
    equalizer.cpp
    pertinence.cpp
    pertinent_scales.cpp
    projection.cpp
    region.cpp
    scale_cluster_params.cpp
    scale_clusters.cpp
  PUBLIC mscale_fit mscale_engine mscale_plot TBB::tbb)

mscale_module(mesh
  SOURCES
    embedding.cpp
    geodesic_ball.cpp
    intrinsic_geometry.cpp
    surface_mesh.cpp
  PUBLIC mscale_core TBB::tbb
  PRIVATE absl::flat_hash_map)

mscale_module(ricci
  SOURCES
    circle_packing.cpp
    curvature_jacobian.cpp
    edge_matrix.cpp
    partitioned_flow.cpp
    ricci_flow.cpp
  PUBLIC mscale_mesh TBB::tbb
  PRIVATE METIS::METIS)

mscale_module(igss
  SOURCES
    descriptor.cpp
    igss_params.cpp
    keypoints.cpp
    pipeline.cpp
    saliency.cpp
    scale_space.cpp
  PUBLIC mscale_ricci)

mscale_module(simplify
  SOURCES
    quadric_simplify.cpp
    simplify_params.cpp
  PUBLIC mscale_mesh)

# OpenVDB stays private to volume (DESIGN §1), in a module of its own that the first VdbSolid
# loads (lib/mscale/volume/vdb_module.h): linked into every program, libopenvdb's relocations
# cost 47 ms at each start.
mscale_module(volume
  SOURCES
    curvature.cpp
    curvature_params.cpp
    integral_invariants.cpp
    solid_columns.cpp
    vdb_solid.cpp
  PUBLIC mscale_mesh mscale_spatial TBB::tbb
  PRIVATE ${CMAKE_DL_LIBS})
add_library(mscale_vdb MODULE lib/mscale/volume/vdb_module.cpp)
target_include_directories(mscale_vdb PRIVATE ${CMAKE_SOURCE_DIR}/lib)
target_link_libraries(mscale_vdb PRIVATE OpenVDB::openvdb)
set_target_properties(mscale_vdb PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR} CXX_VISIBILITY_PRESET hidden)
install(TARGETS mscale_vdb LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/mscale)
file(RELATIVE_PATH vdb_from_bindir ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}
     ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}/mscale/libmscale_vdb.so)
# The module's build identity: a loader takes only a module whose interface and source are its own.
file(SHA256 ${CMAKE_SOURCE_DIR}/lib/mscale/volume/vdb_module.h vdb_header_hash)
file(SHA256 ${CMAKE_SOURCE_DIR}/lib/mscale/volume/vdb_module.cpp vdb_source_hash)
string(SHA256 vdb_build_id "${PROJECT_VERSION} ${vdb_header_hash} ${vdb_source_hash}")
string(SUBSTRING "${vdb_build_id}" 0 16 vdb_build_id)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${CMAKE_SOURCE_DIR}/lib/mscale/volume/vdb_module.h ${CMAKE_SOURCE_DIR}/lib/mscale/volume/vdb_module.cpp)
set(vdb_build_id "${PROJECT_VERSION}-${vdb_build_id}")
target_compile_definitions(mscale_vdb PRIVATE MSCALE_VDB_BUILD_ID="${vdb_build_id}")
target_compile_definitions(mscale_volume PRIVATE
  MSCALE_VDB_BUILD_ID="${vdb_build_id}"
  MSCALE_VDB_MODULE_BUILD_PATH="$<TARGET_FILE:mscale_vdb>"
  MSCALE_VDB_MODULE_INSTALL_PATH="${CMAKE_INSTALL_FULL_LIBDIR}/mscale/libmscale_vdb.so"
  MSCALE_VDB_MODULE_FROM_BINDIR="${vdb_from_bindir}")
add_dependencies(mscale_volume mscale_vdb)
string(APPEND MSCALE_DEPS_TEXT "set(MSCALE_PLUGIN_SOURCES \"volume/vdb_module.cpp\")\n"
                               "set(MSCALE_PLUGIN_LIBS_vdb_module \"OpenVDB::openvdb\")\n")

mscale_module(salient
  SOURCES
    embedding.cpp
    pipeline.cpp
    salient_features.cpp
    salient_params.cpp
    spin_image.cpp
    surface_descriptors.cpp
    viewpoints.cpp
  PUBLIC mscale_volume mscale_plot TBB::tbb)

# Run and write (DESIGN §1): what the CLI and Python call; the one module above the algorithms
# that writes files. HDF5 itself stays behind io.
mscale_module(app
  SOURCES
    analysis_file.cpp
    analysis_store.cpp
    analyze_run.cpp
    curvature_store.cpp
    edit_output.cpp
    export_fields.cpp
    igss_store.cpp
    normals_run.cpp
    salient_outputs.cpp
    view_data.cpp
  PUBLIC mscale_multiscale mscale_salient mscale_igss mscale_io)

# The browser equalizer (`mscale view`, seed 002 §5): the page's files (web/) are compiled in, so
# that an installed mscale serves them; cpp-httplib stays private to view.
set(MSCALE_WEB_FILES index.html viewer.js style.css)
set(web_sources ${MSCALE_WEB_FILES})
list(TRANSFORM web_sources PREPEND ${CMAKE_SOURCE_DIR}/web/)
list(JOIN MSCALE_WEB_FILES "," web_list)  # a ; would split the shell command
add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/generated/web_assets.cpp
  COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_BINARY_DIR}/generated/web_assets.cpp -DFILES=${web_list}
          -DWEB_DIR=${CMAKE_SOURCE_DIR}/web -P ${CMAKE_SOURCE_DIR}/cmake/embed_assets.cmake
  DEPENDS ${web_sources} ${CMAKE_SOURCE_DIR}/cmake/embed_assets.cmake
  COMMENT "Embedding web/ into the view module" VERBATIM)
mscale_module(view
  SOURCES
    server.cpp
    session.cpp
  PUBLIC mscale_app
  PRIVATE PkgConfig::mscale_httplib)
target_sources(mscale_view PRIVATE ${CMAKE_BINARY_DIR}/generated/web_assets.cpp)

# mscale::mscale, every module.
get_property(MSCALE_MODULES GLOBAL PROPERTY MSCALE_MODULES)
list(TRANSFORM MSCALE_MODULES PREPEND mscale_ OUTPUT_VARIABLE module_targets)
add_library(mscale INTERFACE)
target_link_libraries(mscale INTERFACE ${module_targets})

# --- the CLI: build/mscale ---
# The subcommands are an object library so that the fuzz targets call them as main() does.
add_library(mscale_tools OBJECT
  tools/cmd_analyze.cpp
  tools/cmd_curvature.cpp
  tools/cmd_edit.cpp
  tools/cmd_export.cpp
  tools/cmd_igss.cpp
  tools/cmd_info.cpp
  tools/cmd_normals.cpp
  tools/cmd_salient.cpp
  tools/cmd_scales.cpp
  tools/cmd_simplify.cpp
  tools/cmd_synth.cpp
  tools/cli_context.cpp
  tools/command_line.cpp
  tools/command_lines.cpp
  tools/cmd_view.cpp
  tools/engine_options.cpp
  tools/large_allocations.cpp
  tools/mpi_ranks.cpp
  tools/output_claim.cpp)
# CLI11 costs about 5.6 s a translation unit: only tools/command_line.cpp includes it.
target_link_libraries(mscale_tools PUBLIC mscale PRIVATE CLI11::CLI11)
# Distributed runs (issue 17): OpenMPI, for the CLI only (tools/mpi_ranks.cpp is the one unit
# that includes mpi.h); the library and the Python package never load it.
find_package(MPI REQUIRED COMPONENTS C)
target_link_libraries(mscale_tools PUBLIC MPI::MPI_C)
set_source_files_properties(tools/mpi_ranks.cpp PROPERTIES COMPILE_DEFINITIONS OMPI_SKIP_MPICXX)
add_executable(mscale_cli tools/main.cpp)
target_link_libraries(mscale_cli PRIVATE mscale_tools)
set_target_properties(mscale_cli PROPERTIES OUTPUT_NAME mscale RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# --- the installed package: headers, libraries, the CLI, CMake package and pkg-config file ---
include(cmake/mscalePackage.cmake)

# --- the Python package (python/): not under the sanitizers, which a Python process would
# need preloaded ---
option(MSCALE_PYTHON "Build the Python package mscale (pybind11)" ON)
if(MSCALE_PYTHON AND NOT MSCALE_SANITIZE)
  add_subdirectory(python)
endif()

# --- tests: one executable per module ---
function(mscale_test module)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "SOURCES;LIBS")
  list(TRANSFORM arg_SOURCES PREPEND ${CMAKE_SOURCE_DIR}/tests/${module}/)
  add_executable(test_${module} ${arg_SOURCES} ${CMAKE_SOURCE_DIR}/tests/support/test_support.cpp)
  target_include_directories(test_${module} PRIVATE ${CMAKE_SOURCE_DIR}/tests)
  target_link_libraries(test_${module} PRIVATE ${arg_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(test_${module} PRIVATE
    MSCALE_DATA_DIR="${MSCALE_DATA_DIR}" MSCALE_BINARY="$<TARGET_FILE:mscale_cli>" MSCALE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  # One ctest entry per GoogleTest case, so that a case that needs ../shared/data and calls
  # GTEST_SKIP is reported as skipped by ctest, not hidden inside a passing executable.
  gtest_discover_tests(test_${module} TEST_PREFIX "${module}." EXTRA_ARGS --gtest_brief=1
                       DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 1200)
  set_property(GLOBAL APPEND PROPERTY MSCALE_TESTS ${module})
  string(APPEND MSCALE_DEPS_TEXT "set(MSCALE_TEST_LIBS_${module} \"${arg_LIBS}\")\n")
  set(MSCALE_DEPS_TEXT "${MSCALE_DEPS_TEXT}" PARENT_SCOPE)
endfunction()

# Reading figures back (PNG through cairo, SVG through libxml2) for the tests that write them.
pkg_check_modules(LIBXML2 REQUIRED IMPORTED_TARGET libxml-2.0)
add_library(mscale_test_figures STATIC ${CMAKE_SOURCE_DIR}/tests/support/figure_check.cpp)
target_include_directories(mscale_test_figures PUBLIC ${CMAKE_SOURCE_DIR}/tests)
target_link_libraries(mscale_test_figures PRIVATE PkgConfig::mscale_cairo PkgConfig::LIBXML2 mscale_plot GTest::gtest)
# Each test links its own module, and only the modules its own code calls that the module does
# not already reach: the module's declared dependencies must then suffice for it to link, and
# tests/check_module_includes.cmake checks the includes against the same declarations.
mscale_test(core       LIBS mscale_core SOURCES test_bit_round.cpp test_config.cpp test_core.cpp test_radix_sort.cpp test_run_context.cpp)
# The io tests open stores with HDF5 directly, and build k-d trees over what they read.
mscale_test(io         LIBS mscale_io mscale_spatial HDF5::HDF5 ZLIB::ZLIB
                       SOURCES test_bad_input.cpp test_bad_stores.cpp test_formats.cpp test_hdf5.cpp
                               test_messages.cpp test_ply.cpp test_real_data.cpp)
mscale_test(spatial    LIBS mscale_spatial SOURCES test_kd_tree.cpp)
mscale_test(engine     LIBS mscale_engine mscale_synth SOURCES test_engine.cpp test_faults.cpp test_rank_plan.cpp test_refusals.cpp test_run_context.cpp
                            test_tile_scheduler.cpp)
mscale_test(fit        LIBS mscale_fit mscale_synth SOURCES test_gls.cpp test_normals.cpp)
mscale_test(synth      LIBS mscale_synth SOURCES test_synth.cpp)
mscale_test(plot       LIBS mscale_plot mscale_test_figures SOURCES test_plot.cpp)
# The multiscale tests read and write analysis stores through app (openAnalysis, saveAnalysis).
mscale_test(multiscale LIBS mscale_multiscale mscale_app mscale_synth mscale_test_figures
                       SOURCES test_analyze.cpp test_analyze_memory.cpp test_edit_outputs.cpp test_pertinence.cpp test_scales.cpp)
# The mesh and ricci tests read their meshes with io::readScan.
mscale_test(mesh       LIBS mscale_mesh mscale_io SOURCES test_mesh.cpp)
mscale_test(ricci      LIBS mscale_ricci mscale_io SOURCES test_jacobian.cpp test_ricci.cpp)
# The igss, volume and simplify tests read meshes and the CLI's stores with io.
mscale_test(igss       LIBS mscale_igss mscale_io SOURCES test_descriptor.cpp test_igss.cpp)
# Saliency-weighted simplification takes its weights from the IGSS pipeline.
mscale_test(simplify   LIBS mscale_simplify mscale_igss mscale_io SOURCES test_simplify.cpp)
mscale_test(volume     LIBS mscale_volume mscale_io SOURCES test_curvature_cli.cpp test_integral_invariants.cpp test_vdb_reference.cpp)
# The salient tests check the colours of the views app writes.
mscale_test(salient    LIBS mscale_salient mscale_app mscale_test_figures SOURCES test_salient.cpp test_salient_config.cpp)
# The store layout against the stores the CLI writes and docs/hdf5-layout.md.
mscale_test(app        LIBS mscale_app SOURCES test_runs.cpp test_store_layout.cpp)
# The server in-process and over HTTP (cpp-httplib's client), and the CLI's edit to compare with.
mscale_test(view       LIBS mscale_view PkgConfig::mscale_httplib SOURCES test_server.cpp)
# The page in headless Chromium (tests/browser; skipped, 77, without playwright-core or chromium).
find_program(MSCALE_NODE node)
if(MSCALE_NODE)
  add_test(NAME view.browser COMMAND ${MSCALE_NODE} ${CMAKE_SOURCE_DIR}/tests/browser/view_test.mjs
           --mscale $<TARGET_FILE:mscale_cli> --out ${CMAKE_SOURCE_DIR}/out/browser)
  set_tests_properties(view.browser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
endif()
# mscale/pcl.h is header-only over core; its test estimates normals, hence fit.
mscale_test(pcl        LIBS mscale_fit SOURCES test_pcl.cpp)
target_include_directories(test_pcl SYSTEM PRIVATE ${PCL_INCLUDE})

# The CLI: its --help against its parser, its configs (tests/tools), and its exit codes, case by
# case, against the table recorded before the move to CLI11. Not an mscale_test(): tools/ is
# not a module, it links them all.
add_executable(test_tools ${CMAKE_SOURCE_DIR}/tests/tools/test_cli.cpp ${CMAKE_SOURCE_DIR}/tests/support/test_support.cpp)
target_include_directories(test_tools PRIVATE ${CMAKE_SOURCE_DIR}/tests ${CMAKE_SOURCE_DIR}/tools)
target_link_libraries(test_tools PRIVATE mscale_tools GTest::gtest GTest::gtest_main)
target_compile_definitions(test_tools PRIVATE
  MSCALE_DATA_DIR="${MSCALE_DATA_DIR}" MSCALE_BINARY="$<TARGET_FILE:mscale_cli>" MSCALE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(test_tools TEST_PREFIX "tools." EXTRA_ARGS --gtest_brief=1 DISCOVERY_MODE PRE_TEST
                     PROPERTIES TIMEOUT 1200)
add_test(NAME tools.cli_cases
         COMMAND bash ${CMAKE_SOURCE_DIR}/tests/tools/cli_cases.sh $<TARGET_FILE:mscale_cli>
                 ${CMAKE_SOURCE_DIR}/tests/tools/cli_cases.tsv ${CMAKE_SOURCE_DIR} ${MSCALE_DATA_DIR})
set_tests_properties(tools.cli_cases PROPERTIES TIMEOUT 600)

# Distributed runs: mpirun of the CLI at 1 to 4 ranks against one process, bitwise; a rank
# killed and resumed; bad input (tests/mpi, pytest with h5py). Not under the sanitizers, whose
# leak checker stops on OpenMPI's own allocations at exit.
if(NOT MSCALE_SANITIZE)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the package is built for")  # with h5py (DESIGN §10)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME mpi.pytest COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_SOURCE_DIR}/tests/mpi)
  set_tests_properties(mpi.pytest PROPERTIES TIMEOUT 900
    ENVIRONMENT "MSCALE_BINARY=$<TARGET_FILE:mscale_cli>;MSCALE_DATA_DIR=${MSCALE_DATA_DIR}")
endif()

# Every include of a module's sources and of its test is covered by the dependencies declared
# above (tests/check_module_includes.cmake).
get_property(MSCALE_TESTS GLOBAL PROPERTY MSCALE_TESTS)
file(CONFIGURE OUTPUT ${CMAKE_BINARY_DIR}/mscale_module_deps.cmake
     CONTENT "set(MSCALE_MODULES \"${MSCALE_MODULES}\")\nset(MSCALE_TESTS \"${MSCALE_TESTS}\")\n${MSCALE_DEPS_TEXT}" @ONLY)
add_test(NAME build.module_includes
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DDEPS_FILE=${CMAKE_BINARY_DIR}/mscale_module_deps.cmake
                 -P ${CMAKE_SOURCE_DIR}/tests/check_module_includes.cmake)

# The README's table of speed against the peers is the one docs/figures.csv (a `./run bench`
# figures.csv) gives (bench/figures_table.py).
find_program(MSCALE_PYTHON3 python3 REQUIRED)
add_test(NAME docs.figures_table
         COMMAND ${MSCALE_PYTHON3} ${CMAKE_SOURCE_DIR}/bench/figures_table.py ${CMAKE_SOURCE_DIR}/docs/figures.csv
                 --check ${CMAKE_SOURCE_DIR}/README.md)

# The installed package used from outside the source tree, through find_package and pkg-config
# (tests/package/consumer.sh); the script takes this build's settings from the environment.
list(JOIN MSCALE_MODULES " " modules_words)
set(package_env
  MSCALE_BUILD_DIR=${CMAKE_BINARY_DIR}
  MSCALE_SOURCE_DIR=${CMAKE_SOURCE_DIR}
  MSCALE_CONFIGURED_DATA_DIR=${MSCALE_DATA_DIR}
  MSCALE_INSTALL_LIBDIR=${CMAKE_INSTALL_LIBDIR}
  MSCALE_MODULES=${modules_words}
  MSCALE_BUILD_TYPE=${CMAKE_BUILD_TYPE}
  MSCALE_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
  CXX=${CMAKE_CXX_COMPILER}
  CC=${CMAKE_C_COMPILER}
  PKG_CONFIG=${PKG_CONFIG_EXECUTABLE})
add_test(NAME package.consumer COMMAND bash ${CMAKE_SOURCE_DIR}/tests/package/consumer.sh)
set_tests_properties(package.consumer PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900 ENVIRONMENT "${package_env}")

# --- fuzz targets (tests/fuzz): built with the sanitizer build when the compiler is clang ---
if(MSCALE_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  add_subdirectory(tests/fuzz)
endif()

# --- benchmarks ---
if(MSCALE_BENCH)
  add_subdirectory(bench)
endif()
