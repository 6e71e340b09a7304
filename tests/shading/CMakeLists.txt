illum_test(shading_test SOURCES illumination_test.cpp LIBS illum_shading LABEL unit)
