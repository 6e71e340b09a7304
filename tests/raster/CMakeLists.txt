illum_test(raster_test SOURCES rasterizer_test.cpp explain_test.cpp texture_raster_test.cpp
  LIBS illum_raster LABEL unit)
illum_test(shadow_test SOURCES shadow_test.cpp LIBS illum_raster illum_trace illum_io LABEL unit)
