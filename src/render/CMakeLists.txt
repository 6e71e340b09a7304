# The one render entry point over the rasterizer and the two ray tracers.
add_library(illum_render render.cpp)
target_link_libraries(illum_render PUBLIC illum_raster illum_trace PRIVATE fmt::fmt)
illum_layer(illum_render render)
