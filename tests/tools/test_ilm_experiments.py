#!/usr/bin/env python3
"""Process-level tests of ilm-experiments: each case runs `ilm-experiments --quick --out DIR` (or checks
an existing output folder with --existing DIR) and asserts what the figures, results.json and
REPORT.md promise. Usage: test_ilm_experiments.py CASE --experiments BIN --work DIR [--existing DIR]
(ctest passes these; see tests/tools/CMakeLists.txt)."""
import argparse
import json
import math
import os
import struct
import subprocess
import sys
import zlib

LINE_PLOT = (900, 600)
EXPECTED_PNGS = {
    "assignment_time_vs_landmarks.png": LINE_PLOT,
    "pose_error_position.png": LINE_PLOT,
    "pose_error_heading.png": LINE_PLOT,
    "ilm_frame_time_cdf.png": LINE_PLOT,
    "heatmap_ilm.png": (1980, 760),
    "heatmap_icp.png": (1980, 760),
    "heatmap_random_orientation.png": (1080, 410),
    "heatmap_correct_fraction.png": LINE_PLOT,
    "matching_rate_vs_position_error.png": LINE_PLOT,
    "matching_rate_vs_orientation_error.png": LINE_PLOT,
    "sim_trajectory.png": (1100, 800),
    "sim_position_error.png": LINE_PLOT,
    "sim_orientation_error.png": LINE_PLOT,
}
TRAJECTORIES = ("c", "x", "zigzag")
for _shape in TRAJECTORIES:
    EXPECTED_PNGS[f"field_test_{_shape}_trajectory.png"] = (1100, 800)
    EXPECTED_PNGS[f"field_test_{_shape}_error.png"] = (900, 1200)  # position above orientation
EXPECTED_CSVS = [
    "assignment_time_vs_landmarks.csv", "pose_estimation_error.csv", "ilm_frame_time_quantiles.csv",
    "heatmap_correct_fraction.csv", "heatmap_cells.csv", "matching_rate_vs_position_error.csv",
    "matching_rate_vs_orientation_error.csv", "sim_trajectory.csv",
] + [f"field_test_{shape}.csv" for shape in TRAJECTORIES]
SOLVERS = ("hungarian", "jv_crouse", "jv_square_padded")
TRAJECTORY_KEYS = ("position_rmse_m", "position_min_m", "position_max_m", "orientation_rmse_deg",
                   "orientation_min_deg", "orientation_max_deg", "mean_time_ms")


def expect(condition, message):
    if not condition:
        sys.exit("FAILED: " + message)


def run(cmd, check=True):
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=110)
    if check and p.returncode != 0:
        sys.exit(f"command failed ({p.returncode}): {' '.join(cmd)}\n{p.stderr}")
    return p


def output_dir(a, name="out", seed=None):
    """The folder to check: --existing, or a fresh --quick run into the work folder."""
    if a.existing and seed is None:
        return a.existing
    out = os.path.join(a.work, name)
    cmd = [a.experiments, "--quick", "--out", out] + (["--seed", str(seed)] if seed is not None else [])
    p = run(cmd)
    a.stderr = p.stderr
    return out


def png_pixels(path):
    """(width, height, raw scanline bytes) of an 8-bit RGB PNG, decoded with zlib only."""
    with open(path, "rb") as f:
        data = f.read()
    expect(data[:8] == b"\x89PNG\r\n\x1a\n", f"{path} is not a PNG")
    pos, idat, width, height = 8, b"", 0, 0
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour = struct.unpack(">IIBB", body[:10])
            expect(depth == 8 and colour == 2, f"{path}: not 8-bit RGB")
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    return width, height, zlib.decompress(idat)


def load_results(out):
    with open(os.path.join(out, "results.json")) as f:
        return json.load(f)


def is_fraction(v):
    return isinstance(v, (int, float)) and 0.0 <= v <= 1.0


def is_positive(v):
    return isinstance(v, (int, float)) and math.isfinite(v) and v > 0.0


def check_trajectories(r):
    """results.json's `trajectories`: c, x, zigzag, each with ilm and amcl carrying the paper's table."""
    t = r["trajectories"]
    expect(sorted(t) == sorted(TRAJECTORIES), f"trajectories has keys {sorted(t)}")
    for shape in TRAJECTORIES:
        expect(sorted(t[shape]) == ["amcl", "ilm"], f"trajectories.{shape} has keys {sorted(t[shape])}")
        for method in ("ilm", "amcl"):
            m = t[shape][method]
            for key in TRAJECTORY_KEYS:
                expect(key in m and is_positive(m[key]), f"trajectories.{shape}.{method}.{key} = {m.get(key)}")
            for what in ("position", "orientation"):
                unit = "m" if what == "position" else "deg"
                lo, rmse, hi = (m[f"{what}_{k}_{unit}"] for k in ("min", "rmse", "max"))
                expect(lo <= rmse <= hi, f"trajectories.{shape}.{method}: {what} min {lo} rmse {rmse} max {hi}")
            expect(m["position_rmse_m"] < 1.5 and m["orientation_rmse_deg"] < 30.0 and m["frames_over_1m"] >= 0,
                   f"trajectories.{shape}.{method} lost the robot: {m}")
            expect(m["frames_evaluated"] > 0.9 * m["frames"] > 100, f"trajectories.{shape}.{method} frames: {m}")
            expect(m["mean_time_with_odometry_ms"] >= m["mean_time_ms"],
                   f"trajectories.{shape}.{method}: time with odometry below the frame time")


def case_files(a):
    """Every figure exists, is a PNG of the expected size and is not blank; every CSV has data."""
    out = output_dir(a)
    for name, (w, h) in EXPECTED_PNGS.items():
        path = os.path.join(out, name)
        expect(os.path.isfile(path), f"missing {name}")
        width, height, raw = png_pixels(path)
        expect((width, height) == (w, h), f"{name} is {width}x{height}, expected {w}x{h}")
        expect(len(raw) == height * (1 + 3 * width), f"{name}: truncated image data")
        expect(len(set(raw)) >= 16, f"{name} looks blank ({len(set(raw))} distinct byte values)")
    for name in EXPECTED_CSVS:
        with open(os.path.join(out, name)) as f:
            lines = [l for l in f.read().splitlines() if l.strip()]
        expect(len(lines) >= 3, f"{name} has {len(lines)} lines")
        columns = len(lines[0].split(","))
        expect(all(len(l.split(",")) == columns for l in lines), f"{name}: ragged rows")
    for name in ("results.json", "REPORT.md"):
        expect(os.path.getsize(os.path.join(out, name)) > 500, f"{name} is (nearly) empty")


def case_results_shape(a):
    """results.json has the promised keys with the right shapes."""
    r = load_results(output_dir(a))
    for s in SOLVERS:
        t = r["lap_ms"][s]
        expect(all(t[k] > 0 for k in ("mean", "p50", "p99")), f"lap_ms.{s} = {t}")
        expect(t["p50"] <= t["p99"], f"lap_ms.{s}: p50 above p99")
    for e in ("dlt", "kabsch"):
        t = r["ilm_frame_ms"][e]
        expect(all(t[k] > 0 for k in ("mean", "p50", "p99")) and t["p50"] <= t["p99"], f"ilm_frame_ms.{e} = {t}")
    for key in ("heatmap_correct_fraction", "random_orientation_correct_fraction"):
        for method in ("ilm", "icp"):
            values = r[key][method]
            expect(isinstance(values, list) and len(values) == 8, f"{key}.{method} has {len(values)} values")
            expect(all(is_fraction(v) for v in values), f"{key}.{method} outside [0, 1]: {values}")
    pe = r["pose_estimation"]
    for e in ("dlt", "kabsch"):
        expect(len(pe[e]["position_error_m"]) == len(pe["noise_m"]) >= 5, f"pose_estimation.{e} length")
    sim = r["simulation"]
    expect(sim["frames"] > 100 and 0 < sim["fused"]["position_rmse_m"] < 1.0, f"simulation: {sim['fused']}")
    expect(r["machine"]["cores"] >= 1 and r["machine"]["cpu_model"], "machine info missing")
    amcl = r["experiments"]["amcl"]
    expect("pending" not in amcl and amcl["seconds"] > 0, f"experiment 7 (aMCL) did not run: {amcl}")
    check_trajectories(r)


def case_paper_claims(a):
    """The paper's qualitative claims hold on our implementation."""
    r = load_results(output_dir(a))
    ilm, icp = r["heatmap_correct_fraction"]["ilm"], r["heatmap_correct_fraction"]["icp"]
    for k, (i, c) in enumerate(zip(ilm, icp), start=1):
        expect(i >= c, f"heat map, {k} iterations: ILM {i:.4f} below ICP {c:.4f}")
    expect(ilm[-1] >= 0.5, f"ILM converges from only {ilm[-1]:.2%} of the field after 8 iterations")
    expect(ilm[-1] > ilm[0], "ILM's basin does not grow with iterations")
    # Not asserted: the modified JV's median below the Hungarian's. Both take under a microsecond
    # and are within 20 % of each other, so the order of the two medians flips from run to run
    # (and beside other tests, ctest -j2); a timing is measured (REPORT.md, BM_Assignment), not
    # tested. The ILM/aMCL order below has a margin of more than 20 times.
    pe = r["pose_estimation"]
    for e in ("kabsch", "dlt"):
        errors = pe[e]["position_error_m"]
        expect(all(hi > lo for lo, hi in zip(errors, errors[1:])), f"{e} position error does not grow: {errors}")
        expect(errors[0] < 1e-6, f"{e} error on noiseless pairs {errors[0]}")
        heading = pe[e]["heading_error_deg"]
        expect(heading[-1] > heading[0], f"{e} heading error does not grow: {heading}")
    sim = r["simulation"]
    expect(sim["fused"]["position_rmse_m"] < sim["odometry_only"]["position_rmse_m"],
           "fused track no better than odometry alone")
    # The paper's speed claim (ILM faster per frame than aMCL). Its accuracy claim (ILM more accurate)
    # does not hold in this simulator and is not asserted; REPORT.md says so.
    for shape in TRAJECTORIES:
        ilm, amcl = r["trajectories"][shape]["ilm"], r["trajectories"][shape]["amcl"]
        expect(ilm["mean_time_ms"] < amcl["mean_time_ms"],
               f"{shape}: ILM {ilm['mean_time_ms']} ms per frame not below aMCL {amcl['mean_time_ms']} ms")


def case_report(a):
    """REPORT.md: the machine, a section per experiment with the paper's values, none pending."""
    out = output_dir(a)
    with open(os.path.join(out, "REPORT.md")) as f:
        report = f.read()
    r = load_results(out)
    expect(r["machine"]["cpu_model"] in report, "CPU model not in REPORT.md")
    for paper_value in ("0.0537", "0.901", "1.132", "86.67 %", "52.78 %", "11.4", "0.214", "0.241", "0.294",
                        "3.189", "4.092", "16.050"):
        expect(paper_value in report, f"paper value {paper_value} not in REPORT.md")
    for n in range(1, 8):
        expect(f"\n## {n}. " in report, f"no section {n}")
    expect(report.count("**Agreement.**") == 7, "not one agreement sentence per experiment")
    expect("**Pending.**" not in report, "an experiment is still marked pending")
    section = report[report.index("\n## 7. "):]
    for claim in ("aMCL", "ILM", "motion updates"):
        expect(claim in section, f"section 7 does not mention {claim}")
    for name in EXPECTED_PNGS:
        expect(f"]({name})" in report, f"{name} not shown in REPORT.md")


def case_seeded(a):
    """The same seed gives the same matching figures; another seed changes the sampled ones."""
    if a.existing:
        return
    first, second = load_results(output_dir(a, "seed3a", 3)), load_results(output_dir(a, "seed3b", 3))
    other = load_results(output_dir(a, "seed4", 4))
    for key in ("heatmap_correct_fraction", "field_matching_rate", "pose_estimation"):
        if key == "pose_estimation":
            first[key]["kabsch"].pop("time_ms"), second[key]["kabsch"].pop("time_ms")
            first[key]["dlt"].pop("time_ms"), second[key]["dlt"].pop("time_ms")
        expect(first[key] == second[key], f"{key} differs between two runs with seed 3")
    expect(first["field_matching_rate"] != other["field_matching_rate"], "seed 4 gives the same samples as seed 3")
    accuracy = lambda r: {(s, m, k): v[m][k] for s, v in r["trajectories"].items() for m in ("ilm", "amcl")
                          for k in TRAJECTORY_KEYS if k != "mean_time_ms"}
    expect(accuracy(first) == accuracy(second), "trajectories' errors differ between two runs with seed 3")
    expect(accuracy(first) != accuracy(other), "seed 4 gives the same trajectories' errors as seed 3")


def case_progress_and_errors(a):
    """Plain progress lines on a non-terminal stderr; bad arguments fail with a message."""
    if a.existing:
        return
    out = output_dir(a, "progress")
    expect("\r" not in a.stderr, "carriage returns on a non-terminal stderr")
    expect("heat maps (ILM, ICP): 100 %" in a.stderr, "no plain progress line for experiment 4")
    p = run([a.experiments, "--quick"], check=False)
    expect(p.returncode != 0, "ran without --out")
    p = run([a.experiments, "--quick", "--out", out, "--only", "nonsense"], check=False)
    expect(p.returncode != 0 and "nonsense" in p.stderr, "unknown --only key accepted")
    p = run([a.experiments, "--quick", "--out", os.path.join(a.work, "one"), "--only", "pose_estimation"])
    r = load_results(os.path.join(a.work, "one"))
    expect("pose_estimation" in r and "lap_ms" not in r, "--only ran other experiments")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("case")
    parser.add_argument("--experiments", required=True)
    parser.add_argument("--work", required=True)
    parser.add_argument("--existing", help="check this output folder instead of running --quick")
    a = parser.parse_args()
    a.stderr = ""
    os.makedirs(a.work, exist_ok=True)
    globals()["case_" + a.case](a)
    print("PASSED", a.case)


if __name__ == "__main__":
    main()
