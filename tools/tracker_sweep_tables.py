#!/usr/bin/env python3
"""The tables of docs/tracker-sweep.md from the tracker sweep's per-scenario lines.

    ILM_SWEEP_SEEDS=3 ILM_SWEEP_ALL=1 build/release/tests/test_tracker_sweep \\
        --gtest_filter='TrackerSweep.*' | tools/tracker_sweep_tables.py

reads the lines the sweep prints for every scenario (ILM_SWEEP_ALL=1) and prints the totals, the
tables by detections, camera and path (each with and without odometry), and how the scenarios in
which the tracker is worse are worse: fewer correct frames only, a higher RMSE only, or both; and
whether the deficit in correct frames is at most 1 % of the frames.
"""
import collections
import re
import sys

LINE = re.compile(
    r"^(worse: |       )(?P<fov>\S+) deg (?P<range>\S+) m(?P<pan> panning)?, (?P<noise>.*?), "
    r"(?P<path>centre spot|touch lines|goal areas|random walk), (?P<odo>no odometry|odometry), "
    r"seed \d+: tracker (?P<tc>\d+) correct of (?P<tl>\d+) localized of (?P<n>\d+) frames, "
    r"RMSE (?P<tr>\S+) m; plain (?P<pc>\d+) correct of (?P<pl>\d+) localized of \d+ frames, "
    r"RMSE (?P<pr>\S+) m"
)


def read(stream):
    rows = []
    for line in stream:
        m = LINE.match(line)
        if not m:
            continue
        rows.append(
            {
                "worse": m.group(1).startswith("worse"),
                "camera": f"{m['fov']} deg {m['range']} m" + (" panning" if m["pan"] else ""),
                "detections": m["noise"],
                "path": m["path"],
                "odometry": m["odo"],
                "frames": int(m["n"]),
                "tracker": (int(m["tc"]), int(m["tl"]), float(m["tr"])),
                "plain": (int(m["pc"]), int(m["pl"]), float(m["pr"])),
            }
        )
    return rows


def total(rows, mode):
    correct = sum(r[mode][0] for r in rows)
    localized = sum(r[mode][1] for r in rows)
    squared = sum(r[mode][2] ** 2 * r[mode][1] for r in rows)  # RMSE^2 * localized = sum of e^2
    return correct, localized, (squared / localized) ** 0.5 if localized else 0.0


def cell(rows, mode):
    c, l, rmse = total(rows, mode)
    return f"{c} / {l}, {rmse:.3f} m"


def table(rows, key, title):
    print(f"| {title}, odometry | scenarios | tracker: correct / localized, RMSE | "
          "plain: correct / localized, RMSE | tracker worse in |")
    print("|---|---|---|---|---|")
    groups = collections.OrderedDict()
    for r in rows:
        groups.setdefault((r[key], r["odometry"]), []).append(r)
    for (k, odo), rs in groups.items():
        print(f"| {k}, {odo} | {len(rs)} | {cell(rs, 'tracker')} | {cell(rs, 'plain')} | "
              f"{sum(r['worse'] for r in rs)} |")
    print()


def kinds(rows):
    """How each worse scenario is worse, by detections and odometry."""
    print("| detections, odometry | worse | fewer correct (at most 1 % of the frames) | "
          "fewer correct (more) | RMSE only |")
    print("|---|---|---|---|---|")
    groups = collections.OrderedDict()
    for r in rows:
        groups.setdefault((r["detections"], r["odometry"]), []).append(r)
    for (k, odo), rs in groups.items():
        worse = [r for r in rs if r["worse"]]
        fewer = [r for r in worse if r["tracker"][0] < r["plain"][0]]
        small = [r for r in fewer if r["plain"][0] - r["tracker"][0] <= 0.01 * r["frames"]]
        print(f"| {k}, {odo} | {len(worse)} | {len(small)} | {len(fewer) - len(small)} | "
              f"{len(worse) - len(fewer)} |")
    print()


def main():
    rows = read(open(sys.argv[1]) if len(sys.argv) > 1 else sys.stdin)
    if not rows:
        sys.exit("no scenario lines (run the sweep with ILM_SWEEP_ALL=1)")
    frames = sum(r["frames"] for r in rows)
    print(f"{len(rows)} scenarios, {frames} frames; tracker worse in {sum(r['worse'] for r in rows)}\n")
    print("| | correct | localized | RMSE |\n|---|---|---|---|")
    for mode, name in (("tracker", "tracker"), ("plain", "plain ILM")):
        c, l, rmse = total(rows, mode)
        print(f"| {name} | {c:,} | {l:,} | {rmse:.3f} m |")
    print()
    table(rows, "detections", "detections")
    table(rows, "camera", "camera")
    table(rows, "path", "path")
    kinds(rows)


if __name__ == "__main__":
    main()
