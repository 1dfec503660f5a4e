// Decodes the raw CDR samples `dds_probe ros2` took from the ROS 2 view's
// topics with Foxglove's ROS 2 definitions and CDR deserializer, and prints
// a JSON summary per topic (count, type, first and last sample); exits 1 on
// the first sample that does not decode or has bytes left over.
//   node decode_samples.mjs DIR
import { readFileSync } from "node:fs";
import { decode, summarize } from "./decoders.mjs";

// "nav_msgs::msg::dds_::OccupancyGrid_" -> "nav_msgs/msg/OccupancyGrid"
const rosType = (ddsType) => ddsType.replace("::dds_::", "::").replaceAll("::", "/").replace(/_$/, "");

try {
  const directory = process.argv[2];
  const index = JSON.parse(readFileSync(`${directory}/index.json`, "utf8"));
  const out = {};
  for (const [topic, entry] of Object.entries(index)) {
    const type = rosType(entry.type);
    const summary = { type, count: entry.count };
    if (entry.count > 0) {
      for (const which of ["first", "last"]) {
        const bytes = readFileSync(`${directory}/${entry.file}.${which}.cdr`);
        summary[which] = summarize(type, decode(type, bytes));
        summary[`${which}_bytes`] = bytes.length;
      }
    }
    out[topic] = summary;
  }
  console.log(JSON.stringify(out, null, 1));
} catch (error) {
  console.error(`decode_samples: ${error.message}`);
  process.exit(1);
}
