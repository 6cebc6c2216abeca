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

# The smooth data, where the file has it: "normal" (4 components) and "jacobian" (12: J_x, J_y,
# J_z). Rows that are all NaN mark vertices without a smooth normal; every other normal must be
# unit, orthogonal to its Jacobian's columns, oriented with them (det(J_x, J_y, J_z, n) > 0), and
# within 30 degrees of the mesh's own normal there: the 3-volume-weighted mean of the R^4 normals
# of the tets around it (one tet's normal may be far more off on a valid coarse mesh), computed
# here from the embedding alone.
if "normal" in mesh.point_data:
    n = mesh.point_data["normal"]
    assert n.shape == (len(p), 4), f"{path}: normal has shape {n.shape}"
    undefined = np.isnan(n).all(axis=1)
    defined = np.isfinite(n).all(axis=1)
    assert (undefined | defined).all(), f"{path}: normals mixing NaN and numbers"
    lengths = np.linalg.norm(n[defined], axis=1)
    assert np.abs(lengths - 1).max() <= 1e-6, f"{path}: normal lengths up to {lengths.max()}"
    if "jacobian" in mesh.point_data:
        jac = mesh.point_data["jacobian"]
        assert jac.shape == (len(p), 12), f"{path}: jacobian has shape {jac.shape}"
        columns = jac.reshape(len(p), 3, 4)
        # A vertex without a normal has no Jacobian either; one with a normal may lack only the
        # Jacobian (at the black hole's horizon the Jacobian is infinite, the normal is not).
        no_jacobian = np.isnan(jac).all(axis=1)
        assert no_jacobian[undefined].all(), f"{path}: Jacobians where there is no normal"
        assert (no_jacobian | np.isfinite(jac).all(axis=1)).all(), f"{path}: Jacobians mixing NaN"
        both = defined & ~no_jacobian
        along = np.abs(np.einsum("vk,vck->vc", n[both], columns[both]))
        assert (along <= 1e-6 * np.linalg.norm(columns[both], axis=2)).all(), \
            f"{path}: normals off their Jacobians by up to {along.max()}"
        frames = np.concatenate([columns[both], n[both][:, None, :]], axis=1)
        assert (np.linalg.det(frames) > 0).all(), f"{path}: normals against the Jacobian's orientation"
    # Each tet's R^4 normal: the last right-singular vector of its edge matrix, oriented like the
    # chart's positive orientation (det(edges, n) > 0).
    edges = np.stack([emb[tets[:, k]] - emb[tets[:, 0]] for k in (1, 2, 3)], axis=1)
    facet = np.linalg.svd(edges)[2][:, 3, :]
    sign = np.sign(np.linalg.det(np.concatenate([edges, facet[:, None, :]], axis=1)))
    facet *= sign[:, None]
    volumes = np.sqrt(np.maximum(np.linalg.det(np.einsum("tik,tjk->tij", edges, edges)), 0)) / 6
    mean = np.zeros((len(p), 4))
    for k in range(4):
        np.add.at(mean, tets[:, k], facet * volumes[:, None])
    lengths = np.linalg.norm(mean, axis=1)
    ok = defined & (lengths > 0)
    cosines = np.clip(np.einsum("vk,vk->v", mean[ok] / lengths[ok][:, None], n[ok]), -1, 1)
    worst = float(np.degrees(np.arccos(cosines)).max(initial=0))
    assert worst <= 30, f"{path}: a vertex normal is {worst:.1f} deg from the mesh's normal there"
    print(f"{path}: {int(defined.sum())} vertex normals, {int(undefined.sum())} undefined, "
          f"largest angle to the mesh's normal {worst:.2f} deg")
