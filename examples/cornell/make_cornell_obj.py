#!/usr/bin/env python3
"""Writes the Cornell box of ../../../shared/scenes/cornell/cornell.json as one OBJ per material
(white.obj, red.obj, green.obj, light.obj) beside this script, for cornell.toml.

Every quad (v0, v1, v2, v3) becomes the triangles (v0, v1, v2), (v0, v2, v3), exactly as the
JSON's "triangulation" says, with the vertex order kept (counter-clockwise seen from the quad's
'normal' side, so the light's front, its emitting side, faces down). Each quad has its own
vertices and no normals, so every triangle is shaded with its face normal.

    python3 examples/cornell/make_cornell_obj.py [path/to/cornell.json]
"""
import json
import os
import sys

here = os.path.dirname(os.path.abspath(__file__))
src = sys.argv[1] if len(sys.argv) > 1 else os.path.join(
    here, "..", "..", "..", "shared", "scenes", "cornell", "cornell.json")
scene = json.load(open(src))
by_material = {}
for quad in scene["quads"]:
    by_material.setdefault(quad["material"], []).append(quad)
for material, quads in by_material.items():
    lines = [f"# Cornell box, material '{material}', from cornell.json by make_cornell_obj.py",
             "# quads (v0 v1 v2 v3) -> triangles (v0 v1 v2), (v0 v2 v3); CCW = front"]
    n = 0
    for q in quads:
        lines.append(f"o {q['name']}")
        for v in q["vertices"]:
            lines.append("v {:.6f} {:.6f} {:.6f}".format(*v))
        lines.append(f"f {n + 1} {n + 2} {n + 3}")
        lines.append(f"f {n + 1} {n + 3} {n + 4}")
        n += 4
    with open(os.path.join(here, material + ".obj"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print(f"{material}.obj: {len(quads)} quads")
