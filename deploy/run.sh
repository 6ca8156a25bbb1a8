#!/usr/bin/env bash
# The main job: set-up if needed, build, then localize the shipped sample log with ilm-localize and
# print its accuracy summary. Extra arguments go to ilm-localize (for example --fuse off).
set -euo pipefail
cd "$(dirname "$0")/.."
./deploy/build.sh
mkdir -p runs
out=runs/sample_log_localized.jsonl
./build/release/tools/ilm-localize tests/data/sample_log.jsonl --field config/field/adult_size.yaml \
  --config config/localizer/ilm.yaml "$@" > "$out"
echo "per-frame output: $out"
