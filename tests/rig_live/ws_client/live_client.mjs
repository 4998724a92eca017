// A Foxglove WebSocket client (@foxglove/ws-protocol's FoxgloveClient over the
// `ws` package, as Foxglove's own tooling uses them) for tests/rig_live:
//
//   node live_client.mjs URL OUT.jsonl TOPIC...
//
// Subscribes to every advertised channel whose topic is one of TOPIC (a TOPIC
// ending in '*' matches by prefix), writes each message it receives to
// OUT.jsonl as {"topic", "t_ns", "hex"} (the payload bytes, hex) and, when the
// server closes the connection, prints one JSON summary on stdout: serverInfo,
// the channels advertised, messages received per topic, the status messages.
// Exit code 0 after a close, 1 on a connection error or after 300 s.
import fs from "node:fs";
import wsProtocol from "@foxglove/ws-protocol";  // CommonJS: no named exports under ESM
import WebSocket from "ws";

const { FoxgloveClient } = wsProtocol;

const [url, outFile, ...topics] = process.argv.slice(2);
if (!url || !outFile || topics.length === 0) {
  console.error("usage: node live_client.mjs URL OUT.jsonl TOPIC...");
  process.exit(2);
}
const wanted = (topic) =>
  topics.some((t) => (t.endsWith("*") ? topic.startsWith(t.slice(0, -1)) : topic === t));

const out = fs.createWriteStream(outFile);
const summary = { serverInfo: null, channels: [], received: {}, statuses: [], errors: [] };
const topicOfSubscription = new Map();

const ws = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
const client = new FoxgloveClient({ ws });

client.on("serverInfo", (info) => {
  summary.serverInfo = info;
});
client.on("advertise", (channels) => {
  for (const c of channels) {
    summary.channels.push({
      id: c.id,
      topic: c.topic,
      encoding: c.encoding,
      schemaName: c.schemaName,
      schemaEncoding: c.schemaEncoding,
      schema: c.schema,
    });
    if (wanted(c.topic)) topicOfSubscription.set(client.subscribe(c.id), c.topic);
  }
});
client.on("message", ({ subscriptionId, timestamp, data }) => {
  const topic = topicOfSubscription.get(subscriptionId) ?? `?${subscriptionId}`;
  summary.received[topic] = (summary.received[topic] ?? 0) + 1;
  const bytes = Buffer.from(data.buffer, data.byteOffset, data.byteLength);
  out.write(JSON.stringify({ topic, t_ns: timestamp.toString(), hex: bytes.toString("hex") }) + "\n");
});
client.on("status", (status) => summary.statuses.push(status));
client.on("error", (error) => summary.errors.push(String(error?.message ?? error)));

const finish = (code) => {
  out.end(() => {
    process.stdout.write(JSON.stringify(summary) + "\n");
    process.exit(code);
  });
};
client.on("close", () => finish(summary.serverInfo ? 0 : 1));
setTimeout(() => {
  summary.errors.push("no close within 300 s");
  finish(1);
}, 300_000).unref();
