add_library(illum_scene camera.cpp limits.cpp memory.cpp normals.cpp primitives.cpp scene.cpp
  subdivision.cpp texture.cpp)
target_link_libraries(illum_scene PUBLIC illum_core)
illum_layer(illum_scene scene)
