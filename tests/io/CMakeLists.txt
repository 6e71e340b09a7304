illum_test(io_scene_toml_test SOURCES scene_toml_test.cpp LIBS illum_io LABEL unit)
illum_test(io_mesh_import_test SOURCES mesh_import_test.cpp LIBS illum_io LABEL unit)
