add_library(illum_image image.cpp encode.cpp metrics.cpp tonemap.cpp)
target_link_libraries(illum_image PUBLIC illum_core PRIVATE $<BUILD_INTERFACE:PkgConfig::STB>)
illum_layer(illum_image image)
