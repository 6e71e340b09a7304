# core/text.h (cutting quoted input) and Diagnostic formatting (excerpt, "… and N more").
illum_test(core_text_test SOURCES text_test.cpp LIBS illum_core LABEL unit)
