#!/usr/bin/env bash
# The fault matrix (docs/robustness.md): faults injected into the running simulated pipeline
# (config/deploy/sim.yaml under ilm-launch, loopback DDS only), one fresh pipeline per fault:
#   every process SIGKILLed, SIGSTOPped for 3 s, restarted (SIGTERM: the launcher starts it again);
#   an odometry gap (ilm-sim withholds odometry for 2 s while frames go on); the observation clock
#   stepping forward and back by 5 s; a burst of late and duplicated samples (ilm-sim's
#   --fault-signals hooks); both cores busy with other work for 10 s; and a soak that samples each
#   process's CPU and RSS.
# A second ilm-monitor, started here and never faulted, records the fused error per 100 ms
# (report.json error_series); tools/fault_matrix.py prints per fault the largest error, the time
# from the fault's end to the pose being back within 0.3 m for good, the reliable samples lost and
# the processes that died unexpectedly.
#
#   tools/fault_matrix.sh [--soak-minutes N] [--domain D] [--build DIR] [--out DIR] [--only REGEX]
#                         [--filter ekf|particle]
#
# --filter: ilm-fusion's fusion.filter (a copy of config/localizer/ilm.yaml with it set; default ekf).
# Defaults: a 10-minute soak, its own domain (tests/domains.txt), build/release,
# runs/fault-matrix-<time>. Build first (deploy/build.sh, or cmake --build <DIR>). Takes about 9 minutes plus the soak.
set -euo pipefail
cd "$(dirname "$0")/.."

soak_minutes=10
domain=$(tests/domains.sh tools/fault_matrix.sh)
build=build/release
out=""
only="."
filter=ekf
while [ $# -gt 0 ]; do
  case "$1" in
    --soak-minutes) soak_minutes="$2"; shift 2 ;;
    --domain) domain="$2"; shift 2 ;;
    --build) build="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --only) only="$2"; shift 2 ;;
    --filter) filter="$2"; shift 2 ;;
    -h|--help) sed -n '2,21p' "$0"; exit 0 ;;
    *) echo "unknown argument $1" >&2; exit 2 ;;
  esac
done
[ -n "$out" ] || out="runs/fault-matrix-$(date +%Y%m%d-%H%M%S)"
mkdir -p "$out"
out="$(cd "$out" && pwd)"
launch="$build/tools/ilm-launch"
monitor="$build/services/ilm-monitor/ilm-monitor"
for binary in "$launch" "$monitor"; do
  [ -x "$binary" ] || { echo "missing $binary: build first" >&2; exit 1; }
done

# The deployment as config/deploy/sim.yaml, but ilm-sim obeys the fault signals (off by default).
deployment="$out/sim_faults.yaml"
python3 - "$deployment" "$filter" "$out/localizer.yaml" <<'EOF'
import sys, yaml
with open("config/deploy/sim.yaml") as f:
    d = yaml.safe_load(f)
d["name"] = "fault"
for p in d["processes"]:
    if p["command"] == "ilm-sim":
        p["args"] = list(p.get("args", [])) + ["--fault-signals"]
    if p["command"] == "ilm-fusion" and sys.argv[2] != "ekf":
        with open("config/localizer/ilm.yaml") as f:
            localizer = yaml.safe_load(f)
        localizer["fusion"]["filter"] = sys.argv[2]
        with open(sys.argv[3], "w") as f:
            yaml.safe_dump(localizer, f)
        p["args"] = ["--config", sys.argv[3]]
with open(sys.argv[1], "w") as f:
    yaml.safe_dump(d, f)
EOF

settle=9      # [s] from the start to the fault: the robot stands 2 s, then walks
after=7       # [s] from the fault's end to the end of the run
faults_json="$out/faults.jsonl"
: > "$faults_json"

now() { date +%s.%N; }

# The pid of the launcher's child running `name` (processes of this run only).
child_pid() { pgrep -P "$1" -x "$2" | head -n 1; }

# Sum of utime+stime [clock ticks] and RSS [kB] of a pid.
proc_sample() {
  local pid=$1
  [ -r "/proc/$pid/stat" ] || { echo "- -"; return; }
  local ticks rss
  ticks=$(awk '{print $14 + $15}' "/proc/$pid/stat" 2>/dev/null || echo -)
  rss=$(awk '/^VmRSS:/ {print $2}' "/proc/$pid/status" 2>/dev/null || echo -)
  echo "$ticks $rss"
}

# run_fault NAME SECONDS_OF_FAULT INJECT_COMMAND...: one pipeline, one fault at t = settle.
run_fault() {
  local name=$1 fault_seconds=$2
  shift 2
  [[ "$name" =~ $only ]] || return 0
  local dir="$out/$name"
  mkdir -p "$dir"
  local total
  total=$(python3 -c "print(int($settle + $fault_seconds + $after + 1))")
  echo "== $name (domain $domain, $total s)"
  "$monitor" --domain "$domain" --out "$dir/instrument" --duration "$((total + 1))" --no-live \
    > "$dir/instrument.log" 2>&1 &
  local monitor_pid=$!
  "$launch" "$deployment" --domain "$domain" --duration "$total" --out "$dir/launch" > "$dir/launch.log" 2>&1 &
  local launcher_pid=$!
  sleep "$settle"
  local start end
  start=$(now)
  "$@" "$launcher_pid" || echo "   (injection failed: $*)"
  end=$(now)
  python3 -c "import json,sys; print(json.dumps({'fault': sys.argv[1], 'start': float(sys.argv[2]), 'end': float(sys.argv[3]), 'target': sys.argv[4]}))" \
    "$name" "$start" "$end" "${FAULT_TARGET:-}" >> "$faults_json"
  local status=0
  wait "$launcher_pid" || status=$?
  wait "$monitor_pid" || true
  echo "$status" > "$dir/launch.status"
  # Whatever a killed process left in shared memory is removed by the next launcher start.
}

# Injections: called with the launcher's pid last.
signal_process() {  # SIGNAL PROCESS LAUNCHER_PID
  local pid
  pid=$(child_pid "$3" "$2")
  [ -n "$pid" ] || return 1
  kill -s "$1" "$pid"
}
stop_process() {  # PROCESS SECONDS LAUNCHER_PID
  local pid
  pid=$(child_pid "$3" "$1")
  [ -n "$pid" ] || return 1
  kill -s STOP "$pid"
  sleep "$2"
  kill -s CONT "$pid"
}
odometry_gap() {  # SECONDS LAUNCHER_PID: ilm-sim withholds odometry (its --fault-odometry-gap, 2 s)
  signal_process USR1 ilm-sim "$2"
  sleep "$1"
}
busy_cores() {  # SECONDS LAUNCHER_PID: two busy loops at the pipeline's own priority
  local pids=()
  for _ in 1 2; do
    python3 -c "import time
end = time.time() + $1
while time.time() < end: pass" &
    pids+=($!)
  done
  wait "${pids[@]}"
}

processes=(ilm-fusion ilm-solver ilm-perception ilm-sim ilm-monitor)
for p in "${processes[@]}"; do
  FAULT_TARGET=$p run_fault "kill-$p" 0 signal_process KILL "$p"
  FAULT_TARGET=$p run_fault "stop-$p" 3 stop_process "$p" 3
  FAULT_TARGET=$p run_fault "restart-$p" 0 signal_process TERM "$p"
done
FAULT_TARGET=ilm-sim run_fault odometry-gap 2 odometry_gap 2
FAULT_TARGET=ilm-sim run_fault clock-forward 0 signal_process RTMIN ilm-sim
FAULT_TARGET=ilm-sim run_fault clock-back 0 signal_process RTMIN+1 ilm-sim
FAULT_TARGET=ilm-sim run_fault late-duplicates 0 signal_process USR2 ilm-sim
FAULT_TARGET= run_fault busy-cores 10 busy_cores 10

# The soak: one pipeline for --soak-minutes, each process's CPU time and RSS every 10 s.
if [ "$soak_minutes" != 0 ] && [[ soak =~ $only ]]; then
  dir="$out/soak"
  mkdir -p "$dir"
  seconds=$(python3 -c "print(int(float($soak_minutes) * 60))")
  echo "== soak ($soak_minutes min, domain $domain)"
  "$monitor" --domain "$domain" --out "$dir/instrument" --duration "$((seconds + 12))" --no-live \
    > "$dir/instrument.log" 2>&1 &
  monitor_pid=$!
  "$launch" "$deployment" --domain "$domain" --duration "$((seconds + 10))" --out "$dir/launch" \
    > "$dir/launch.log" 2>&1 &
  launcher_pid=$!
  sleep 10
  : > "$dir/samples.tsv"
  end=$(python3 -c "import time; print(time.time() + $seconds)")
  while python3 -c "import sys,time; sys.exit(0 if time.time() < $end else 1)"; do
    t=$(now)
    for p in "${processes[@]}"; do
      pid=$(child_pid "$launcher_pid" "$p" || true)
      [ -n "$pid" ] || continue
      echo -e "$t\t$p\t$pid\t$(proc_sample "$pid" | tr ' ' '\t')" >> "$dir/samples.tsv"
    done
    sleep 10
  done
  status=0
  wait "$launcher_pid" || status=$?
  wait "$monitor_pid" || true
  echo "$status" > "$dir/launch.status"
fi

python3 tools/fault_matrix.py "$out" | tee "$out/table.md"
