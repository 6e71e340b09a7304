// Built-in shapes as meshes, in object space.
#pragma once

#include "scene/mesh.h"

namespace illum::scene {

/// UV sphere centred at the origin with its poles on the y axis. `stacks` >= 2 bands from pole
/// to pole, `slices` >= 3 around; 2 * slices * (stacks - 1) triangles (one triangle per slice in
/// each polar band). Normals are the analytic ones (position / radius).
Mesh make_sphere(float radius, int stacks, int slices);
/// The square [-1, 1] x [-1, 1] in the xz-plane at y = 0, facing +y; two triangles.
Mesh make_plane();
/// The cube [-1, 1]^3 with a separate vertex per face, so normals are the face normals.
Mesh make_cube();

}  // namespace illum::scene
