#!/usr/bin/env python3
"""Writes a small equirectangular "globe" texture as an 8-bit RGB PNG, for textured objects in
scenes (docs/scenes.md, "Checkers and textures"): longitude phi from -180 degrees (left edge) to
180 (right edge), polar angle theta from 0 (top row, the object's +z) to 180 (bottom row).

The northern hemisphere is warm (orange), the southern cool (blue); meridians every 30 degrees
and parallels every 30 degrees are dark lines, the equator is white, the meridian phi = 0 is red
and the meridian phi = 90 degrees green, so a rendered object shows which way its frame points.

    scripts/make_globe_texture.py OUT.png [WIDTH HEIGHT]   (default 256 x 128)

Standard library only (zlib, struct); written to a temporary file, then renamed.
"""
import os
import struct
import sys
import zlib


def texel(theta_deg, phi_deg, deg_per_texel):
    def near(value, step, width):
        r = value % step
        return min(r, step - r) < width

    line = 0.75 * deg_per_texel
    if abs(theta_deg - 90) < line:
        return (255, 255, 255)  # the equator
    if abs(phi_deg) < line:
        return (230, 20, 20)  # phi = 0
    if abs(phi_deg - 90) < line:
        return (20, 200, 40)  # phi = 90 degrees
    if near(phi_deg, 30, line) or near(theta_deg, 30, line):
        return (40, 40, 50)
    return (240, 150, 50) if theta_deg < 90 else (60, 110, 220)


def png_bytes(width, height, rows):
    def chunk(kind, data):
        body = kind + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body) & 0xFFFFFFFF)

    raw = b"".join(b"\x00" + bytes(row) for row in rows)  # filter type 0 on every row
    header = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)  # 8-bit RGB
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(raw, 9))
            + chunk(b"IEND", b""))


def main():
    if len(sys.argv) not in (2, 4):
        sys.exit(__doc__)
    out = sys.argv[1]
    width, height = (int(sys.argv[2]), int(sys.argv[3])) if len(sys.argv) == 4 else (256, 128)
    if width < 8 or height < 4:
        sys.exit(f"make_globe_texture: {width}x{height} is too small (at least 8x4)")
    deg_per_texel = 360.0 / width
    rows = []
    for j in range(height):
        theta = (j + 0.5) * 180.0 / height
        row = []
        for i in range(width):
            phi = -180.0 + (i + 0.5) * 360.0 / width
            row.extend(texel(theta, phi, deg_per_texel))
        rows.append(row)
    tmp = out + ".tmp"
    with open(tmp, "wb") as f:
        f.write(png_bytes(width, height, rows))
    os.replace(tmp, out)


if __name__ == "__main__":
    main()
