# The path tracer (issue 4, items 3-4), its own library beside W's illum_trace (TraceScene,
# Whitted), so that the two can be built and changed independently. Included from the top-level
# CMakeLists.txt after src/trace; paths are relative to the project root.
add_library(illum_path
  ${PROJECT_SOURCE_DIR}/src/trace/path.cpp
  ${PROJECT_SOURCE_DIR}/src/trace/film.cpp
  ${PROJECT_SOURCE_DIR}/src/trace/lights.cpp)
target_link_libraries(illum_path PUBLIC illum_trace illum_shading illum_image PRIVATE TBB::tbb)
# No errno from math functions: sqrt and friends compile to single instructions.
target_compile_options(illum_path PRIVATE -fno-math-errno)
