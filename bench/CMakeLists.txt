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
