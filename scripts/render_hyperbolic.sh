#!/usr/bin/env bash
# Regenerates docs/hyperbolic_lattice.png: a lattice of equal balls seen from inside hyperbolic
# space (left) and, for comparison, the same chart objects in flat space (right). The meshes and
# pictures land in out/; the side-by-side picture is copied to docs/. These are geodesics of a
# Riemannian 3-space (the Poincare ball of curvature -1), meshed by edge lengths with no embedding.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${BUILD_DIR:-build}
spacemesh="$build/apps/spacemesh"
spacetrace="$build/apps/spacetrace"
mkdir -p out

# The ball of hyperbolic radius 1.6 (chart radius tanh(0.8) = 0.664), every edge at most 0.2
# long in the metric; and a flat ball of the same chart radius.
"$spacemesh" generate hyperbolic --param rho=1.6 --max-edge 0.2 -o out/hyperbolic.vtu \
  --bases out/hyperbolic.bases --quiet
"$spacemesh" check out/hyperbolic.vtu
"$spacemesh" generate flat --domain ball:0.664037 --max-volume 0.0005 -o out/hyperbolic_flat.vtu \
  --bases out/hyperbolic_flat.bases --quiet

# data/scenes/hyperbolic_lattice.toml: the camera near the ball's edge, looking in along x.
for space in hyperbolic hyperbolic_flat; do
  "$spacetrace" render "out/$space.bases" --scene data/scenes/hyperbolic_lattice.toml \
    --geodesics flat --samples 4 -o "out/${space}_lattice.png"
done
ffmpeg -loglevel error -y -i out/hyperbolic_lattice.png -i out/hyperbolic_flat_lattice.png \
  -filter_complex hstack out/hyperbolic_side_by_side.png
cp out/hyperbolic_side_by_side.png docs/hyperbolic_lattice.png
