#!/usr/bin/env bash
# Regenerates docs/spaceview_scene.png and docs/spaceview_scene_near.png: spaceview flying among
# the objects of data/scenes/wormhole_poles.toml (the wormhole is meshed from its spec on start,
# about half a minute on 2 cores). A script screenshots the refined view at the scene's camera,
# then again after holding W for 0.6 s (the camera glides through the throat to sheet B). Runs
# under Xvfb; spaceview's default device (auto: OpenCL where there is one) and geodesics
# (smooth-quadratic on this built-in space; the flight follows the same model).
# These are geodesics of a spatial slice (a Riemannian 3-space), not light in spacetime.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${BUILD_DIR:-build}
script=$(mktemp)
trap 'rm -f "$script"' EXIT
printf 'wait-refined\nscreenshot docs/spaceview_scene.png\nkey w 0.6\nwait-refined\nscreenshot docs/spaceview_scene_near.png\nquit\n' >"$script"
xvfb-run -a -s "-screen 0 1280x800x24" "$build/apps/spaceview" \
  --scene data/scenes/wormhole_poles.toml --size 480x360 --script "$script" >/dev/null
echo "render_spaceview_scene: wrote docs/spaceview_scene.png and docs/spaceview_scene_near.png"
