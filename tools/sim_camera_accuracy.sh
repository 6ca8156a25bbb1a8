#!/usr/bin/env bash
# Accuracy of the live pipeline from pixels (config/deploy/sim_camera.yaml: ilm-sim in camera mode
# -> camera_detections -> ilm-perception --robot adultsize -> ilm-solver -> ilm-fusion, real
# processes over loopback DDS in real time), over several seeds and trajectory shapes. Each run is
# the deployment with ilm-sim's --shape and --seed set, for DURATION seconds; the monitor's
# report.json gives the fused pose's position and heading RMSE against the simulator's truth.
# Prints a Markdown table, one row per run, and the pooled RMSE over all of them (the camera
# target, docs/camera.md: position under 0.15 m, heading under 3 deg).
#
#   tools/sim_camera_accuracy.sh [--seeds "1 2"] [--shapes "rectangle c x zigzag random_walk"]
#                                [--duration S] [--extra "ilm-sim options"] [--unit-weights]
#                                [--out DIR] [--lock FILE]
#
# --extra adds options to ilm-sim's command line (e.g. "--misclassification 0.05 --false-positives
# 0.3 --miss-rate 0.1" for a detector that also errs, or "--robot FILE" to simulate other sensor
# errors than the robot file perception projects with). --unit-weights runs ilm-solver with
# covariance_weighting off (a copy of config/localizer/ilm.yaml): each point weighted by its
# confidence alone, for the comparison with the propagated covariances. On a DDS domain of its own
# (tests/domains.txt). --lock FILE holds flock FILE for each run (not for the whole script), so that
# other DDS tests sharing the machine wait for one run at most:
#   tools/sim_camera_accuracy.sh --lock /tmp/ilm-dds-tests.lock
# Build first (deploy/build.sh). Takes DURATION + about 4 s per run.
set -euo pipefail
cd "$(dirname "$0")/.."
seeds="1 2"
shapes="rectangle c x zigzag random_walk"
duration=40
extra=""
out="runs/sim-camera-accuracy-$(date +%Y%m%d-%H%M%S)"
lock=""
unit_weights=0
while [ $# -gt 0 ]; do
  case "$1" in
    --seeds) seeds=$2; shift 2 ;;
    --shapes) shapes=$2; shift 2 ;;
    --duration) duration=$2; shift 2 ;;
    --extra) extra=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --lock) lock=$2; shift 2 ;;
    --unit-weights) unit_weights=1; shift ;;
    *) echo "usage: $0 [--seeds \"1 2\"] [--shapes \"rectangle c ...\"] [--duration S] [--extra \"...\"] [--unit-weights] [--out DIR] [--lock FILE]" >&2
       exit 2 ;;
  esac
done
bin=${ILM_BUILD:-build/release}
domain=$(tests/domains.sh tools/sim_camera_accuracy.sh)
mkdir -p "$out"
solver_config=config/localizer/ilm.yaml
if [ "$unit_weights" = 1 ]; then
  solver_config="$out/ilm_unit_weights.yaml"
  sed 's/^covariance_weighting: true/covariance_weighting: false/' config/localizer/ilm.yaml > "$solver_config"
  grep -q '^covariance_weighting: false' "$solver_config" || { echo "cannot turn covariance_weighting off" >&2; exit 1; }
fi
echo "machine: $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg); ${duration} s per run, domain $domain"
echo
echo "| shape | seed | fused states | position RMSE | heading RMSE | max position error | pixels projected | refused (above horizon, beyond range, outside image) |"
echo "|---|---|---|---|---|---|---|---|"
for shape in $shapes; do
  for seed in $seeds; do
    run="$out/$shape-$seed"
    mkdir -p "$run"
    # The deployment with ilm-sim's shape and seed (and --extra) added to its arguments.
    python3 - config/deploy/sim_camera.yaml "$run/deploy.yaml" "$shape" "$seed" "$extra" "$solver_config" <<'PY'
import sys, yaml
src, dst, shape, seed, extra, solver_config = sys.argv[1:7]
d = yaml.safe_load(open(src))
for p in d["processes"]:
    if p["command"] == "ilm-sim":
        p["args"] = p.get("args", []) + ["--shape", shape, "--seed", seed] + extra.split()
    if p["command"] == "ilm-solver":
        p["args"] = [solver_config if a == "config/localizer/ilm.yaml" else a for a in p["args"]]
d["name"] = f"sim_camera_{shape}_{seed}"
yaml.safe_dump(d, open(dst, "w"), sort_keys=False)
PY
    ${lock:+flock "$lock"} "$bin/tools/ilm-launch" "$run/deploy.yaml" --duration "$duration" --domain "$domain" --out "$run/run" \
      > "$run/launch.log" 2>&1 || { echo "run $shape seed $seed failed, see $run/launch.log" >&2; exit 1; }
    python3 - "$run/run/report.json" "$shape" "$seed" <<'PY'
import json, re, sys
r = json.load(open(sys.argv[1]))
detail = r["processes"].get("ilm-perception", {}).get("detail", "")
count = lambda key: int(m.group(1)) if (m := re.search(rf"\b{key}=(\d+)", detail)) else 0
print(f"| {sys.argv[2]} | {sys.argv[3]} | {r['matched_states']} | {r['position_rmse_m']:.3f} m | "
      f"{r['orientation_rmse_deg']:.2f} deg | {r['max_position_error_m']:.3f} m | {count('pixels_projected')} | "
      f"{count('above_horizon')}, {count('beyond_range')}, {count('outside_image')} |")
PY
  done
done
python3 - "$out" <<'PY'
import glob, json, math, sys
n = p2 = h2 = 0.0
runs = 0
worst = (0.0, "")
for path in sorted(glob.glob(sys.argv[1] + "/*/run/report.json")):
    r = json.load(open(path))
    k = r["matched_states"]
    if not k:
        continue
    runs += 1
    n += k
    p2 += k * r["position_rmse_m"] ** 2
    h2 += k * r["orientation_rmse_deg"] ** 2
    worst = max(worst, (r["position_rmse_m"], path.split("/")[-3]))
if n:
    print(f"\npooled over {runs} runs ({int(n)} fused states): position RMSE {math.sqrt(p2 / n):.3f} m, "
          f"heading RMSE {math.sqrt(h2 / n):.2f} deg; worst run {worst[1]} at {worst[0]:.3f} m")
PY
echo "reports in $out"
