# Scenes and comparison helpers shared by the two conformance executables.
add_library(illum_conformance_support STATIC scenes.cpp compare.cpp)
target_include_directories(illum_conformance_support PUBLIC ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(illum_conformance_support
  PUBLIC illum_scene illum_image illum_io GTest::gtest PRIVATE illum_options)
target_compile_definitions(illum_conformance_support
  PRIVATE ILLUM_TEST_OUTPUT_DIR="${PROJECT_BINARY_DIR}/test-output")

# The OpenGL reference checked on its own (needs no rasterizer).
illum_test(gl_reference_test SOURCES gl_reference_test.cpp
  LIBS illum_conformance_support illum_gl_reference illum_io LABEL golden)

# illum's rasterizer against Mesa's OpenGL, scene by scene.
illum_test(conformance_test SOURCES conformance_test.cpp
  LIBS illum_conformance_support illum_gl_reference illum_raster LABEL golden)
