// Writes an MCAP file with the reference TypeScript library (@mcap/core's McapWriter): chunks
// (uncompressed), an attachment, metadata, a message outside the usual topics; for mcap_tool verify
// (the other direction of check.mjs). Prints the message count.
// Usage: node write.mjs FILE
import { open } from "node:fs/promises";
import { McapWriter } from "@mcap/core";

const [file] = process.argv.slice(2);
const handle = await open(file, "w");
let position = 0n;
const writable = {
  write: async (buffer) => {
    await handle.write(buffer);
    position += BigInt(buffer.byteLength);
  },
  position: () => position,
};
const writer = new McapWriter({ writable, chunkSize: 4096 });
await writer.start({ profile: "", library: "@mcap/core write.mjs" });
const schemaId = await writer.registerSchema({
  name: "Point", encoding: "jsonschema", data: new TextEncoder().encode("{}"),
});
const a = await writer.registerChannel({ topic: "a", schemaId, messageEncoding: "json", metadata: new Map() });
const b = await writer.registerChannel({
  topic: "b", schemaId: 0, messageEncoding: "raw", metadata: new Map([["k", "v"]]),
});
let count = 0;
for (let i = 0; i < 1000; i++) {
  const t = 1000n + BigInt(i) * 10n;
  await writer.addMessage({ channelId: i % 4 === 0 ? b : a, sequence: i, logTime: t, publishTime: t,
                            data: new TextEncoder().encode(`{"i":${i}}`) });
  count++;
}
await writer.addAttachment({ name: "notes.txt", logTime: 5n, createTime: 5n, mediaType: "text/plain",
                             data: new TextEncoder().encode("hello") });
await writer.addMetadata({ name: "run", metadata: new Map([["who", "write.mjs"]]) });
await writer.end();
await handle.close();
console.log(count);
