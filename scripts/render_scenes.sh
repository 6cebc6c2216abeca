#!/usr/bin/env bash
# Regenerates the example scene pictures in docs/ from data/scenes/: the wormhole with poles on
# both sheets, the cubic wormhole with a lattice of cubes, and the black hole with a chart ball
# and a local one. Each scene names its space as a spec, generated when the scene loads (a few
# seconds each). The wormhole and the black hole take the default model on a built-in space
# (smooth-quadratic geodesics, the smooth launch); OpenCL where there is a device. These are geodesics of a spatial
# slice (a Riemannian 3-space), not light in spacetime.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${BUILD_DIR:-build}
spacetrace="$build/apps/spacetrace"

# The wormhole (rs = 1) from sheet A, 2.4 chart units from the throat: warm poles on sheet A in
# the throat's plane, cool poles on sheet B seen through the throat. 4 samples a pixel.
"$spacetrace" render --scene data/scenes/wormhole_poles.toml --samples 4 -o docs/wormhole_poles.png

# The cubic wormhole from inside its tunnel, looking down it (along w) at a lattice of 32 small
# cubes on sheet B. The flat walk, named: it is exact on this piecewise-flat space, while the
# default there (smooth geodesics with normals estimated from the mesh) rounds off the 90-degree
# folds between the tesseract's cells and breaks the straight checker edges (docs/extrusion.md).
"$spacetrace" render --scene data/scenes/cubic_lattice.toml --samples 4 --geodesics flat \
  -o docs/cubic_lattice.png

# The black hole beside its horizon: a chart ball and a frame = "local" ball of the same radius
# (one sample a pixel, as docs/scenes.md says).
"$spacetrace" render --scene data/scenes/blackhole_local.toml -o docs/blackhole_local.png

echo "render_scenes: wrote docs/wormhole_poles.png, docs/cubic_lattice.png and docs/blackhole_local.png"
