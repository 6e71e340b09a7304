add_library(illum_scene camera.cpp primitives.cpp scene.cpp)
target_link_libraries(illum_scene PUBLIC illum_core)
