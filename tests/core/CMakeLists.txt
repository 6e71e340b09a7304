# core/text.h (cutting quoted input) and Diagnostic formatting (excerpt, "… and N more").
illum_test(core_text_test SOURCES text_test.cpp LIBS illum_core LABEL unit)
# core/enum_names.h: every enum's name table.
illum_test(core_enum_names_test SOURCES enum_names_test.cpp
           LIBS illum_scene illum_image illum_shading illum_trace LABEL unit)
# The layers: no file of src/ includes a layer above its own.
illum_test(core_layers_test SOURCES layers_test.cpp LIBS illum_core LABEL unit)
