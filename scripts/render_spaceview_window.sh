#!/usr/bin/env bash
# Regenerates docs/spaceview.png: the spaceview window, panel included, on the 122k-tet wormhole
# of the README (`spacemesh generate wormhole --max-edge 1.7`), after holding W for 0.5 s from the
# space's view point. Runs under Xvfb with spaceview's defaults (device auto: OpenCL where there is
# one; smooth-quadratic geodesics on this built-in space, which the flight follows too). The mesh
# is written as wormhole.vtu in a scratch folder, so the panel names the file as the README does.
# These are geodesics of a spatial slice (a Riemannian 3-space), not light in spacetime.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
build=${BUILD_DIR:-build}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$root/$build/apps/spacemesh" generate wormhole --max-edge 1.7 -o "$work/wormhole.vtu" --quiet
printf 'key w 0.5\nwait-refined\nscreenshot-window window.png\nquit\n' >"$work/script.txt"
(cd "$work" && xvfb-run -a -s "-screen 0 1280x800x24" "$root/$build/apps/spaceview" wormhole.vtu \
  --size 640x360 --script script.txt >/dev/null)
cp "$work/window.png" docs/spaceview.png
echo "render_spaceview_window: wrote docs/spaceview.png"
