#!/usr/bin/env bash
# Where the pipeline's latency goes (docs/performance.md): the floors under every hop.
#  0. syscall_cost: the price of the cheapest system call and of a clock read;
#  1. sleep_lag: how late a thread that sleeps until a deadline wakes (ilm-sim spins the last 0.3 ms);
#  2. udp_pingpong: a plain UDP datagram between two processes on 127.0.0.1, one way, and the
#     sender's sendto (which pays for waking the reader), at 20 and 100 Hz;
#  3. one frame's round trip through ilm-solver alone (ilm-solver-load at 20 Hz, the camera's rate)
#     with pose_estimate's QoS as configured, best effort, without its deadline, and both, and the
#     solver's context switches per frame (all its threads, voluntary + involuntary).
# Usage: tools/latency_probes.sh [--out DIR]. Loopback only, on a DDS domain of its own
# (tests/domains.txt). Build first: deploy/build.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
out="runs/probes-$(date +%Y%m%d-%H%M%S)"
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out=$2; shift 2 ;;
    *) echo "usage: $0 [--out DIR]" >&2; exit 2 ;;
  esac
done
bin=${ILM_BUILD:-build/release}
domain=$(tests/domains.sh tools/latency_probes.sh)
mkdir -p "$out"
echo "machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"

"$bin/tools/syscall_cost" | tee "$out/syscall_cost.json"
"$bin/tools/sleep_lag" --rate 100 --count 500 | tee "$out/sleep_lag.json"
for rate in 20 100; do "$bin/tools/udp_pingpong" --rate "$rate" --count $((rate * 10)); done | tee "$out/udp.jsonl"

# QoS variants of pose_estimate: copies of config/dds with only that topic's profiles changed.
variant() {  # name -> directory with loopback.xml and a changed topics.xml
  local dir="$out/dds-$1"
  rm -rf "$dir"; cp -r config/dds "$dir"
  python3 - "$dir/topics.xml" "$1" <<'PY'
import re, sys
path, name = sys.argv[1], sys.argv[2]
s = open(path).read()
i, j = s.index('<data_writer profile_name="pose_estimate">'), s.index('<!-- fused_state')
part = s[i:j]
if name in ("best_effort", "best_effort_no_deadline"):
    part = part.replace("<kind>RELIABLE</kind>", "<kind>BEST_EFFORT</kind>")
if name in ("no_deadline", "best_effort_no_deadline"):
    part = re.sub(r"<deadline>.*?</deadline>", "", part)
open(path, "w").write(s[:i] + part + s[j:])
PY
  echo "$dir/loopback.xml"
}
switches() {  # pid -> context switches of all its threads so far
  cat /proc/"$1"/task/*/status | awk '/^(non)?voluntary_ctxt_switches/ {s += $2} END {print s}'
}
: > "$out/solver.jsonl"
for name in as_configured best_effort no_deadline best_effort_no_deadline; do
  profiles=$(variant "$name")
  "$bin/services/ilm-solver/ilm-solver" --domain "$domain" --dds-profiles "$profiles" --config config/localizer/ilm.yaml \
    --field config/field/adult_size.yaml > "$out/solver-$name.log" 2>&1 &
  solver=$!
  sleep 1
  "$bin/tools/ilm-solver-load" --domain "$domain" --dds-profiles "$profiles" --rate 20 --duration 10 > "$out/load.json" &
  load=$!
  sleep 3  # discovery is over; count 5 s of frames only
  before=$(switches $solver); sleep 5; after=$(switches $solver)
  wait $load
  kill -INT $solver; wait $solver || true
  python3 - "$out/load.json" "$name" $(( after - before )) <<'PY' | tee -a "$out/solver.jsonl"
import json, sys
r = json.load(open(sys.argv[1]))
print(json.dumps({"pose_estimate_qos": sys.argv[2], "round_trip_ms": r["latency_ms"],
                  "answered_fraction": r["answered_fraction"],
                  "solver_context_switches_per_frame": int(sys.argv[3]) / 100.0}))
PY
done
echo "results in $out"
