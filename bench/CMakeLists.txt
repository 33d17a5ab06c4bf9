# Benchmarks: Google Benchmark micro-benchmarks, with the peer (PCL) in the same binary.
# PCL is linked by component; its headers are found by path in the top CMakeLists.txt (PCL_INCLUDE).
find_package(benchmark REQUIRED)
find_package(OpenMP REQUIRED)

add_executable(bench_io bench_io.cpp)
target_link_libraries(bench_io PRIVATE mscale benchmark::benchmark)

add_executable(bench_normals bench_normals.cpp)
target_include_directories(bench_normals SYSTEM PRIVATE ${PCL_INCLUDE})
target_link_libraries(bench_normals PRIVATE mscale benchmark::benchmark pcl_features pcl_search pcl_kdtree
                      pcl_common flann_cpp lz4 OpenMP::OpenMP_CXX)

add_executable(bench_gls bench_gls.cpp)
target_include_directories(bench_gls SYSTEM PRIVATE ${PCL_INCLUDE})
target_link_libraries(bench_gls PRIVATE mscale benchmark::benchmark pcl_surface pcl_search pcl_kdtree pcl_common
                      flann_cpp lz4 OpenMP::OpenMP_CXX)

add_executable(bench_equalizer bench_equalizer.cpp)
target_link_libraries(bench_equalizer PRIVATE mscale benchmark::benchmark)

# Experiments of seed 000 (figures for the issue notes), run by harness.sh.
add_executable(igss_repeatability igss_repeatability.cpp)
target_link_libraries(igss_repeatability PRIVATE mscale)

add_executable(igss_face_matching igss_face_matching.cpp)
target_link_libraries(igss_face_matching PRIVATE mscale)

add_executable(bench_curvature bench_curvature.cpp)
target_include_directories(bench_curvature SYSTEM PRIVATE ${PCL_INCLUDE})
target_link_libraries(bench_curvature PRIVATE mscale benchmark::benchmark pcl_features pcl_search pcl_kdtree pcl_common)
target_compile_definitions(bench_curvature PRIVATE MSCALE_DATA_DIR="${MSCALE_DATA_DIR}")

# The coarse-scale subsampling of analyze against --exact, level by level (README figures).
add_executable(subsample_error subsample_error.cpp)
target_link_libraries(subsample_error PRIVATE mscale TBB::tbb)

# The plan of a distributed analyze of a synthetic 1-billion-point survey (issue 17), run by
# bench/mpi_bench.sh with the per-point costs it measures.
add_executable(mpi_plan mpi_plan.cpp)
target_link_libraries(mpi_plan PRIVATE mscale)

# Where the time of the Ricci flow of a noisy mesh goes (issue 18).
add_executable(ricci_noisy_flow ricci_noisy_flow.cpp)
target_link_libraries(ricci_noisy_flow PRIVATE mscale)

# mscale's k-d tree against FLANN and nanoflann, the trees of the user's package list (issue 18).
add_executable(bench_kdtree bench_kdtree.cpp)
target_link_libraries(bench_kdtree PRIVATE mscale benchmark::benchmark flann_cpp lz4)

# The bounded circle-packing radii: mscale's projected Gauss-Seidel against Ceres (issue 18).
find_package(Ceres REQUIRED)
add_executable(radius_init_ceres radius_init_ceres.cpp)
target_link_libraries(radius_init_ceres PRIVATE mscale Ceres::ceres)
add_executable(ricci_step_convergence ricci_step_convergence.cpp)
target_link_libraries(ricci_step_convergence PRIVATE mscale)
add_executable(ricci_solvers ricci_solvers.cpp)
target_link_libraries(ricci_solvers PRIVATE mscale Eigen3::Eigen)
