#!/usr/bin/env bash
# Regenerates docs/wormhole_flight_frames.png: eight frames of a 2 s geodesic flight from sheet A
# of the default wormhole through its throat onto sheet B (`spacetrace animate`, 4 frames/s, the
# default model: smooth-quadratic geodesics on this built-in space),
# tiled by ffmpeg. Needs out/wormhole.bases from scripts/demo.sh and ffmpeg.
set -euo pipefail
cd "$(dirname "$0")/.."
spacetrace=${SPACETRACE:-build/apps/spacetrace}
frames=$(mktemp -d)
trap 'rm -rf "$frames"' EXIT
"$spacetrace" animate out/wormhole.bases --eye 0,-7,0.3 --look 0,1,0 --up 0,0,1 --speed 6 \
  --duration 2 --fps 4 --size 240x135 --fov 80 -o "$frames"
ffmpeg -v error -y -i "$frames/frame_%04d.png" -vf tile=4x2:padding=4:color=white \
  docs/wormhole_flight_frames.png
echo "wrote docs/wormhole_flight_frames.png"
