// Reads an adcs_mcap file with the reference TypeScript library (@mcap/core), both its indexed
// reader and its stream reader, every CRC checked, and compares it with an expected JSON
// (mcap_tool selftest-write --expected). Exits 0 when all agrees, 1 otherwise.
// Usage: node check.mjs FILE EXPECTED_JSON
import { open, readFile } from "node:fs/promises";
import { crc32 } from "node:zlib";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { decompress } from "fzstd";

const [file, expectedPath] = process.argv.slice(2);
if (!file || !expectedPath) {
  console.error("usage: node check.mjs FILE EXPECTED_JSON");
  process.exit(2);
}
const expected = JSON.parse(await readFile(expectedPath, "utf8"));
const decompressHandlers = {
  zstd: (buffer, decompressedSize) => {
    const out = decompress(buffer);
    if (BigInt(out.byteLength) !== decompressedSize) {
      throw new Error(`zstd gave ${out.byteLength} bytes, the chunk says ${decompressedSize}`);
    }
    return out;
  },
};
const failures = [];
const expect = (what, actual, wanted) => {
  if (String(actual) !== String(wanted)) failures.push(`${what}: ${actual}, expected ${wanted}`);
};
const compareCounts = (who, counts) => {
  const want = expected.channels;
  for (const topic of new Set([...Object.keys(want), ...Object.keys(counts)])) {
    expect(`${who} messages on ${topic}`, counts[topic] ?? 0, want[topic] ?? 0);
  }
};

// 1. Indexed reader: footer, summary (CRC checked by Initialize), chunk indexes, message indexes,
// each chunk's CRC (validateCrcs).
const handle = await open(file, "r");
const readable = {
  size: async () => BigInt((await handle.stat()).size),
  read: async (offset, size) => {
    const buffer = new Uint8Array(Number(size));
    const { bytesRead } = await handle.read(buffer, 0, buffer.length, Number(offset));
    if (bytesRead !== buffer.length) throw new Error(`short read at ${offset}`);
    return buffer;
  },
};
try {
  const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
  const stats = reader.statistics;
  if (!stats) {
    failures.push("indexed: no statistics record");
  } else {
    expect("statistics messageCount", stats.messageCount, expected.messageCount);
    expect("statistics chunkCount", stats.chunkCount, expected.chunkCount);
    expect("statistics metadataCount", stats.metadataCount, expected.metadataCount);
    expect("statistics channelCount", stats.channelCount, Object.keys(expected.channels).length);
    expect("statistics schemaCount", stats.schemaCount, expected.schemas.length);
    expect("statistics messageStartTime", stats.messageStartTime, expected.messageStartTime);
    expect("statistics messageEndTime", stats.messageEndTime, expected.messageEndTime);
    const byTopic = {};
    for (const [id, n] of stats.channelMessageCounts) {
      byTopic[reader.channelsById.get(id)?.topic ?? `#${id}`] = Number(n);
    }
    compareCounts("statistics", byTopic);
  }
  expect("indexed chunk indexes", reader.chunkIndexes.length, expected.chunkCount);
  for (const ci of reader.chunkIndexes) expect("chunk compression", ci.compression, expected.compression);
  const schemas = [...reader.schemasById.values()].map((s) => `${s.name}/${s.encoding}`).sort();
  expect("indexed schemas", schemas.join(","),
         expected.schemas.map((s) => `${s.name}/${s.encoding}`).sort().join(","));
  const counts = {};
  let last = -1n;
  for await (const m of reader.readMessages({ validateCrcs: true })) {
    const topic = reader.channelsById.get(m.channelId).topic;
    counts[topic] = (counts[topic] ?? 0) + 1;
    if (m.logTime < last) failures.push(`indexed: log time goes back at ${m.logTime}`);
    last = m.logTime;
  }
  compareCounts("indexed", counts);
  let metadata = 0;
  for await (const _ of reader.readMetadata()) metadata += 1;
  expect("indexed metadata records", metadata, expected.metadataCount);
  if (reader.dataSectionCrc === undefined) failures.push("indexed: no data section CRC");
} catch (e) {
  failures.push(`indexed reader: ${e.message}`);
} finally {
  await handle.close();
}

// 2. Stream reader over the whole file: every record, chunk CRCs checked (validateCrcs), the
// Data End CRC recomputed here with zlib's CRC-32 and the summary CRC likewise.
try {
  const bytes = new Uint8Array(await readFile(file));
  const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
  stream.append(bytes);
  const channels = new Map();
  const counts = {};
  let dataEnd, footer;
  for (let record; (record = stream.nextRecord()); ) {
    if (record.type === "Channel") channels.set(record.id, record);
    if (record.type === "Message") {
      const topic = channels.get(record.channelId).topic;
      counts[topic] = (counts[topic] ?? 0) + 1;
    }
    if (record.type === "DataEnd") dataEnd = record;
    if (record.type === "Footer") footer = record;
  }
  if (!stream.done()) failures.push("stream: the reader did not reach a valid end");
  compareCounts("stream", counts);
  if (!dataEnd || !footer) {
    failures.push("stream: no data end or no footer");
  } else {
    // Data End is 13 bytes, the footer 29, the trailing magic 8; the summary starts right after
    // Data End.
    const footerStart = bytes.length - 8 - 29;
    const summaryStart = Number(footer.summaryStart);
    const dataEndStart = summaryStart - 13;
    expect("data section CRC", crc32(bytes.subarray(0, dataEndStart)) >>> 0, dataEnd.dataSectionCrc);
    expect("summary CRC", crc32(bytes.subarray(summaryStart, footerStart + 9 + 16)) >>> 0,
           footer.summaryCrc);
  }
} catch (e) {
  failures.push(`stream reader: ${e.message}`);
}

if (failures.length > 0) {
  for (const f of failures) console.error(`check.mjs: ${file}: ${f}`);
  process.exit(1);
}
console.log(`check.mjs: ${file}: @mcap/core reads it (indexed and stream), every CRC checks, ` +
            `counts and statistics as expected`);
