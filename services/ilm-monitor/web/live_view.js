// The monitor's live view (docs/web-view.md): draws the newest state the monitor pushes on
// /live, at most once per animation frame. Replaying a recording (ilm-monitor --replay), the
// states carry the player's position, and the controls send play, pause and seek requests back. Messages are kept newest-only: a page that falls
// behind skips states, it never queues them. window.ilmLive holds what was received and drawn,
// for tests and for a look from the browser's console.
"use strict";

const TYPE_COLOURS = { L: "#ffd54f", T: "#4fc3f7", X: "#f06292", goalpost: "#ffffff" };
const TRAIL_SECONDS = 15;

const live = (window.ilmLive = {
  field: null, state: null, messages: 0, states: 0, draws: 0, drawnTime: null,
  connected: false, trail: [], replay: null, send: null,
});

const canvas = document.getElementById("field");
const ctx = canvas.getContext("2d");
let scale = 1, dirty = false;

function toCanvas(x, y) {  // field metres (x right, y up, origin the centre spot) -> pixels
  return [canvas.width / 2 + x * scale, canvas.height / 2 - y * scale];
}

function fitField(d) {
  const margin = 1.0;  // [m] around the lines
  scale = Math.min(canvas.width / (d.field_length + 2 * margin), canvas.height / (d.field_width + 2 * margin));
}

function line(points, colour, width) {
  ctx.strokeStyle = colour; ctx.lineWidth = width; ctx.beginPath();
  points.forEach(([x, y], i) => { const [u, v] = toCanvas(x, y); i ? ctx.lineTo(u, v) : ctx.moveTo(u, v); });
  ctx.stroke();
}

function rect(x0, y0, x1, y1) { line([[x0, y0], [x1, y0], [x1, y1], [x0, y1], [x0, y0]], "#ffffff", 2); }

function drawField() {
  const d = live.field.dimensions, hl = d.field_length / 2, hw = d.field_width / 2;
  ctx.fillStyle = "#2e7d32"; ctx.fillRect(0, 0, canvas.width, canvas.height);
  rect(-hl, -hw, hl, hw);
  line([[0, -hw], [0, hw]], "#ffffff", 2);
  for (const side of [-1, 1]) {
    rect(side * hl, -d.goal_area_width / 2, side * (hl - d.goal_area_length), d.goal_area_width / 2);
    rect(side * hl, -d.penalty_area_width / 2, side * (hl - d.penalty_area_length), d.penalty_area_width / 2);
    const [mx, my] = toCanvas(side * (hl - d.penalty_mark_distance), 0);
    ctx.fillStyle = "#ffffff"; ctx.fillRect(mx - 2, my - 2, 4, 4);
    line([[side * hl, -d.goal_width / 2], [side * (hl + 0.6), -d.goal_width / 2],
          [side * (hl + 0.6), d.goal_width / 2], [side * hl, d.goal_width / 2]], "#cfd8dc", 3);
  }
  const [cx, cy] = toCanvas(0, 0);
  ctx.beginPath(); ctx.arc(cx, cy, (d.centre_circle_diameter / 2) * scale, 0, 2 * Math.PI); ctx.stroke();
  for (const l of live.field.landmarks) drawLandmark(l);
}

function drawLandmark(l) {
  const [u, v] = toCanvas(l.x, l.y), r = 6;
  ctx.strokeStyle = TYPE_COLOURS[l.type] || "#ffffff"; ctx.lineWidth = 2; ctx.beginPath();
  if (l.type === "L") ctx.rect(u - r, v - r, 2 * r, 2 * r);
  else if (l.type === "T") { ctx.moveTo(u, v - r); ctx.lineTo(u + r, v + r); ctx.lineTo(u - r, v + r); ctx.closePath(); }
  else if (l.type === "X") { ctx.moveTo(u - r, v - r); ctx.lineTo(u + r, v + r); ctx.moveTo(u + r, v - r); ctx.lineTo(u - r, v + r); }
  else ctx.arc(u, v, r, 0, 2 * Math.PI);
  ctx.stroke();
}

function drawPose(p, colour, size, hollow) {
  const [u, v] = toCanvas(p.x, p.y), c = Math.cos(p.theta), s = Math.sin(p.theta), r = size;
  ctx.beginPath();
  ctx.moveTo(u + 1.8 * r * c, v - 1.8 * r * s);
  ctx.lineTo(u - r * c + r * s, v + r * s + r * c);
  ctx.lineTo(u - r * c - r * s, v + r * s - r * c);
  ctx.closePath();
  ctx.lineWidth = 2; ctx.strokeStyle = colour; ctx.fillStyle = colour;
  hollow ? ctx.stroke() : ctx.fill();
}

function drawEllipse(p, cov) {  // 2-sigma of the position block (row-major 3 x 3)
  const a = cov[0], b = cov[1], c = cov[4];
  const t = (a + c) / 2, d = Math.sqrt(Math.max(0, ((a - c) / 2) ** 2 + b * b));
  const l1 = t + d, l2 = Math.max(0, t - d), angle = 0.5 * Math.atan2(2 * b, a - c);
  if (!(l1 >= 0)) return;
  const [u, v] = toCanvas(p.x, p.y);
  ctx.beginPath();
  ctx.ellipse(u, v, Math.max(2, 2 * Math.sqrt(l1) * scale), Math.max(2, 2 * Math.sqrt(l2) * scale), -angle, 0, 2 * Math.PI);
  ctx.strokeStyle = "#40c4ff"; ctx.lineWidth = 1.5; ctx.stroke();
}

function drawFrame(frame) {
  for (const d of frame.detections) {
    const [u, v] = toCanvas(d.x, d.y);
    if (d.matched) {
      line([[d.x, d.y], [d.matched.x, d.matched.y]], "rgba(255,255,255,0.8)", 1);
      ctx.fillStyle = TYPE_COLOURS[d.type] || "#fff"; ctx.beginPath(); ctx.arc(u, v, 3.5, 0, 2 * Math.PI); ctx.fill();
    } else {
      ctx.strokeStyle = "#ff5252"; ctx.lineWidth = 2; ctx.beginPath();
      ctx.moveTo(u - 5, v - 5); ctx.lineTo(u + 5, v + 5); ctx.moveTo(u + 5, v - 5); ctx.lineTo(u - 5, v + 5); ctx.stroke();
    }
  }
}

function draw() {
  requestAnimationFrame(draw);
  if (!dirty || !live.field) return;
  dirty = false;
  drawField();
  const state = live.state;
  if (state) {
    const now = state.time;
    live.trail = live.trail.filter((t) => now - t.time < TRAIL_SECONDS);
    live.trail.forEach((t, i) => {
      if (i === 0) return;
      const alpha = 1 - (now - t.time) / TRAIL_SECONDS;
      line([[live.trail[i - 1].x, live.trail[i - 1].y], [t.x, t.y]], `rgba(64,196,255,${alpha.toFixed(2)})`, 2);
    });
    for (const mate of state.teammates) drawPose(mate.pose, "#ea80fc", 7, !mate.localized);
    for (const r of state.robots) {
      if (r.frame && r.frame.detections) drawFrame(r.frame);
      if (r.truth) drawPose(r.truth, "#fafafa", 7, true);
      if (r.odometry) drawPose(r.odometry, "#ffab40", 6, true);
      if (r.pose) { drawEllipse(r.pose, r.covariance); drawPose(r.pose, r.localized ? "#40c4ff" : "#90a4ae", 8, false); }
    }
    live.draws += 1;
    live.drawnTime = now;
  }
}

function fixed(v, digits) { return typeof v === "number" ? v.toFixed(digits) : "-"; }

function showPanel(state) {
  const robots = document.getElementById("robots");
  robots.replaceChildren(...state.robots.map((r) => {
    const div = document.createElement("div");
    div.className = "robot"; div.dataset.robot = r.id;
    const sxy = r.covariance ? Math.sqrt((r.covariance[0] + r.covariance[4]) / 2) : null;
    const st = r.covariance ? Math.sqrt(r.covariance[8]) * 180 / Math.PI : null;
    const pose = r.pose ? `x ${fixed(r.pose.x, 2)} y ${fixed(r.pose.y, 2)} m, ${fixed(r.pose.theta * 180 / Math.PI, 1)} deg` : "no pose yet";
    const error = r.error ? `, error ${fixed(r.error.position, 2)} m ${fixed(r.error.heading_deg, 1)} deg` : "";
    div.textContent = "";
    const name = document.createElement("div");
    name.className = "name";
    name.textContent = `${r.id}: ${r.localized ? "localized" : "NOT localized"}${r.penalized ? ", penalized" : ""} (${r.solver || "-"})`;
    const detail = document.createElement("div");
    detail.textContent = `${pose}, sigma ${fixed(sxy, 2)} m ${fixed(st, 1)} deg${error}`;
    div.append(name, detail);
    return div;
  }));
  const table = document.getElementById("processes");
  table.replaceChildren(...state.processes.map((p) => {
    const tr = document.createElement("tr");
    const name = document.createElement("td"); name.textContent = p.name;
    const st = document.createElement("td");
    // Health comes once a second: one older than 3 s is a process that went silent (killed, hung).
    const silent = typeof p.age === "number" && p.age > 3;
    st.textContent = silent ? `silent ${p.age.toFixed(0)} s` : p.state;
    st.className = silent ? "error" : p.state;
    const detail = document.createElement("td"); detail.textContent = p.detail;
    tr.append(name, st, detail);
    return tr;
  }));
  const events = document.getElementById("events");
  events.replaceChildren(...state.events.slice().reverse().map((e) => {
    const li = document.createElement("li");
    li.textContent = `${new Date(e.time * 1000).toLocaleTimeString()} ${e.text}`;
    li.dataset.kind = e.kind;
    return li;
  }));
}

let dragging = false;  // the slider is in the user's hand: the states do not move it

function showReplay(replay) {
  const bar = document.getElementById("replay");
  bar.hidden = false;
  const slider = document.getElementById("slider");
  slider.min = replay.start; slider.max = replay.end;
  if (!dragging) slider.value = replay.time;
  document.getElementById("play").textContent = replay.playing ? "pause" : "play";
  document.getElementById("replay-time").textContent =
    `${(replay.time - replay.start).toFixed(1)} / ${(replay.end - replay.start).toFixed(1)} s`;
}

function setUpReplayControls() {
  const slider = document.getElementById("slider");
  slider.addEventListener("pointerdown", () => { dragging = true; });
  slider.addEventListener("pointerup", () => { dragging = false; });
  slider.addEventListener("input", () => live.send && live.send({ op: "seek", time: Number(slider.value) }));
  document.getElementById("play").addEventListener("click", () => {
    if (live.send && live.replay) live.send({ op: live.replay.playing ? "pause" : "play" });
  });
}

function connect() {
  const ws = new WebSocket(`ws://${location.host}/live`);
  const status = document.getElementById("connection");
  ws.onopen = () => {
    live.connected = true; status.textContent = "live"; status.className = "good";
    live.send = (request) => ws.send(JSON.stringify(request));
  };
  ws.onclose = () => {
    live.connected = false; status.textContent = "disconnected: retrying"; status.className = "bad";
    setTimeout(connect, 1000);
  };
  ws.onmessage = (event) => {
    const message = JSON.parse(event.data);
    live.messages += 1;
    if (message.type === "field") { live.field = message; fitField(message.dimensions); dirty = true; return; }
    if (message.type !== "state") return;
    live.states += 1;
    // A replay sought backwards: the trail of the later part goes.
    if (live.state && message.time < live.state.time - 0.5) live.trail = [];
    live.state = message;  // newest only: a state not yet drawn is replaced, not queued
    if (message.replay) {
      live.replay = message.replay;
      status.textContent = "replay"; status.className = "good";
      showReplay(message.replay);
    }
    for (const r of message.robots)
      if (r.pose && r.localized) live.trail.push({ time: message.time, x: r.pose.x, y: r.pose.y });
    showPanel(message);
    dirty = true;
  };
}

setUpReplayControls();
connect();
requestAnimationFrame(draw);
