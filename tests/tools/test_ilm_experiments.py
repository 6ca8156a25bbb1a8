"""Process-level tests of ilm-experiments: each test runs `ilm-experiments --quick --out DIR` (or checks
an existing output folder with --existing DIR) and asserts what the figures, results.json and
REPORT.md promise. Run by ctest, one entry per test (tests/tools/CMakeLists.txt), or by hand:
python3 -m pytest tests/tools/test_ilm_experiments.py --experiments BIN [--existing DIR]."""
import json
import math
import os
import subprocess
from types import SimpleNamespace

import pytest
from PIL import Image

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


@pytest.fixture
def tool(experiments, work, existing):
    """The binary under test, the test's work folder, --existing, and the last run's stderr."""
    return SimpleNamespace(experiments=experiments, work=work, existing=existing, stderr="")


def run(cmd, check=True):
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=110)
    if check and p.returncode != 0:
        pytest.fail(f"command failed ({p.returncode}): {' '.join(cmd)}\n{p.stderr}")
    return p


def output_dir(tool, name="out", seed=None):
    """The folder to check: --existing, or a fresh --quick run into the work folder."""
    if tool.existing and seed is None:
        return tool.existing
    out = os.path.join(tool.work, name)
    cmd = [tool.experiments, "--quick", "--out", out] + (["--seed", str(seed)] if seed is not None else [])
    p = run(cmd)
    tool.stderr = p.stderr
    return out


def png_image(path):
    """The PNG at `path`, decoded (Pillow): it must be an 8-bit RGB image, not truncated."""
    with Image.open(path) as image:
        assert image.format == "PNG", f"{path} is not a PNG"
        assert image.mode == "RGB", f"{path}: not 8-bit RGB ({image.mode})"
        image.load()  # decodes every scanline: raises on truncated image data
        return image.copy()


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
    assert sorted(t) == sorted(TRAJECTORIES), f"trajectories has keys {sorted(t)}"
    for shape in TRAJECTORIES:
        assert sorted(t[shape]) == ["amcl", "ilm"], f"trajectories.{shape} has keys {sorted(t[shape])}"
        for method in ("ilm", "amcl"):
            m = t[shape][method]
            for key in TRAJECTORY_KEYS:
                assert key in m and is_positive(m[key]), f"trajectories.{shape}.{method}.{key} = {m.get(key)}"
            for what in ("position", "orientation"):
                unit = "m" if what == "position" else "deg"
                lo, rmse, hi = (m[f"{what}_{k}_{unit}"] for k in ("min", "rmse", "max"))
                assert lo <= rmse <= hi, f"trajectories.{shape}.{method}: {what} min {lo} rmse {rmse} max {hi}"
            assert m["position_rmse_m"] < 1.5 and m["orientation_rmse_deg"] < 30.0 and m["frames_over_1m"] >= 0, f"trajectories.{shape}.{method} lost the robot: {m}"
            assert m["frames_evaluated"] > 0.9 * m["frames"] > 100, f"trajectories.{shape}.{method} frames: {m}"
            assert m["mean_time_with_odometry_ms"] >= m["mean_time_ms"], f"trajectories.{shape}.{method}: time with odometry below the frame time"


def test_files(tool):
    """Every figure exists, is a PNG of the expected size and is not blank; every CSV has data."""
    out = output_dir(tool)
    for name, (w, h) in EXPECTED_PNGS.items():
        path = os.path.join(out, name)
        assert os.path.isfile(path), f"missing {name}"
        image = png_image(path)
        assert image.size == (w, h), f"{name} is {image.width}x{image.height}, expected {w}x{h}"
        values = set(image.tobytes())
        assert len(values) >= 16, f"{name} looks blank ({len(values)} distinct byte values)"
    for name in EXPECTED_CSVS:
        with open(os.path.join(out, name)) as f:
            lines = [l for l in f.read().splitlines() if l.strip()]
        assert len(lines) >= 3, f"{name} has {len(lines)} lines"
        columns = len(lines[0].split(","))
        assert all(len(l.split(",")) == columns for l in lines), f"{name}: ragged rows"
    for name in ("results.json", "REPORT.md"):
        assert os.path.getsize(os.path.join(out, name)) > 500, f"{name} is (nearly) empty"


def test_results_shape(tool):
    """results.json has the promised keys with the right shapes."""
    r = load_results(output_dir(tool))
    for s in SOLVERS:
        t = r["lap_ms"][s]
        assert all(t[k] > 0 for k in ("mean", "p50", "p99")), f"lap_ms.{s} = {t}"
        assert t["p50"] <= t["p99"], f"lap_ms.{s}: p50 above p99"
    for e in ("dlt", "kabsch"):
        t = r["ilm_frame_ms"][e]
        assert all(t[k] > 0 for k in ("mean", "p50", "p99")) and t["p50"] <= t["p99"], f"ilm_frame_ms.{e} = {t}"
    for key in ("heatmap_correct_fraction", "random_orientation_correct_fraction"):
        for method in ("ilm", "icp"):
            values = r[key][method]
            assert isinstance(values, list) and len(values) == 8, f"{key}.{method} has {len(values)} values"
            assert all(is_fraction(v) for v in values), f"{key}.{method} outside [0, 1]: {values}"
    pe = r["pose_estimation"]
    for e in ("dlt", "kabsch"):
        assert len(pe[e]["position_error_m"]) == len(pe["noise_m"]) >= 5, f"pose_estimation.{e} length"
    sim = r["simulation"]
    assert sim["frames"] > 100 and 0 < sim["fused"]["position_rmse_m"] < 1.0, f"simulation: {sim['fused']}"
    assert r["machine"]["cores"] >= 1 and r["machine"]["cpu_model"], "machine info missing"
    amcl = r["experiments"]["amcl"]
    assert "pending" not in amcl and amcl["seconds"] > 0, f"experiment 7 (aMCL) did not run: {amcl}"
    check_trajectories(r)


def test_paper_claims(tool):
    """The paper's qualitative claims hold on our implementation."""
    r = load_results(output_dir(tool))
    ilm, icp = r["heatmap_correct_fraction"]["ilm"], r["heatmap_correct_fraction"]["icp"]
    for k, (i, c) in enumerate(zip(ilm, icp), start=1):
        assert i >= c, f"heat map, {k} iterations: ILM {i:.4f} below ICP {c:.4f}"
    assert ilm[-1] >= 0.5, f"ILM converges from only {ilm[-1]:.2%} of the field after 8 iterations"
    assert ilm[-1] > ilm[0], "ILM's basin does not grow with iterations"
    # Not asserted: the modified JV's median below the Hungarian's. Both take under a microsecond
    # and are within 20 % of each other, so the order of the two medians flips from run to run
    # (and beside other tests, ctest -j2); a timing is measured (REPORT.md, BM_Assignment), not
    # tested. The ILM/aMCL order below has a margin of more than 20 times.
    pe = r["pose_estimation"]
    for e in ("kabsch", "dlt"):
        errors = pe[e]["position_error_m"]
        assert all(hi > lo for lo, hi in zip(errors, errors[1:])), f"{e} position error does not grow: {errors}"
        assert errors[0] < 1e-6, f"{e} error on noiseless pairs {errors[0]}"
        heading = pe[e]["heading_error_deg"]
        assert heading[-1] > heading[0], f"{e} heading error does not grow: {heading}"
    sim = r["simulation"]
    assert sim["fused"]["position_rmse_m"] < sim["odometry_only"]["position_rmse_m"], "fused track no better than odometry alone"
    # The paper's speed claim (ILM faster per frame than aMCL). Its accuracy claim (ILM more accurate)
    # does not hold in this simulator and is not asserted; REPORT.md says so.
    for shape in TRAJECTORIES:
        ilm, amcl = r["trajectories"][shape]["ilm"], r["trajectories"][shape]["amcl"]
        assert ilm["mean_time_ms"] < amcl["mean_time_ms"], f"{shape}: ILM {ilm['mean_time_ms']} ms per frame not below aMCL {amcl['mean_time_ms']} ms"


def test_report(tool):
    """REPORT.md: the machine, a section per experiment with the paper's values, none pending."""
    out = output_dir(tool)
    with open(os.path.join(out, "REPORT.md")) as f:
        report = f.read()
    r = load_results(out)
    assert r["machine"]["cpu_model"] in report, "CPU model not in REPORT.md"
    for paper_value in ("0.0537", "0.901", "1.132", "86.67 %", "52.78 %", "11.4", "0.214", "0.241", "0.294",
                        "3.189", "4.092", "16.050"):
        assert paper_value in report, f"paper value {paper_value} not in REPORT.md"
    for n in range(1, 8):
        assert f"\n## {n}. " in report, f"no section {n}"
    assert report.count("**Agreement.**") == 7, "not one agreement sentence per experiment"
    assert "**Pending.**" not in report, "an experiment is still marked pending"
    section = report[report.index("\n## 7. "):]
    for claim in ("aMCL", "ILM", "motion updates"):
        assert claim in section, f"section 7 does not mention {claim}"
    for name in EXPECTED_PNGS:
        assert f"]({name})" in report, f"{name} not shown in REPORT.md"


def test_seeded(tool):
    """The same seed gives the same matching figures; another seed changes the sampled ones."""
    if tool.existing:
        pytest.skip("runs ilm-experiments itself: not a check of an --existing folder")
    first, second = load_results(output_dir(tool, "seed3a", 3)), load_results(output_dir(tool, "seed3b", 3))
    other = load_results(output_dir(tool, "seed4", 4))
    for key in ("heatmap_correct_fraction", "field_matching_rate", "pose_estimation"):
        if key == "pose_estimation":
            first[key]["kabsch"].pop("time_ms"), second[key]["kabsch"].pop("time_ms")
            first[key]["dlt"].pop("time_ms"), second[key]["dlt"].pop("time_ms")
        assert first[key] == second[key], f"{key} differs between two runs with seed 3"
    assert first["field_matching_rate"] != other["field_matching_rate"], "seed 4 gives the same samples as seed 3"
    accuracy = lambda r: {(s, m, k): v[m][k] for s, v in r["trajectories"].items() for m in ("ilm", "amcl")
                          for k in TRAJECTORY_KEYS if k != "mean_time_ms"}
    assert accuracy(first) == accuracy(second), "trajectories' errors differ between two runs with seed 3"
    assert accuracy(first) != accuracy(other), "seed 4 gives the same trajectories' errors as seed 3"


def test_progress_and_errors(tool):
    """Plain progress lines on a non-terminal stderr; bad arguments fail with a message."""
    if tool.existing:
        pytest.skip("runs ilm-experiments itself: not a check of an --existing folder")
    out = output_dir(tool, "progress")
    assert "\r" not in tool.stderr, "carriage returns on a non-terminal stderr"
    assert "heat maps (ILM, ICP): 100 %" in tool.stderr, "no plain progress line for experiment 4"
    p = run([tool.experiments, "--quick"], check=False)
    assert p.returncode != 0, "ran without --out"
    p = run([tool.experiments, "--quick", "--out", out, "--only", "nonsense"], check=False)
    assert p.returncode != 0 and "nonsense" in p.stderr, "unknown --only key accepted"
    p = run([tool.experiments, "--quick", "--out", os.path.join(tool.work, "one"), "--only", "pose_estimation"])
    r = load_results(os.path.join(tool.work, "one"))
    assert "pose_estimation" in r and "lap_ms" not in r, "--only ran other experiments"
