#!/usr/bin/env bash
# Installs what is needed, builds, and runs the viewer on the default scene. Without a display it
# says so and renders a preview of the default scene headlessly instead.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build/release -j"$(nproc)"
exec build/release/src/geppetto "$@"
