#!/usr/bin/env bash
# Recovery of the running system in a scripted game (config/deploy/sim_game.yaml: ilm-sim plays
# config/games/sim_game.yaml and sends its GameController packets to ilm-gamecontroller; two
# halves, two penalties, two kidnaps), over several seeds of the simulator's noise. Real processes
# over loopback DDS and UDP in real time. For each run the monitor's report.json lists every
# unpenalize, kidnap and placement with the time until the fused pose was back within 0.5 m and
# 10 degrees of the truth for good, and whether it took the mirror pose (docs/services.md,
# "ilm-monitor"). Prints a Markdown table, one row per event, and checks the targets: every
# recovery under 2 s after an unpenalize, under 5 s after a kidnap, no mirror pose taken. Exits 1
# when a target is missed.
#
#   tools/game_recovery.sh [--seeds "1 2 3"] [--out DIR] [--lock FILE]
#
# On a DDS domain of its own (tests/domains.txt) and a UDP port of its own (30000 + 10 * domain,
# on 127.0.0.1). --lock FILE holds flock FILE for each run, so that other DDS tests sharing the
# machine wait for one run at most:  tools/game_recovery.sh --lock /tmp/ilm-dds-tests.lock
# Build first (deploy/build.sh). Takes about 112 s per seed.
set -euo pipefail
cd "$(dirname "$0")/.."
seeds="1 2 3"
out="runs/game-recovery-$(date +%Y%m%d-%H%M%S)"
lock=""
while [ $# -gt 0 ]; do
  case "$1" in
    --seeds) seeds=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --lock) lock=$2; shift 2 ;;
    *) echo "usage: $0 [--seeds \"1 2 3\"] [--out DIR] [--lock FILE]" >&2; exit 2 ;;
  esac
done
bin=${ILM_BUILD:-build/release}
domain=$(tests/domains.sh tools/game_recovery.sh)
port=$((30000 + 10 * domain))
mkdir -p "$out"
echo "machine: $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg); domain $domain, GameController port $port"
echo
echo "| seed | event | at [s] | recovered after [s] | mirror taken | target |"
echo "|---|---|---|---|---|---|"
for seed in $seeds; do
  run="$out/seed-$seed"
  mkdir -p "$run"
  # The deployment with ilm-sim's seed and the run's own GameController port.
  python3 - config/deploy/sim_game.yaml "$run/deploy.yaml" "$seed" "$port" <<'PY'
import sys, yaml
src, dst, seed, port = sys.argv[1:5]
d = yaml.safe_load(open(src))
for p in d["processes"]:
    args = p.get("args", [])
    if p["command"] == "ilm-sim":
        args = [f"127.0.0.1:{port}" if a.startswith("127.0.0.1:") else a for a in args] + ["--seed", seed]
    if p["command"] == "ilm-gamecontroller":
        args = [port if prev == "--port" else a for prev, a in zip([""] + args, args)]
    p["args"] = args
d["name"] = f"sim_game_{seed}"
yaml.safe_dump(d, open(dst, "w"), sort_keys=False)
PY
  ${lock:+flock "$lock"} "$bin/tools/ilm-launch" "$run/deploy.yaml" --domain "$domain" --out "$run/run" \
    > "$run/launch.log" 2>&1 || { echo "run seed $seed failed, see $run/launch.log" >&2; exit 1; }
  python3 - "$run/run/report.json" "$seed" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
start = r["game_states"][0]["time"] if r["game_states"] else 0.0
limits = {"unpenalized": 2.0, "kidnapped": 5.0}
for e in r["recoveries"]:
    s = e["recovery_s"]
    limit = limits.get(e["event"])
    met = e["recovered"] and not e["mirror_taken"] and (limit is None or s < limit)
    after = f"{s:.2f}" if s is not None else "never"
    target = (f"< {limit:.0f} s" if limit else "recovered") + (": met" if met else ": MISSED")
    print(f"| {sys.argv[2]} | {e['event']} | {e['time'] - start:.1f} | {after} | {'yes' if e['mirror_taken'] else 'no'} | {target} |")
PY
done
python3 - "$out" <<'PY'
import glob, json, sys
limits = {"unpenalized": 2.0, "kidnapped": 5.0}
worst, missed, events = {}, 0, 0
for path in sorted(glob.glob(sys.argv[1] + "/*/run/report.json")):
    for e in json.load(open(path))["recoveries"]:
        events += 1
        s = e["recovery_s"]
        limit = limits.get(e["event"])
        if not e["recovered"] or e["mirror_taken"] or (limit is not None and s >= limit):
            missed += 1
        if s is not None:
            worst[e["event"]] = max(worst.get(e["event"], 0.0), s)
print("\nworst recovery per event: " + ", ".join(f"{k} {v:.2f} s" for k, v in sorted(worst.items())))
print(f"{events} events, {missed} missed a target")
sys.exit(1 if missed or not events else 0)
PY
echo "reports in $out"
