#!/usr/bin/env bash
# Set-up if needed, build, and run every test with ctest. Extra arguments go to ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
./deploy/build.sh
ctest --preset release -j2 "$@"
