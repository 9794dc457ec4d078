// Decodes every message of a recording (monitor/recorder) as Foxglove Studio does: each channel's
// schema parsed by @foxglove/omgidl-parser (encoding omgidl), each message's CDR read by
// @foxglove/omgidl-serialization. Checks that every message decodes, that per channel the
// decoded count is the expected one (recording_check's expected.json), and that on every rig
// topic each writer's stamp.seq only grows (one writer per satellite, and per process on
// adcs/loop_timing). Exits 0 when all holds, 1 otherwise.
// Usage: node decode.mjs FILE EXPECTED_JSON
import { readFile } from "node:fs/promises";
import { McapStreamReader } from "@mcap/core";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";
import { decompress } from "fzstd";

const [file, expectedPath] = process.argv.slice(2);
if (!file || !expectedPath) {
  console.error("usage: node decode.mjs FILE EXPECTED_JSON");
  process.exit(2);
}
const expected = JSON.parse(await readFile(expectedPath, "utf8"));
const failures = [];
const schemas = new Map();
const channels = new Map();  // id → { topic, reader, count, lastSeq: Map(writer → seq) }
const stream = new McapStreamReader({ decompressHandlers: { zstd: (b) => decompress(b) } });
stream.append(new Uint8Array(await readFile(file)));
for (let r; (r = stream.nextRecord()); ) {
  if (r.type === "Schema") schemas.set(r.id, r);
  // The summary repeats the schemas and channels: the first of each counts.
  if (r.type === "Channel" && !channels.has(r.id)) {
    const s = schemas.get(r.schemaId);
    const channel = { topic: r.topic, reader: undefined, count: 0, lastSeq: new Map() };
    try {
      if (s.encoding !== "omgidl") throw new Error(`schema encoding ${s.encoding}`);
      channel.reader = new MessageReader(s.name, parseIDL(new TextDecoder().decode(s.data)));
    } catch (e) {
      failures.push(`${r.topic}: schema ${s?.name}: ${e.message}`);
    }
    channels.set(r.id, channel);
  }
  if (r.type === "Message") {
    const c = channels.get(r.channelId);
    if (!c.reader) continue;
    let m;
    try {
      m = c.reader.readMessage(r.data);
    } catch (e) {
      failures.push(`${c.topic} message ${r.sequence}: ${e.message}`);
      continue;
    }
    c.count += 1;
    if (m.stamp !== undefined) {
      // One writer per satellite (and per process on adcs/loop_timing).
      const writer = `satellite ${m.satellite_id}${m.process ? ` ${m.process}` : ""}`;
      const seq = BigInt(m.stamp.seq);
      const last = c.lastSeq.get(writer) ?? 0n;
      if (seq <= last) failures.push(`${c.topic} ${writer}: seq ${seq} after ${last}`);
      c.lastSeq.set(writer, seq);
    }
  }
}
let decoded = 0;
for (const c of channels.values()) {
  decoded += c.count;
  const want = expected.channels[c.topic] ?? 0;
  if (c.count !== want) failures.push(`${c.topic}: ${c.count} messages decoded, expected ${want}`);
}
if (failures.length > 0) {
  for (const f of failures) console.error(`decode.mjs: ${file}: ${f}`);
  process.exit(1);
}
console.log(`decode.mjs: ${file}: ${decoded} messages on ${channels.size} channels decoded with ` +
            `@foxglove/omgidl-parser and omgidl-serialization, seq growing per satellite`);
