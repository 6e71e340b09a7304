add_library(illum_shading illumination.cpp bsdf.cpp)
target_link_libraries(illum_shading PUBLIC illum_scene)
illum_layer(illum_shading shading)
