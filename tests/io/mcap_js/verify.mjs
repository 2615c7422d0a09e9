// Cross-check of fr-lio's MCAP writer with the reference TypeScript implementation:
// reads <file.mcap> with @mcap/core (McapIndexedReader and McapStreamReader, CRCs validated),
// decodes every message with @foxglove/rosmsg2-serialization using the file's own schema text,
// and compares the fields with <expected.json> written by tests/io/mcap/mcap_typed_test.cpp.
// Usage: node verify.mjs file.mcap expected.json   (prints OK and exits 0 on success)
import { readFileSync } from "node:fs";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { parse } from "@foxglove/rosmsg";
import { MessageReader } from "@foxglove/rosmsg2-serialization";
import { decompress as zstdDecompress } from "fzstd";
import lz4 from "lz4js";

const [mcapPath, expectedPath] = process.argv.slice(2);
if (!mcapPath || !expectedPath) {
  console.error("usage: node verify.mjs file.mcap expected.json");
  process.exit(2);
}
const bytes = new Uint8Array(readFileSync(mcapPath));
const expected = JSON.parse(readFileSync(expectedPath, "utf8"));
const failures = [];
const fail = (what) => {
  if (failures.length < 20) failures.push(what);
};

const decompressHandlers = {
  zstd: (buf, size) => {
    const out = zstdDecompress(buf);
    if (BigInt(out.length) !== size) throw new Error(`zstd size ${out.length} != ${size}`);
    return out;
  },
  lz4: (buf, size) => {
    const out = Uint8Array.from(lz4.decompress(buf));
    if (BigInt(out.length) !== size) throw new Error(`lz4 size ${out.length} != ${size}`);
    return out;
  },
};

const same = (a, b, path) => {
  if (typeof b === "number") {
    if (Number(a) !== b) fail(`${path}: got ${a}, want ${b}`);
  } else if (typeof b === "string") {
    if (String(a) !== b) fail(`${path}: got ${a}, want ${b}`);
  } else if (Array.isArray(b)) {
    if (a == null || a.length !== b.length) {
      fail(`${path}: length ${a?.length} != ${b.length}`);
      return;
    }
    b.forEach((v, i) => same(a[i], v, `${path}[${i}]`));
  }
};
const xyz = (v) => [v.x, v.y, v.z];
const xyzw = (q) => [q.x, q.y, q.z, q.w];

/** Compares one decoded message with the expected field values. */
function check(type, m, want, where) {
  same(m.header.stamp.sec, want.sec, `${where}.header.stamp.sec`);
  same(m.header.stamp.nanosec, want.nanosec, `${where}.header.stamp.nanosec`);
  same(m.header.frame_id, want.frame_id, `${where}.header.frame_id`);
  if (type === "sensor_msgs/msg/Imu") {
    same(xyzw(m.orientation), want.orientation, `${where}.orientation`);
    same(m.orientation_covariance, want.orientation_covariance, `${where}.orientation_covariance`);
    same(xyz(m.angular_velocity), want.angular_velocity, `${where}.angular_velocity`);
    same(m.angular_velocity_covariance, want.angular_velocity_covariance, `${where}.av_cov`);
    same(xyz(m.linear_acceleration), want.linear_acceleration, `${where}.linear_acceleration`);
    same(m.linear_acceleration_covariance, want.linear_acceleration_covariance, `${where}.la_cov`);
  } else if (type === "nav_msgs/msg/Odometry") {
    same(m.child_frame_id, want.child_frame_id, `${where}.child_frame_id`);
    same(xyz(m.pose.pose.position), want.position, `${where}.position`);
    same(xyzw(m.pose.pose.orientation), want.orientation, `${where}.orientation`);
    same(m.pose.covariance, want.pose_covariance, `${where}.pose.covariance`);
    same(xyz(m.twist.twist.linear), want.linear, `${where}.twist.linear`);
    same(xyz(m.twist.twist.angular), want.angular, `${where}.twist.angular`);
    same(m.twist.covariance, want.twist_covariance, `${where}.twist.covariance`);
  } else if (type === "livox_ros_driver2/msg/CustomMsg") {
    same(m.timebase, want.timebase, `${where}.timebase`);  // uint64 -> BigInt -> string
    same(m.point_num, want.point_num, `${where}.point_num`);
    same(m.lidar_id, want.lidar_id, `${where}.lidar_id`);
    same(m.rsvd, want.rsvd, `${where}.rsvd`);
    const pts = m.points.map((p) => [p.offset_time, p.x, p.y, p.z, p.reflectivity, p.tag, p.line]);
    same(pts, want.points, `${where}.points`);
  } else {
    fail(`${where}: unexpected type ${type}`);
  }
}

/** Decodes and checks a stream of {channel, schema, logTime, data}. */
function verifyMessages(label, messages) {
  const readers = new Map();
  if (messages.length !== expected.length) {
    fail(`${label}: ${messages.length} messages, want ${expected.length}`);
  }
  messages.forEach((msg, i) => {
    const want = expected[i];
    if (!want) return;
    const where = `${label}#${i}`;
    if (msg.channel.topic !== want.topic) fail(`${where}: topic ${msg.channel.topic} != ${want.topic}`);
    if (msg.logTime.toString() !== want.log_time) fail(`${where}: log_time ${msg.logTime} != ${want.log_time}`);
    if (msg.channel.messageEncoding !== "cdr") fail(`${where}: encoding ${msg.channel.messageEncoding}`);
    if (msg.schema.encoding !== "ros2msg") fail(`${where}: schema encoding ${msg.schema.encoding}`);
    if (!msg.channel.metadata.get("offered_qos_profiles")) fail(`${where}: no offered_qos_profiles`);
    let reader = readers.get(msg.schema.id);
    if (!reader) {
      const text = new TextDecoder().decode(msg.schema.data);
      reader = new MessageReader(parse(text, { ros2: true }));
      readers.set(msg.schema.id, reader);
    }
    check(msg.schema.name, reader.readMessage(msg.data), want.msg, where);
  });
}

// 1. Indexed reader: footer, summary (CRC checked), chunk indexes, chunk CRCs.
const readable = {
  size: async () => BigInt(bytes.length),
  read: async (offset, size) => bytes.subarray(Number(offset), Number(offset + size)),
};
const indexed = await McapIndexedReader.Initialize({ readable, decompressHandlers });
if (indexed.header.profile !== "ros2") fail(`profile ${indexed.header.profile}`);
if (indexed.header.library !== "fr-lio") fail(`library ${indexed.header.library}`);
if (!indexed.statistics) fail("no Statistics record");
else if (Number(indexed.statistics.messageCount) !== expected.length) {
  fail(`statistics.messageCount ${indexed.statistics.messageCount}`);
}
const metadata = [];
for await (const m of indexed.readMetadata({ name: "rosbag2" })) metadata.push(m);
if (metadata.length !== 1 || !metadata[0].metadata.get("serialized_metadata")) {
  fail("rosbag2 metadata record missing");
}
// The indexed reader reaches messages through chunk indexes only: an unchunked file (no chunks)
// is checked for its summary here and for its messages by the stream reader below.
if (indexed.chunkIndexes.length > 0) {
  const fromIndex = [];
  for await (const m of indexed.readMessages({ validateCrcs: true })) {
    const channel = indexed.channelsById.get(m.channelId);
    fromIndex.push({ channel, schema: indexed.schemasById.get(channel.schemaId), ...m });
  }
  verifyMessages("indexed", fromIndex);
} else if (indexed.channelsById.size !== 3 || indexed.schemasById.size !== 3) {
  fail(`summary of an unchunked file: ${indexed.channelsById.size} channels`);
}

// 2. Stream reader: every record in file order, CRCs validated; messages then sorted by time.
const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
stream.append(bytes);
const schemas = new Map();
const channels = new Map();
const fromStream = [];
const seen = new Set();
for (let rec; (rec = stream.nextRecord()); ) {
  seen.add(rec.type);
  if (rec.type === "Schema") schemas.set(rec.id, rec);
  else if (rec.type === "Channel") channels.set(rec.id, rec);
  else if (rec.type === "Message") {
    const channel = channels.get(rec.channelId);
    fromStream.push({ channel, schema: schemas.get(channel.schemaId), ...rec });
  }
}
if (!stream.done()) fail("stream reader did not reach the end of the file");
for (const t of ["Header", "Schema", "Channel", "Message", "DataEnd", "Footer"]) {
  if (!seen.has(t)) fail(`stream: no ${t} record`);
}
fromStream.sort((a, b) => (a.logTime < b.logTime ? -1 : a.logTime > b.logTime ? 1 : 0));
verifyMessages("stream", fromStream);

if (failures.length > 0) {
  console.error(`FAILED ${mcapPath}:\n  ${failures.join("\n  ")}`);
  process.exit(1);
}
console.log(`OK ${mcapPath}: ${expected.length} messages, indexed and stream readers agree`);
