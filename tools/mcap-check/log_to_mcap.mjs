// An independent writer of recordings (tests and docs; tests/tools/test_mcap_logs.py runs it): a
// JSON-lines log (ilm-make-sample-log's, docs/tools.md) becomes an MCAP file written by the MCAP
// project's own McapWriter (@mcap/core), each message serialized by Foxglove's CDR writers from the
// schema text alone, none of the project's C++:
//   --format ilm   what ilm-monitor's run.mcap holds: `detections`, `odometry` and `sim/ground_truth`
//                  of robot --robot-id, schema encoding omgidl (idl/ilm_msgs.idl, written by
//                  @foxglove/omgidl-serialization);
//   --format ros2  a ROS 2 bag as a team's robot records it (profile ros2, schema encoding ros2msg from
//                  the .msg files of idl/ros, written by @foxglove/rosmsg2-serialization):
//                  /vision/markings (soccer_vision_3d_msgs/msg/MarkingArray: L, T, X as
//                  MarkingIntersections with 2, 3, 4 rays), /vision/goalposts (GoalpostArray: each
//                  post a bounding box standing on its ground point), /odometry (nav_msgs/msg/Odometry:
//                  the body-frame velocities as the twist). The ground truth stays in the JSON log:
//                  a real robot's bag has none.
//   node log_to_mcap.mjs LOG.jsonl OUT.mcap --format ilm|ros2 --source REPO [--compression zstd|lz4|none]
//        [--robot-id ID] [--chunk-size BYTES]
import { McapWriter } from "@mcap/core";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageWriter as IdlWriter } from "@foxglove/omgidl-serialization";
import { parse as parseMsg } from "@foxglove/rosmsg";
import { MessageWriter as RosWriter } from "@foxglove/rosmsg2-serialization";
import * as zstd from "@foxglove/wasm-zstd";
import lz4 from "lz4js";
import { open, readFile } from "node:fs/promises";
import { existsSync, readFileSync } from "node:fs";
import path from "node:path";

const args = process.argv.slice(2);
const option = (name, fallback) => {
  const i = args.indexOf(name);
  return i >= 0 ? args[i + 1] : fallback;
};
const [logPath, outPath] = args;
const format = option("--format", "ilm");
const source = option("--source", ".");
const compression = option("--compression", "zstd");
const robotId = option("--robot-id", "robot1");
const chunkSize = Number(option("--chunk-size", 256 * 1024));

// ---- the ros2msg schema text: the type's .msg, then each type it uses (depth first, once each)
// after a line of 80 '=' and "MSG: pkg/Name", as rosbag2 and MCAP's ros2 profile store it.
const primitives = new Set(["bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16",
  "int32", "uint32", "int64", "uint64", "string", "wstring"]);
function msgText(type) {  // "pkg/Name"
  const [pkg, name] = type.split("/");
  return readFileSync(path.join(source, "idl/ros", pkg, "msg", name + ".msg"), "utf8");
}
function dependencies(type, seen = new Set()) {
  const pkg = type.split("/")[0];
  const out = [];
  for (const raw of msgText(type).split("\n")) {
    const line = raw.replace(/#.*/, "").trim();
    if (!line) continue;
    let fieldType = line.split(/\s+/)[0].replace(/\[.*\]$/, "").replace(/<=\d+$/, "");
    if (primitives.has(fieldType) || line.split(/\s+/)[1]?.includes("=")) continue;
    if (!fieldType.includes("/")) fieldType = `${pkg}/${fieldType}`;
    if (seen.has(fieldType)) continue;
    seen.add(fieldType);
    out.push(fieldType, ...dependencies(fieldType, seen));
  }
  return out;
}
// In-package field types are written qualified (Goalpost[] -> soccer_vision_3d_msgs/Goalpost[]): the
// text then means the same, and @foxglove/rosmsg can tell soccer_vision_3d_msgs/Goalpost from
// soccer_vision_attribute_msgs/Goalpost, which GoalpostArray's text holds both of.
function qualified(type) {
  const pkg = type.split("/")[0];
  return msgText(type).split("\n").map((raw) => {
    const [fieldType, ...rest] = raw.trim().split(/\s+/);
    const base = fieldType?.replace(/\[.*\]$/, "").replace(/<=\d+$/, "");
    if (!base || raw.trim().startsWith("#") || primitives.has(base) || base.includes("/") || rest.length === 0 ||
        rest[0].includes("="))
      return raw;
    return raw.replace(fieldType, `${pkg}/${fieldType}`);
  }).join("\n");
}
function ros2msgSchema(type) {
  let text = qualified(type);
  for (const dep of dependencies(type)) text += `\n${"=".repeat(80)}\nMSG: ${dep}\n${qualified(dep)}`;
  return text;
}

// ---- the log
const records = (await readFile(logPath, "utf8")).split("\n").filter((l) => l.trim()).map((l) => JSON.parse(l));
const ns = (t) => BigInt(Math.round(t * 1e9));
const stamp = (t) => {
  const n = ns(t);
  return { sec: Number(n / 1000000000n), nanosec: Number(n % 1000000000n) };
};

// ---- the writer
await zstd.isLoaded;
const compressors = {
  zstd: (data) => ({ compression: "zstd", compressedData: zstd.compress(data, 3) }),
  lz4: (data) => ({ compression: "lz4", compressedData: lz4.compress(data) }),
  none: undefined,
};
if (!(compression in compressors)) throw new Error(`--compression ${compression}: zstd, lz4 or none`);
const handle = await open(outPath, "w");
let position = 0n;
const writer = new McapWriter({
  writable: {
    position: () => position,
    write: async (buffer) => {
      await handle.write(buffer);
      position += BigInt(buffer.byteLength);
    },
  },
  chunkSize,
  compressChunk: compressors[compression],
});
await writer.start({ profile: format === "ros2" ? "ros2" : "", library: "log_to_mcap.mjs (@mcap/core)" });
const encoder = new TextEncoder();
const channels = {};  // topic -> {id, serialize}
let sequence = 0;
async function channel(topic, schemaName, encoding, schemaText, serialize) {
  const schemaId = await writer.registerSchema({ name: schemaName, encoding, data: encoder.encode(schemaText) });
  const id = await writer.registerChannel({ schemaId, topic, messageEncoding: "cdr", metadata: new Map() });
  channels[topic] = { id, serialize };
}
async function write(topic, t, message) {
  const c = channels[topic];
  await writer.addMessage({ channelId: c.id, sequence: ++sequence, logTime: ns(t), publishTime: ns(t),
                            data: c.serialize(message) });
}
const counts = {};
const count = (topic) => { counts[topic] = (counts[topic] ?? 0) + 1; };

if (format === "ilm") {
  const idl = readFileSync(path.join(source, "idl/ilm_msgs.idl"), "utf8");
  const definitions = parseIDL(idl);
  for (const [topic, type] of [["detections", "Detections"], ["odometry", "Odometry"], ["sim/ground_truth", "GroundTruth"]]) {
    const w = new IdlWriter(`ilm::msg::${type}`, definitions);
    await channel(topic, `ilm::msg::${type}`, "omgidl", idl, (m) => w.writeMessage(m));
  }
  const types = { L: 0, T: 1, X: 2, goalpost: 3 };  // enum LandmarkType
  let frameId = 0;
  for (const r of records) {
    if (r.odometry) {
      await write("odometry", r.t, { robot_id: robotId, stamp: stamp(r.t), ...r.odometry });
      count("odometry");
    } else if (r.landmarks) {
      if (r.ground_truth) {  // before the frame, as ilm-sim writes it
        await write("sim/ground_truth", r.t, { robot_id: robotId, stamp: stamp(r.t), pose: r.ground_truth });
        count("sim/ground_truth");
      }
      await write("detections", r.t, {
        robot_id: robotId, stamp: stamp(r.t), frame_id: BigInt(++frameId),
        items: r.landmarks.map((l) => ({ type: types[l.type], x: l.x, y: l.y, confidence: l.confidence ?? 1,
                                         covariance: [0, 0, 0, 0] })),
      });
      count("detections");
    }
  }
} else if (format === "ros2") {
  const types = { markings: "soccer_vision_3d_msgs/MarkingArray", posts: "soccer_vision_3d_msgs/GoalpostArray",
                  odometry: "nav_msgs/Odometry" };
  for (const [topic, type] of [["/vision/markings", types.markings], ["/vision/goalposts", types.posts],
                               ["/odometry", types.odometry]]) {
    const text = ros2msgSchema(type);
    const w = new RosWriter(parseMsg(text, { ros2: true }));
    const [pkg, name] = type.split("/");
    await channel(topic, `${pkg}/msg/${name}`, "ros2msg", text, (m) => w.writeMessage(m));
  }
  const rays = { L: 2, T: 3, X: 4 };
  const zero3 = { x: 0, y: 0, z: 0 };
  const identity = { x: 0, y: 0, z: 0, w: 1 };
  for (const r of records) {
    if (r.odometry) {
      await write("/odometry", r.t, {
        header: { stamp: stamp(r.t), frame_id: "odom" }, child_frame_id: "base_footprint",
        pose: { pose: { position: zero3, orientation: identity }, covariance: new Float64Array(36) },
        twist: { twist: { linear: { x: r.odometry.v_forward, y: r.odometry.v_side, z: 0 },
                          angular: { x: 0, y: 0, z: r.odometry.yaw_rate } },
                 covariance: new Float64Array(36) },
      });
      count("/odometry");
    } else if (r.landmarks) {
      const header = { stamp: stamp(r.t), frame_id: "base_footprint" };
      const confidence = (l) => ({ confidence: l.confidence ?? -1 });
      const intersections = r.landmarks.filter((l) => l.type in rays).map((l) => {
        // The rays: unit directions of the lines that meet there (their bearing is no landmark
        // property of ours; spread evenly).
        const n = rays[l.type];
        return { center: { x: l.x, y: l.y, z: 0 }, num_rays: n, confidence: confidence(l),
                 rays: Array.from({ length: n }, (_, k) => ({ x: Math.cos((2 * Math.PI * k) / n),
                                                              y: Math.sin((2 * Math.PI * k) / n), z: 0 })) };
      });
      await write("/vision/markings", r.t, { header, ellipses: [], intersections, segments: [] });
      count("/vision/markings");
      const posts = r.landmarks.filter((l) => l.type === "goalpost").map((l) => ({
        bb: { center: { position: { x: l.x, y: l.y, z: 0.55 }, orientation: identity },
              size: { x: 0.12, y: 0.12, z: 1.1 } },
        attributes: { side: 0, team: 0 }, confidence: confidence(l),
      }));
      if (posts.length) {
        await write("/vision/goalposts", r.t, { header, posts });
        count("/vision/goalposts");
      }
    }
  }
} else {
  throw new Error(`--format ${format}: ilm or ros2`);
}
await writer.end();
await handle.close();
console.log(JSON.stringify({ format, compression, messages: counts }));
