// An outside reader of our MCAP files (tests only; tests/unit/test_mcap_writer.cpp runs it):
// @mcap/core reads the file twice, as a stream (every record in order, every CRC checked: chunks,
// data section, summary) and through the summary's indexes (schemas, channels, statistics, chunk
// indexes, message indexes). It prints one JSON object: what each way saw, so the test compares
// it with what it wrote. Exit 1 with the reader's error on a malformed file.
// With --decode, every message of an "omgidl" channel is also decoded by Foxglove's own IDL
// parser and CDR reader (@foxglove/omgidl-parser, @foxglove/omgidl-serialization), and every one of
// a "ros2msg" channel by Foxglove's .msg parser and ROS 2 CDR reader (@foxglove/rosmsg,
// @foxglove/rosmsg2-serialization), from the schema text stored in the file, and printed as
// "decoded": [{topic, logTime, value}] (64-bit integers as strings). zstd and lz4 chunks are decompressed.
//   node check_mcap.mjs FILE.mcap [--decode]
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";
import { parse as parseMsg } from "@foxglove/rosmsg";
import { MessageReader as RosReader } from "@foxglove/rosmsg2-serialization";
import * as zstd from "@foxglove/wasm-zstd";
import lz4 from "lz4js";
import { open, readFile } from "node:fs/promises";

const path = process.argv[2];
const decode = process.argv.includes("--decode");
const hex = (bytes) => Buffer.from(bytes).toString("hex");
// Chunks other writers compress (our writer does not).
await zstd.isLoaded;
const decompressHandlers = {
  zstd: (data, size) => zstd.decompress(data, Number(size)),
  lz4: (data, size) => lz4.decompress(data, Number(size)),
};

async function streamed() {
  const reader = new McapStreamReader({ validateCrcs: true, decompressHandlers });
  reader.append(await readFile(path));
  const out = { messages: [], opcodes: {} };
  for (let record; (record = reader.nextRecord()); ) {
    out.opcodes[record.type] = (out.opcodes[record.type] ?? 0) + 1;
    if (record.type === "Message")
      out.messages.push({ channel: record.channelId, sequence: record.sequence,
                          logTime: record.logTime.toString(), data: hex(record.data) });
  }
  if (!reader.done()) throw new Error("the stream reader did not reach the end magic");
  return out;
}

async function indexed() {
  const handle = await open(path, "r");
  const size = BigInt((await handle.stat()).size);
  const readable = {
    size: async () => size,
    read: async (offset, length) => {
      const buffer = new Uint8Array(Number(length));
      await handle.read(buffer, 0, Number(length), Number(offset));
      return buffer;
    },
  };
  try {
    const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
    const channels = [...reader.channelsById.values()].map((c) => ({
      id: c.id, topic: c.topic, messageEncoding: c.messageEncoding, metadata: Object.fromEntries(c.metadata),
      schema: reader.schemasById.get(c.schemaId)?.name, schemaEncoding: reader.schemasById.get(c.schemaId)?.encoding,
    }));
    const messages = [], decoded = [];
    const decoders = new Map();  // channel id -> MessageReader, from the schema text in the file
    for (const c of reader.channelsById.values()) {
      const schema = reader.schemasById.get(c.schemaId);
      if (decode && schema?.encoding === "omgidl" && c.messageEncoding === "cdr")
        decoders.set(c.id, new MessageReader(schema.name, parseIDL(new TextDecoder().decode(schema.data))));
      // ROS 2 channels (profile ros2): Foxglove's .msg parser and ROS 2 CDR reader.
      if (decode && schema?.encoding === "ros2msg" && c.messageEncoding === "cdr")
        decoders.set(c.id, new RosReader(parseMsg(new TextDecoder().decode(schema.data), { ros2: true })));
    }
    for await (const m of reader.readMessages({ validateCrcs: true })) {
      if (decode) {
        const decoder = decoders.get(m.channelId);
        if (decoder)
          decoded.push({ topic: reader.channelsById.get(m.channelId).topic, logTime: m.logTime.toString(),
                         value: decoder.readMessage(m.data) });
        continue;  // the decoded values stand for the bytes
      }
      messages.push({ channel: m.channelId, sequence: m.sequence, logTime: m.logTime.toString(), data: hex(m.data) });
    }
    const s = reader.statistics;
    return {
      header: reader.header, channels, messages, decoded, chunks: reader.chunkIndexes.length,
      statistics: s && { messageCount: s.messageCount.toString(), chunkCount: s.chunkCount,
                         channelCount: s.channelCount, schemaCount: s.schemaCount,
                         messageStartTime: s.messageStartTime.toString(), messageEndTime: s.messageEndTime.toString() },
    };
  } finally {
    await handle.close();
  }
}

try {
  const result = { stream: await streamed(), indexed: await indexed() };
  if (decode) result.stream.messages = [];  // the decoded values are what the caller wants
  // Fixed-size numeric arrays (a covariance) decode as typed arrays: printed as JSON arrays.
  console.log(JSON.stringify(result, (_, v) =>
    typeof v === "bigint" ? v.toString() : ArrayBuffer.isView(v) ? Array.from(v) : v));
} catch (error) {
  console.error(`${path}: ${error.message}`);
  process.exit(1);
}
