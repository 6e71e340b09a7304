#!/usr/bin/env python3
"""Collects raw seed inputs for the fuzzers into OUT/<target>/ (default /tmp/illum-seeds), from
tests/data, examples/, Debian's assimp-testmodels (/usr/share/assimp/models) and a few small
images made here. scripts/fuzz.sh --merge-seeds minimises them into fuzz/corpus/<target>/ with
libFuzzer's -merge=1; the raw seeds are not checked in."""
import base64, hashlib, json, os, re, struct, sys, zlib
from pathlib import Path

root = Path(__file__).resolve().parent.parent
out = Path(sys.argv[1] if len(sys.argv) > 1 else "/tmp/illum-seeds")
assimp = Path("/usr/share/assimp/models")
max_size = 64 * 1024  # the fuzzers' -max_len


def put(target, data, name):
    if len(data) > max_size:
        return
    d = out / target
    d.mkdir(parents=True, exist_ok=True)
    safe = re.sub(r"[^A-Za-z0-9._-]", "_", name)
    (d / (hashlib.sha1(data).hexdigest()[:16] + "-" + safe)).write_bytes(data)


def files(*patterns, base=(root / "tests", root / "examples", assimp)):
    for b in base:
        if b.exists():
            for p in patterns:
                yield from sorted(b.rglob(p))


# Scene files, their file references pointed at the fuzzer's own small files (fuzz_scene_toml.cpp).
def own_file(m):
    name = m.group(2).lower()
    own = b"tex.ppm" if name.endswith((b".png", b".jpg", b".hdr", b".tga", b".bmp")) else \
        b"tri.ply" if name.endswith(b".ply") else b"tri.obj"
    return m.group(1) + b'"' + own + b'"'


for p in files("*.toml"):
    text = re.sub(rb'(\b(?:file|texture)\s*=\s*)"([^"]*)"', own_file, p.read_bytes())
    put("scene_toml", text, p.name)

# OBJ with its first MTL library appended (fuzz/fuzz_obj.cpp's layout).
for p in files("*.obj", "*.OBJ"):
    text = p.read_bytes()
    m = re.search(rb"^mtllib[ \t]+(.+?)\s*$", text, re.M)
    mtl = b""
    if m:
        lib = p.parent / m.group(1).decode("latin-1")
        if lib.is_file():
            mtl = lib.read_bytes()
        text = text[: m.start()] + b"mtllib fuzz.mtl" + text[m.end():]
    put("obj", text + (b"\n#--mtl--\n" + mtl if mtl else b""), p.name)

for p in files("*.ply", "*.PLY"):
    put("ply", p.read_bytes(), p.name)

# glTF: external buffers inlined as data URIs (the fuzzer writes one file), and GLB files.
for p in files("*.gltf"):
    try:
        doc = json.loads(p.read_bytes())
        buffers = doc.get("buffers", [])
        for b in buffers if isinstance(buffers, list) else buffers.values():  # glTF 2.0 / 1.0
            uri = b.get("uri", "")
            if uri and not uri.startswith("data:") and (p.parent / uri).is_file():
                data = (p.parent / uri).read_bytes()
                b["uri"] = "data:application/octet-stream;base64," + base64.b64encode(data).decode()
        put("assimp", json.dumps(doc).encode(), p.name)
    except (ValueError, OSError, AttributeError):
        put("assimp", p.read_bytes(), p.name)
for p in files("*.glb"):
    put("assimp", p.read_bytes(), p.name)

# Images.
for p in files("*.png", "*.jpg", "*.jpeg", "*.JPG", "*.tga", "*.bmp", "*.hdr", "*.gif", "*.exr"):
    put("texture", p.read_bytes(), p.name)


def png(w, h, color_type, depth, rows):
    def chunk(t, d):
        return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d))
    raw = b"".join(b"\0" + r for r in rows)
    ihdr = struct.pack(">IIBBBBB", w, h, depth, color_type, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr)
            + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))


put("texture", png(3, 2, 2, 16, [bytes(range(18)), bytes(range(18, 36))]), "rgb16.png")
put("texture", png(4, 2, 0, 8, [b"\0\x40\x80\xff", b"\xff\x80\x40\0"]), "grey.png")
put("texture", b"P6\n3 2\n255\n" + bytes(range(18)), "rgb.ppm")
put("texture", b"P5\n3 2\n65535\n" + bytes(range(12)), "grey16.pgm")
put("texture", b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 2 +X 3\n" + bytes(range(100, 124)),
    "flat.hdr")
# An RLE HDR scan line (width 8 in [8, 32767] is run-length coded): 4 channels, each one run.
put("texture", b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 1 +X 8\n\x02\x02\x00\x08"
    + b"\x88\x80\x88\x40\x88\x20\x88\x81", "rle.hdr")
put("texture", struct.pack("<BBBHHBHHHHBB", 0, 0, 2, 0, 0, 0, 0, 0, 2, 2, 24, 0) + bytes(range(12)),
    "rgb.tga")
put("texture", struct.pack("<BBBHHBHHHHBB", 0, 0, 10, 0, 0, 0, 0, 0, 2, 2, 24, 0)
    + b"\x83\x10\x20\x30", "rle.tga")
bmp_pixels = bytes(range(6)) + b"\0\0" + bytes(range(6, 12)) + b"\0\0"
put("texture", b"BM" + struct.pack("<IHHI", 54 + len(bmp_pixels), 0, 0, 54)
    + struct.pack("<IiiHHIIiiII", 40, 2, 2, 1, 24, 0, len(bmp_pixels), 0, 0, 0, 0) + bmp_pixels,
    "rgb.bmp")


def exr(w, h, pixel_type, channels=b"BGR"):
    """An uncompressed scan-line OpenEXR file (pixel_type 1 = HALF, 2 = FLOAT)."""
    def attr(name, kind, value):
        return name + b"\0" + kind + b"\0" + struct.pack("<i", len(value)) + value
    chlist = b"".join(c.to_bytes(1, "little") + b"\0" + struct.pack("<iB3xii", pixel_type, 0, 1, 1)
                      for c in channels) + b"\0"
    header = (b"\x76\x2f\x31\x01" + struct.pack("<I", 2) + attr(b"channels", b"chlist", chlist)
              + attr(b"compression", b"compression", b"\0")
              + attr(b"dataWindow", b"box2i", struct.pack("<4i", 0, 0, w - 1, h - 1))
              + attr(b"displayWindow", b"box2i", struct.pack("<4i", 0, 0, w - 1, h - 1))
              + attr(b"lineOrder", b"lineOrder", b"\0")
              + attr(b"pixelAspectRatio", b"float", struct.pack("<f", 1))
              + attr(b"screenWindowCenter", b"v2f", struct.pack("<2f", 0, 0))
              + attr(b"screenWindowWidth", b"float", struct.pack("<f", 1)) + b"\0")
    size = 2 if pixel_type == 1 else 4
    line = bytes(range(len(channels) * w * size))
    blocks = [struct.pack("<ii", y, len(line)) + line for y in range(h)]
    at = len(header) + 8 * h
    offsets = b""
    for b in blocks:
        offsets += struct.pack("<Q", at)
        at += len(b)
    return header + offsets + b"".join(blocks)


put("texture", exr(2, 2, 2), "float.exr")
put("texture", exr(3, 1, 1), "half.exr")
put("texture", exr(2, 1, 1, b"Y"), "grey.exr")
