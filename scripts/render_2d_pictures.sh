#!/bin/sh
# Makes the 2D pictures of docs/spaces_2d.md (issue 16): geodesics through the 2D wormhole's
# throat, parallel geodesics on the torus, and the 1D view from inside the wormhole. Needs the
# built spacemesh and spacetrace (BUILD, default build) and python3-vtk9; without a display it
# runs the VTK renders under xvfb-run. About 30 s.
#   scripts/render_2d_pictures.sh [OUT_DIR]     (default docs)
set -eu
BUILD=${BUILD:-build}
OUT=${1:-docs}
SM=$BUILD/apps/spacemesh
ST=$BUILD/apps/spacetrace
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
RENDER="/usr/bin/python3 $(dirname "$0")/render_fan_2d.py"
[ -n "${DISPLAY:-}" ] || RENDER="xvfb-run -a $RENDER"

# Wormhole: both sheets of Flamm's paraboloid (rs 1, mouths at areal radius 8), a fan of 19
# geodesics from sheet A aimed past the throat.
$SM generate --dim 2 wormhole --rs 1 --r-out 8 --max-edge 0.35 --quiet -o "$WORK/wh.vtu"
$ST fan "$WORK/wh.vtu" --from 5,-1.2 --dir -1,0.18 --spread 36 --count 19 -o "$WORK/wh_fan.vtp"
$RENDER "$WORK/wh.vtu" "$WORK/wh_fan.vtp" "$OUT/wormhole_2d_fan.png" \
  --camera 22,-26,9 --focal 0,0,0 --zoom 1.2 --tube 0.06

# Torus (R 3, a 1): five geodesics started parallel (along u) about the outer equator and five
# about the inner equator.
$SM generate --dim 2 torus --param R=3 --param a=1 --max-edge 0.15 --quiet -o "$WORK/torus.vtu"
i=0
for v in -0.3 -0.15 0 0.15 0.3; do
  i=$((i + 1))
  $ST path "$WORK/torus.vtu" --from 3.9,$v --dir 1,0 --max-steps 150 -o "$WORK/outer$i.vtp" >/dev/null 2>&1
done
for v in 3.08159265 3.11159265 3.14159265 3.17159265 3.20159265; do
  i=$((i + 1))
  $ST path "$WORK/torus.vtu" --from 0.5,$v --dir 1,0 --max-steps 220 -o "$WORK/inner$i.vtp" >/dev/null 2>&1
done
$RENDER "$WORK/torus.vtu" "$WORK"/outer*.vtp "$WORK"/inner*.vtp "$OUT/torus_2d_parallel.png" \
  --camera 0,-7,9 --focal 0,0.6,0 --zoom 1.4 --tube 0.035

# The 1D view from inside: a panorama from sheet A of the wormhole, 720 rays.
$ST render "$WORK/wh.vtu" --eye 3,0 --look -1,0 --camera panorama --size 720x60 \
  -o "$OUT/wormhole_2d_view.png"
