#!/usr/bin/env python3
"""Writes checker.png: the 2 x 2 texel checker of ../shared/scenes/whitted/whitted.json.

16-bit linear PNG (the scene reads it with color_space = "linear"), so the json's linear colours
survive to within 1/65535. Texel layout (derived in whitted.toml): the top row of the file is
[color_a, color_b], the bottom row [color_b, color_a]. Standard library only.

    python3 examples/whitted/make-checker.py   # writes examples/whitted/checker.png
"""
import pathlib
import struct
import zlib

COLOR_A = (1.0, 0.85, 0.1)  # floor(x) + floor(z) even
COLOR_B = (0.8, 0.1, 0.1)   # odd
ROWS = [[COLOR_A, COLOR_B],  # top row of the file = texture row t = 1
        [COLOR_B, COLOR_A]]  # bottom row = texture row t = 0


def chunk(kind, data):
    body = kind + data
    return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body) & 0xFFFFFFFF)


def main():
    raw = b""
    for row in ROWS:
        raw += b"\x00"  # filter type None
        for color in row:
            raw += b"".join(struct.pack(">H", round(c * 65535)) for c in color)
    png = b"\x89PNG\r\n\x1a\n"
    png += chunk(b"IHDR", struct.pack(">IIBBBBB", 2, 2, 16, 2, 0, 0, 0))  # 16-bit RGB
    png += chunk(b"IDAT", zlib.compress(raw, 9))
    png += chunk(b"IEND", b"")
    out = pathlib.Path(__file__).with_name("checker.png")
    out.write_bytes(png)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
