#!/usr/bin/env python3
"""The fault matrix's table from a tools/fault_matrix.sh run folder (docs/robustness.md).

Per fault (faults.jsonl: name, start and end on the system clock, the process it hit) it reads the
never-faulted instrument monitor's report.json (error_series: the fused position error per 100 ms
of arrival) and the launcher's log, and prints
  - the largest error from the fault's start to the end of the run,
  - the time from the fault's end to the pose being back within 0.3 m for good ("never" when the
    run ended above it or without fused states),
  - the reliable samples the instrument monitor lost,
  - the processes that died without the fault asking for it, and whether the deployment restarted
    the faulted one or ended,
  - whether the targets hold (back within 2 s, no unexpected death, nothing reliable lost).
Then the soak: each process's CPU share and RSS at the start and end.
Standard library only (python3, as deploy/setup.sh installs).
"""
import json
import os
import re
import sys

BOUND = 0.3  # [m]
TARGET = 2.0  # [s]


def load_series(report):
    s = report.get("error_series") or {}
    start, period = s.get("start_s"), s.get("period_s", 0.1)
    if start is None:
        return []
    return [(start + k * period, e) for k, e in enumerate(s.get("max_position_error_m", [])) if e is not None]


def analyse(series, start, end):
    """(largest error since start, recovery [s] after end or None, largest error before start).
    Not recovered unless fused states still come in the run's last seconds (from TARGET + 2 s
    after the end of the fault): a pipeline that stopped is not back."""
    before = [e for t, e in series if start - 3.0 <= t and t + 0.1 <= start]  # bins ended before it
    during = [e for t, e in series if t >= start]
    largest = max(during) if during else None
    after = [(t, e) for t, e in series if t >= end]
    late = [e for t, e in after if t >= end + TARGET + 2.0]
    if not after or not late or after[-1][1] > BOUND:
        return largest, None, max(before) if before else None
    since = end
    for t, e in after:
        if e > BOUND:
            since = t + 0.1  # the bin's end
    return largest, max(since - end, 0.0), max(before) if before else None


def deaths(launch_log, target, fault):
    """(unexpected deaths, what happened to the faulted process) from ilm-launch's own lines."""
    unexpected, target_fate = [], ""
    for line in launch_log.splitlines():
        m = re.match(r"\[ilm-launch\] (?:FAILED: )?(\S+) (.*)", line)
        if not m:
            continue
        name, rest = m.groups()
        failed = "FAILED:" in line
        if "restarting" in rest or failed:
            status = rest.split(";")[0]
            if name == target and not fault.startswith("stop"):
                target_fate = "restarted" if not failed else "not restarted: the deployment ended"
            else:
                unexpected.append(f"{name} {status}")
        elif "did not stop within" in rest:
            unexpected.append(f"{name} did not stop on SIGTERM at the end")
    return unexpected, target_fate


def fmt(v, unit="", digits=2):
    return "-" if v is None else f"{v:.{digits}f}{unit}"


def main(out):
    rows = []
    faults_path = os.path.join(out, "faults.jsonl")
    faults = [json.loads(l) for l in open(faults_path)] if os.path.exists(faults_path) else []
    print(f"| fault | largest error | back within {BOUND} m after | error before | reliable lost | "
          f"died unexpectedly | faulted process | targets |")
    print("|---|---|---|---|---|---|---|---|")
    for f in faults:
        d = os.path.join(out, f["fault"])
        try:
            report = json.load(open(os.path.join(d, "instrument", "report.json")))
        except (OSError, ValueError):
            report = {}
        series = load_series(report)
        largest, recovery, before = analyse(series, f["start"], f["end"])
        lost = report.get("lost_reliable_samples")
        log = open(os.path.join(d, "launch.log"), errors="replace").read() if os.path.exists(
            os.path.join(d, "launch.log")) else ""
        unexpected, fate = deaths(log, f.get("target", ""), f["fault"])
        status = open(os.path.join(d, "launch.status")).read().strip() if os.path.exists(
            os.path.join(d, "launch.status")) else "?"
        if status != "0" and not fate:
            fate = f"launcher exit {status}"
        ok = recovery is not None and recovery <= TARGET and not unexpected and lost == 0
        print(f"| {f['fault']} | {fmt(largest, ' m')} | {fmt(recovery, ' s', 1) if recovery is not None else 'never'} | "
              f"{fmt(before, ' m')} | {lost if lost is not None else '-'} | {', '.join(unexpected) or 'none'} | "
              f"{fate or '-'} | {'met' if ok else 'NOT met'} |")
    soak = os.path.join(out, "soak", "samples.tsv")
    if os.path.exists(soak):
        per = {}
        for line in open(soak):
            parts = line.rstrip("\n").split("\t")
            if len(parts) != 5 or "-" in parts[3:]:
                continue
            t, name, pid, ticks, rss = float(parts[0]), parts[1], parts[2], int(parts[3]), int(parts[4])
            per.setdefault(name, []).append((t, pid, ticks, rss))
        hz = os.sysconf("SC_CLK_TCK")
        print()
        print("| process | samples | CPU (one core = 100 %) | RSS first | RSS after 1 min | RSS last | growth after 1 min | restarts |")
        print("|---|---|---|---|---|---|---|---|")
        for name, s in per.items():
            pids = {p for _, p, _, _ in s}
            same = [x for x in s if x[1] == s[-1][1]]
            span = same[-1][0] - same[0][0]
            cpu = 100.0 * (same[-1][2] - same[0][2]) / hz / span if span > 0 else 0.0
            warm = next((x for x in same if x[0] >= same[0][0] + 60.0), same[0])
            print(f"| {name} | {len(s)} | {cpu:.1f} % | {same[0][3] / 1024:.1f} MB | {warm[3] / 1024:.1f} MB | "
                  f"{same[-1][3] / 1024:.1f} MB | {(same[-1][3] - warm[3]) / 1024:+.1f} MB | {len(pids) - 1} |")
        try:
            report = json.load(open(os.path.join(out, "soak", "instrument", "report.json")))
            print(f"\nsoak accuracy: {report.get('matched_states')} fused states, position RMSE "
                  f"{report.get('position_rmse_m', 0):.3f} m, max {report.get('max_position_error_m', 0):.3f} m; "
                  f"reliable samples lost {report.get('lost_reliable_samples')}")
        except (OSError, ValueError):
            pass


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else ".")
