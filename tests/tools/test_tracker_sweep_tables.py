"""tools/tracker_sweep_tables.py: the tables of docs/tracker-sweep.md from the sweep's lines. The
lines below have the sweep's own format (tests/unit/test_tracker_sweep.cpp, ILM_SWEEP_ALL=1)."""
import os
import subprocess
import sys

import pytest

LINES = [
    # worse: fewer correct frames than plain (by 1 of 800: at most 1 %)
    "worse: 50 deg 4 m, noiseless, centre spot, no odometry, seed 1: tracker 700 correct of 750 "
    "localized of 800 frames, RMSE 0.100 m; plain 701 correct of 760 localized of 800 frames, RMSE 0.200 m",
    # not worse
    "       50 deg 4 m panning, paper noise, touch lines, odometry, seed 1: tracker 790 correct of 800 "
    "localized of 800 frames, RMSE 0.300 m; plain 780 correct of 800 localized of 800 frames, RMSE 0.400 m",
    # worse by its RMSE only
    "worse: 110 deg 8 m, paper noise, random walk, no odometry, seed 2: tracker 600 correct of 600 "
    "localized of 800 frames, RMSE 0.500 m; plain 600 correct of 700 localized of 800 frames, RMSE 0.400 m",
    "a line of another kind, ignored",
]


def run(source, stdin):
    script = os.path.join(source, "tools", "tracker_sweep_tables.py")
    return subprocess.run([sys.executable, script], input=stdin, capture_output=True, text=True, timeout=30)


def test_totals_pool_the_squared_errors_of_every_localized_frame(source):
    out = run(source, "\n".join(LINES) + "\n")
    assert out.returncode == 0, out.stderr
    assert "3 scenarios, 2400 frames; tracker worse in 2" in out.stdout
    # tracker: 2090 correct of 2150 localized; RMSE = sqrt((0.1^2*750 + 0.3^2*800 + 0.5^2*600) / 2150)
    expected = ((0.01 * 750 + 0.09 * 800 + 0.25 * 600) / 2150) ** 0.5
    assert f"| tracker | 2,090 | 2,150 | {expected:.3f} m |" in out.stdout
    plain = ((0.04 * 760 + 0.16 * 800 + 0.16 * 700) / 2260) ** 0.5
    assert f"| plain ILM | 2,081 | 2,260 | {plain:.3f} m |" in out.stdout


def test_groups_and_kinds_of_worse(source):
    out = run(source, "\n".join(LINES) + "\n").stdout
    assert "| noiseless, no odometry | 1 | 700 / 750, 0.100 m | 701 / 760, 0.200 m | 1 |" in out
    assert "| 50 deg 4 m panning, odometry | 1 | 790 / 800, 0.300 m | 780 / 800, 0.400 m | 0 |" in out
    # worse, fewer correct by at most 1 %, fewer by more, RMSE only
    assert "| noiseless, no odometry | 1 | 1 | 0 | 0 |" in out
    assert "| paper noise, no odometry | 1 | 0 | 0 | 1 |" in out


def test_no_scenario_lines_is_an_error(source):
    out = run(source, "nothing of the sweep\n")
    assert out.returncode != 0
    assert "ILM_SWEEP_ALL=1" in out.stderr
