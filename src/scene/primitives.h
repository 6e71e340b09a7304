// Built-in shapes as meshes, in object space.
#pragma once

#include "scene/mesh.h"

namespace illum::scene {

/// UV sphere centred at the origin with its poles on the y axis. `stacks` >= 2 bands from pole
/// to pole, `slices` >= 3 around; 2 * slices * (stacks - 1) triangles (one triangle per slice in
/// each polar band). Normals are the analytic ones (position / radius). Texture coordinates:
/// s = longitude / 360 degrees from the seam on +z (towards +x), t = 0 at the -y pole to 1 at
/// +y, as the classic sphere map.
Mesh make_sphere(float radius, int stacks, int slices);
/// The square [-1, 1] x [-1, 1] in the xz-plane at y = 0, facing +y; two triangles. The texture
/// covers it once: s along +x, t along -z.
Mesh make_plane();
/// The plane y = 0 over [cx - h, cx + h] x [cz - h, cz + h] as a grid whose lines are at cx,
/// cx +- r, +- 2r, +- 4r, ... (and likewise in z) up to h: cells of side r at the centre, growing
/// geometrically outwards, so that a camera above (cx, cz) sees small triangles near it (a
/// rasterizer's float clipping at the near plane stays exact) and few far away. The texture
/// coordinates continue make_plane's unit square (s = (x + 1) / 2, t = (1 - z) / 2). r > 0,
/// h >= r.
Mesh make_plane_grid(float cx, float cz, float r, float h);
/// The cube [-1, 1]^3 with a separate vertex per face, so normals are the face normals. Each
/// face shows the whole texture upright (t up, or towards -z on the top and bottom faces).
Mesh make_cube();

}  // namespace illum::scene
