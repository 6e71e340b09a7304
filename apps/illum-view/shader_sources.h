// The viewer's GLSL sources (apps/illum-view/shaders/), built into the binary, or read from a
// folder at run time (`--shaders DIR`, for editing them live).
#pragma once

#include <filesystem>
#include <map>
#include <string>

namespace illum::view {

/// File name ("scene.frag") -> GLSL text, without the #version line.
using ShaderSources = std::map<std::string, std::string>;

/// The sources as they were when the viewer was built.
const ShaderSources& builtin_shader_sources();

/// Every file of builtin_shader_sources() read from `dir`. Throws std::runtime_error naming a
/// file that cannot be read.
ShaderSources read_shader_sources(const std::filesystem::path& dir);

}  // namespace illum::view
