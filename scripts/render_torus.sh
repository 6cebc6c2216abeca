#!/usr/bin/env bash
# The README's picture of the flat 3-torus from inside (docs/gluing.md): the unit box with its
# opposite faces glued, one ball in it, rays ended at geodesic length 12 (a closed space has no
# boundary for a ray to reach). Usage: scripts/render_torus.sh [BUILD_DIR] [OUTPUT.png]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
output=${2:-$root/docs/torus3_render.png}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$build/apps/spacemesh" generate flat --domain box:0,0,0,1,1,1 --periodic xyz --max-edge 0.3 \
  --quiet -o "$work/torus3.vtu" --bases "$work/torus3.bases"
"$build/apps/spacetrace" render "$work/torus3.bases" --scene "$root/data/scenes/torus3_ball.toml" \
  --max-length 12 --device cpu -o "$output"
