illum_test(raster_test SOURCES rasterizer_test.cpp explain_test.cpp texture_raster_test.cpp
  LIBS illum_raster LABEL unit)
