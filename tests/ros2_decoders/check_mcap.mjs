// Reads an MCAP file with Foxglove's reader (@mcap/core, indexed and
// streamed), decodes every message of every channel with Foxglove's ROS 2
// definitions and prints a JSON summary of what it found; exits 1 on the
// first thing that does not read or decode.
//   node check_mcap.mjs FILE.mcap
import { readFile } from "node:fs/promises";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { decompress } from "fzstd";
import { decode, schemaDifferences } from "./decoders.mjs";

const decompressHandlers = { zstd: (data, size) => decompress(data, new Uint8Array(Number(size))) };

const yawOf = (q) => Math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z));
const stampOf = (stamp) => stamp.sec + stamp.nanosec * 1e-9;

function summarize(type, message) {
  switch (type) {
    case "nav_msgs/msg/OccupancyGrid": {
      const counts = { free: 0, occupied: 0, unknown: 0, other: 0 };
      for (const value of message.data) {
        if (value === 0) counts.free++;
        else if (value === 100) counts.occupied++;
        else if (value === -1) counts.unknown++;
        else counts.other++;
      }
      const { info } = message;
      return { frame: message.header.frame_id, width: info.width, height: info.height, resolution: info.resolution,
               origin: [info.origin.position.x, info.origin.position.y], cells: message.data.length, ...counts };
    }
    case "sensor_msgs/msg/LaserScan": {
      const finite = Array.from(message.ranges).filter(Number.isFinite);
      return { frame: message.header.frame_id, beams: message.ranges.length, angle_min: message.angle_min,
               angle_increment: message.angle_increment, range_max: message.range_max, returns: finite.length,
               max_return: finite.length ? Math.max(...finite) : null };
    }
    case "tf2_msgs/msg/TFMessage":
      return { transforms: message.transforms.map((t) => ({ parent: t.header.frame_id, child: t.child_frame_id,
               x: t.transform.translation.x, y: t.transform.translation.y, yaw: yawOf(t.transform.rotation) })) };
    case "rosgraph_msgs/msg/Clock":
      return { clock_s: stampOf(message.clock) };
    case "geometry_msgs/msg/PoseStamped":
      return { frame: message.header.frame_id, x: message.pose.position.x, y: message.pose.position.y,
               yaw: yawOf(message.pose.orientation) };
    case "nav_msgs/msg/Path":
      return { frame: message.header.frame_id, poses: message.poses.length,
               end: message.poses.length ? [message.poses.at(-1).pose.position.x, message.poses.at(-1).pose.position.y] : null };
    case "visualization_msgs/msg/MarkerArray":
      return { markers: message.markers.map((m) => ({ ns: m.ns, type: m.type, frame: m.header.frame_id,
               points: m.points.length, color: [m.color.r, m.color.g, m.color.b] })) };
    default:
      throw new Error(`unexpected type ${type}`);
  }
}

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
