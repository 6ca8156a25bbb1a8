"""Process-level tests of ilm-localize: each test runs the real binary on real files and asserts what
a user of the tool relies on. Run by ctest, one entry per test (tests/tools/CMakeLists.txt), or by hand:
python3 -m pytest tests/tools/test_ilm_localize.py --localize BIN --generate BIN --source REPO."""
import json
import math
import os
import subprocess
from types import SimpleNamespace

import pytest


@pytest.fixture
def tool(localize, generate, source, work):
    """The binaries under test, the repository and the test's work folder."""
    return SimpleNamespace(localize=localize, generate=generate, source=source, work=work)


def run(cmd, stdin=None, check=True):
    p = subprocess.run(cmd, input=stdin, capture_output=True, text=True, timeout=100)
    if check and p.returncode != 0:
        pytest.fail(f"command failed ({p.returncode}): {' '.join(cmd)}\n{p.stderr}")
    return p


def frames_of(path):
    with open(path) as f:
        return [json.loads(l) for l in f if '"landmarks"' in l]


def outputs_of(text):
    return [json.loads(l) for l in text.splitlines() if l.strip()]


def heading_error(a, b):
    return abs(math.remainder(a - b, 2 * math.pi))


def rmse(outputs, frames, key=None):
    errs = []
    for out, frame in zip(outputs, frames):
        pose = out.get(key) if key else (out if out["status"] == "ok" else None)
        if pose is None or pose.get("x") is None:
            continue
        g = frame["ground_truth"]
        errs.append(math.hypot(pose["x"] - g["x"], pose["y"] - g["y"]))
    assert errs, "no localized frame"
    return math.sqrt(sum(e * e for e in errs) / len(errs)), len(errs)


def test_sample_log_accuracy(tool):
    """The shipped paper-noise sample log: ILM fused with odometry under 0.2 m position RMSE."""
    log = os.path.join(tool.source, "tests/data/sample_log.jsonl")
    p = run([tool.localize, log])
    outputs, frames = outputs_of(p.stdout), frames_of(log)
    assert len(outputs) == len(frames), f"{len(outputs)} output lines for {len(frames)} frames"
    fused, n = rmse(outputs, frames, "fused")
    print(f"fused position RMSE {fused:.3f} m over {n} frames")
    assert n >= 0.95 * len(frames), f"only {n} of {len(frames)} frames have a fused pose"
    assert fused < 0.2, f"fused position RMSE {fused:.3f} m >= 0.2 m"
    assert "position RMSE" in p.stderr, "no accuracy summary on stderr"


def test_per_frame_accuracy(tool):
    """Frame-by-frame ILM (no odometry) with the paper's noise on the paper's rectangle."""
    log = os.path.join(tool.work, "rectangle.jsonl")
    run([tool.generate, "--shape", "rectangle", "--seed", "5", "--no-odometry", "--out", log])
    outputs, frames = outputs_of(run([tool.localize, log, "--quiet"]).stdout), frames_of(log)
    err, n = rmse(outputs, frames)
    print(f"rectangle: per-frame position RMSE {err:.3f} m over {n}/{len(frames)} frames")
    assert n >= 0.85 * len(frames), f"only {n} of {len(frames)} frames localized"
    assert err < 0.4, f"per-frame RMSE {err:.3f} m"
    assert all("fused" not in o for o in outputs), "fused output without odometry in the log"


def test_hard_detections_fused(tool):
    """Every trajectory, a detector that misclassifies, invents and misses landmarks, fused with
    odometry: the robot is never lost for good."""
    for shape, seed in (("rectangle", 21), ("c", 22), ("x", 23), ("zigzag", 24), ("random_walk", 25)):
        log = os.path.join(tool.work, f"{shape}.jsonl")
        run([tool.generate, "--shape", shape, "--seed", str(seed), "--misclassification", "0.05",
             "--false-positives", "0.3", "--miss-rate", "0.1", "--out", log])
        outputs, frames = outputs_of(run([tool.localize, log, "--quiet"]).stdout), frames_of(log)
        err, n = rmse(outputs, frames, "fused")
        print(f"{shape}: fused position RMSE {err:.3f} m over {n}/{len(frames)} frames")
        assert n >= 0.95 * len(frames), f"{shape}: only {n} of {len(frames)} frames have a fused pose"
        assert err < 0.3, f"{shape}: fused RMSE {err:.3f} m"


def test_noiseless_exact(tool):
    """Noiseless frames: every localized frame is the true pose to 1e-9."""
    log = os.path.join(tool.work, "noiseless.jsonl")
    run([tool.generate, "--shape", "c", "--noise", "0", "--no-odometry", "--seed", "2", "--out", log])
    outputs, frames = outputs_of(run([tool.localize, log, "--quiet"]).stdout), frames_of(log)
    ok = [(o, f) for o, f in zip(outputs, frames) if o["status"] == "ok"]
    assert len(ok) >= 0.9 * len(frames), f"only {len(ok)} of {len(frames)} noiseless frames localized"
    worst = max(max(math.hypot(o["x"] - f["ground_truth"]["x"], o["y"] - f["ground_truth"]["y"]),
                    heading_error(o["theta"], f["ground_truth"]["theta"])) for o, f in ok)
    print(f"{len(ok)} frames, worst error {worst:.2e}")
    assert worst < 1e-9, f"worst error {worst:.3e} >= 1e-9"
    for o, f in ok:
        assert o["mean_error"] < 1e-9 and o["inliers"] == len(f["landmarks"]), "not every landmark matched"


def test_malformed_lines_are_skipped(tool):
    good = '{"t": 0.0, "landmarks": [{"type": "X", "x": 1.0, "y": 0.0}, {"type": "X", "x": 1.0, "y": 3.0}]}'
    lines = [good, "this is not json", '{"t": 1, "landmarks": [{"type": "Q", "x": 1, "y": 2}]}',
             '{"landmarks": []}', '{"t": 2, "landmarks": [{"type": "L", "x": "far", "y": 2}]}', good,
             '{"t": 3, "landmarks": [{"type": "L", "x": 1e999, "y": 0}]}']
    p = run([tool.localize, "--initial", "-1,0,0"], stdin="\n".join(lines) + "\n")
    outputs = outputs_of(p.stdout)
    assert len(outputs) == 2, f"expected 2 output lines, got {len(outputs)}"
    for n in (2, 3, 4, 5, 7):  # 7: JSON has no infinity; 1e999 is out of range, so not valid JSON
        assert f":{n}: skipped malformed line" in p.stderr, f"line {n} not reported:\n{p.stderr}"
    assert 'unknown type "Q"' in p.stderr, "unknown type not named"
    # The good lines are answered (their status is the tracker's business: two X landmarks 3 m
    # apart from a prior between them tie exactly between matchings, so it is not asserted here).
    assert all(o["t"] == 0.0 and "status" in o for o in outputs), "the good lines were not answered"
    assert "5 malformed lines skipped" in p.stderr, "summary does not count malformed lines"


def test_standard_input(tool):
    log = os.path.join(tool.source, "tests/data/sample_log.jsonl")
    with open(log) as f:
        text = f.read()
    from_stdin = run([tool.localize, "--quiet"], stdin=text).stdout
    from_file = run([tool.localize, log, "--quiet"]).stdout
    assert from_stdin == from_file, "standard input and file give different results"


def test_print_map(tool):
    rows = outputs_of(run([tool.localize, "--print-map"]).stdout)
    assert len(rows) == 31, f"{len(rows)} landmarks"
    counts = {t: sum(r["type"] == t for r in rows) for t in ("L", "T", "X", "goalpost")}
    assert counts == {"L": 12, "T": 10, "X": 5, "goalpost": 4}, f"counts {counts}"
    assert [r["id"] for r in rows] == list(range(31)), "ids are not 0..30"
    kid = outputs_of(run([tool.localize, "--print-map", "--field",
                          os.path.join(tool.source, "config/field/kid_size.yaml")]).stdout)
    assert max(r["x"] for r in kid) == 4.5, "KidSize goal line is not at x = 4.5"


def test_initial_pose(tool):
    log = os.path.join(tool.work, "start.jsonl")
    run([tool.generate, "--shape", "x", "--noise", "0", "--no-odometry", "--out", log])
    frames = frames_of(log)
    g = frames[0]["ground_truth"]
    out = outputs_of(run([tool.localize, log, "--quiet", "--initial", f"{g['x']},{g['y']},{g['theta']}"]).stdout)
    assert out[0]["status"] == "ok" and out[0]["state"] == "tracking", f"first frame: {out[0]}"


def test_bad_arguments(tool):
    p = run([tool.localize, "--initial", "1,2"], check=False)
    assert p.returncode == 2 and "--initial" in p.stderr, f"bad --initial: {p.returncode} {p.stderr}"
    p = run([tool.localize, "/nonexistent/log.jsonl"], check=False)
    assert p.returncode != 0 and "/nonexistent/log.jsonl" in p.stderr, "missing log not named"
    p = run([tool.localize, "--method", "mcl"], check=False)
    assert p.returncode != 0, "unknown --method accepted"


def test_field_file(tool):
    bad = os.path.join(tool.work, "bad_field.yaml")
    with open(bad, "w") as f:
        f.write("base: " + os.path.join(tool.source, "config/field/adult_size.yaml") + "\nfield_width: -9\n")
    p = run([tool.localize, "--field", bad, "--print-map"], check=False)
    assert p.returncode != 0, "negative width accepted"
    assert "bad_field.yaml" in p.stderr and "field_width" in p.stderr, f"error does not name file and key: {p.stderr}"


def test_icp_method(tool):
    log = os.path.join(tool.work, "icp.jsonl")
    run([tool.generate, "--shape", "rectangle", "--noise", "0", "--no-odometry", "--out", log])
    out = outputs_of(run([tool.localize, log, "--quiet", "--method", "icp", "--max-iterations", "8"]).stdout)
    assert sum(o["status"] == "ok" for o in out) > 0.8 * len(out), "ICP baseline does not track a noiseless log"


def test_amcl_solver(tool):
    """--solver amcl on the paper's field-test shapes (C, X, zigzag) with odometry: from the rules'
    start on the touch lines, the heaviest cluster tracks the robot within the paper's aMCL accuracy
    (0.24-0.29 m), the summary reports it, and the same log gives the same output twice (seeded)."""
    for shape, seed in (("c", 31), ("x", 32), ("zigzag", 33)):
        log = os.path.join(tool.work, f"{shape}.jsonl")
        run([tool.generate, "--shape", shape, "--seed", str(seed), "--out", log])
        p = run([tool.localize, log, "--solver", "amcl"])
        outputs, frames = outputs_of(p.stdout), frames_of(log)
        assert len(outputs) == len(frames), f"{shape}: {len(outputs)} output lines for {len(frames)} frames"
        assert all(o["solver"] == "amcl" and "clusters" in o for o in outputs), f"{shape}: not aMCL output"
        first_ok = next(i for i, o in enumerate(outputs) if o["status"] == "ok")
        err, n = rmse([dict(o, status="ok") for o in outputs[first_ok:]], frames[first_ok:])
        print(f"{shape}: aMCL position RMSE {err:.3f} m over {n}/{len(frames)} frames (first ok frame {first_ok})")
        assert first_ok < 60, f"{shape}: first ok frame {first_ok} (more than 3 s)"
        assert err < 0.35, f"{shape}: aMCL RMSE {err:.3f} m"
        assert "aMCL" in p.stderr and "position RMSE" in p.stderr, f"{shape}: no aMCL accuracy summary"
        assert run([tool.localize, log, "--solver", "amcl", "--quiet"]).stdout == p.stdout, f"{shape}: not repeatable"
    p = run([tool.localize, "--solver", "mcl"], check=False)
    assert p.returncode != 0, "unknown --solver accepted"


def test_fusion_filters(tool):
    """--fusion ekf|particle fuses with the core's PoseFusion filters. On the sample log and on the
    field-test shapes (C, X, zigzag), EkfFusion reproduces the built-in EKF, the particle filter's
    fused position RMSE is within 20 % of the EKF's, its runs repeat (seeded), and the config file's
    fusion.filter: particle selects it without the option."""
    logs = [("sample", os.path.join(tool.source, "tests/data/sample_log.jsonl"))]
    for shape, seed in (("c", 3), ("x", 3), ("zigzag", 3)):
        log = os.path.join(tool.work, f"{shape}.jsonl")
        run([tool.generate, "--shape", shape, "--seed", str(seed), "--out", log])
        logs.append((shape, log))
    for name, log in logs:
        frames = frames_of(log)
        builtin, _ = rmse(outputs_of(run([tool.localize, log, "--quiet"]).stdout), frames, "fused")
        ekf, _ = rmse(outputs_of(run([tool.localize, log, "--quiet", "--fusion", "ekf"]).stdout), frames, "fused")
        p = run([tool.localize, log, "--fusion", "particle"])
        pf, n = rmse(outputs_of(p.stdout), frames, "fused")
        print(f"{name}: fused position RMSE built-in EKF {builtin:.4f} m, --fusion ekf {ekf:.4f} m, "
              f"--fusion particle {pf:.4f} m over {n}/{len(frames)} frames")
        assert abs(ekf - builtin) < 0.005, f"{name}: DelayedFusion {ekf:.4f} m vs the built-in EKF {builtin:.4f} m"
        assert n >= 0.95 * len(frames), f"{name}: only {n} of {len(frames)} frames have a fused pose"
        assert pf < 1.2 * ekf, f"{name}: particle filter {pf:.4f} m vs EKF {ekf:.4f} m"
        assert "ILM + odometry particle filter" in p.stderr, f"{name}: no particle filter summary"
        assert run([tool.localize, log, "--quiet", "--fusion", "particle"]).stdout == p.stdout, f"{name}: not repeatable"
    config = os.path.join(tool.work, "particle.yaml")
    with open(config, "w") as f:
        f.write("fusion:\n  filter: particle\n  particle:\n    particles: 100\n")
    p = run([tool.localize, logs[0][1], "--config", config, "--quiet"])
    q = run([tool.localize, logs[0][1], "--config", config, "--quiet", "--fusion", "particle"])
    assert p.stdout == q.stdout, "fusion.filter: particle in the config file does not select the particle filter"
    p = run([tool.localize, logs[0][1], "--fusion", "ukf"], check=False)
    assert p.returncode != 0, "unknown --fusion accepted"


def test_tracker_switch(tool):
    """--tracker off is plain mode (every ILM fix taken, tracker.enabled: false in the config file
    does the same). On the same logs the tracker's position RMSE is no higher than plain mode's and
    it localizes as many frames correctly (within 1 m and 0.5 rad) on noiseless frames; with noise,
    at most 0.5 % of the frames fewer (its motion gates refuse a few fixes 0.5-1 m off that plain
    mode takes and counts as correct)."""
    logs = []
    for shape, seed, extra in (("x", 7, ["--noise", "0"]), ("zigzag", 8, []),
                               ("c", 9, ["--misclassification", "0.05", "--false-positives", "0.3"])):
        log = os.path.join(tool.work, f"{shape}.jsonl")
        run([tool.generate, "--shape", shape, "--seed", str(seed), "--no-odometry", "--out", log] + extra)
        logs.append((shape, log, extra[:2] == ["--noise", "0"]))
    for shape, log, noiseless in logs:
        frames = frames_of(log)
        args = [tool.localize, log, "--quiet", "--initial", "{x},{y},{theta}".format(**frames[0]["ground_truth"])]
        if noiseless:
            config = os.path.join(tool.work, "noiseless.yaml")
            with open(config, "w") as f:
                f.write("tracker:\n  detection_noise: 0\n")
            args += ["--config", config]
        scores = {}
        for mode in ("on", "off"):
            outputs = outputs_of(run(args + ["--tracker", mode]).stdout)
            ok = [(o, f["ground_truth"]) for o, f in zip(outputs, frames) if o["status"] == "ok"]
            correct = sum(1 for o, g in ok if math.hypot(o["x"] - g["x"], o["y"] - g["y"]) <= 1.0
                          and heading_error(o["theta"], g["theta"]) <= 0.5)
            err = math.sqrt(sum((o["x"] - g["x"]) ** 2 + (o["y"] - g["y"]) ** 2 for o, g in ok) / max(1, len(ok)))
            scores[mode] = (correct, err)
            print(f"{shape}: --tracker {mode}: {correct} correct of {len(ok)} localized of {len(frames)}, RMSE {err:.3f} m")
        allowance = 0 if noiseless else 0.005 * len(frames)
        assert scores["on"][0] >= scores["off"][0] - allowance, f"{shape}: tracker {scores['on']} below plain {scores['off']}"
        assert scores["on"][1] <= scores["off"][1] + 1e-3, f"{shape}: tracker {scores['on']} less accurate than plain {scores['off']}"
    config = os.path.join(tool.work, "plain.yaml")
    with open(config, "w") as f:
        f.write("tracker:\n  enabled: false\n")
    log = logs[1][1]
    assert (run([tool.localize, log, "--quiet", "--config", config]).stdout ==
           run([tool.localize, log, "--quiet", "--tracker", "off"]).stdout), "tracker.enabled: false is not --tracker off"
    assert (run([tool.localize, log, "--quiet", "--tracker", "off"]).stdout !=
           run([tool.localize, log, "--quiet"]).stdout), "--tracker off changes nothing"
    p = run([tool.localize, log, "--tracker", "maybe"], check=False)
    assert p.returncode != 0, "--tracker maybe accepted"
