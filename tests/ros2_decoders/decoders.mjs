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
