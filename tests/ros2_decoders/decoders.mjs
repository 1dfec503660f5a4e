// Decoders for the tests, none of them ours: Foxglove's ROS 2 message
// definitions (Humble), CDR deserializer and .msg parser.
import { ros2humble } from "@foxglove/rosmsg-msgs-common";
import { parse } from "@foxglove/rosmsg";
import { MessageReader } from "@foxglove/rosmsg2-serialization";

// "nav_msgs/msg/OccupancyGrid" -> "nav_msgs/OccupancyGrid"
export function shortName(type) {
  return type.replace("/msg/", "/");
}

// Foxglove's definition of `type` and every type it uses, root first.
export function definitionsOf(type) {
  const root = ros2humble[shortName(type)];
  if (!root) throw new Error(`no Foxglove ROS 2 definition for ${type}`);
  const out = [root];
  const seen = new Set([root.name]);
  for (let i = 0; i < out.length; ++i) {
    for (const field of out[i].definitions) {
      if (!field.isComplex || seen.has(field.type)) continue;
      const used = ros2humble[field.type];
      if (!used) throw new Error(`no Foxglove ROS 2 definition for ${field.type}, used by ${type}`);
      seen.add(field.type);
      out.push(used);
    }
  }
  return out;
}

const readers = new Map();
// Decodes a CDR sample of `type` with Foxglove's definitions.
export function decode(type, bytes) {
  if (!readers.has(type)) readers.set(type, new MessageReader(definitionsOf(type)));
  return readers.get(type).readMessage(bytes);
}

// Differences between a recorded "ros2msg" schema and Foxglove's definition
// of the same type: field names, types and array shapes, nested types too.
export function schemaDifferences(type, schemaText) {
  const fields = (definition) =>
    definition.definitions
      .filter((field) => !field.isConstant)
      .map((field) => `${field.type}${field.isArray ? `[${field.arrayLength ?? ""}]` : ""} ${field.name}`);
  const ours = new Map(parse(schemaText, { ros2: true }).map((d, i) => [i === 0 ? shortName(type) : d.name, fields(d)]));
  const differences = [];
  for (const definition of definitionsOf(type)) {
    const theirs = fields(definition);
    const mine = ours.get(definition.name);
    if (!mine) differences.push(`${type}: the schema lacks ${definition.name}`);
    else if (mine.join("; ") !== theirs.join("; ")) {
      differences.push(`${type}: ${definition.name} is {${mine.join("; ")}}, Foxglove's {${theirs.join("; ")}}`);
    }
  }
  return differences;
}

const yawOf = (q) => Math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z));
export const stampOf = (stamp) => stamp.sec + stamp.nanosec * 1e-9;

// What the tests check of a decoded message of `type`.
export function summarize(type, message) {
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

