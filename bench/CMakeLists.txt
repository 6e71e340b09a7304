# Benchmarks (Google Benchmark): built with the project, run by hand (see README.md).
find_package(benchmark REQUIRED)
if(NOT TARGET illum_gl_reference)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/support ${PROJECT_BINARY_DIR}/bench/gl_reference)
endif()

add_executable(raster_bench raster_bench.cpp)
target_link_libraries(raster_bench PRIVATE illum_raster illum_gl_reference benchmark::benchmark
  illum_io illum_options)
# examples/bunny/bunny.toml is read from the source tree.
target_compile_definitions(raster_bench PRIVATE ILLUM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# A 10-million-triangle mesh loaded and rendered (issue 3, item 7). The mesh file is written by
# the first run into the build folder, not by the build.
add_executable(scale_bench scale_bench.cpp)
target_link_libraries(scale_bench PRIVATE illum_raster illum_io assimp::assimp
  benchmark::benchmark illum_options)
target_compile_definitions(scale_bench PRIVATE ILLUM_BENCH_DATA_DIR="${CMAKE_BINARY_DIR}/bench-data")
