#!/usr/bin/env bash
# The main job: set-up if needed, build, then run the simulated system with ilm-launch
# (config/deploy/sim.yaml: ilm-sim, ilm-perception, ilm-solver, ilm-fusion, ilm-monitor on loopback
# DDS) for ILM_RUN_DURATION seconds (default 60). On a terminal the monitor's live view (the robot's
# pose, uncertainty, localization and error first) stays at the bottom, refreshed in place; piped,
# it prints plain lines once a second. At the end it prints the accuracy and latency summary and
# where the report, log and figure are.
#   ./deploy/run.sh              the simulated system
#   ./deploy/run.sh --offline    localize the shipped sample log with ilm-localize instead
# Other arguments go to ilm-launch (for example --domain 7), or to ilm-localize with --offline.
set -euo pipefail
cd "$(dirname "$0")/.."
./deploy/build.sh
mkdir -p runs
if [ "${1:-}" = "--offline" ]; then
  shift
  out=runs/sample_log_localized.jsonl
  ./build/release/tools/ilm-localize tests/data/sample_log.jsonl --field config/field/adult_size.yaml \
    --config config/localizer/ilm.yaml "$@" > "$out"
  echo "per-frame output: $out"
  exit 0
fi
out="runs/sim-$(date +%Y%m%d-%H%M%S)"
echo "live view: http://127.0.0.1:8090/ in a browser; Foxglove: ws://127.0.0.1:8765 (docs/web-view.md)"
./build/release/tools/ilm-launch config/deploy/sim.yaml --duration "${ILM_RUN_DURATION:-60}" --out "$out" "$@"
echo "run folder: $out (report.json, log.jsonl, trajectory.png, run.mcap, one log per process)"
echo "replay it in the browser: build/release/services/ilm-monitor/ilm-monitor --replay $out"
