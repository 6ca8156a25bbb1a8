"""ilm-localize --mcap on recordings written by an independent writer (tools/mcap-check/log_to_mcap.mjs:
the MCAP project's @mcap/core and Foxglove's CDR writers, no C++ of ours) from a simulated walk whose
ground truth is known: our own topics (what ilm-monitor's run.mcap holds) localize exactly as the JSON
log they were written from; a ROS 2 bag of soccer_vision_3d_msgs markings (L/T/X as intersections with
2/3/4 rays) and goal posts with nav_msgs odometry, as a team records it, localizes to the walk's truth;
a bag cut short localizes the frames before the cut; a wrong --topic is refused naming file and topic.
Run by ctest (tests/tools/CMakeLists.txt), or by hand:
python3 -m pytest tests/tools/test_mcap_logs.py --localize BIN --generate BIN --source REPO."""
import json
import math
import os
import subprocess
from types import SimpleNamespace

import pytest


@pytest.fixture
def tool(localize, generate, source, work):
    return SimpleNamespace(localize=localize, generate=generate, source=source, work=work)


def run(cmd, check=True):
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=100)
    if check and p.returncode != 0:
        pytest.fail(f"command failed ({p.returncode}): {' '.join(cmd)}\n{p.stderr}")
    return p


def walk(tool, name, *args):
    """A simulated walk's JSON-lines log (ilm-make-sample-log): frames with ground truth, odometry."""
    log = os.path.join(tool.work, name + ".jsonl")
    with open(log, "w") as f:
        subprocess.run([tool.generate, *args], stdout=f, check=True, timeout=100)
    return log


def to_mcap(tool, log, fmt, compression="zstd"):
    out = os.path.join(tool.work, f"{os.path.basename(log)}.{fmt}.{compression}.mcap")
    writer = os.path.join(tool.source, "tools/mcap-check/log_to_mcap.mjs")
    run(["node", writer, log, out, "--format", fmt, "--source", tool.source, "--compression", compression])
    return out


def outputs_of(text):
    return [json.loads(l) for l in text.splitlines() if l.strip()]


def truth_by_time(log):
    with open(log) as f:
        frames = [json.loads(l) for l in f if '"landmarks"' in l]
    return {round(fr["t"], 6): fr["ground_truth"] for fr in frames}


def rmse(outputs, truth, key):
    errs = []
    for out in outputs:
        pose = out.get(key) if key else (out if out["status"] == "ok" else None)
        if pose is None or pose.get("x") is None:
            continue
        g = truth[round(out["t"], 6)]
        errs.append(math.hypot(pose["x"] - g["x"], pose["y"] - g["y"]))
    assert errs, "no localized frame"
    return math.sqrt(sum(e * e for e in errs) / len(errs)), len(errs)


def test_our_recording_localizes_exactly_as_its_log(tool):
    log = walk(tool, "ours", "--duration", "30", "--seed", "2")
    mcap = to_mcap(tool, log, "ilm")
    from_log = outputs_of(run([tool.localize, log]).stdout)
    p = run([tool.localize, "--mcap", mcap])
    from_mcap = outputs_of(p.stdout)
    assert len(from_mcap) == len(from_log) > 500
    for a, b in zip(from_log, from_mcap):
        assert abs(a["t"] - b["t"]) < 1e-6
        assert a["status"] == b["status"] and a["matches"] == b["matches"], f"t={a['t']}"
        for k in ("x", "y", "theta"):
            assert abs(a[k] - b[k]) < 1e-6, f"t={a['t']} {k}: {a[k]} vs {b[k]}"
        for k in ("x", "y", "theta"):
            assert abs(a["fused"][k] - b["fused"][k]) < 1e-6, f"t={a['t']} fused {k}"
    # The file's ground truth reaches the summary, as the log's does.
    assert "ILM + odometry EKF vs ground truth over" in p.stderr, p.stderr


def ros_bag_accuracy(tool, shape):
    """The figures of docs/tools.md ("ilm-localize --mcap"): the walk at the paper's detection noise
    (0.5 m), 60 s, as a ROS 2 bag with zstd chunks."""
    log = walk(tool, "walk_" + shape, "--duration", "60", "--shape", shape, "--seed", "5")
    bag = to_mcap(tool, log, "ros2")
    p = run([tool.localize, "--mcap", bag])
    outputs, truth = outputs_of(p.stdout), truth_by_time(log)
    assert len(outputs) == len(truth), f"{len(outputs)} frames localized of the walk's {len(truth)}"
    fused, n = rmse(outputs, truth, "fused")
    per_frame, m = rmse(outputs, truth, None)
    print(f"{shape}: {len(outputs)} frames; ILM per frame RMSE {per_frame:.3f} m over {m} ok frames; "
          f"fused with the bag's odometry {fused:.3f} m over {n}")
    assert n >= 0.95 * len(outputs)
    assert fused < 0.15, f"fused position RMSE {fused:.3f} m"
    assert per_frame < 0.35, f"per-frame position RMSE {per_frame:.3f} m"
    assert "frames from /vision/markings, /vision/goalposts" in p.stderr, p.stderr


def test_ros_bag_of_markings_localizes_to_the_walks_truth_rectangle(tool):
    ros_bag_accuracy(tool, "rectangle")


def test_ros_bag_of_markings_localizes_to_the_walks_truth_zigzag(tool):
    ros_bag_accuracy(tool, "zigzag")


def test_ros_bag_with_lz4_chunks_localizes_as_with_zstd(tool):
    ros_bag_compression(tool, "lz4")


def test_ros_bag_without_compression_localizes_as_with_zstd(tool):
    ros_bag_compression(tool, "none")


def ros_bag_compression(tool, compression):
    log = walk(tool, "short", "--duration", "15", "--seed", "6")
    reference = outputs_of(run([tool.localize, "--mcap", to_mcap(tool, log, "ros2", "zstd")]).stdout)
    other = outputs_of(run([tool.localize, "--mcap", to_mcap(tool, log, "ros2", compression)]).stdout)
    assert other == reference and len(reference) > 200


def test_bag_cut_short_localizes_the_frames_before_the_cut(tool):
    log = walk(tool, "cut", "--duration", "30", "--seed", "7")
    bag = to_mcap(tool, log, "ros2")
    whole = outputs_of(run([tool.localize, "--mcap", bag]).stdout)
    with open(bag, "rb") as f:
        data = f.read()
    cut = os.path.join(tool.work, "cut.mcap")
    with open(cut, "wb") as f:
        f.write(data[: len(data) * 6 // 10])  # what a recorder killed mid-run leaves
    p = run([tool.localize, "--mcap", cut])
    part = outputs_of(p.stdout)
    assert 0.3 * len(whole) < len(part) < 0.8 * len(whole), f"{len(part)} of {len(whole)} frames"
    assert part == whole[: len(part)], "the frames before the cut localize as in the whole bag"
    assert f"{cut}: offset " in p.stderr and "every complete message before it is read" in p.stderr, p.stderr


def test_wrong_topic_and_file_are_refused(tool):
    log = walk(tool, "topics", "--duration", "5", "--seed", "8")
    bag = to_mcap(tool, log, "ros2")
    p = run([tool.localize, "--mcap", bag, "--topic", "/camera/image"], check=False)
    assert p.returncode == 1 and f"{bag}: --topic /camera/image: no such channel in the file" in p.stderr
    p = run([tool.localize, "--mcap", bag, "--topic", "/odometry"], check=False)
    assert p.returncode == 1 and "holds no landmark frames" in p.stderr, p.stderr
    # Only the markings: the goal posts' channel left out.
    p = run([tool.localize, "--mcap", bag, "--topic", "/vision/markings"])
    assert "frames from /vision/markings)" in p.stderr, p.stderr
    p = run([tool.localize, "--mcap", log], check=False)  # a JSON log is no MCAP file
    assert p.returncode == 1 and f"{log}: offset 0: not an MCAP file (bad magic)" in p.stderr, p.stderr


def test_shipped_bag_localizes_as_the_sample_log(tool):
    """tests/data/sample_log_ros2.mcap: tests/data/sample_log.jsonl written as a ROS 2 bag by
    log_to_mcap.mjs (--format ros2, zstd), shipped so that `ilm-localize --mcap` can be tried without
    Node.js. It localizes frame for frame as the log does; the truth stays in the log."""
    log = os.path.join(tool.source, "tests/data/sample_log.jsonl")
    bag = os.path.join(tool.source, "tests/data/sample_log_ros2.mcap")
    from_log = outputs_of(run([tool.localize, log]).stdout)
    from_bag = outputs_of(run([tool.localize, "--mcap", bag]).stdout)
    assert len(from_bag) == len(from_log) == 1650
    for a, b in zip(from_log, from_bag):
        # The bag lists a frame's intersections before its goal posts, so the matches' observation
        # indices differ from the log's; the poses do not.
        assert a["status"] == b["status"] and len(a["matches"]) == len(b["matches"]), f"t={a['t']}"
        assert abs(a["fused"]["x"] - b["fused"]["x"]) < 1e-6 and abs(a["fused"]["y"] - b["fused"]["y"]) < 1e-6
    fused, n = rmse(from_bag, truth_by_time(log), "fused")
    print(f"shipped bag: fused position RMSE {fused:.4f} m over {n} frames")
    assert fused < 0.2
