# The OpenGL reference renderer for the conformance tests and the benchmarks (Mesa's OSMesa).
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)

add_library(illum_gl_reference STATIC gl_reference.cpp)
target_include_directories(illum_gl_reference PUBLIC ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(illum_gl_reference
  PUBLIC illum_scene illum_image
  PRIVATE PkgConfig::OSMESA illum_options)
