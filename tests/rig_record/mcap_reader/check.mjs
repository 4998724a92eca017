// Reads an MCAP file with the independent @mcap/core reader and prints what it
// found as one JSON object on stdout, for tests/rig_record/mcap_core_test.cpp.
//
//   node check.mjs indexed FILE [START_NS END_NS]   McapIndexedReader: summary, then
//                                                   readMessages() (optionally a time window)
//   node check.mjs stream FILE                      McapStreamReader: records until EOF
//
// The indexed mode also checks every message against its channel's JSON schema
// (the subset the rig's schemas use: type, enum, properties, required,
// additionalProperties, items, minItems, maxItems), written here independently
// of the C++ side: "schemaViolations" counts the messages that do not conform.
//
// Exits 1 with {"error": ...} if the reader throws.
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { crc32 } from "@foxglove/crc";
import { open, readFile } from "node:fs/promises";

const [mode, path, startNs, endNs] = process.argv.slice(2);

function typeIs(v, t) {
  switch (t) {
    case "object":
      return v !== null && typeof v === "object" && !Array.isArray(v);
    case "array":
      return Array.isArray(v);
    case "string":
      return typeof v === "string";
    case "boolean":
      return typeof v === "boolean";
    case "integer":
      return Number.isInteger(v);
    case "number":
      return typeof v === "number";
    case "null":
      return v === null;
    default:
      return false;
  }
}

// Problems of value `v` against `schema`, appended to `out` as "path: what".
function validate(schema, v, path, out) {
  if (schema.type !== undefined) {
    const types = Array.isArray(schema.type) ? schema.type : [schema.type];
    if (!types.some((t) => typeIs(v, t))) {
      out.push(`${path}: expected ${types.join("|")}, got ${JSON.stringify(v)}`);
      return;
    }
  }
  if (schema.enum && !schema.enum.some((e) => e === v)) out.push(`${path}: ${v} not in enum`);
  if (typeIs(v, "object")) {
    const props = schema.properties ?? {};
    for (const r of schema.required ?? []) if (!(r in v)) out.push(`${path}: missing ${r}`);
    for (const [k, child] of Object.entries(v)) {
      if (k in props) validate(props[k], child, `${path}.${k}`, out);
      else if (schema.additionalProperties === false) out.push(`${path}: unexpected ${k}`);
      else if (typeof schema.additionalProperties === "object")
        validate(schema.additionalProperties, child, `${path}.${k}`, out);
    }
  }
  if (Array.isArray(v)) {
    if (schema.minItems !== undefined && v.length < schema.minItems) out.push(`${path}: too few`);
    if (schema.maxItems !== undefined && v.length > schema.maxItems) out.push(`${path}: too many`);
    if (schema.items) v.forEach((x, i) => validate(schema.items, x, `${path}[${i}]`, out));
  }
}

function countsByTopic(counts, channels) {
  const out = {};
  for (const [id, n] of counts) out[channels.get(id)?.topic ?? `?${id}`] = n;
  return out;
}

async function readIndexed() {
  const handle = await open(path, "r");
  const readable = {
    size: async () => BigInt((await handle.stat()).size),
    read: async (offset, size) => {
      const buf = Buffer.alloc(Number(size));
      await handle.read(buf, 0, Number(size), Number(offset));
      return new Uint8Array(buf.buffer, buf.byteOffset, buf.byteLength);
    },
  };
  const reader = await McapIndexedReader.Initialize({ readable });
  const counts = new Map();
  const schemas = new Map();
  for (const [id, c] of reader.channelsById) {
    const schema = reader.schemasById.get(c.schemaId);
    if (schema?.encoding === "jsonschema")
      schemas.set(id, JSON.parse(new TextDecoder().decode(schema.data)));
  }
  let schemaViolations = 0;
  const firstViolations = [];
  let parsedJson = 0;
  let lastLogTime = -1n;
  let ordered = true;
  const args = startNs ? { startTime: BigInt(startNs), endTime: BigInt(endNs) } : {};
  for await (const m of reader.readMessages(args)) {
    counts.set(m.channelId, (counts.get(m.channelId) ?? 0) + 1);
    const value = JSON.parse(new TextDecoder().decode(m.data));
    ++parsedJson;
    if (schemas.has(m.channelId)) {
      const problems = [];
      validate(schemas.get(m.channelId), value, "$", problems);
      if (problems.length > 0) {
        ++schemaViolations;
        if (firstViolations.length < 5)
          firstViolations.push(`${reader.channelsById.get(m.channelId).topic}: ${problems[0]}`);
      }
    }
    if (m.logTime < lastLogTime) ordered = false;
    lastLogTime = m.logTime;
  }
  const whole = await readFile(path);
  const s = reader.statistics;
  const result = {
    mode,
    header: reader.header,
    channels: [...reader.channelsById.values()].map((c) => ({
      id: c.id,
      topic: c.topic,
      messageEncoding: c.messageEncoding,
      schemaName: reader.schemasById.get(c.schemaId)?.name,
      schemaEncoding: reader.schemasById.get(c.schemaId)?.encoding,
    })),
    statistics: s && {
      messageCount: Number(s.messageCount),
      chunkCount: s.chunkCount,
      channelCount: s.channelCount,
      messageStartTime: s.messageStartTime.toString(),
      messageEndTime: s.messageEndTime.toString(),
      channelMessageCounts: countsByTopic(
        new Map([...s.channelMessageCounts].map(([k, v]) => [k, Number(v)])),
        reader.channelsById,
      ),
    },
    chunkIndexCount: reader.chunkIndexes.length,
    summaryOffsetOpcodes: [...reader.summaryOffsetsByOpcode.keys()].sort((a, b) => a - b),
    countsByTopic: countsByTopic(counts, reader.channelsById),
    parsedJson,
    schemaViolations,
    firstViolations,
    orderedByLogTime: ordered,
    dataSectionCrc: reader.dataSectionCrc ?? 0,
    computedDataSectionCrc: crc32(whole.subarray(0, Number(reader.dataEndOffset))),
  };
  await handle.close();
  return result;
}

async function readStream() {
  const reader = new McapStreamReader();
  reader.append(new Uint8Array(await readFile(path)));
  const channels = new Map();
  const counts = new Map();
  let lastLogTime = "0";
  for (let r; (r = reader.nextRecord()); ) {
    if (r.type === "Channel") channels.set(r.id, r);
    if (r.type === "Message") {
      counts.set(r.channelId, (counts.get(r.channelId) ?? 0) + 1);
      lastLogTime = r.logTime.toString();
    }
  }
  return {
    mode,
    done: reader.done(),
    bytesRemaining: reader.bytesRemaining(),
    countsByTopic: countsByTopic(counts, channels),
    lastLogTime,
  };
}

try {
  const result = mode === "stream" ? await readStream() : await readIndexed();
  process.stdout.write(JSON.stringify(result) + "\n");
} catch (e) {
  process.stdout.write(JSON.stringify({ error: String(e?.message ?? e) }) + "\n");
  process.exit(1);
}
