// The scenes that illum's rasterizer and Mesa's OpenGL both render in the conformance tests.
// Built in C++ (no scene files), each with model = opengl, encoding = raw and
// flat_rule = provoking, so that OpenGL can draw exactly the same thing.
#pragma once

#include "scene/scene.h"
#include "support/gl_reference.h"

#include <string>
#include <vector>

namespace illum::test {

struct ConformanceScene {
    std::string name;  ///< a valid GoogleTest parameter name: letters, digits, '_'
    scene::Scene scene;
    /// The 8-bit source of each of scene.textures, for the OpenGL reference to decode itself.
    std::vector<TextureImage> textures{};
    /// Textures minified: the mipmap level depends on how rho is computed, which OpenGL lets
    /// implementations approximate (2.1, section 3.8.8: anything between max(|du/dx|, ...) and
    /// the sum of the absolute derivatives), and GL_GENERATE_MIPMAP's filter is
    /// implementation-defined. Compared with minified_criterion instead.
    bool minified = false;
};

/// Every conformance scene, in a fixed order.
std::vector<ConformanceScene> conformance_scenes();
/// The scene called `name`; throws std::out_of_range if there is none.
ConformanceScene conformance_scene(const std::string& name);
/// The names of all scenes, for INSTANTIATE_TEST_SUITE_P.
std::vector<std::string> conformance_scene_names();

/// Textured scenes (GL_MODULATE with the separate specular colour; bilinear, nearest, wrap
/// modes, sRGB and linear textures, trilinear mipmaps), compared with their own criterion.
std::vector<ConformanceScene> textured_conformance_scenes();

/// A (segments x segments) grid over [-1, 1]^2 in the xz-plane, facing +y: make_plane() finely
/// tessellated, so that per-vertex lighting can follow a spot light's cone.
scene::Mesh make_grid(int segments);

}  // namespace illum::test
