#!/usr/bin/env python3
"""Process-level tests of ilm-localize: each case runs the real binary on real files and asserts what
a user of the tool relies on. Usage: test_ilm_localize.py CASE --localize BIN --generate BIN
--source REPO --work DIR (ctest passes these; see tests/tools/CMakeLists.txt)."""
import argparse
import json
import math
import os
import subprocess
import sys


def run(cmd, stdin=None, check=True):
    p = subprocess.run(cmd, input=stdin, capture_output=True, text=True, timeout=100)
    if check and p.returncode != 0:
        sys.exit(f"command failed ({p.returncode}): {' '.join(cmd)}\n{p.stderr}")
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


def expect(condition, message):
    if not condition:
        sys.exit("FAILED: " + message)


def case_sample_log_accuracy(a):
    """The shipped paper-noise sample log: ILM fused with odometry under 0.2 m position RMSE."""
    log = os.path.join(a.source, "tests/data/sample_log.jsonl")
    p = run([a.localize, log])
    outputs, frames = outputs_of(p.stdout), frames_of(log)
    expect(len(outputs) == len(frames), f"{len(outputs)} output lines for {len(frames)} frames")
    fused, n = rmse(outputs, frames, "fused")
    print(f"fused position RMSE {fused:.3f} m over {n} frames")
    expect(n >= 0.95 * len(frames), f"only {n} of {len(frames)} frames have a fused pose")
    expect(fused < 0.2, f"fused position RMSE {fused:.3f} m >= 0.2 m")
    expect("position RMSE" in p.stderr, "no accuracy summary on stderr")


def case_per_frame_accuracy(a):
    """Frame-by-frame ILM (no odometry) with the paper's noise on the paper's rectangle."""
    log = os.path.join(a.work, "rectangle.jsonl")
    run([a.generate, "--shape", "rectangle", "--seed", "5", "--no-odometry", "--out", log])
    outputs, frames = outputs_of(run([a.localize, log, "--quiet"]).stdout), frames_of(log)
    err, n = rmse(outputs, frames)
    print(f"rectangle: per-frame position RMSE {err:.3f} m over {n}/{len(frames)} frames")
    expect(n >= 0.85 * len(frames), f"only {n} of {len(frames)} frames localized")
    expect(err < 0.4, f"per-frame RMSE {err:.3f} m")
    expect(all("fused" not in o for o in outputs), "fused output without odometry in the log")


def case_hard_detections_fused(a):
    """Every trajectory, a detector that misclassifies, invents and misses landmarks, fused with
    odometry: the robot is never lost for good."""
    for shape, seed in (("rectangle", 21), ("c", 22), ("x", 23), ("zigzag", 24), ("random_walk", 25)):
        log = os.path.join(a.work, f"{shape}.jsonl")
        run([a.generate, "--shape", shape, "--seed", str(seed), "--misclassification", "0.05",
             "--false-positives", "0.3", "--miss-rate", "0.1", "--out", log])
        outputs, frames = outputs_of(run([a.localize, log, "--quiet"]).stdout), frames_of(log)
        err, n = rmse(outputs, frames, "fused")
        print(f"{shape}: fused position RMSE {err:.3f} m over {n}/{len(frames)} frames")
        expect(n >= 0.95 * len(frames), f"{shape}: only {n} of {len(frames)} frames have a fused pose")
        expect(err < 0.3, f"{shape}: fused RMSE {err:.3f} m")


def case_noiseless_exact(a):
    """Noiseless frames: every localized frame is the true pose to 1e-9."""
    log = os.path.join(a.work, "noiseless.jsonl")
    run([a.generate, "--shape", "c", "--noise", "0", "--no-odometry", "--seed", "2", "--out", log])
    outputs, frames = outputs_of(run([a.localize, log, "--quiet"]).stdout), frames_of(log)
    ok = [(o, f) for o, f in zip(outputs, frames) if o["status"] == "ok"]
    expect(len(ok) >= 0.9 * len(frames), f"only {len(ok)} of {len(frames)} noiseless frames localized")
    worst = max(max(math.hypot(o["x"] - f["ground_truth"]["x"], o["y"] - f["ground_truth"]["y"]),
                    heading_error(o["theta"], f["ground_truth"]["theta"])) for o, f in ok)
    print(f"{len(ok)} frames, worst error {worst:.2e}")
    expect(worst < 1e-9, f"worst error {worst:.3e} >= 1e-9")
    for o, f in ok:
        expect(o["mean_error"] < 1e-9 and o["inliers"] == len(f["landmarks"]), "not every landmark matched")


def case_malformed_lines_are_skipped(a):
    good = '{"t": 0.0, "landmarks": [{"type": "X", "x": 1.0, "y": 0.0}, {"type": "X", "x": 1.0, "y": 3.0}]}'
    lines = [good, "this is not json", '{"t": 1, "landmarks": [{"type": "Q", "x": 1, "y": 2}]}',
             '{"landmarks": []}', '{"t": 2, "landmarks": [{"type": "L", "x": "far", "y": 2}]}', good,
             '{"t": 3, "landmarks": [{"type": "L", "x": 1e999, "y": 0}]}']
    p = run([a.localize, "--initial", "-1,0,0"], stdin="\n".join(lines) + "\n")
    outputs = outputs_of(p.stdout)
    expect(len(outputs) == 2, f"expected 2 output lines, got {len(outputs)}")
    for n in (2, 3, 4, 5, 7):  # 7: JSON has no infinity; 1e999 is out of range, so not valid JSON
        expect(f":{n}: skipped malformed line" in p.stderr, f"line {n} not reported:\n{p.stderr}")
    expect('unknown type "Q"' in p.stderr, "unknown type not named")
    # The good lines are answered (their status is the tracker's business: two X landmarks 3 m
    # apart from a prior between them tie exactly between matchings, so it is not asserted here).
    expect(all(o["t"] == 0.0 and "status" in o for o in outputs), "the good lines were not answered")
    expect("5 malformed lines skipped" in p.stderr, "summary does not count malformed lines")


def case_standard_input(a):
    log = os.path.join(a.source, "tests/data/sample_log.jsonl")
    with open(log) as f:
        text = f.read()
    from_stdin = run([a.localize, "--quiet"], stdin=text).stdout
    from_file = run([a.localize, log, "--quiet"]).stdout
    expect(from_stdin == from_file, "standard input and file give different results")


def case_print_map(a):
    rows = outputs_of(run([a.localize, "--print-map"]).stdout)
    expect(len(rows) == 31, f"{len(rows)} landmarks")
    counts = {t: sum(r["type"] == t for r in rows) for t in ("L", "T", "X", "goalpost")}
    expect(counts == {"L": 12, "T": 10, "X": 5, "goalpost": 4}, f"counts {counts}")
    expect([r["id"] for r in rows] == list(range(31)), "ids are not 0..30")
    kid = outputs_of(run([a.localize, "--print-map", "--field",
                          os.path.join(a.source, "config/field/kid_size.yaml")]).stdout)
    expect(max(r["x"] for r in kid) == 4.5, "KidSize goal line is not at x = 4.5")


def case_initial_pose(a):
    log = os.path.join(a.work, "start.jsonl")
    run([a.generate, "--shape", "x", "--noise", "0", "--no-odometry", "--out", log])
    frames = frames_of(log)
    g = frames[0]["ground_truth"]
    out = outputs_of(run([a.localize, log, "--quiet", "--initial", f"{g['x']},{g['y']},{g['theta']}"]).stdout)
    expect(out[0]["status"] == "ok" and out[0]["state"] == "tracking", f"first frame: {out[0]}")


def case_bad_arguments(a):
    p = run([a.localize, "--initial", "1,2"], check=False)
    expect(p.returncode == 2 and "--initial" in p.stderr, f"bad --initial: {p.returncode} {p.stderr}")
    p = run([a.localize, "/nonexistent/log.jsonl"], check=False)
    expect(p.returncode != 0 and "/nonexistent/log.jsonl" in p.stderr, "missing log not named")
    p = run([a.localize, "--method", "mcl"], check=False)
    expect(p.returncode != 0, "unknown --method accepted")


def case_field_file(a):
    bad = os.path.join(a.work, "bad_field.yaml")
    with open(bad, "w") as f:
        f.write("base: " + os.path.join(a.source, "config/field/adult_size.yaml") + "\nfield_width: -9\n")
    p = run([a.localize, "--field", bad, "--print-map"], check=False)
    expect(p.returncode != 0, "negative width accepted")
    expect("bad_field.yaml" in p.stderr and "field_width" in p.stderr, f"error does not name file and key: {p.stderr}")


def case_icp_method(a):
    log = os.path.join(a.work, "icp.jsonl")
    run([a.generate, "--shape", "rectangle", "--noise", "0", "--no-odometry", "--out", log])
    out = outputs_of(run([a.localize, log, "--quiet", "--method", "icp", "--max-iterations", "8"]).stdout)
    expect(sum(o["status"] == "ok" for o in out) > 0.8 * len(out), "ICP baseline does not track a noiseless log")


def case_amcl_solver(a):
    """--solver amcl on the paper's field-test shapes (C, X, zigzag) with odometry: from the rules'
    start on the touch lines, the heaviest cluster tracks the robot within the paper's aMCL accuracy
    (0.24-0.29 m), the summary reports it, and the same log gives the same output twice (seeded)."""
    for shape, seed in (("c", 31), ("x", 32), ("zigzag", 33)):
        log = os.path.join(a.work, f"{shape}.jsonl")
        run([a.generate, "--shape", shape, "--seed", str(seed), "--out", log])
        p = run([a.localize, log, "--solver", "amcl"])
        outputs, frames = outputs_of(p.stdout), frames_of(log)
        expect(len(outputs) == len(frames), f"{shape}: {len(outputs)} output lines for {len(frames)} frames")
        expect(all(o["solver"] == "amcl" and "clusters" in o for o in outputs), f"{shape}: not aMCL output")
        first_ok = next(i for i, o in enumerate(outputs) if o["status"] == "ok")
        err, n = rmse([dict(o, status="ok") for o in outputs[first_ok:]], frames[first_ok:])
        print(f"{shape}: aMCL position RMSE {err:.3f} m over {n}/{len(frames)} frames (first ok frame {first_ok})")
        expect(first_ok < 60, f"{shape}: first ok frame {first_ok} (more than 3 s)")
        expect(err < 0.35, f"{shape}: aMCL RMSE {err:.3f} m")
        expect("aMCL" in p.stderr and "position RMSE" in p.stderr, f"{shape}: no aMCL accuracy summary")
        expect(run([a.localize, log, "--solver", "amcl", "--quiet"]).stdout == p.stdout, f"{shape}: not repeatable")
    p = run([a.localize, "--solver", "mcl"], check=False)
    expect(p.returncode != 0, "unknown --solver accepted")



def case_fusion_filters(a):
    """--fusion ekf|particle fuses with the core's PoseFusion filters. On the sample log and on the
    field-test shapes (C, X, zigzag), EkfFusion reproduces the built-in EKF, the particle filter's
    fused position RMSE is within 20 % of the EKF's, its runs repeat (seeded), and the config file's
    fusion.filter: particle selects it without the option."""
    logs = [("sample", os.path.join(a.source, "tests/data/sample_log.jsonl"))]
    for shape, seed in (("c", 3), ("x", 3), ("zigzag", 3)):
        log = os.path.join(a.work, f"{shape}.jsonl")
        run([a.generate, "--shape", shape, "--seed", str(seed), "--out", log])
        logs.append((shape, log))
    for name, log in logs:
        frames = frames_of(log)
        builtin, _ = rmse(outputs_of(run([a.localize, log, "--quiet"]).stdout), frames, "fused")
        ekf, _ = rmse(outputs_of(run([a.localize, log, "--quiet", "--fusion", "ekf"]).stdout), frames, "fused")
        p = run([a.localize, log, "--fusion", "particle"])
        pf, n = rmse(outputs_of(p.stdout), frames, "fused")
        print(f"{name}: fused position RMSE built-in EKF {builtin:.4f} m, --fusion ekf {ekf:.4f} m, "
              f"--fusion particle {pf:.4f} m over {n}/{len(frames)} frames")
        expect(abs(ekf - builtin) < 0.005, f"{name}: EkfFusion {ekf:.4f} m vs the built-in EKF {builtin:.4f} m")
        expect(n >= 0.95 * len(frames), f"{name}: only {n} of {len(frames)} frames have a fused pose")
        expect(pf < 1.2 * ekf, f"{name}: particle filter {pf:.4f} m vs EKF {ekf:.4f} m")
        expect("ILM + odometry particle filter" in p.stderr, f"{name}: no particle filter summary")
        expect(run([a.localize, log, "--quiet", "--fusion", "particle"]).stdout == p.stdout, f"{name}: not repeatable")
    config = os.path.join(a.work, "particle.yaml")
    with open(config, "w") as f:
        f.write("fusion:\n  filter: particle\n  particle:\n    particles: 100\n")
    p = run([a.localize, logs[0][1], "--config", config, "--quiet"])
    q = run([a.localize, logs[0][1], "--config", config, "--quiet", "--fusion", "particle"])
    expect(p.stdout == q.stdout, "fusion.filter: particle in the config file does not select the particle filter")
    p = run([a.localize, logs[0][1], "--fusion", "ukf"], check=False)
    expect(p.returncode != 0, "unknown --fusion accepted")


def case_tracker_switch(a):
    """--tracker off is plain mode (every ILM fix taken, tracker.enabled: false in the config file
    does the same). On the same logs the tracker's position RMSE is no higher than plain mode's and
    it localizes as many frames correctly (within 1 m and 0.5 rad) on noiseless frames; with noise,
    at most 0.5 % of the frames fewer (its motion gates refuse a few fixes 0.5-1 m off that plain
    mode takes and counts as correct)."""
    logs = []
    for shape, seed, extra in (("x", 7, ["--noise", "0"]), ("zigzag", 8, []),
                               ("c", 9, ["--misclassification", "0.05", "--false-positives", "0.3"])):
        log = os.path.join(a.work, f"{shape}.jsonl")
        run([a.generate, "--shape", shape, "--seed", str(seed), "--no-odometry", "--out", log] + extra)
        logs.append((shape, log, extra[:2] == ["--noise", "0"]))
    for shape, log, noiseless in logs:
        frames = frames_of(log)
        args = [a.localize, log, "--quiet", "--initial", "{x},{y},{theta}".format(**frames[0]["ground_truth"])]
        if noiseless:
            config = os.path.join(a.work, "noiseless.yaml")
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
        expect(scores["on"][0] >= scores["off"][0] - allowance, f"{shape}: tracker {scores['on']} below plain {scores['off']}")
        expect(scores["on"][1] <= scores["off"][1] + 1e-3, f"{shape}: tracker {scores['on']} less accurate than plain {scores['off']}")
    config = os.path.join(a.work, "plain.yaml")
    with open(config, "w") as f:
        f.write("tracker:\n  enabled: false\n")
    log = logs[1][1]
    expect(run([a.localize, log, "--quiet", "--config", config]).stdout ==
           run([a.localize, log, "--quiet", "--tracker", "off"]).stdout, "tracker.enabled: false is not --tracker off")
    expect(run([a.localize, log, "--quiet", "--tracker", "off"]).stdout !=
           run([a.localize, log, "--quiet"]).stdout, "--tracker off changes nothing")
    p = run([a.localize, log, "--tracker", "maybe"], check=False)
    expect(p.returncode != 0, "--tracker maybe accepted")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("case")
    for option in ("--localize", "--generate", "--source", "--work"):
        parser.add_argument(option, required=True)
    a = parser.parse_args()
    os.makedirs(a.work, exist_ok=True)
    globals()["case_" + a.case](a)
    print("PASSED", a.case)


if __name__ == "__main__":
    main()
