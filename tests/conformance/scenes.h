// The scenes that illum's rasterizer and Mesa's OpenGL both render in the conformance tests.
// Built in C++ (no scene files), each with model = opengl, encoding = raw and
// flat_rule = provoking, so that OpenGL can draw exactly the same thing.
#pragma once

#include <string>
#include <vector>

#include "scene/scene.h"

namespace illum::test {

struct ConformanceScene {
    std::string name;  ///< a valid GoogleTest parameter name: letters, digits, '_'
    scene::Scene scene;
};

/// Every conformance scene, in a fixed order.
std::vector<ConformanceScene> conformance_scenes();
/// The scene called `name`; throws std::out_of_range if there is none.
ConformanceScene conformance_scene(const std::string& name);
/// The names of all scenes, for INSTANTIATE_TEST_SUITE_P.
std::vector<std::string> conformance_scene_names();

/// A (segments x segments) grid over [-1, 1]^2 in the xz-plane, facing +y: make_plane() finely
/// tessellated, so that per-vertex lighting can follow a spot light's cone.
scene::Mesh make_grid(int segments);

}  // namespace illum::test
