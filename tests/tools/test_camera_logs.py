"""Process-level tests of camera-frame logs (docs/camera.md): ilm-make-sample-log --camera writes
pixels through the camera model, ilm-localize projects them back and localizes; body-frame and
camera records mix; malformed camera records are reported with their line number and skipped.
Run by ctest, one entry per test (tests/tools/CMakeLists.txt)."""
import json
import math
import os
import re

from test_ilm_localize import outputs_of, rmse, run, tool  # noqa: F401 (tool is a fixture)


def robot(tool, name="adultsize"):
    return os.path.join(tool.source, "config", "robot", f"{name}.yaml")


def camera_frames_of(path):
    with open(path) as f:
        return [json.loads(l) for l in f if '"pixels"' in l]


def make_camera_log(tool, name, *args, robot_name="adultsize"):
    log = os.path.join(tool.work, name)
    stop = [] if "--duration" in args else ["--laps", "1"]
    run([tool.generate, "--camera", "--robot", robot(tool, robot_name), *stop, *args, "--out", log])
    return log


def summary_number(stderr, pattern):
    m = re.search(pattern, stderr)
    assert m, f"no '{pattern}' in the summary:\n{stderr}"
    return float(m.group(1))


def test_camera_log_records(tool):
    """Each camera frame carries the intrinsics, the measured head and torso angles, pixels inside
    the image and the truth; the head sweeps and the torso sways."""
    log = make_camera_log(tool, "adult.jsonl", "--seed", "3", "--shape", "rectangle")
    frames = camera_frames_of(log)
    assert len(frames) > 1000
    cam = frames[0]["camera"]
    assert cam["width"] == 640 and cam["distortion_model"] == "plumb_bob" and len(cam["distortion"]) == 5
    yaws = [f["head"]["yaw"] for f in frames]
    assert max(yaws) > math.radians(55) and min(yaws) < -math.radians(55), "the head does not sweep +-60 deg"
    assert max(abs(f["torso"]["roll"]) for f in frames) > math.radians(1.5), "no torso sway"
    pixels = [p for f in frames for p in f["pixels"]]
    assert len(pixels) > 2 * len(frames)
    assert all(0 <= p["u"] < 640 and 0 <= p["v"] < 480 for p in pixels)
    assert all("ground_truth" in f for f in frames)


def test_camera_log_localizes(tool):
    """An AdultSize camera log with the shipped sensor errors: fused position RMSE under 0.2 m."""
    log = make_camera_log(tool, "adult.jsonl", "--seed", "4", "--shape", "c")
    p = run([tool.localize, log, "--robot", robot(tool)])
    outputs, frames = outputs_of(p.stdout), camera_frames_of(log)
    assert len(outputs) == len(frames)
    fused, n = rmse(outputs, frames, "fused")
    print(f"fused position RMSE {fused:.3f} m over {n} frames\n{p.stderr}")
    assert n >= 0.95 * len(frames)
    assert fused < 0.2, f"fused position RMSE {fused:.3f} m"
    assert f"camera frames: {len(frames)}" in p.stderr
    assert "0 malformed lines" in p.stderr


def test_kidsize_fisheye_log_localizes(tool):
    """The KidSize robot's fisheye camera, its own robot file: fused position RMSE under 0.25 m."""
    log = make_camera_log(tool, "kid.jsonl", "--seed", "5", robot_name="kidsize")
    frames = camera_frames_of(log)
    assert frames[0]["camera"]["distortion_model"] == "equidistant"
    p = run([tool.localize, log, "--robot", robot(tool, "kidsize")])
    fused, n = rmse(outputs_of(p.stdout), frames, "fused")
    print(f"fused position RMSE {fused:.3f} m over {n} frames")
    assert fused < 0.25, f"fused position RMSE {fused:.3f} m"


def test_covariance_weights_beat_unit_weights(tool):
    """The propagated covariance as a per-point weight: per-frame ILM is more accurate than with
    the confidences alone, on the same log."""
    log = make_camera_log(tool, "adult.jsonl", "--seed", "6", "--shape", "rectangle")
    frames = camera_frames_of(log)
    errors = {}
    for weights in ("covariance", "unit"):
        p = run([tool.localize, log, "--robot", robot(tool), "--fuse", "off", "--point-weights", weights])
        errors[weights], _ = rmse(outputs_of(p.stdout), frames)
    print(errors)
    assert errors["covariance"] < errors["unit"], errors


def test_whole_camera_pose_needs_no_robot_file(tool):
    """--camera-pose-whole writes camera_pose instead of head and torso: localizable without --robot,
    with the same result as the angles through the robot file's chain."""
    whole = make_camera_log(tool, "whole.jsonl", "--seed", "7", "--camera-pose-whole")
    angles = make_camera_log(tool, "angles.jsonl", "--seed", "7")
    assert all("camera_pose" in f and "head" not in f for f in camera_frames_of(whole))
    a = run([tool.localize, whole, "--quiet"]).stdout
    b = run([tool.localize, angles, "--robot", robot(tool), "--quiet"]).stdout
    ea, _ = rmse(outputs_of(a), camera_frames_of(whole), "fused")
    eb, _ = rmse(outputs_of(b), camera_frames_of(angles), "fused")
    assert abs(ea - eb) < 1e-6, (ea, eb)


def test_head_and_torso_without_robot_file_are_reported(tool):
    """Head and torso angles need the robot's chain: without --robot every camera frame is
    reported with its line number and skipped; the odometry still counts."""
    log = make_camera_log(tool, "angles.jsonl", "--seed", "8", "--duration", "2")
    p = run([tool.localize, log])
    n = len(camera_frames_of(log))
    assert f"{n} malformed lines skipped" in p.stderr
    assert re.search(r"angles\.jsonl:\d+: skipped camera frame: head and torso angles need", p.stderr)


def test_mixed_log(tool):
    """A log of body-frame frames and camera frames of the same walk, interleaved by time: every
    frame is localized as one stream."""
    camera_log = make_camera_log(tool, "cam.jsonl", "--seed", "9", "--camera-pose-whole")
    body_log = os.path.join(tool.work, "body.jsonl")
    run([tool.generate, "--laps", "1", "--seed", "9", "--no-odometry", "--out", body_log])
    records = []
    with open(camera_log) as f:
        records += [json.loads(l) for l in f]
    with open(body_log) as f:
        # Every other body frame, shifted by 1 ms, so both kinds alternate.
        records += [dict(json.loads(l), t=json.loads(l)["t"] + 0.001) for i, l in enumerate(f) if i % 2 == 0]
    records.sort(key=lambda r: r["t"])
    mixed = os.path.join(tool.work, "mixed.jsonl")
    with open(mixed, "w") as f:
        for r in records:
            f.write(json.dumps(r) + "\n")
    frames = [r for r in records if "pixels" in r or "landmarks" in r]
    p = run([tool.localize, mixed])
    outputs = outputs_of(p.stdout)
    assert len(outputs) == len(frames)
    n_camera = sum(1 for r in frames if "pixels" in r)
    assert f"camera frames: {n_camera}" in p.stderr and n_camera < len(frames)
    fused, n = rmse(outputs, frames, "fused")
    assert fused < 0.2, f"fused position RMSE {fused:.3f} m"


GOOD = {"t": 1.0, "camera": {"fx": 600, "fy": 600, "cx": 320, "cy": 240, "width": 640, "height": 480,
                             "distortion": [0.0, 0.0, 0.0, 0.0, 0.0]},
        "camera_pose": {"x": 0.05, "y": 0.0, "z": 1.10, "roll": 0.0, "pitch": 0.45, "yaw": 0.3},
        "pixels": [{"type": "L", "u": 301.5, "v": 377.0, "confidence": 0.9}]}


def with_change(path, value):
    """GOOD with the key at `path` (a tuple of keys) set to `value`, or removed for None."""
    record = json.loads(json.dumps(GOOD))
    target = record
    for key in path[:-1]:
        target = target[key]
    if value is None:
        del target[path[-1]]
    else:
        target[path[-1]] = value
    return json.dumps(record)


MALFORMED = [
    (("camera_pose",), None, 'needs "camera_pose", or "head" and "torso"'),
    (("camera_pose", "pitch"), None, 'camera_pose: missing "pitch"'),
    (("camera", "fx"), 0, "focal lengths"),
    (("camera", "width"), 640.5, "whole numbers"),
    (("camera", "distortion"), [0.1, 0.2], "array of 5 numbers"),
    (("camera", "distortion_model"), "pinhole", "distortion_model"),
    (("pixels",), {"u": 1}, '"pixels" is not an array'),
    (("pixels",), [{"type": "Q", "u": 1, "v": 2}], "pixels[0]: unknown type"),
    (("pixels",), [{"type": "L", "u": 1}], 'pixels[0]: missing "v"'),
    (("head",), {"yaw": 0.1, "pitch": 0.2}, 'either "camera_pose" or "head" and "torso"'),
]


def test_malformed_camera_records(tool):
    """Each malformed camera record is reported with its line number and reason and skipped; the
    records around it still count."""
    for path, value, reason in MALFORMED:
        text = json.dumps(GOOD) + "\n" + with_change(path, value) + "\n" + json.dumps(dict(GOOD, t=2.0)) + "\n"
        p = run([tool.localize], stdin=text)
        assert len(outputs_of(p.stdout)) == 2, (path, value)
        assert "1 malformed lines skipped" in p.stderr, p.stderr
        assert re.search(r"<stdin>:2: skipped .*" + re.escape(reason), p.stderr), (reason, p.stderr)
