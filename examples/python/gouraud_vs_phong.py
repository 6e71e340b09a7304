"""The lecture's Gouraud-vs-Phong experiment from Python (docs/python.md).

A low-poly gold sphere whose highlight falls in the middle of a triangle: Gouraud shading
evaluates the model at the vertices only and loses the highlight; Phong shading evaluates it
at every pixel and keeps it; subdividing the mesh gives Gouraud the vertices it needs.

    PYTHONPATH=build/python python3 examples/python/gouraud_vs_phong.py [OUT_DIR]
"""
import pathlib
import sys

import illum

here = pathlib.Path(__file__).resolve().parent
out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".")
out.mkdir(parents=True, exist_ok=True)

scene = illum.load(here.parent / "lecture" / "gouraud.toml")
print(scene)

# The brightest pixel is the highlight's peak: compare it across shadings and subdivisions.
results = {}
for shading in ("gouraud", "phong"):
    scene.set("shading", shading)
    image = scene.render()
    results[shading] = image
    print(f"{shading:>8}: brightest pixel {image.max():.3f}")

for levels in (1, 2, 3):
    scene.set("shading", "gouraud")
    scene.set("object[0].subdivide", levels)
    image = scene.render()
    error = illum.rmse(image, results["phong"])
    print(f"gouraud, {levels} subdivision level(s): brightest {image.max():.3f}, "
          f"RMSE against phong {error:.4f}")
scene.set("object[0].subdivide", 0)

# Why: the equation at the highlight's pixel, for each shading.
x, y = 235, 110
for shading in ("gouraud", "phong"):
    scene.set("shading", shading)
    e = scene.explain(x, y)
    spec = e["lights"][0]["specular"]
    print(f"{shading:>8} at pixel ({x}, {y}): specular term {spec[0]:.3f}, "
          f"{len(e['evaluations'])} evaluation(s) of the model")

sheet = scene.compare("shading", ["flat", "gouraud", "phong"])
illum.write_image(sheet, out / "gouraud-vs-phong.png", scene.encoding)
print(f"wrote {out / 'gouraud-vs-phong.png'}")
