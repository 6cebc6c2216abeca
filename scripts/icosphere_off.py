#!/usr/bin/env python3
"""Writes the unit icosphere (the icosahedron, each face split into 4^LEVEL, every vertex pushed
onto the unit sphere; faces counter-clockwise seen from outside) as an OFF file: a triangulated
sphere to import as the 2D space `surface` (docs/spaces_2d.md).

    scripts/icosphere_off.py LEVEL OUT.off
"""
import math
import os
import sys


def icosphere(level):
    g = (1 + math.sqrt(5)) / 2

    def unit(v):
        n = math.sqrt(sum(c * c for c in v))
        return tuple(c / n for c in v)

    vertices = [unit(v) for v in [(-1, g, 0), (1, g, 0), (-1, -g, 0), (1, -g, 0), (0, -1, g),
                                  (0, 1, g), (0, -1, -g), (0, 1, -g), (g, 0, -1), (g, 0, 1),
                                  (-g, 0, -1), (-g, 0, 1)]]
    faces = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4),
             (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8),
             (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    for _ in range(level):
        middle = {}

        def mid(a, b):
            key = (min(a, b), max(a, b))
            if key not in middle:
                vertices.append(unit(tuple(x + y for x, y in zip(vertices[a], vertices[b]))))
                middle[key] = len(vertices) - 1
            return middle[key]

        split = []
        for a, b, c in faces:
            ab, bc, ca = mid(a, b), mid(b, c), mid(c, a)
            split += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        faces = split
    return vertices, faces


def main():
    if len(sys.argv) != 3 or not sys.argv[1].isdigit() or int(sys.argv[1]) > 7:
        sys.exit("usage: icosphere_off.py LEVEL(0-7) OUT.off")
    vertices, faces = icosphere(int(sys.argv[1]))
    out = sys.argv[2]
    temp = out + ".tmp"
    with open(temp, "w") as f:
        f.write("OFF\n%d %d 0\n" % (len(vertices), len(faces)))
        for v in vertices:
            f.write("%.17g %.17g %.17g\n" % v)
        for a, b, c in faces:
            f.write("3 %d %d %d\n" % (a, b, c))
    os.replace(temp, out)


if __name__ == "__main__":
    main()
