// Reads an MCAP file with Foxglove's reader (@mcap/core, indexed and
// streamed), decodes every message of every channel with Foxglove's ROS 2
// definitions and prints a JSON summary of what it found; exits 1 on the
// first thing that does not read or decode.
//   node check_mcap.mjs FILE.mcap
import { readFile } from "node:fs/promises";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { decompress } from "fzstd";
import { decode, schemaDifferences, stampOf, summarize } from "./decoders.mjs";

const decompressHandlers = { zstd: (data, size) => decompress(data, new Uint8Array(Number(size))) };

// The header stamp of a message that has one, in seconds.
function headerStamp(message) {
  if (message.header) return stampOf(message.header.stamp);
  if (message.transforms?.length) return stampOf(message.transforms[0].header.stamp);
  if (message.clock) return stampOf(message.clock);
  return null;
}

async function main() {
  const path = process.argv[2];
  const bytes = await readFile(path);
  const readable = {
    size: async () => BigInt(bytes.length),
    read: async (offset, size) => bytes.subarray(Number(offset), Number(offset + size)),
  };
  const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
  const topics = {};
  const schemaProblems = [];
  for (const channel of reader.channelsById.values()) {
    const schema = reader.schemasById.get(channel.schemaId);
    if (channel.messageEncoding !== "cdr" || schema.encoding !== "ros2msg") {
      throw new Error(`${channel.topic}: encodings ${channel.messageEncoding}/${schema.encoding}`);
    }
    schemaProblems.push(...schemaDifferences(schema.name, new TextDecoder().decode(schema.data)));
    topics[channel.topic] = { type: schema.name, count: 0 };
  }
  let stampMismatches = 0;
  let ordered = true;
  let previous = -1n;
  for await (const record of reader.readMessages()) {
    const channel = reader.channelsById.get(record.channelId);
    const type = reader.schemasById.get(channel.schemaId).name;
    const message = decode(type, record.data);
    const topic = topics[channel.topic];
    topic.count++;
    const time_s = Number(record.logTime) * 1e-9;
    topic.first_s ??= time_s;
    topic.last_s = time_s;
    const stamp = headerStamp(message);
    if (stamp !== null && Math.abs(stamp - time_s) > 1e-6) stampMismatches++;
    if (record.logTime < previous) ordered = false;
    previous = record.logTime;
    topic.first ??= summarize(type, message);
    topic.last = summarize(type, message);
  }
  // The same file read front to back, as a live stream would be.
  const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
  stream.append(bytes);
  let streamed = 0;
  let footer = false;
  for (let record; (record = stream.nextRecord()); ) {
    if (record.type === "Message") streamed++;
    if (record.type === "Footer") footer = true;
  }
  const statistics = reader.statistics;
  console.log(JSON.stringify({
    profile: reader.header.profile, library: reader.header.library,
    messages: Number(statistics.messageCount), chunks: statistics.chunkCount,
    streamed, stream_done: stream.done() && footer, ordered, stamp_mismatches: stampMismatches,
    compression: [...new Set(reader.chunkIndexes.map((c) => c.compression))],
    schema_problems: schemaProblems, topics,
  }, null, 1));
}

main().catch((error) => {
  console.error(`check_mcap: ${error.message}`);
  process.exit(1);
});
