# Runs the built `illum` binary; its path comes in as ILLUM_EXE.
illum_test(apps_illum_test SOURCES illum_cli_test.cpp compare_test.cpp memory_limit_test.cpp
  LIBS illum_core illum_io illum_raster illum_image LABEL unit)
target_compile_definitions(apps_illum_test PRIVATE ILLUM_EXE="$<TARGET_FILE:illum>")
add_dependencies(apps_illum_test illum)
