#!/usr/bin/env python3
"""Writes the glTF 2.0 test models of bench/gltf/compare.sh: one sphere of the material under
test on a rough grey floor, each a single .gltf file with its buffer as a data URI.

    make_models.py OUT_DIR

Models (name: the sphere's material): metal (gold, metallic 1, roughness 0.35), rough (blue
dielectric, roughness 1), glossy (red dielectric, roughness 0.25), emissive (emissiveFactor
(1, 0.5, 0.1) on a dark base), alpha (base colour alpha 0.3, alphaMode BLEND). Standard
library only.
"""
import base64
import json
import math
import struct
import sys

MATERIALS = {
    "metal": {"pbrMetallicRoughness": {"baseColorFactor": [1.0, 0.77, 0.34, 1.0],
                                       "metallicFactor": 1.0, "roughnessFactor": 0.35}},
    "rough": {"pbrMetallicRoughness": {"baseColorFactor": [0.2, 0.4, 0.8, 1.0],
                                       "metallicFactor": 0.0, "roughnessFactor": 1.0}},
    "glossy": {"pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.1, 0.1, 1.0],
                                        "metallicFactor": 0.0, "roughnessFactor": 0.25}},
    "emissive": {"pbrMetallicRoughness": {"baseColorFactor": [0.1, 0.1, 0.1, 1.0],
                                          "metallicFactor": 0.0, "roughnessFactor": 0.8},
                 "emissiveFactor": [1.0, 0.5, 0.1]},
    "alpha": {"pbrMetallicRoughness": {"baseColorFactor": [0.2, 0.8, 0.3, 0.3],
                                       "metallicFactor": 0.0, "roughnessFactor": 0.5},
              "alphaMode": "BLEND"},
}
FLOOR = {"pbrMetallicRoughness": {"baseColorFactor": [0.6, 0.6, 0.6, 1.0],
                                  "metallicFactor": 0.0, "roughnessFactor": 1.0}}


def sphere(stacks=48, slices=96):
    pos, nrm, idx = [], [], []
    for i in range(stacks + 1):
        theta = math.pi * i / stacks
        for j in range(slices + 1):
            phi = 2 * math.pi * j / slices
            n = (math.sin(theta) * math.cos(phi), math.cos(theta), -math.sin(theta) * math.sin(phi))
            pos.append((n[0], n[1] + 1.0, n[2]))  # resting on y = 0
            nrm.append(n)
    for i in range(stacks):
        for j in range(slices):
            a = i * (slices + 1) + j
            b = a + slices + 1
            idx += [a, b, a + 1, a + 1, b, b + 1]  # counter-clockwise seen from outside
    return pos, nrm, idx


def floor(half=6.0):
    pos = [(-half, 0, half), (half, 0, half), (half, 0, -half), (-half, 0, -half)]
    return pos, [(0, 1, 0)] * 4, [0, 1, 2, 0, 2, 3]


def model(material):
    blob = bytearray()
    views, accessors, meshes = [], [], []

    def add(data, fmt, count, kind, target, minmax=None):
        while len(blob) % 4:
            blob.append(0)
        offset = len(blob)
        for item in data:
            blob.extend(struct.pack(fmt, *item) if isinstance(item, tuple) else struct.pack(fmt, item))
        views.append({"buffer": 0, "byteOffset": offset, "byteLength": len(blob) - offset,
                      "target": target})
        acc = {"bufferView": len(views) - 1, "componentType": 5126 if kind != "SCALAR" else 5125,
               "count": count, "type": kind}
        if minmax:
            acc["min"], acc["max"] = minmax
        accessors.append(acc)
        return len(accessors) - 1

    for k, (pos, nrm, idx) in enumerate([floor(), sphere()]):
        lo = [min(p[a] for p in pos) for a in range(3)]
        hi = [max(p[a] for p in pos) for a in range(3)]
        p = add(pos, "<3f", len(pos), "VEC3", 34962, (lo, hi))
        n = add(nrm, "<3f", len(nrm), "VEC3", 34962)
        i = add(idx, "<I", len(idx), "SCALAR", 34963)
        meshes.append({"primitives": [{"attributes": {"POSITION": p, "NORMAL": n},
                                       "indices": i, "material": k}]})
    uri = "data:application/octet-stream;base64," + base64.b64encode(bytes(blob)).decode()
    return {
        "asset": {"version": "2.0", "generator": "illum bench/gltf/make_models.py"},
        "scene": 0, "scenes": [{"nodes": [0, 1]}],
        "nodes": [{"mesh": 0}, {"mesh": 1}],
        "meshes": meshes, "materials": [FLOOR, material],
        "buffers": [{"byteLength": len(blob), "uri": uri}],
        "bufferViews": views, "accessors": accessors,
    }


def main(out):
    for name, material in MATERIALS.items():
        with open(f"{out}/{name}.gltf", "w") as f:
            json.dump(model(material), f)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else ".")
