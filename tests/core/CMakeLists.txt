# core/text.h (cutting quoted input) and Diagnostic formatting (excerpt, "… and N more").
illum_test(core_text_test SOURCES text_test.cpp LIBS illum_core LABEL unit)
# core/enum_names.h: every enum's name table.
illum_test(core_enum_names_test SOURCES enum_names_test.cpp
           LIBS illum_scene illum_image illum_shading illum_trace LABEL unit)
# The layers: no file of src/ includes a layer above its own.
illum_test(core_layers_test SOURCES layers_test.cpp LIBS illum_core LABEL unit)
# ... and the build refuses one: with illum_core's include root, "io/…" is not found, while
# "core/…" is.
set(core_root ${PROJECT_BINARY_DIR}/layers/core)
add_test(NAME Layers.AnUpwardIncludeDoesNotCompile
         COMMAND ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only -I${core_root}
                 ${CMAKE_CURRENT_SOURCE_DIR}/layers/upward_include.cpp)
set_tests_properties(Layers.AnUpwardIncludeDoesNotCompile PROPERTIES
  PASS_REGULAR_EXPRESSION "scene_toml.h.*(No such file or directory|file not found)" LABELS unit)
add_test(NAME Layers.AnOwnIncludeCompiles
         COMMAND ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only -I${core_root}
                 ${CMAKE_CURRENT_SOURCE_DIR}/layers/own_include.cpp)
set_tests_properties(Layers.AnOwnIncludeCompiles PROPERTIES LABELS unit)
