"""Reads the .vtp that `spacetrace scene-export` writes without VTK and checks it.

meshio has no VTK PolyData (.vtp) reader, so this is a reader of its own for the VTK XML format
(the "VTK File Formats" document: data arrays appended, raw or base64, zlib compressed in blocks
behind a header of UInt32 or UInt64 integers; what VTK's XML writers write by default), written from the format's
description with the Python standard library and numpy only: nothing in it is shared with the
VTK writer that made the file.

Usage: read_objects_vtp.py FILE.vtp
The scene is the one tests/tracer/run_objects_vtp_reader.cmake writes: in flat space (the chart
box [-1, 1]^3), a red box from (-0.6, -0.5, -0.4) to (-0.2, -0.1, 0.3), a green sphere of radius
0.25 centred at (0.3, 0.2, -0.1) and a cube mesh (OFF, 6 quads) scaled by 0.4 at (0.1, -0.5, 0.5).
"""
import base64
import re
import sys
import xml.etree.ElementTree as ET
import zlib

import numpy as np

TYPES = {"Int8": "i1", "UInt8": "u1", "Int16": "i2", "UInt16": "u2", "Int32": "i4",
         "UInt32": "u4", "Int64": "i8", "UInt64": "u8", "Float32": "f4", "Float64": "f8"}


def read_vtk_xml(path):
    raw = open(path, "rb").read()
    # The appended block is binary after an underscore; the XML before it is parsed on its own.
    appended = b""
    start = raw.find(b"<AppendedData")
    if start >= 0:
        underscore = raw.index(b"_", raw.index(b">", start)) + 1
        end = raw.rindex(b"</AppendedData>")
        appended = raw[underscore:end].rstrip()
        encoding = re.search(rb'encoding="(\w+)"', raw[start:underscore]).group(1).decode()
        text = raw[:start] + b"</VTKFile>"
    else:
        encoding = None
        text = raw
    root = ET.fromstring(text)
    assert root.get("type") == "PolyData", root.get("type")
    header = TYPES[root.get("header_type", "UInt32")]
    order = "<" if root.get("byte_order", "LittleEndian") == "LittleEndian" else ">"
    assert root.get("compressor") == "vtkZLibDataCompressor", root.get("compressor")

    def decode_bytes(data):
        """One array's bytes from its place in the appended block: a header of integers (the
        block count, the block size, the last block's size, each block's compressed size), then
        the zlib blocks. In base64 the header is encoded on its own, then the blocks."""
        hsize = np.dtype(header).itemsize

        def integers(buffer, count):
            return np.frombuffer(buffer[:count * hsize], dtype=order + header).astype(int)

        if encoding == "base64":
            blocks = integers(base64.b64decode(data[:((3 * hsize + 2) // 3) * 4]), 1)[0]
            header_chars = (((3 + blocks) * hsize + 2) // 3) * 4
            sizes = integers(base64.b64decode(data[:header_chars]), 3 + blocks)[3:]
            body = base64.b64decode(data[header_chars:header_chars + ((sum(sizes) + 2) // 3) * 4])
        else:
            blocks = integers(data, 1)[0]
            sizes = integers(data, 3 + blocks)[3:]
            body = data[(3 + blocks) * hsize:]
        out, at = [], 0
        for size in sizes:
            out.append(zlib.decompress(body[at:at + size]))
            at += size
        return b"".join(out)

    def array(element):
        kind = element.get("type")
        fmt = element.get("format")
        # What VTK's XML writers write by default; other encodings are not read here.
        assert fmt == "appended" and encoding in ("raw", "base64"), f"{path}: {fmt}, {encoding}"
        data = decode_bytes(appended[int(element.get("offset")):])
        if kind == "String":
            return [s.decode() for s in data.split(b"\0")[:-1]]
        return np.frombuffer(data, dtype=order + TYPES[kind]).copy()

    def arrays(parent):
        result = {}
        if parent is None:
            return result
        for element in parent.findall("DataArray") + parent.findall("Array"):
            values = array(element)
            components = int(element.get("NumberOfComponents", "1"))
            if not isinstance(values, list) and components > 1:
                values = values.reshape(-1, components)
            result[element.get("Name")] = values
        return result

    pieces = root.find("PolyData").findall("Piece")
    assert len(pieces) == 1, f"{path}: {len(pieces)} pieces"
    piece = pieces[0]
    for kind in ("NumberOfVerts", "NumberOfLines", "NumberOfStrips"):
        assert int(piece.get(kind, "0")) == 0, f"{path}: {kind} = {piece.get(kind)}"
    points = arrays(piece.find("Points"))
    polys = arrays(piece.find("Polys"))
    return {
        "points": next(iter(points.values())).reshape(-1, 3),
        "number_of_points": int(piece.get("NumberOfPoints")),
        "number_of_polys": int(piece.get("NumberOfPolys")),
        "connectivity": polys["connectivity"],
        "offsets": polys["offsets"],
        "point_data": arrays(piece.find("PointData")),
        "cell_data": arrays(piece.find("CellData")),
        "field_data": arrays(root.find("PolyData").find("FieldData")),
    }


path = sys.argv[1]
d = read_vtk_xml(path)
p = d["points"]
assert len(p) == d["number_of_points"]
offsets = d["offsets"]
assert len(offsets) == d["number_of_polys"]
sizes = np.diff(np.concatenate([[0], offsets]))
assert (sizes == 3).all(), f"{path}: cells of {sorted(set(sizes))} points, not triangles only"
triangles = d["connectivity"].reshape(-1, 3)
assert triangles.min() >= 0 and triangles.max() < len(p)

names = d["field_data"]["object_names"]
assert names == ["crate", "ball", "cube"], names
object_id = d["cell_data"]["object"]
color = d["cell_data"]["color"]
counts = np.bincount(object_id, minlength=3)
assert list(counts) == [12, 1280, 12], f"{path}: triangles per object {list(counts)}"
expected_color = {0: [255, 0, 0], 1: [0, 255, 0], 2: [204, 204, 204]}  # the cube: default 0.8
for k, rgb in expected_color.items():
    assert (color[object_id == k] == rgb).all(), f"{path}: object {k} colours {color[object_id == k][0]}"

# Every triangle has area; the sphere's triangles make a closed surface (each edge twice).
e1 = p[triangles[:, 1]] - p[triangles[:, 0]]
e2 = p[triangles[:, 2]] - p[triangles[:, 0]]
areas = 0.5 * np.linalg.norm(np.cross(e1, e2), axis=1)
assert (areas > 1e-8).all(), f"{path}: {int((areas <= 1e-8).sum())} triangles without area"
# (Points are merged by position first: a writer may repeat a point per triangle.)
_, merged = np.unique(np.round(p, 12), axis=0, return_inverse=True)
ball = merged.reshape(-1)[triangles[object_id == 1]]
edges = np.sort(np.concatenate([ball[:, [0, 1]], ball[:, [1, 2]], ball[:, [2, 0]]]), axis=1)
_, uses = np.unique(edges, axis=0, return_counts=True)
assert (uses == 2).all(), f"{path}: sphere edges used {sorted(set(uses))} times"

# Each object's points where its shape says, in chart coordinates.
def points_of(k):
    return p[np.unique(triangles[object_id == k])]


ball_points = points_of(1)
radii = np.linalg.norm(ball_points - [0.3, 0.2, -0.1], axis=1)
assert np.abs(radii - 0.25).max() < 1e-9, f"{path}: sphere points at radii {radii.min()}..{radii.max()}"
sphere_area = areas[object_id == 1].sum()
assert 0.99 * 4 * np.pi * 0.25**2 < sphere_area < 4 * np.pi * 0.25**2, sphere_area
for k, lo, hi in ((0, [-0.6, -0.5, -0.4], [-0.2, -0.1, 0.3]),
                  (2, [-0.1, -0.7, 0.3], [0.3, -0.3, 0.7])):
    corners = np.unique(np.round(points_of(k), 12), axis=0)
    assert len(corners) == 8, f"{path}: object {k} has {len(corners)} points"
    on_face = np.isclose(corners, lo, atol=1e-12) | np.isclose(corners, hi, atol=1e-12)
    assert on_face.all(), f"{path}: object {k} points off its box corners: {corners}"
    area = areas[object_id == k].sum()
    size = np.array(hi) - np.array(lo)
    box_area = 2 * (size[0] * size[1] + size[1] * size[2] + size[0] * size[2])
    assert abs(area - box_area) < 1e-12, f"{path}: object {k} area {area}, box {box_area}"

# Flat space embeds the chart as w = 0: every point's R^4 embedding is (x, y, z, 0).
embedding = d["point_data"]["embedding"]
assert embedding.shape == (len(p), 4), embedding.shape
assert np.abs(embedding[:, :3] - p).max() < 1e-9, np.abs(embedding[:, :3] - p).max()
assert np.abs(embedding[:, 3]).max() < 1e-12

print(f"{path}: {len(triangles)} triangles ({list(counts)} per object), {len(p)} points, "
      f"read without VTK")
