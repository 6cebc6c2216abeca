#!/usr/bin/env bash
# Installs the Debian 12 packages spacemesh builds and tests with. Idempotent and non-interactive:
# packages already installed are not touched, and apt-get runs only when something is missing.
# Note: do not add Debian's python3-paraview here; it conflicts with libvtk9-dev.
set -euo pipefail

packages=(
  build-essential cmake pkg-config clang-format
  libcgal-dev libtet1.5-dev libopenmesh-dev libeigen3-dev libvtk9-dev
  pocl-opencl-icd ocl-icd-opencl-dev opencl-clhpp-headers opencl-c-headers clinfo
  libcli11-dev libmuparser-dev libtomlplusplus-dev nlohmann-json3-dev libboost-dev libopenexr-dev
  libgtest-dev libbenchmark-dev
  # spaceview (the viewer) and its tests under a virtual X server with Mesa's llvmpipe
  libglfw3-dev libimgui-dev libgl-dev xvfb xauth libgl1-mesa-dri
  python3 python3-numpy python3-meshio
  # `spacetrace animate --video` encodes through ffmpeg (its test runs where ffmpeg is).
  ffmpeg
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]})); then
  echo "install_deps: installing ${missing[*]}"
  sudo_cmd=()
  if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "install_deps: all ${#packages[@]} packages present"
fi
