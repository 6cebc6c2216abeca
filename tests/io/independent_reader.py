"""Reads a spacemesh .vtu with meshio (an implementation independent of VTK) and checks it."""
import sys

import meshio
import numpy as np

path = sys.argv[1]
mesh = meshio.read(path)
tets = [c.data for c in mesh.cells if c.type == "tetra"]
others = [c.type for c in mesh.cells if c.type != "tetra"]
assert len(tets) == 1 and not others, f"{path}: expected only tetra cells, got {others}"
tets = tets[0]
p = mesh.points
a, b, c, d = (p[tets[:, k]] for k in range(4))
volumes = np.einsum("ij,ij->i", np.cross(b - a, c - a), d - a) / 6.0
assert (volumes > 0).all(), f"{path}: {int((volumes <= 0).sum())} tets with non-positive volume"
emb = mesh.point_data["embedding"]
assert emb.shape == (len(p), 4), f"{path}: embedding has shape {emb.shape}"
assert np.allclose(emb[:, 3], mesh.point_data["w"]), f"{path}: w differs from embedding[:, 3]"
assert np.isfinite(emb).all()
print(f"{path}: {len(tets)} tets, all positive (min volume {volumes.min():.3g}), meshio {meshio.__version__}")
