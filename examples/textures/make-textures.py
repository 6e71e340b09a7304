#!/usr/bin/env python3
"""Writes the example textures (checker.png, uv-grid.png) with the standard library only.

Run from anywhere: python3 examples/textures/make-textures.py. The PNGs are committed; this
script says how they were made.
"""
import colorsys
import os
import struct
import zlib


def write_png(path, width, height, rgb_rows):
    """8-bit sRGB RGB PNG; rgb_rows yields rows of (r, g, b) tuples, top row first."""
    raw = bytearray()
    for row in rgb_rows:
        raw.append(0)  # filter: none
        for r, g, b in row:
            raw += bytes((r, g, b))

    def chunk(kind, data):
        c = kind + data
        return struct.pack(">I", len(data)) + c + struct.pack(">I", zlib.crc32(c) & 0xFFFFFFFF)

    png = b"\x89PNG\r\n\x1a\n"
    png += chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0))
    png += chunk(b"sRGB", b"\x00")
    png += chunk(b"IDAT", zlib.compress(bytes(raw), 9))
    png += chunk(b"IEND", b"")
    with open(path, "wb") as f:
        f.write(png)


def checker(size=512, checks=16, light=(235, 235, 235), dark=(30, 30, 30)):
    cell = size // checks
    for y in range(size):
        yield [light if ((x // cell) + (y // cell)) % 2 == 0 else dark for x in range(size)]


def uv_grid(size=512, cells=8):
    """Each cell a hue (by column) and lightness (by row), with thin dark grid lines and a
    white mark in the bottom-left corner of the texture, so orientation is visible."""
    cell = size // cells
    for y in range(size):
        row = []
        v = size - 1 - y  # t grows upwards: row 0 of the file is the top, t = 1
        for x in range(size):
            i, j = x // cell, v // cell
            if x % cell < 3 or v % cell < 3:
                row.append((20, 20, 20))
                continue
            if i == 0 and j == 0 and (x % cell) < cell // 2 and (v % cell) < cell // 2:
                row.append((255, 255, 255))
                continue
            r, g, b = colorsys.hls_to_rgb(i / cells, 0.35 + 0.4 * j / (cells - 1), 0.75)
            row.append((round(255 * r), round(255 * g), round(255 * b)))
        yield row


here = os.path.dirname(os.path.abspath(__file__))
write_png(os.path.join(here, "checker.png"), 512, 512, checker())
write_png(os.path.join(here, "uv-grid.png"), 512, 512, uv_grid())
