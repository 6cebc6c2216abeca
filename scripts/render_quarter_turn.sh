#!/usr/bin/env bash
# docs/gluing.md's picture of the quarter-turn space from inside, beside the 3-torus: the unit box
# with its x and y faces glued by translation and its z faces glued with a quarter turn
# (--twist z:90) or by translation, two balls in it (data/scenes/quarter_turn_balls.toml), rays
# ended at geodesic length 12. Needs ffmpeg for the side-by-side.
# Usage: scripts/render_quarter_turn.sh [BUILD_DIR] [OUTPUT.png]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
output=${2:-$root/docs/quarter_turn_render.png}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for twist in z:90 none; do
  name=${twist/:/}
  flags=()
  [[ $twist != none ]] && flags=(--twist "$twist")
  "$build/apps/spacemesh" generate flat --domain box:0,0,0,1,1,1 --periodic xyz "${flags[@]}" \
    --max-edge 0.3 --quiet -o "$work/$name.vtu" --bases "$work/$name.bases"
  "$build/apps/spacetrace" render "$work/$name.bases" \
    --scene "$root/data/scenes/quarter_turn_balls.toml" --max-length 12 --device cpu \
    -o "$work/$name.png"
done
ffmpeg -loglevel error -y -i "$work/z90.png" -i "$work/none.png" \
  -filter_complex "[0][1]hstack=inputs=2" "$work/side_by_side.png"
cp "$work/side_by_side.png" "$output"
