// The live view's page (docs/live.md, "The page"): a Foxglove WebSocket client
// (subprotocol foxglove.websocket.v1) for the server that serves this file. It
// subscribes to /scene (the field's shapes), /tf (where each MAV and the
// platform are), /paths/<mav> and /log (mission states, fault events), and
// draws a top view of the field frame (x right, y up). window.hilrigView holds
// what it has seen, for the test that drives it in headless Chromium.
"use strict";

const view = {
  connected: false,
  messages: 0,
  channels: {},        // id -> advertised channel
  topicOf: {},         // subscription id -> topic
  lines: [],           // [{points: [[x, y]], color}] from /scene
  boxes: [],           // [{x, y, sx, sy, color, frame}] from /scene
  frames: {},          // child frame of "field" -> {x, y, z, t_s}
  trails: {},          // frame -> [[x, y]] from /tf
  paths: {},           // mav -> [[x, y]] from /paths/<mav>
  events: [],          // [{t_s, level, text}] from /log
  capabilities: null,  // the server's, from serverInfo
};
window.hilrigView = view;

const canvas = document.getElementById("top");
const statusLine = document.getElementById("status");
const eventList = document.getElementById("events");
const vehicleRows = document.querySelector("#vehicles tbody");
const kWantedTopics = (topic) =>
  topic === "/scene" || topic === "/tf" || topic === "/log" || topic.startsWith("/paths/");
const kMaxTrailPoints = 4000;

function setStatus(text, cls) {
  statusLine.textContent = text;
  statusLine.className = cls || "";
}

function colour(c, fallback) {
  if (!c) return fallback;
  const byte = (v) => Math.round(Math.max(0, Math.min(1, v)) * 255);
  return `rgba(${byte(c.r)}, ${byte(c.g)}, ${byte(c.b)}, ${c.a ?? 1})`;
}

function secondsOf(stamp) {
  return stamp ? stamp.sec + stamp.nsec * 1e-9 : 0;
}

// The scene: line loops and boxes of the field frame; frame-locked boxes of the
// MAVs and the platform are drawn at their transforms instead.
function onScene(update) {
  for (const entity of update.entities || []) {
    for (const line of entity.lines || []) {
      const o = line.pose ? line.pose.position : { x: 0, y: 0 };
      view.lines.push({
        points: line.points.map((p) => [p.x + o.x, p.y + o.y]),
        closed: line.type === 1,
        color: colour(line.color, "#999"),
      });
    }
    for (const cube of entity.cubes || []) {
      view.boxes.push({
        frame: entity.frame_id,
        x: cube.pose.position.x,
        y: cube.pose.position.y,
        sx: cube.size.x,
        sy: cube.size.y,
        color: colour(cube.color, "#36c"),
      });
    }
  }
}

function onTransforms(message, t_s) {
  for (const tf of message.transforms || []) {
    if (tf.parent_frame_id !== "field") continue;
    const p = tf.translation;
    view.frames[tf.child_frame_id] = { x: p.x, y: p.y, z: p.z, t_s };
    const trail = (view.trails[tf.child_frame_id] ||= []);
    const last = trail[trail.length - 1];
    if (!last || Math.hypot(last[0] - p.x, last[1] - p.y) > 0.05) trail.push([p.x, p.y]);
    if (trail.length > kMaxTrailPoints) trail.splice(0, trail.length - kMaxTrailPoints);
  }
}

function onPath(topic, message) {
  view.paths[topic.slice("/paths/".length)] = message.poses.map((q) => [q.position.x, q.position.y]);
}

const kLevels = { 1: "debug", 2: "info", 3: "warning", 4: "error", 5: "fatal" };

function onLog(message, t_s) {
  const level = kLevels[message.level] || "info";
  const text = `${message.name ? message.name + ": " : ""}${message.message}`;
  view.events.push({ t_s, level, text });
  const item = document.createElement("li");
  item.className = level;
  const time = document.createElement("span");
  time.className = "t";
  time.textContent = `${t_s.toFixed(1)} s `;
  item.append(time, text);
  eventList.append(item);
  item.scrollIntoView({ block: "nearest" });
}

function onMessage(topic, payload, t_s) {
  const message = JSON.parse(payload);
  if (topic === "/scene") onScene(message);
  else if (topic === "/tf") onTransforms(message, t_s);
  else if (topic === "/log") onLog(message, t_s);
  else if (topic.startsWith("/paths/")) onPath(topic, message);
  dirty = true;
}

// Binary Message Data: opcode 0x01, uint32 LE subscription id, uint64 LE timestamp [ns].
const decoder = new TextDecoder();
function onBinary(buffer) {
  const bytes = new DataView(buffer);
  if (bytes.byteLength < 13 || bytes.getUint8(0) !== 0x01) return;
  const topic = view.topicOf[bytes.getUint32(1, true)];
  if (!topic) return;
  const t_s = Number(bytes.getBigUint64(5, true)) * 1e-9;
  ++view.messages;
  onMessage(topic, decoder.decode(new Uint8Array(buffer, 13)), t_s);
}

function onText(socket, text) {
  const message = JSON.parse(text);
  if (message.op === "serverInfo") {
    setStatus(`connected to ${message.name}`, "connected");
    view.capabilities = message.capabilities;
    view.connected = true;
  } else if (message.op === "advertise") {
    const subscriptions = [];
    for (const channel of message.channels) {
      view.channels[channel.id] = channel;
      if (!kWantedTopics(channel.topic)) continue;
      const id = Object.keys(view.topicOf).length + 1;
      view.topicOf[id] = channel.topic;
      subscriptions.push({ id, channelId: channel.id });
    }
    if (subscriptions.length) socket.send(JSON.stringify({ op: "subscribe", subscriptions }));
  } else if (message.op === "status") {
    console.warn("server status:", message.message);
  }
}

function connect() {
  const socket = new WebSocket(`ws://${location.host}/`, ["foxglove.websocket.v1"]);
  socket.binaryType = "arraybuffer";
  socket.onmessage = (e) =>
    typeof e.data === "string" ? onText(socket, e.data) : onBinary(e.data);
  socket.onclose = () => {
    view.connected = false;
    setStatus("the run has ended (connection closed)", "closed");
  };
  socket.onerror = () => setStatus("cannot connect to the rig", "closed");
}

// --- drawing -----------------------------------------------------------------

let dirty = true;

function fieldBounds() {
  const xs = [], ys = [];
  for (const line of view.lines) for (const [x, y] of line.points) xs.push(x), ys.push(y);
  for (const f of Object.values(view.frames)) xs.push(f.x), ys.push(f.y);
  if (xs.length === 0) return { x0: -30, x1: 30, y0: -30, y1: 30 };
  const pad = 6;
  return { x0: Math.min(...xs) - pad, x1: Math.max(...xs) + pad,
           y0: Math.min(...ys) - pad, y1: Math.max(...ys) + pad };
}

function drawPolyline(ctx, toPixel, points, closed) {
  if (points.length < 2) return;
  ctx.beginPath();
  points.forEach(([x, y], i) => {
    const [u, v] = toPixel(x, y);
    i === 0 ? ctx.moveTo(u, v) : ctx.lineTo(u, v);
  });
  if (closed) ctx.closePath();
  ctx.stroke();
}

function draw() {
  requestAnimationFrame(draw);
  if (!dirty) return;
  dirty = false;
  const ratio = window.devicePixelRatio || 1;
  canvas.width = canvas.clientWidth * ratio;
  canvas.height = canvas.clientHeight * ratio;
  const ctx = canvas.getContext("2d");
  const b = fieldBounds();
  const scale = Math.min(canvas.width / (b.x1 - b.x0), canvas.height / (b.y1 - b.y0));
  const u0 = (canvas.width - scale * (b.x1 - b.x0)) / 2;
  const v0 = (canvas.height - scale * (b.y1 - b.y0)) / 2;
  const toPixel = (x, y) => [u0 + (x - b.x0) * scale, canvas.height - v0 - (y - b.y0) * scale];

  ctx.lineWidth = ratio;
  ctx.strokeStyle = "#eee";
  for (let x = Math.ceil(b.x0 / 10) * 10; x <= b.x1; x += 10)
    drawPolyline(ctx, toPixel, [[x, b.y0], [x, b.y1]], false);
  for (let y = Math.ceil(b.y0 / 10) * 10; y <= b.y1; y += 10)
    drawPolyline(ctx, toPixel, [[b.x0, y], [b.x1, y]], false);
  ctx.lineWidth = Math.max(1, 0.15 * scale);
  for (const line of view.lines) {
    ctx.strokeStyle = line.color;
    drawPolyline(ctx, toPixel, line.points, line.closed);
  }
  ctx.setLineDash([4 * ratio, 4 * ratio]);
  ctx.strokeStyle = "rgba(40, 90, 200, 0.8)";
  for (const path of Object.values(view.paths)) drawPolyline(ctx, toPixel, path, false);
  ctx.setLineDash([]);
  for (const [frame, trail] of Object.entries(view.trails)) {
    ctx.strokeStyle = frame === "landing_platform" ? "rgba(200, 80, 40, 0.35)"
                                                   : "rgba(40, 90, 200, 0.5)";
    drawPolyline(ctx, toPixel, trail, false);
  }
  // Frame-locked boxes at their frame's position; others where the scene put them.
  for (const box of view.boxes) {
    const at = view.frames[box.frame] || (box.frame === "field" ? { x: 0, y: 0 } : null);
    if (!at) continue;
    const [u, v] = toPixel(at.x + box.x, at.y + box.y);
    const w = Math.max(6 * ratio, box.sx * scale), h = Math.max(6 * ratio, box.sy * scale);
    ctx.fillStyle = box.color;
    ctx.fillRect(u - w / 2, v - h / 2, w, h);
  }
  ctx.fillStyle = "#222";
  ctx.font = `${12 * ratio}px system-ui, sans-serif`;
  for (const [frame, at] of Object.entries(view.frames)) {
    const [u, v] = toPixel(at.x, at.y);
    const nearRightEdge = u + ctx.measureText(frame).width + 12 * ratio > canvas.width;
    ctx.textAlign = nearRightEdge ? "right" : "left";
    ctx.fillText(frame, nearRightEdge ? u - 8 * ratio : u + 8 * ratio, v - 8 * ratio);
  }
  drawVehicleTable();
}

function drawVehicleTable() {
  vehicleRows.replaceChildren(
    ...Object.entries(view.frames).map(([frame, at]) => {
      const row = document.createElement("tr");
      for (const text of [frame, `x ${at.x.toFixed(1)} m`, `y ${at.y.toFixed(1)} m`,
                          `z ${at.z.toFixed(1)} m`, `${at.t_s.toFixed(1)} s`]) {
        const cell = document.createElement("td");
        cell.textContent = text;
        row.append(cell);
      }
      return row;
    }));
}

window.addEventListener("resize", () => (dirty = true));
connect();
requestAnimationFrame(draw);
