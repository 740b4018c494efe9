#!/usr/bin/env bash
# Installs every Debian package Geppetto needs to build, test, render and export.
# Idempotent: when every package is already installed it does nothing (and needs no network).
set -euo pipefail
PACKAGES=(
  build-essential cmake ninja-build pkg-config git
  libopenmesh-dev libglm-dev libglfw3-dev libtinygltf-dev libembree-dev libosmesa6-dev
  libimgui-dev nlohmann-json3-dev libstb-dev libepoxy-dev libglew-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev librecast-dev
  clang libclang-rt-14-dev
  xvfb xauth xdotool x11-apps imagemagick ffmpeg
)
# The Khronos glTF validator (npm package gltf-validator), used by the glTF export test when
# Node.js is present: installed once into BUILD/.npm (BUILD: $GEPPETTO_BUILD_DIR, default
# <repo>/build). Without it that test skips.
if command -v npm >/dev/null 2>&1; then
  npm_dir="${GEPPETTO_BUILD_DIR:-$(cd "$(dirname "$0")/.." && pwd)/build}/.npm"
  if [[ ! -f "$npm_dir/node_modules/gltf-validator/package.json" ]]; then
    npm install --silent --no-audit --no-fund --prefix "$npm_dir" gltf-validator >/dev/null 2>&1 ||
      echo "install-deps: could not install gltf-validator (the glTF validator test will skip)" >&2
  fi
fi
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} == 0)); then
  exit 0
fi
echo "install-deps: installing ${missing[*]}" >&2
SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
