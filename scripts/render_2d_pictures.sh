#!/bin/sh
# Makes the 2D pictures of docs/spaces_2d.md (issue 16), with the default smooth geodesics
# (--geodesics smooth): a fan on Flamm's paraboloid, geodesics through the 2D wormhole's
# throat, parallel geodesics on the torus, the 1D view from inside the wormhole, and great circles
# on an imported icosphere. Needs the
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

# Flamm's paraboloid (rs 1, r 1..10): a fan of 21 geodesics from (9, -3), 50 degrees about
# (-1, 0.3), with the renderer's default camera.
$SM generate --dim 2 blackhole --rs 1 --r-in 1 --r-out 10 --max-edge 0.4 --quiet -o "$WORK/bh2.vtu"
$ST fan "$WORK/bh2.vtu" --from 9,-3 --dir -1,0.3 --spread 50 --count 21 -o "$WORK/bh2_fan.vtp"
$RENDER "$WORK/bh2.vtu" "$WORK/bh2_fan.vtp" "$OUT/blackhole_2d_fan.png"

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

# An imported surface (the 2D space `surface`): the level-4 icosphere (5120 triangles) from
# scripts/icosphere_off.py, and a fan of 11 geodesics of length pi (half a great circle) from one
# point, 30 degrees apart: they meet again at the antipode.
python3 "$(dirname "$0")/icosphere_off.py" 4 "$WORK/ico4.off"
$SM generate --dim 2 surface --surface "$WORK/ico4.off" --quiet -o "$WORK/ico4.vtu"
$ST fan "$WORK/ico4.vtu" --from 0.3,-0.5,0.81 --dir 1,0.2,0 --spread 300 --count 11 \
  --max-length 3.14159265 -o "$WORK/ico4_fan.vtp"
$RENDER "$WORK/ico4.vtu" "$WORK/ico4_fan.vtp" "$OUT/sphere_2d_fan.png" \
  --camera 2.5,-3,2 --focal 0,0,0 --zoom 1.5 --tube 0.012

# The 1D view from inside: a panorama from sheet A of the wormhole, 720 rays.
$ST render "$WORK/wh.vtu" --eye 3,0 --look -1,0 --camera panorama --size 720x60 \
  -o "$OUT/wormhole_2d_view.png"
