# The viewer's render jobs (a worker thread per offline render); no OpenGL, so built without
# the viewer too, and in the ThreadSanitizer build (ILLUM_TSAN).
illum_test(view_jobs_test
  SOURCES view_jobs_test.cpp ${PROJECT_SOURCE_DIR}/apps/illum-view/view_jobs.cpp
  LIBS illum_render LABEL unit)
target_include_directories(view_jobs_test PRIVATE ${PROJECT_SOURCE_DIR}/apps/illum-view)

# illum-view against illum's software rasterizer (issue 5, items 2 and 5). Built only with the
# viewer (ILLUM_BUILD_VIEWER).
if(NOT TARGET illum_viewer_gl OR ILLUM_TSAN)
  return()
endif()

# In-process: the viewer's renderer on an EGL surfaceless (or hidden GLFW) context, scene by
# scene, against raster::render. Skips only when no OpenGL 3.3 context can be made.
illum_test(viewer_gl_test SOURCES viewer_gl_test.cpp
  LIBS illum_viewer_gl illum_conformance_support illum_raster illum_io LABEL golden)

# The illum-view binary: --screenshot under xvfb-run (when installed) and without any display
# (EGL surfaceless), compared with `illum render` of the same scene files.
illum_test(viewer_cli_test SOURCES viewer_cli_test.cpp
  LIBS illum_io illum_image illum_conformance_support LABEL golden)
target_compile_definitions(viewer_cli_test PRIVATE ILLUM_VIEW_EXE="$<TARGET_FILE:illum-view>"
  ILLUM_EXE="$<TARGET_FILE:illum>")
add_dependencies(viewer_cli_test illum-view illum)

