#include "io/material_textures.h"

#include "io/texture_io.h"

#include <map>
#include <string>
#include <utility>

namespace illum::io {

void load_material_textures(
    scene::Scene& scene, const std::function<void(size_t material, const IoError&)>& on_failure) {
    struct Loaded {
        int32_t index = -1;
        std::string error;  ///< why it failed, for every material that names it
    };
    std::map<std::pair<std::string, scene::ColorSpace>, Loaded> loaded;
    for (size_t i = 0; i < scene.materials.size(); ++i) {
        scene::TextureMap& tex = scene.materials[i].texture;
        if (!tex.has_file() || tex.loaded() || tex.file[0] == '*') continue;
        auto [it, first] = loaded.try_emplace(std::pair(tex.file, tex.color_space));
        if (first) {
            try {
                scene.textures.push_back(load_texture(tex.file, tex.color_space));
                it->second.index = static_cast<int32_t>(scene.textures.size() - 1);
            } catch (const IoError& e) {
                it->second.error = e.what();
            }
        }
        if (it->second.index < 0) on_failure(i, IoError(it->second.error));
        tex.index = it->second.index;
    }
}

}  // namespace illum::io
