// An outside reader of our MCAP files (tests only; tests/unit/test_mcap_writer.cpp runs it):
// @mcap/core reads the file twice, as a stream (every record in order, every CRC checked: chunks,
// data section, summary) and through the summary's indexes (schemas, channels, statistics, chunk
// indexes, message indexes). It prints one JSON object: what each way saw, so the test compares
// it with what it wrote. Exit 1 with the reader's error on a malformed file.
//   node check_mcap.mjs FILE.mcap
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { open, readFile } from "node:fs/promises";

const path = process.argv[2];
const hex = (bytes) => Buffer.from(bytes).toString("hex");

async function streamed() {
  const reader = new McapStreamReader({ validateCrcs: true });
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
    const reader = await McapIndexedReader.Initialize({ readable });
    const channels = [...reader.channelsById.values()].map((c) => ({
      id: c.id, topic: c.topic, messageEncoding: c.messageEncoding, metadata: Object.fromEntries(c.metadata),
      schema: reader.schemasById.get(c.schemaId)?.name, schemaEncoding: reader.schemasById.get(c.schemaId)?.encoding,
    }));
    const messages = [];
    for await (const m of reader.readMessages({ validateCrcs: true }))
      messages.push({ channel: m.channelId, sequence: m.sequence, logTime: m.logTime.toString(), data: hex(m.data) });
    const s = reader.statistics;
    return {
      header: reader.header, channels, messages, chunks: reader.chunkIndexes.length,
      statistics: s && { messageCount: s.messageCount.toString(), chunkCount: s.chunkCount,
                         channelCount: s.channelCount, schemaCount: s.schemaCount,
                         messageStartTime: s.messageStartTime.toString(), messageEndTime: s.messageEndTime.toString() },
    };
  } finally {
    await handle.close();
  }
}

try {
  console.log(JSON.stringify({ stream: await streamed(), indexed: await indexed() }));
} catch (error) {
  console.error(`${path}: ${error.message}`);
  process.exit(1);
}
