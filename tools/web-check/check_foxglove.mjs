// Connects to a Foxglove WebSocket server (the monitor's --foxglove) with Foxglove's own client,
// @foxglove/ws-protocol over the `ws` package, subscribes to every channel it advertises, and
// prints as JSON what it received: the server's info, the channels, and per topic the number of
// messages, the last one decoded (JSON encoding) with its log time, and the status messages (it
// also sends three malformed requests, which the server must answer with one each).
//   node tools/web-check/check_foxglove.mjs ws://127.0.0.1:8765 [--seconds S]
import wsProtocol from "@foxglove/ws-protocol";
import { WebSocket } from "ws";

const { FoxgloveClient } = wsProtocol;

const args = process.argv.slice(2);
const url = args[0];
const i = args.indexOf("--seconds");
const seconds = i >= 0 ? Number(args[i + 1]) : 3;
if (!url) {
  console.error("usage: check_foxglove.mjs ws://HOST:PORT [--seconds S]");
  process.exit(2);
}

const result = { serverInfo: null, channels: [], topics: {}, status: [], subprotocol: null };
const ws = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
const client = new FoxgloveClient({ ws });
const bySubscription = new Map();
const decoder = new TextDecoder();
const timeout = setTimeout(() => {
  console.error(`${url}: no advertise within 10 s`);
  process.exit(1);
}, 10000);
client.on("error", (e) => { console.error(`${url}: ${e.message ?? e}`); process.exit(1); });
client.on("serverInfo", (info) => { result.serverInfo = info; });
client.on("status", (s) => result.status.push(s));
client.on("advertise", (channels) => {
  clearTimeout(timeout);
  result.channels.push(...channels);
  for (const c of channels) bySubscription.set(client.subscribe(c.id), c);
  // Malformed requests, each to be answered with a status message, the connection going on: a
  // channel that does not exist, text that is not JSON, a subscription id already in use.
  client.subscribe(999999);
  ws.send("not json");
  ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 0, channelId: channels[0].id }] }));
  setTimeout(() => { client.close(); console.log(JSON.stringify(result)); }, seconds * 1000);
});
client.on("message", ({ subscriptionId, timestamp, data }) => {
  const channel = bySubscription.get(subscriptionId);
  if (!channel) return;
  const topic = (result.topics[channel.topic] ??= { count: 0, last: null, log_time_ns: null });
  topic.count += 1;
  topic.last = JSON.parse(decoder.decode(data));
  topic.log_time_ns = timestamp.toString();
});
