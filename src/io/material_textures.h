// Loading the texture files that a scene's materials name.
#pragma once

#include "core/error.h"
#include "scene/scene.h"

#include <cstddef>
#include <functional>

namespace illum::io {

/// Decodes the image file of every material whose texture is named but not yet decoded
/// (TextureMap::file set, index -1, not an embedded "*N") into scene.textures, each distinct
/// (file, colour space) once, and sets TextureMap::index. A file that fails to load is passed
/// to `on_failure` with the material's index; that material stays untextured.
void load_material_textures(scene::Scene& scene,
                            const std::function<void(size_t material, const IoError&)>& on_failure);

}  // namespace illum::io
