// An outside writer of MCAP files (tests only; tests/unit/test_mcap_reader.cpp runs it): the MCAP
// project's own McapWriter (@mcap/core) writes the schemas, channels and messages a JSON file
// describes, its chunks compressed as asked: zstd (@foxglove/wasm-zstd), lz4 (an LZ4 frame, lz4js)
// or none; or no chunks at all. So ilm_mcap's reader is held to files it did not write itself.
//   node write_mcap.mjs SPEC.json OUT.mcap
// SPEC: {"compression": "zstd"|"lz4"|"", "chunkSize": N, "useChunks": true, "profile": "",
//        "schemas": [{"name", "encoding", "data"}],
//        "channels": [{"schema": index into schemas or -1, "topic", "messageEncoding", "metadata": {}}],
//        "messages": [{"channel": index into channels, "sequence", "logTime": "ns", "publishTime": "ns",
//                      "data": "hex"}]}
import { McapWriter } from "@mcap/core";
import * as zstd from "@foxglove/wasm-zstd";
import lz4 from "lz4js";
import { open, readFile } from "node:fs/promises";

const [specPath, outPath] = process.argv.slice(2);
const spec = JSON.parse(await readFile(specPath, "utf8"));
await zstd.isLoaded;

const compressors = {
  zstd: (data) => ({ compression: "zstd", compressedData: zstd.compress(data, 3) }),
  lz4: (data) => ({ compression: "lz4", compressedData: lz4.compress(data) }),
};
const handle = await open(outPath, "w");
let position = 0n;
const writable = {
  position: () => position,
  write: async (buffer) => {
    await handle.write(buffer);
    position += BigInt(buffer.byteLength);
  },
};
const writer = new McapWriter({
  writable,
  useChunks: spec.useChunks ?? true,
  chunkSize: spec.chunkSize ?? 1024 * 1024,
  compressChunk: compressors[spec.compression ?? ""],
});
await writer.start({ profile: spec.profile ?? "", library: "@mcap/core McapWriter (write_mcap.mjs)" });
const encoder = new TextEncoder();
const schemaIds = [];
for (const s of spec.schemas ?? [])
  schemaIds.push(await writer.registerSchema({ name: s.name, encoding: s.encoding, data: encoder.encode(s.data) }));
const channelIds = [];
for (const c of spec.channels)
  channelIds.push(await writer.registerChannel({
    schemaId: c.schema >= 0 ? schemaIds[c.schema] : 0, topic: c.topic, messageEncoding: c.messageEncoding,
    metadata: new Map(Object.entries(c.metadata ?? {})),
  }));
for (const m of spec.messages)
  await writer.addMessage({
    channelId: channelIds[m.channel], sequence: m.sequence, logTime: BigInt(m.logTime),
    publishTime: BigInt(m.publishTime), data: Buffer.from(m.data, "hex"),
  });
await writer.end();
await handle.close();
console.log(JSON.stringify({ schemaIds, channelIds }));
