// Checks the Foxglove channels of a rig recording against what nobody here
// wrote: every message whose schema is one of Foxglove's well-known names is
// validated (Ajv) against the JSON schema Foxglove publishes for it in
// @foxglove/schemas, the MCAP is read with @mcap/core, and the 3D scene is
// checked for consistency with the rig's own truth channels:
//
//   node foxglove_check.mjs FILE
//
// prints one JSON object: messages per Foxglove topic, the first violations,
// how many /tf transforms of a MAV body or the platform were compared with the
// truth message of the same time and how many disagreed (> 1e-9), the frames
// seen, and for camera images how many decode as JPEG (SOI and EOI markers).
// Exits 1 with {"error": ...} if reading throws.
import { McapIndexedReader } from "@mcap/core";
import Ajv from "ajv";
import { createRequire } from "node:module";
import { open } from "node:fs/promises";

// The package is CommonJS without an exports map: its JSON schemas by name.
const foxgloveSchemas = createRequire(import.meta.url)("@foxglove/schemas/dist/jsonschema/index.js");

const [path] = process.argv.slice(2);

async function main() {
  const handle = await open(path, "r");
  const reader = await McapIndexedReader.Initialize({
    readable: {
      size: async () => BigInt((await handle.stat()).size),
      read: async (offset, size) => {
        const buf = Buffer.alloc(Number(size));
        await handle.read(buf, 0, Number(size), Number(offset));
        return new Uint8Array(buf.buffer, buf.byteOffset, buf.byteLength);
      },
    },
  });
  const ajv = new Ajv({ strict: false, allErrors: true });
  const validators = new Map(); // channel id -> validate function (Foxglove channels only)
  const topics = new Map();
  for (const [id, channel] of reader.channelsById) {
    topics.set(id, channel.topic);
    const schema = reader.schemasById.get(channel.schemaId);
    if (!schema || !schema.name.startsWith("foxglove.")) continue;
    const published = foxgloveSchemas[schema.name.slice("foxglove.".length)];
    if (!published) throw new Error(`no published schema for ${schema.name}`);
    validators.set(id, ajv.compile(published));
  }

  const out = {
    messages: {},
    violations: [],
    violationCount: 0,
    tfCompared: 0,
    tfMismatches: 0,
    frames: [],
    images: 0,
    jpeg: 0,
    sceneEntities: [],
    logMessages: [],
  };
  const frames = new Set();
  const truth = new Map(); // "child@logTime" -> {p, q} from the rig's own channels
  const transforms = []; // {key, p, q} from /tf
  const decoder = new TextDecoder();
  for await (const m of reader.readMessages()) {
    const topic = topics.get(m.channelId);
    const text = decoder.decode(m.data);
    if (topic.startsWith("/truth/")) {
      const j = JSON.parse(text);
      const child = topic.slice("/truth/".length);
      truth.set(`${child}@${m.logTime}`, { p: j.p_world_m, q: j.q_world_body, heading: j.heading_rad });
      continue;
    }
    const validate = validators.get(m.channelId);
    if (!validate) continue;
    out.messages[topic] = (out.messages[topic] ?? 0) + 1;
    const j = JSON.parse(text);
    if (!validate(j)) {
      out.violationCount += 1;
      if (out.violations.length < 10) out.violations.push({ topic, errors: validate.errors.slice(0, 3) });
    }
    if (topic === "/tf") {
      for (const t of j.transforms ?? []) {
        frames.add(`${t.parent_frame_id}->${t.child_frame_id}`);
        if (t.parent_frame_id === "field") transforms.push({ key: `${t.child_frame_id}@${m.logTime}`, t });
      }
    } else if (topic === "/scene") {
      for (const e of j.entities ?? []) out.sceneEntities.push(`${e.frame_id}:${e.id}`);
    } else if (topic === "/log") {
      if (out.logMessages.length < 200) out.logMessages.push(`${j.name}: ${j.message}`);
    } else if (topic.startsWith("/cameras/")) {
      out.images += 1;
      const bytes = Buffer.from(j.data, "base64");
      const n = bytes.length;
      if (n > 4 && bytes[0] === 0xff && bytes[1] === 0xd8 && bytes[n - 2] === 0xff && bytes[n - 1] === 0xd9)
        out.jpeg += 1;
    }
  }
  // The MAV's transform is the truth channel's pose; the platform's is its top
  // centre turned by the heading about z.
  const close = (a, b) => Math.abs(a - b) <= 1e-9;
  for (const { key, t } of transforms) {
    const s = truth.get(key);
    if (!s) continue;
    out.tfCompared += 1;
    const tr = t.translation;
    let same = close(tr.x, s.p.x) && close(tr.y, s.p.y) && close(tr.z, s.p.z);
    const q = s.q ?? { w: Math.cos(s.heading / 2), x: 0, y: 0, z: Math.sin(s.heading / 2) };
    const r = t.rotation;
    same = same && close(r.w, q.w) && close(r.x, q.x) && close(r.y, q.y) && close(r.z, q.z);
    if (!same) out.tfMismatches += 1;
  }
  out.frames = [...frames].sort();
  await handle.close();
  process.stdout.write(JSON.stringify(out) + "\n");
}

main().catch((e) => {
  process.stdout.write(JSON.stringify({ error: String(e?.stack ?? e) }) + "\n");
  process.exit(1);
});
