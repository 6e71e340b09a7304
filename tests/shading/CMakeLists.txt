illum_test(shading_test SOURCES illumination_test.cpp LIBS illum_shading LABEL unit)
illum_test(bsdf_test SOURCES bsdf_test.cpp LIBS illum_shading LABEL unit)
