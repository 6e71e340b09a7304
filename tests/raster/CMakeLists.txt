illum_test(raster_test SOURCES rasterizer_test.cpp explain_test.cpp LIBS illum_raster LABEL unit)
