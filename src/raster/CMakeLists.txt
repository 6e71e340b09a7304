add_library(illum_raster rasterizer.cpp shadow_map.cpp explain.cpp)
target_link_libraries(illum_raster PUBLIC illum_scene illum_shading illum_image PRIVATE TBB::tbb)
# No errno from math functions: lets lrint and sqrt compile to single instructions.
target_compile_options(illum_raster PRIVATE -fno-math-errno)
illum_layer(illum_raster raster)
