#!/usr/bin/env bash
# The demo: generate the default space (the black hole) and the wormhole from their spec files,
# check them, write .vtu / boundary .vtp / .bases, and render what an observer inside sees.
# Everything lands in out/. These are geodesics of a spatial slice, not light in spacetime.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${BUILD_DIR:-build}
spacemesh="$build/apps/spacemesh"
spacetrace="$build/apps/spacetrace"
mkdir -p out

for space in blackhole wormhole; do
  echo "== $space"
  "$spacemesh" generate --spec "data/spaces/$space.toml" -o "out/$space.vtu" \
    --boundary "out/${space}_boundary.vtp" --bases "out/$space.bases"
  "$spacemesh" check "out/$space.vtu"
  "$spacemesh" info "out/$space.vtu"
done

# The black hole from areal radius 7, looking at the horizon (orange checker) past the lensed sky.
"$spacetrace" render out/blackhole.bases --eye 0,-7,0 --look 0,1,0 --up 0,0,1 --fov 90 \
  --size 640x480 --shade checker -o out/blackhole.png
# The wormhole from sheet A (chart radius 4), looking through the throat at sheet B's mouth.
"$spacetrace" render out/wormhole.bases --eye 0,-4,0 --look 0,1,0 --up 0,0,1 --fov 90 \
  --size 640x480 --shade checker -o out/wormhole.png
# One geodesic through the throat, as a polyline for ParaView.
"$spacetrace" path out/wormhole.bases --from 0,-4,0 --dir 0.02,1,0 -o out/wormhole_path.vtp
"$spacetrace" ray out/wormhole.bases --from 0,-4,0 --dir 0.02,1,0 --json

echo "demo: wrote out/ ($(ls out | tr '\n' ' '))"
