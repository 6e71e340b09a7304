add_library(illum_raster rasterizer.cpp)
target_link_libraries(illum_raster PUBLIC illum_scene illum_shading illum_image PRIVATE TBB::tbb)
