// An independent reader of poise-export's MCAP: @mcap/core (Foxglove's own MCAP library)
// reads it both ways, through the summary and chunk indexes (as Foxglove and PlotJuggler seek)
// and record by record with every CRC checked; each message is decoded with its schema from
// the file by @foxglove/rosmsg + @foxglove/rosmsg2-serialization (Foxglove's ROS 2 CDR
// decoder), never with poise's own definitions. Prints one JSON object: per-topic counts,
// the statistics record, and the first message of each topic, decoded.
//   NODE_PATH=<where scripts/setup.sh installed them> node read_mcap.js FILE.mcap
"use strict";
const fs = require("fs");
const { McapIndexedReader, McapStreamReader } = require("@mcap/core");
const { parse } = require("@foxglove/rosmsg");
const { MessageReader } = require("@foxglove/rosmsg2-serialization");

function plain(v) {
  return JSON.parse(
    JSON.stringify(v, (_k, x) =>
      typeof x === "bigint" ? Number(x) : ArrayBuffer.isView(x) ? Array.from(x) : x));
}

async function main() {
  const file = process.argv[2];
  const fd = await fs.promises.open(file, "r");
  const size = (await fd.stat()).size;
  const readable = {
    size: async () => BigInt(size),
    read: async (offset, length) => {
      const buf = Buffer.alloc(Number(length));
      await fd.read(buf, 0, Number(length), Number(offset));
      return new Uint8Array(buf.buffer, buf.byteOffset, buf.length);
    },
  };
  const indexed = await McapIndexedReader.Initialize({ readable });
  const decoders = new Map();
  for (const [id, ch] of indexed.channelsById) {
    const schema = indexed.schemasById.get(ch.schemaId);
    const defs = parse(new TextDecoder().decode(schema.data), { ros2: true });
    decoders.set(id, { topic: ch.topic, type: schema.name, encoding: ch.messageEncoding,
                       schemaEncoding: schema.encoding, reader: new MessageReader(defs) });
  }
  const counts = {}, first = {}, types = {};
  let lastTime = -1n, ordered = true;
  for await (const m of indexed.readMessages()) {
    const d = decoders.get(m.channelId);
    const msg = d.reader.readMessage(m.data);
    counts[d.topic] = (counts[d.topic] || 0) + 1;
    if (!(d.topic in first)) first[d.topic] = msg;
    types[d.topic] = { type: d.type, encoding: d.encoding, schema_encoding: d.schemaEncoding };
    if (m.logTime < lastTime) ordered = false;
    lastTime = m.logTime;
  }
  await fd.close();

  const stream = new McapStreamReader({ validateCrcs: true });
  stream.append(fs.readFileSync(file));
  const streamed = {};
  let profile = null;
  for (let r; (r = stream.nextRecord()) !== undefined;) {
    if (r.type === "Header") profile = r.profile;
    if (r.type === "Message") streamed[r.channelId] = (streamed[r.channelId] || 0) + 1;
  }
  const streamedByTopic = {};
  for (const [id, n] of Object.entries(streamed)) {
    streamedByTopic[decoders.get(Number(id)).topic] = n;
  }
  process.stdout.write(JSON.stringify(plain({
    profile,
    counts,
    streamed: streamedByTopic,
    stream_done: stream.done(),
    statistics: indexed.statistics,
    chunks: indexed.chunkIndexes.length,
    time_ordered: ordered,
    types,
    first,
  })) + "\n");
}

main().catch((e) => {
  process.stderr.write(`read_mcap.js: ${e.stack || e}\n`);
  process.exit(1);
});
