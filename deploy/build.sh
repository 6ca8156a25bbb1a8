#!/usr/bin/env bash
# Set-up if needed, then configure and build the release preset (build/release) with -j2.
set -euo pipefail
cd "$(dirname "$0")/.."
./deploy/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release
