#!/usr/bin/env bash
# Regenerates docs/cubic_wormhole_render.png: the cubic wormhole (dissertation Figs. 4.12-4.13)
# seen from inside its tunnel. The mesh and the picture land in out/, and the picture is copied to
# docs/. These are geodesics of a spatial slice, not light in spacetime.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${BUILD_DIR:-build}
spacemesh="$build/apps/spacemesh"
spacetrace="$build/apps/spacetrace"
mkdir -p out

# The shipped spec (throat 1, mouth 3, length 2), finer than its defaults: 4 cells per cube side
# and 8 layers per flat sheet, which gives the tunnel 8 layers, one every 0.25 in w.
"$spacemesh" generate --spec data/spaces/cubic-wormhole.toml --steps 8 --subdivisions 4 \
  -o out/cubic-wormhole.vtu --bases out/cubic-wormhole.bases --quiet
"$spacemesh" check out/cubic-wormhole.vtu

# The eye: in the tunnel the chart is (1, y, z) * (mouth + w), so chart (3.875, 0, 0) is the
# centre of the tunnel's side cell x = +1 at w = 0.875. That point is on the vertical mesh edge
# through the face centre, between two layers, so every tet around the eye maps chart x exactly
# to R^4's w and the chart's yz plane into the cell's (y, z): the horizon comes out level. (An eye
# on a layer can sit in a tet whose piecewise-linear chart mixes w into z and tilts the picture.)
# The look is sideways across the cell (chart y, 1/3.875 of R^4's y per unit) tilted about 13
# degrees down the tunnel toward mouth B (chart x, R^4's w). Rays that leave the eye nearly level
# lap the tunnel's cube cross-section again and again, so each band toward the horizon is one
# more copy of the tunnel; up is mouth B (w = 2), down is mouth A (w = 0).
# The walk is named: the flat walk is exact here, since every cell of this space is flat and its
# curvature sits on lines (the cube's corners times the tunnel). The default on this mesh is smooth
# geodesics with normals estimated from the mesh, which average the 90-degree folds between the
# tesseract's cells (under the 60-degree crease limit) and so bend rays near every cube edge,
# where the space does not: its render shows the straight cell edges wavy (docs/extrusion.md).
"$spacetrace" render out/cubic-wormhole.bases --eye 3.875,0,0 --look 0.06,1,0 --up 1,0,0 \
  --fov 100 --size 640x480 --shade position --device cpu --geodesics flat \
  -o out/cubic_wormhole_render.png

cp out/cubic_wormhole_render.png docs/cubic_wormhole_render.png
echo "render_cubic_wormhole: wrote docs/cubic_wormhole_render.png"
