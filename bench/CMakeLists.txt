# Benchmarks (Google Benchmark): built with the project, run by hand (see README.md).
find_package(benchmark REQUIRED)
if(NOT TARGET illum_gl_reference)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/support ${PROJECT_BINARY_DIR}/bench/gl_reference)
endif()

add_executable(raster_bench raster_bench.cpp)
target_link_libraries(raster_bench PRIVATE illum_raster illum_gl_reference benchmark::benchmark
  illum_io illum_options)
# The pbr scenes' peer is the viewer's GLSL program (glTF's BRDF) on llvmpipe.
if(TARGET illum_viewer_gl)
  target_link_libraries(raster_bench PRIVATE illum_viewer_gl)
  target_compile_definitions(raster_bench PRIVATE ILLUM_BENCH_VIEWER)
endif()
# examples/bunny/bunny.toml is read from the source tree.
target_compile_definitions(raster_bench PRIVATE ILLUM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# A 10-million-triangle mesh loaded and rendered (issue 3, item 7). The mesh file is written by
# the first run into the build folder, not by the build.
add_executable(scale_bench scale_bench.cpp)
target_link_libraries(scale_bench PRIVATE illum_raster illum_io assimp::assimp
  benchmark::benchmark illum_options)
target_compile_definitions(scale_bench PRIVATE ILLUM_BENCH_DATA_DIR="${CMAKE_BINARY_DIR}/bench-data")

# The Whitted scene against POV-Ray (issue 4, item 7): whole-process times of both CLIs,
# interleaved, and illum's ray rate against Embree's raw rtcIntersect1 on the same geometry.
add_executable(whitted_bench whitted_bench.cpp)
target_link_libraries(whitted_bench PRIVATE illum_trace illum_io embree TBB::tbb benchmark::benchmark
  illum_options)
target_compile_definitions(whitted_bench PRIVATE ILLUM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ILLUM_CLI="$<TARGET_FILE:illum>")
add_dependencies(whitted_bench illum)
# PSNR of illum's Whitted render against POV-Ray's, with a difference image (README.md).
add_executable(whitted_compare whitted_compare.cpp)
target_link_libraries(whitted_compare PRIVATE illum_io illum_trace illum_image fmt::fmt illum_options)

# Path tracer against Blender Cycles on the Cornell box (issue 4, item 7; README.md). Reads
# examples/cornell/ and tests/data/cornell/ from the source tree; runs ../shared/peers/cycles.
add_executable(path_bench path_bench.cpp)
target_link_libraries(path_bench PRIVATE illum_trace illum_io embree TBB::tbb illum_options)
target_compile_definitions(path_bench PRIVATE ILLUM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Averages two Cycles renders into the Cornell reference and prints its noise.
add_executable(path_reference path_reference.cpp)
target_link_libraries(path_reference PRIVATE illum_io illum_options)

# Adaptive sampling and APR denoising (issue 13; README.md): whole `illum render` processes
# against plain Monte Carlo at equal time on four scenes, and against Cycles (256 spp and its
# adaptive sampling) on the Cornell box.
add_executable(denoise_bench denoise_bench.cpp)
target_link_libraries(denoise_bench PRIVATE illum_io illum_image illum_options)
target_compile_definitions(denoise_bench PRIVATE ILLUM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ILLUM_CLI="$<TARGET_FILE:illum>")
add_dependencies(denoise_bench illum)
