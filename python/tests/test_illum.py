"""The illum Python module: loading, keys set through the scene file's checks, the three
renderers into NumPy arrays, explain as a dict, sheets, images, and errors as exceptions with
illum's messages."""
import math
import os
import pathlib

import numpy as np
import pytest

import illum

SOURCE = pathlib.Path(os.environ.get("ILLUM_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
OUT = pathlib.Path(os.environ.get("ILLUM_TEST_OUTPUT_DIR", "/tmp")) / "python"
ALL_THREE = SOURCE / "examples/lecture/all-three.toml"

SMALL = """
[camera]
eye = [0, 0, 4]
[image]
width = 40
height = 30
encoding = "raw"
[render]
global_ambient = 0
[[light]]
position = [0, 0, 1, 0]
diffuse = 1
specular = 0
[material.red]
ambient = 0
diffuse = [1, 0, 0]
[[object]]
shape = "sphere"
material = "red"
"""


def small(width=40, height=30):
    s = illum.loads(SMALL)
    s.set("width", width)
    s.set("height", height)
    return s


def test_load_a_scene_file():
    s = illum.load(ALL_THREE)
    assert s.width > 0 and s.height > 0
    assert s.light_count >= 1
    assert s.triangle_count > 0
    assert "default" in s.materials
    assert repr(s).startswith("<illum.Scene ")


def test_each_renderer_gives_an_array_of_the_image_size():
    s = small()
    for renderer in ("raster", "whitted", "path"):
        img = s.render(renderer, spp=4)
        assert img.shape == (30, 40, 3)
        assert img.dtype == np.float32
        assert img.max() > 0.5, renderer  # the lit sphere
        assert img[0, 0].tolist() == [0.0, 0.0, 0.0], renderer  # black background


def test_the_centre_pixel_is_lambert_by_hand():
    # A red sphere lit head-on by a directional light of diffuse 1, no ambient: at the centre
    # n.l = 1, so the colour is kd = (1, 0, 0) (OpenGL's diffuse term), within the
    # tessellation's error in n.
    img = small(41, 41).render("raster")
    r, g, b = img[20, 20]
    assert abs(r - 1.0) < 0.02 and g == 0 and b == 0


def test_set_goes_through_the_scene_files_checks():
    s = small()
    s.set("material.red.diffuse", [0, 1, 0])
    assert s.render()[15, 20, 1] > 0.5
    with pytest.raises(illum.InputError, match=r"shininess: -1 is out of range; allowed >= 0"):
        s.set("shininess", -1)
    with pytest.raises(illum.InputError, match=r"unknown value \"shiny\"; expected one of: flat, gouraud, phong"):
        s.set("shading", "shiny")
    # A refused value leaves the scene as it was.
    assert s.render()[15, 20, 1] > 0.5
    with pytest.raises(TypeError):
        s.set("shininess", object())


def test_errors_carry_illums_messages():
    with pytest.raises(illum.InputError, match=r"<string>:2:7: error: camera.fov: 0 is out of range"):
        illum.loads("[camera]\nfov = 0\n")
    with pytest.raises(illum.IoError, match=r"no such file"):
        illum.load(SOURCE / "nowhere.toml")
    with pytest.raises(ValueError, match=r"renderer \"cycles\" is not one of: raster, whitted, path"):
        small().render("cycles")
    with pytest.raises(IndexError, match=r"outside the 40x30 image"):
        small().explain(40, 0)


def test_explain_is_a_dict_of_the_equation():
    s = small(41, 41)
    e = s.explain(20, 20)
    assert e["hit"] is True
    assert e["model"] == "phong"
    light = e["lights"][0]
    assert math.isclose(light["n_dot_l"], 1.0, abs_tol=0.02)
    assert math.isclose(e["color"][0], float(s.render()[20, 20, 0]), rel_tol=1e-6)
    w = s.explain(20, 20, "whitted")
    assert w["renderer"] == "whitted"
    with pytest.raises(ValueError, match="raster or whitted"):
        s.explain(20, 20, "path")


def test_compare_makes_a_labelled_sheet():
    s = small()
    sheet = s.compare("shading", ["flat", "gouraud", "phong"])
    assert sheet.ndim == 3 and sheet.shape[2] == 3
    assert sheet.shape[1] >= 3 * 40 and sheet.shape[0] > 30


def test_images_round_trip_through_files():
    OUT.mkdir(parents=True, exist_ok=True)
    img = small().render()
    illum.write_image(img, OUT / "small.pfm")
    back = illum.read_image(OUT / "small.pfm")
    assert np.array_equal(back, img)
    assert illum.rmse(back, img) == 0.0
    illum.write_image(img, OUT / "small.png", "raw")
    assert illum.read_image(OUT / "small.png").shape == img.shape
    with pytest.raises(ValueError, match=r"shape \(height, width, 3\)"):
        illum.write_image(np.zeros((4, 4)), OUT / "bad.png")


def test_to_toml_reads_back_to_the_same_render():
    s = illum.load(ALL_THREE)
    again = illum.loads(s.to_toml(), base_dir=str(ALL_THREE.parent))
    assert np.array_equal(again.render(), s.render())


def test_a_model_file_takes_image_and_render_keys_only():
    s = illum.load(SOURCE / "examples/meshes/torus.obj")
    assert s.triangle_count > 0
    s.set("image.width", 40)
    s.set("shading", "flat")
    assert s.render().shape[1] == 40
    with pytest.raises(illum.InputError, match="out of range"):
        s.set("width", 0)
    with pytest.raises(illum.InputError, match=r"only \[image\] and \[render\] keys"):
        s.set("shininess", 5)


def test_the_worked_example_runs_and_shows_the_lecture_result():
    # docs/python.md's example: Gouraud loses the highlight, Phong keeps it, subdivision brings
    # Gouraud towards Phong.
    import subprocess
    import sys
    result = subprocess.run(
        [sys.executable, str(SOURCE / "examples/python/gouraud_vs_phong.py"), str(OUT)],
        capture_output=True, text=True, check=True)
    lines = result.stdout.splitlines()
    peak = {l.split(":")[0].strip(): float(l.split()[-1]) for l in lines if "brightest pixel" in l}
    assert peak["phong"] > 1.5 * peak["gouraud"]
    errors = [float(l.split()[-1]) for l in lines if "RMSE against phong" in l]
    assert errors == sorted(errors, reverse=True) and len(errors) == 3
    assert (OUT / "gouraud-vs-phong.png").exists()
