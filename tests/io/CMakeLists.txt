illum_test(io_scene_toml_test SOURCES scene_toml_test.cpp LIBS illum_io LABEL unit)
# The memory budget checked before loading, the caps on scene files and entry counts.
illum_test(io_scene_limits_test SOURCES scene_limits_test.cpp LIBS illum_io LABEL unit)
illum_test(io_mesh_import_test SOURCES mesh_import_test.cpp LIBS illum_io LABEL unit)
illum_test(io_scene_import_test SOURCES scene_import_test.cpp LIBS illum_io LABEL unit)
# Loads every file of Debian's assimp-testmodels invalid/ folder and a sample of valid ones,
# each in a child process with a time and memory budget; skipped when the package is missing.
illum_test(io_assimp_testmodels_test SOURCES assimp_testmodels_test.cpp LIBS illum_io LABEL unit)
illum_test(io_geometry_options_test SOURCES geometry_options_test.cpp LIBS illum_io LABEL unit)
illum_test(io_texture_test SOURCES texture_io_test.cpp LIBS illum_io LABEL unit)
# io::read_ply; also compares with assimp's reading of the assimp-testmodels PLY files.
illum_test(io_ply_test SOURCES ply_test.cpp LIBS illum_io assimp::assimp LABEL unit)
illum_test(io_examples_test SOURCES examples_test.cpp LIBS illum_io illum_raster LABEL unit)
# io::read_obj (illum's own OBJ/MTL reader); also compares triangle counts with assimp's reading
# of the assimp-testmodels OBJ files.
illum_test(io_obj_test SOURCES obj_test.cpp LIBS illum_io assimp::assimp LABEL unit)
# io/nesting_guard.h: deep TOML, JSON/GLB, glTF node hierarchies, XML, FBX and .x refused.
illum_test(io_nesting_guard_test SOURCES nesting_guard_test.cpp LIBS illum_io LABEL unit)
# --confine (MeshImportOptions::confine, SceneLoadOptions::confine).
illum_test(io_confine_test SOURCES confine_test.cpp LIBS illum_io LABEL unit)
illum_test(io_render_state_test SOURCES render_state_test.cpp LIBS illum_io LABEL unit)
# The inputs the fuzzers found (tests/data/fuzz-regressions/, docs/fuzzing.md).
illum_test(io_fuzz_regressions_test SOURCES fuzz_regressions_test.cpp LIBS illum_io LABEL unit)
# io/isolated.h: work in a forked child; a crash, a timeout or a sanitizer's exit is reported.
illum_test(io_isolated_test SOURCES isolated_test.cpp LIBS illum_io LABEL unit)
# io::to_toml, the scene writer: read -> write -> read is the identity for every example.
illum_test(io_scene_write_test SOURCES scene_write_test.cpp LIBS illum_io illum_raster LABEL unit)
illum_test(io_toml_reader_test SOURCES toml_reader_test.cpp LIBS illum_io tomlplusplus::tomlplusplus LABEL unit)
