// MCAP files of mcap_recorder read by @mcap/core, the format's reference TypeScript reader, and played back by
// mcap_player (ctest mcap.reference_reader). Usage: node mcap_reader_test.mjs PUSHFLOW_CLI SOURCE_DIR
//
//  1. A 4 s recording of graphs/record_mcap.pbtxt (SIM clock, zstd) and a 1 s one in lz4: the indexed reader lists
//     the channels and schemas, the statistics count what the recorder says it wrote, and a pose, an image and a
//     command decode with the schema embedded in the file (@mcap/support's protobuf descriptors).
//  2. Round trip: the recording played by mcap_player into a second recorder gives the same messages, byte for
//     byte; graphs/replay_mcap.pbtxt on it gives back the recorded estimates (replay_difference 0 m).
//  3. SIGTERM mid-run leaves a complete file; SIGKILL mid-run leaves one whose complete chunks the reference
//     streaming reader reads, and mcap_player plays the same frames.
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { loadDecompressHandlers, protobufFromBinaryDescriptor } from "@mcap/support";
import assert from "node:assert/strict";
import { spawn, spawnSync } from "node:child_process";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";

const [pushflow, sourceDir] = process.argv.slice(2);
const work = fs.mkdtempSync(path.join(os.tmpdir(), "pushflow-mcap-"));
const graph = (name) => path.join(sourceDir, "graphs", name);
const decompressHandlers = await loadDecompressHandlers();

function run(args, what) {
  const r = spawnSync(pushflow, ["run", ...args], { cwd: sourceDir, encoding: "utf8", timeout: 180_000 });
  if (r.status !== 0) throw new Error(`${what}: pushflow ${args.join(" ")} exited ${r.status}\n${r.stderr.slice(-3000)}`);
  return r.stdout + r.stderr;
}

function fileReadable(file) {
  const fd = fs.openSync(file, "r");
  const size = BigInt(fs.fstatSync(fd).size);
  return {
    size: async () => size,
    read: async (offset, length) => {
      const buffer = new Uint8Array(Number(length));
      fs.readSync(fd, buffer, 0, Number(length), Number(offset));
      return buffer;
    },
  };
}

async function readIndexed(file) {
  const reader = await McapIndexedReader.Initialize({ readable: fileReadable(file), decompressHandlers });
  const messages = [];
  for await (const m of reader.readMessages({ validateCrcs: true })) messages.push(m);
  return { reader, messages };
}

function topicsOf(reader) {
  return new Map([...reader.channelsById.values()].map((c) => [c.topic, c]));
}

function decoderFor(reader, channel) {
  const schema = reader.schemasById.get(channel.schemaId);
  assert.equal(schema.encoding, "protobuf");
  return protobufFromBinaryDescriptor(schema.data).lookupType(schema.name);
}

function wroteCount(log) {
  const m = /wrote (\d+) messages/.exec(log);
  assert.ok(m, "the recorder logs what it wrote:\n" + log.slice(-2000));
  return Number(m[1]);
}

const expectedTopics = ["/camera/image", "/roi", "/robot/pose", "/object/pose", "/robot/state",
  "/prediction/object_pose", "/estimate/object_pose", "/estimate/object_pose_camera", "/cmd_vel"];

// 1. The reference reader on a recording.
const recorded = path.join(work, "run.mcap");
const log = run([graph("record_mcap.pbtxt"), "--duration", "4", "--set", `record.path=${recorded}`], "record");
const { reader, messages } = await readIndexed(recorded);
const topics = topicsOf(reader);
assert.deepEqual([...topics.keys()].sort(), [...expectedTopics].sort());
for (const c of topics.values()) assert.equal(c.messageEncoding, "protobuf");
assert.equal(reader.schemasById.get(topics.get("/camera/image").schemaId).name, "pushflow.msg.Image");
assert.equal(reader.schemasById.get(topics.get("/estimate/object_pose").schemaId).name, "pushflow.msg.Pose");
assert.equal(reader.schemasById.get(topics.get("/cmd_vel").schemaId).name, "pushflow.msg.Control");
const stats = reader.statistics;
assert.equal(Number(stats.messageCount), wroteCount(log));
assert.equal(messages.length, wroteCount(log));
assert.equal(Number(stats.channelCount), expectedTopics.length);
assert.equal(Number(stats.chunkCount), reader.chunkIndexes.length);
const counted = (topic) => messages.filter((m) => m.channelId === topics.get(topic).id).length;
for (const topic of expectedTopics)
  assert.equal(Number(stats.channelMessageCounts.get(topics.get(topic).id)), counted(topic), topic);
const frames = counted("/camera/image");
assert.ok(frames >= 4 * 15 && frames <= 4 * 15 + 1, `4 s of the 15 Hz camera, got ${frames} frames`);
assert.equal(counted("/roi"), frames, "one RoI per frame");
assert.ok(counted("/estimate/object_pose") > frames / 2, "PnP answers most frames");

const poseChannel = topics.get("/estimate/object_pose");
const Pose = decoderFor(reader, poseChannel);
const poses = messages.filter((m) => m.channelId === poseChannel.id).map((m) => [m, Pose.toObject(Pose.decode(m.data), { longs: String })]);
for (const [m, p] of poses) {
  assert.equal(BigInt(p.header.stamp_ns), m.logTime, "a pose's header stamp is its log time");
  assert.equal(p.header.frame_id, "W");
  assert.equal(p.child_frame_id, "O");
  const q = p.orientation;
  assert.ok(Math.abs(Math.hypot(q.w ?? 0, q.x ?? 0, q.y ?? 0, q.z ?? 0) - 1) < 1e-9);
  assert.ok(Math.abs(p.position.x) < 10 && Math.abs(p.position.y) < 10);
}
const imageChannel = topics.get("/camera/image");
const Image = decoderFor(reader, imageChannel);
const image = Image.decode(messages.find((m) => m.channelId === imageChannel.id).data);
assert.equal(image.width, 640);
assert.equal(image.height, 360);
assert.equal(image.data.length, 640 * 360 * 3);
assert.ok(image.camera.fx > 0);
const small = path.join(work, "lz4.mcap");
run([graph("record_mcap.pbtxt"), "--duration", "1", "--set", `record.path=${small}`, "--set", "record.compression=lz4"], "record lz4");
const lz4 = await readIndexed(small);
assert.equal(lz4.reader.chunkIndexes[0].compression, "lz4");
assert.ok(lz4.messages.length > 30);
console.log(`reference reader: ${messages.length} messages on ${topics.size} channels in ${reader.chunkIndexes.length} chunks, ${poses.length} poses decoded`);

// 2. Round trip: player -> recorder gives the same messages; the replay gives the recorded estimates.
const streams = { "/camera/image": "image", "/roi": "roi", "/robot/pose": "robot_pose", "/object/pose": "object_pose",
  "/robot/state": "robot_state", "/prediction/object_pose": "prediction", "/estimate/object_pose": "estimate",
  "/estimate/object_pose_camera": "estimate_camera", "/cmd_vel": "cmd_vel" };
const copy = path.join(work, "copy.mcap");
const copyGraph = path.join(work, "copy.pbtxt");
fs.writeFileSync(copyGraph, `executor { clock: SIM threads: 2 }
node { name: "recording" plugin: "mcap_player" param { key: "path" value: "${recorded}" } }
node { name: "copy" plugin: "mcap_recorder" param { key: "path" value: "${copy}" }
${Object.values(streams).map((p) => `  input { port: "${p}" from: "recording.${p}" }`).join("\n")}
}
`);
run([copyGraph], "copy");
const again = await readIndexed(copy);
const key = (r, m) => `${r.channelsById.get(m.channelId).topic} ${m.logTime}`;
const original = new Map(messages.map((m) => [key(reader, m), m]));
assert.equal(again.messages.length, messages.length, "the copy holds every message");
for (const m of again.messages) {
  const o = original.get(key(again.reader, m));
  assert.ok(o, `the copy's ${key(again.reader, m)} was recorded`);
  assert.ok(Buffer.from(o.data).equals(Buffer.from(m.data)), `${key(again.reader, m)} is the recorded message`);
}
const replay = run([graph("replay_mcap.pbtxt"), "--set", `recording.path=${recorded}`], "replay");
const metric = (text, name) => {
  const m = new RegExp(`^\\s*${name.replace(".", "\\.")}\\s+(\\S+)$`, "m").exec(text);
  assert.ok(m, `the run reports ${name}:\n` + text.slice(-3000));
  return Number(m[1]);
};
assert.equal(metric(replay, "replay_difference.max_translation_error_m"), 0, "the replay gives the recorded estimates");
assert.equal(metric(replay, "replay_difference.max_rotation_error_deg"), 0);
assert.equal(metric(replay, "pnp.frames"), counted("/estimate/object_pose"), "one estimate per recorded estimate");
console.log(`round trip: ${again.messages.length} messages equal; the replay's ${counted("/estimate/object_pose")} estimates are the recorded ones`);

// 3. Interrupted recordings.
function recordUntil(file, signal) {
  return new Promise((resolve, reject) => {
    const child = spawn(pushflow, ["run", graph("record_mcap.pbtxt"), "--duration", "60", "--set", `record.path=${file}`,
      "--set", "executor.clock=WALL"], { cwd: sourceDir, stdio: ["ignore", "pipe", "pipe"] });
    let output = "";
    child.stdout.on("data", (d) => { output += d; });
    child.stderr.on("data", (d) => { output += d; });
    const timer = setInterval(() => {
      if (fs.existsSync(file) && fs.statSync(file).size > 6e6) {
        clearInterval(timer);
        child.kill(signal);
      }
    }, 100);
    const limit = setTimeout(() => { child.kill("SIGKILL"); reject(new Error("the recording never reached 6 MB")); }, 120_000);
    child.on("exit", (code, sig) => { clearInterval(timer); clearTimeout(limit); resolve({ code, sig, output }); });
  });
}
const stopped = path.join(work, "sigterm.mcap");
const term = await recordUntil(stopped, "SIGTERM");
assert.equal(term.code, 143, "SIGTERM ends the run with 143:\n" + term.output.slice(-2000));
const termRead = await readIndexed(stopped);
assert.equal(Number(termRead.reader.statistics.messageCount), termRead.messages.length);
assert.equal(termRead.messages.length, wroteCount(term.output));

const killed = path.join(work, "sigkill.mcap");
const kill = await recordUntil(killed, "SIGKILL");
assert.equal(kill.sig, "SIGKILL");
await assert.rejects(McapIndexedReader.Initialize({ readable: fileReadable(killed), decompressHandlers }),
  "a killed recording has no summary");
const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
stream.append(fs.readFileSync(killed));
const channels = new Map();
let recovered = 0, recoveredFrames = 0;
for (let record; (record = stream.nextRecord()); ) {
  if (record.type === "Channel") channels.set(record.id, record.topic);
  if (record.type === "Message") {
    ++recovered;
    if (channels.get(record.channelId) === "/camera/image") ++recoveredFrames;
  }
}
assert.ok(!stream.done(), "the file ends inside a chunk, without a footer");
assert.ok(recoveredFrames > 10, `complete chunks hold frames (${recoveredFrames})`);
const played = run([graph("replay_mcap.pbtxt"), "--set", `recording.path=${killed}`], "replay of a killed recording");
assert.match(played, /has no summary \(a recording cut short\)/);
const playedFrames = /image played (\d+) messages/.exec(played);
assert.ok(playedFrames, played.slice(-2000));
assert.equal(Number(playedFrames[1]), recoveredFrames, "mcap_player plays the frames the reference reader recovers");
console.log(`SIGTERM: complete file, ${termRead.messages.length} messages; SIGKILL: ${recovered} messages (${recoveredFrames} frames) recovered by both readers`);
fs.rmSync(work, { recursive: true, force: true });
console.log("1 passed, 0 failed");
