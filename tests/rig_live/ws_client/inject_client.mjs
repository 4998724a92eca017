// Calls the rig's rig.inject_fault service over the Foxglove WebSocket protocol
// with @foxglove/ws-protocol's FoxgloveClient (tests/rig_live):
//
//   node inject_client.mjs URL REQUEST_JSON...
//
// Waits for advertiseServices, then sends each REQUEST_JSON (a fault entry)
// as a Service Call Request with encoding json, one after the other, waiting
// for each answer. Prints one JSON summary on stdout: serverInfo, the services
// advertised, and per call {"request", "response"} (the response parsed) or
// {"request", "failure"} (serviceCallFailure's message). Exit code 0 when every
// call was answered, 1 otherwise (no such service, a timeout of 20 s).
import wsProtocol from "@foxglove/ws-protocol";  // CommonJS: no named exports under ESM
import WebSocket from "ws";

const { FoxgloveClient } = wsProtocol;
const [url, ...requests] = process.argv.slice(2);
if (!url || requests.length === 0) {
  console.error("usage: node inject_client.mjs URL REQUEST_JSON...");
  process.exit(2);
}

const summary = { serverInfo: null, services: [], calls: [], errors: [] };
const client = new FoxgloveClient({ ws: new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
const pending = new Map();  // callId -> resolve
const answer = (callId, result) => {
  const resolve = pending.get(callId);
  pending.delete(callId);
  resolve?.(result);
};
client.on("serverInfo", (info) => (summary.serverInfo = info));
client.on("serviceCallResponse", ({ callId, encoding, data }) =>
  answer(callId, { encoding, response: JSON.parse(new TextDecoder().decode(data)) }));
client.on("serviceCallFailure", ({ callId, message }) => answer(callId, { failure: message }));
client.on("error", (e) => summary.errors.push(String(e?.message ?? e)));

const finish = (code) => {
  process.stdout.write(JSON.stringify(summary) + "\n");
  client.close();
  process.exit(code);
};
setTimeout(() => {
  summary.errors.push("timeout");
  finish(1);
}, 20000);

client.on("advertiseServices", async (services) => {
  summary.services.push(...services);
  const service = services.find((s) => s.name === "rig.inject_fault");
  if (!service) {
    summary.errors.push("no rig.inject_fault service");
    return finish(1);
  }
  let callId = 0;
  for (const request of requests) {
    const id = ++callId;
    const result = await new Promise((resolve) => {
      pending.set(id, resolve);
      client.sendServiceCallRequest({ serviceId: service.id, callId: id, encoding: "json",
                                      data: new TextEncoder().encode(request) });
    });
    summary.calls.push({ request, ...result });
  }
  finish(0);
});
