#!/usr/bin/env bash
# Speed and cost of the running service set (docs/performance.md, docs/composition.md):
#  1. end-to-end latency and CPU: the simulated pipeline with the robot's services apart
#     (config/deploy/sim.yaml) and composed into one ilm-node (sim_composed.yaml), side by side, for
#     DURATION s each at every frame rate of --frame-rates (odometry at 100 Hz); the monitor
#     measures, per frame, the observation stamp to the fused_state that includes it, and the same
#     stamp to the frame's detections, landmarks and pose_estimate (breakdown); /proc gives each
#     process's CPU (share of one core) and context switches per frame;
#  2. solver throughput: one ilm-solver alone, driven by ilm-solver-load at rising frame rates; a
#     rate is sustained when every frame is answered (landmarks is keep-last-1: a solver that falls
#     behind skips frames instead of queueing them).
# Usage: tools/bench_pipeline.sh [--duration S] [--frame-rates "20 30"] [--rates "500 1000 ..."] [--out DIR]
# Loopback only (config/dds/loopback.xml), on two DDS domains of its own (tests/domains.txt).
# Build first: deploy/build.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
duration=30
frame_rates="20 30"
rates="500 1000 2000 4000 8000 16000"
out="runs/bench-$(date +%Y%m%d-%H%M%S)"
while [ $# -gt 0 ]; do
  case "$1" in
    --duration) duration=$2; shift 2 ;;
    --rates) rates=$2; shift 2 ;;
    --frame-rates) frame_rates=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    *) echo "usage: $0 [--duration S] [--frame-rates \"F1 F2\"] [--rates \"R1 R2 ...\"] [--out DIR]" >&2; exit 2 ;;
  esac
done
bin=${ILM_BUILD:-build/release}
pipeline_domain=$(tests/domains.sh tools/bench_pipeline.sh)
solver_domain=$((pipeline_domain + 1))
[ "$duration" -ge 10 ] || { echo "--duration: at least 10 s (the CPU window leaves out 6 s)" >&2; exit 2; }
mkdir -p "$out"
echo "machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"

# One run of a deployment at a frame rate: the monitor's latency, and the CPU each process used
# (utime + stime of all its threads from /proc, over the run but its first 4 s and last 2 s, when
# discovery, the resume window and the shutdown are over) and its context switches per frame.
run_pipeline() {  # mode deployment frame_rate
  local mode=$1 deployment=$2 fps=$3 dir="$out/$1-$3hz"
  local yaml="$out/$1-$3hz.yaml"
  # The deployment as shipped, the simulator at this frame rate.
  sed "s|args: \[--config, config/services/sim.yaml\]|args: [--config, config/services/sim.yaml, --frame-rate, \"$fps\"]|" \
    "config/deploy/$deployment.yaml" > "$yaml"
  grep -q -- "--frame-rate" "$yaml" || { echo "$deployment.yaml: no ilm-sim args to set the frame rate" >&2; exit 1; }
  "$bin/tools/ilm-launch" "$yaml" --duration "$duration" --domain "$pipeline_domain" --out "$dir" \
    > "$dir.log" 2>&1 &
  local launcher=$!
  sleep 4
  local children before after window_start window_end
  children=$(pgrep -P "$launcher" | tr '\n' ' ')
  before=$(cpu_sample $children)
  window_start=$(date +%s.%N)
  sleep $((duration - 6))
  after=$(cpu_sample $children)
  window_end=$(date +%s.%N)
  wait "$launcher" || { echo "$mode run failed, see $dir.log" >&2; exit 1; }
  python3 - "$mode" "$fps" "$dir/report.json" "$window_start" "$window_end" "$before" "$after" \
    "$(getconf CLK_TCK)" >> "$out/pipelines.jsonl" <<'PY'
import json, sys
mode, fps, report, t0, t1, before, after, hz = sys.argv[1:9]
seconds = float(t1) - float(t0)
def parse(text):  # "pid:name:ticks:switches ..."
    out = {}
    for item in text.split():
        pid, name, ticks, switches = item.split(":")
        out[pid] = (name, int(ticks), int(switches))
    return out
b, a = parse(before), parse(after)
r = json.load(open(report))
processes = {}
for pid, (name, ticks, switches) in a.items():
    if pid not in b: continue
    processes[name] = {"cpu_percent": 100.0 * (ticks - b[pid][1]) / int(hz) / seconds,
                       "switches_per_frame": (switches - b[pid][2]) / (seconds * float(fps))}
print(json.dumps({"mode": mode, "frame_rate": float(fps), "seconds": seconds, "processes": processes,
                  "latency_ms": r["latency_ms"], "published_ms": r["latency_to_published_ms"],
                  "pipeline_ms": r["latency_pipeline_ms"],
                  "breakdown_ms": r["latency_breakdown_ms"], "written_ms": r["latency_breakdown_written_ms"],
                  "position_rmse_m": r["position_rmse_m"]}))
PY
}

# "pid:name:ticks:switches" per process: utime + stime and context switches of all its threads.
cpu_sample() {
  local pid
  for pid in "$@"; do
    [ -r "/proc/$pid/stat" ] || continue
    local name ticks switches
    name=$(cat "/proc/$pid/comm")
    # utime and stime are fields 14 and 15 of stat (after the name in parentheses: 12 and 13).
    ticks=$(sed 's/^.*) //' "/proc/$pid/stat" | awk '{print $12 + $13}')
    switches=$(cat /proc/"$pid"/task/*/status 2>/dev/null |
      awk '/ctxt_switches/ {n += $2} END {print n + 0}')
    printf '%s:%s:%s:%s ' "$pid" "$name" "$ticks" "$switches"
  done
}

echo "== end-to-end latency and CPU: the sim pipeline apart (sim.yaml) and composed (sim_composed.yaml),"
echo "   ${duration} s each at ${frame_rates// / and } Hz frames, 100 Hz odometry (domain $pipeline_domain)"
: > "$out/pipelines.jsonl"
for fps in $frame_rates; do
  run_pipeline separate sim "$fps"
  run_pipeline composed sim_composed "$fps"
done
python3 - "$out/pipelines.jsonl" <<'PY'
import json, sys
rows = [json.loads(line) for line in open(sys.argv[1])]
robot = ("ilm-perception", "ilm-solver", "ilm-fusion", "ilm-node")  # what runs on the robot
print("latency [ms] to the fused_state that includes a frame, written by fusion (its source timestamp):")
print("from the camera's sample's write (pipeline) and from the observation stamp (written), and at the")
print("monitor from the stamp; CPU of the robot's processes in % of one core")
print(f"  {'mode':9s} {'frames':>6s} {'pipeline p50':>12s} {'p99':>6s} {'written p50':>11s} {'p99':>6s} {'monitor p50':>11s} {'p99':>6s}"
      f" {'robot %':>8s}  per process (% of a core, context switches per frame)")
for r in rows:
    l, w, p = r["latency_ms"], r["published_ms"], r["pipeline_ms"]
    mine = {k: v for k, v in r["processes"].items() if k in robot}
    total = sum(v["cpu_percent"] for v in mine.values())
    detail = ", ".join(f"{k} {v['cpu_percent']:.2f} ({v['switches_per_frame']:.0f})" for k, v in sorted(mine.items()))
    others = ", ".join(f"{k} {v['cpu_percent']:.2f}" for k, v in sorted(r["processes"].items()) if k not in robot)
    print(f"  {r['mode']:9s} {r['frame_rate']:4.0f}Hz {p['p50']:12.3f} {p['p99']:6.3f} {w['p50']:11.3f} {w['p99']:6.3f}"
          f" {l['p50']:11.3f} {l['p99']:6.3f}"
          f" {total:8.2f}  {detail}; apart: {others}")
for title, key in (("written by its writer (source timestamps)", "written_ms"), ("at the monitor", "breakdown_ms")):
    print(f"stamp -> each stage's sample of the frame, {title} [ms], p50 / p99:")
    for r in rows:
        b = r[key]
        print(f"  {r['mode']:9s} {r['frame_rate']:4.0f}Hz " +
              "  ".join(f"{k} {b[k]['p50']:.3f} / {b[k]['p99']:.3f}" for k in ("detections", "landmarks", "pose_estimate", "fused_state")) +
              (f"; position RMSE {r['position_rmse_m']:.3f} m" if key == "breakdown_ms" else ""))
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
