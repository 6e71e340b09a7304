find_package(ZLIB REQUIRED)
add_library(illum_io scene_toml.cpp toml_reader.cpp mesh_import.cpp import_rules.cpp obj.cpp ply.cpp file_buffer.cpp scene_import.cpp scene_write.cpp load_any.cpp image_io.cpp file_write.cpp render_state.cpp font.cpp texture_io.cpp
  material_textures.cpp exr.cpp nesting_guard.cpp isolated.cpp)
target_link_libraries(illum_io
  PUBLIC illum_scene illum_image
  PRIVATE tomlplusplus::tomlplusplus assimp::assimp
    $<BUILD_INTERFACE:PkgConfig::STB> OpenEXR::OpenEXR ZLIB::ZLIB)
illum_layer(illum_io io)
