#!/usr/bin/env bash
# Speed of the running service set (targets: latency p50 < 0.5 ms and p99 < 2 ms
# at 100 Hz, the solver keeps up with >= 2 kHz of observations):
#  1. end-to-end latency: the simulated pipeline (config/deploy/sim.yaml) for DURATION s; the
#     monitor measures, per frame, the observation stamp to the fused_state that includes it, and
#     the same stamp to the frame's detections, landmarks and pose_estimate samples (breakdown);
#  2. solver throughput: one ilm-solver alone, driven by ilm-solver-load at rising frame rates; a
#     rate is sustained when every frame is answered (landmarks is keep-last-1: a solver that falls
#     behind skips frames instead of queueing them).
# Usage: tools/bench_pipeline.sh [--duration S] [--rates "500 1000 ..."] [--out DIR]
# Loopback only (config/dds/loopback.xml), on two DDS domains of its own (tests/domains.txt).
# Build first: deploy/build.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
duration=30
rates="500 1000 2000 4000 8000 16000"
out="runs/bench-$(date +%Y%m%d-%H%M%S)"
while [ $# -gt 0 ]; do
  case "$1" in
    --duration) duration=$2; shift 2 ;;
    --rates) rates=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    *) echo "usage: $0 [--duration S] [--rates \"R1 R2 ...\"] [--out DIR]" >&2; exit 2 ;;
  esac
done
bin=${ILM_BUILD:-build/release}
pipeline_domain=$(tests/domains.sh tools/bench_pipeline.sh)
solver_domain=$((pipeline_domain + 1))
mkdir -p "$out"
echo "machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"

echo "== end-to-end latency: sim pipeline for ${duration} s (domain $pipeline_domain)"
"$bin/tools/ilm-launch" config/deploy/sim.yaml --duration "$duration" --domain "$pipeline_domain" --out "$out/pipeline" \
  > "$out/pipeline.log" 2>&1 || { echo "pipeline run failed, see $out/pipeline.log" >&2; exit 1; }
python3 - "$out/pipeline/report.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
b, l = r["latency_breakdown_ms"], r["latency_ms"]
print(f"frames fused {l['frames']}, not fused {l['frames_not_fused']}; position RMSE {r['position_rmse_m']:.3f} m")
print("stamp -> sample at the monitor [ms]     p50      p99")
for k in ("detections", "landmarks", "pose_estimate", "fused_state"):
    print(f"  {k:36s} {b[k]['p50']:7.3f}  {b[k]['p99']:7.3f}")
print(f"  fused_state max {l['max']:.3f} ms; solver time p50 {r['solver_time_us']['p50']:.1f} us, "
      f"p99 {r['solver_time_us']['p99']:.1f} us")
PY

echo "== solver throughput: ilm-solver alone (domain $solver_domain), 5 s per rate"
"$bin/services/ilm-solver/ilm-solver" --domain "$solver_domain" --config config/localizer/ilm.yaml \
  --field config/field/adult_size.yaml > "$out/solver.log" 2>&1 &
solver=$!
trap 'kill $solver 2>/dev/null || true' EXIT
sleep 1
: > "$out/solver_rates.jsonl"
for rate in $rates; do
  "$bin/tools/ilm-solver-load" --domain "$solver_domain" --rate "$rate" --duration 5 >> "$out/solver_rates.jsonl"
done
kill -INT $solver; wait $solver || true
python3 - "$out/solver_rates.jsonl" <<'PY'
import json, sys
rows = [json.loads(line) for line in open(sys.argv[1])]
print("   rate [Hz]  sent rate  answered  round trip p50 [ms]  p99 [ms]")
best = 0
for r in rows:
    print(f"  {r['rate_hz']:9.0f}  {r['achieved_send_rate_hz']:9.0f}  {100*r['answered_fraction']:7.2f}%"
          f"  {r['latency_ms']['p50']:19.3f}  {r['latency_ms']['p99']:8.3f}")
    if r["answered_fraction"] >= 0.999 and r["achieved_send_rate_hz"] >= 0.98 * r["rate_hz"]:
        best = max(best, r["rate_hz"])
print(f"highest rate with every frame answered: {best:.0f} Hz")
PY
echo "results in $out"
