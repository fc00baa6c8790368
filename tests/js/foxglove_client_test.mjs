// The Foxglove bridge against Foxglove's own client (@foxglove/ws-protocol over the `ws` WebSocket): a 12 s WALL
// run of graphs/demo_live.pbtxt on a free port, a client that lists the channels, subscribes to all of them, and
// decodes what comes with the schemas the server advertised (protobufjs, from the base64 FileDescriptorSet).
//
//   node foxglove_client_test.mjs PUSHFLOW_CLI SOURCE_DIR
//
// How the values are checked against the graph's: the same run has the demo's trajectory_plot tap write its path
// samples (plot.csv=true: the robot's pose every 0.1 s, at the stamp of the pose sampled, 1 ms and 0.1 mm
// resolution). Every robot pose the bridge sent on /pushflow/robot_pose whose stamp is in that CSV must equal the
// CSV's row: two taps of one stream in one run, so the comparison holds on the WALL clock, where a run is not
// reproducible. The camera frames must be JPEGs of the graph's 640x360 size and the estimates finite poses of a
// box standing on the floor.
import foxgloveProtocol from "@foxglove/ws-protocol";
import protobuf from "protobufjs";
import "protobufjs/ext/descriptor.js";
import WebSocket from "ws";

import { spawn } from "node:child_process";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";

const { FoxgloveClient } = foxgloveProtocol;

const [cli, sourceDir] = process.argv.slice(2);
const kRunSeconds = 12;
const kMinMessages = 20;  // per checked stream: images come at 15 Hz, robot poses at 120 Hz
const kHardTimeoutMs = 90_000;

const outDir = fs.mkdtempSync(path.join(os.tmpdir(), "foxglove_client_test_"));
let pushflow = null;

function fail(message) {
  console.error(`FAIL: ${message}`);
  if (pushflow && pushflow.exitCode === null) pushflow.kill("SIGKILL");
  process.exit(1);
}
process.on("exit", () => {
  if (pushflow && pushflow.exitCode === null) pushflow.kill("SIGKILL");
});
setTimeout(() => fail(`no result within ${kHardTimeoutMs / 1000} s`), kHardTimeoutMs).unref();

// Starts the graph and resolves with the port the bridge logs.
function startGraph() {
  pushflow = spawn(cli, [
    "run", path.join(sourceDir, "graphs/demo_live.pbtxt"), "--duration", String(kRunSeconds),
    "--set", "live.port=0", "--set", `plot.out_dir=${outDir}`, "--set", "plot.csv=true",
    "--set", `overlay.out_dir=${outDir}/overlays`,
  ], { stdio: ["ignore", "pipe", "pipe"] });
  let log = "";
  const exited = new Promise((resolve) => pushflow.on("exit", (code) => resolve({ code, log })));
  const port = new Promise((resolve, reject) => {
    const onData = (chunk) => {
      log += chunk.toString();
      const match = /foxglove_bridge listening on ws:\/\/[0-9.]+:(\d+)/.exec(log);
      if (match) resolve(Number(match[1]));
    };
    pushflow.stdout.on("data", onData);
    pushflow.stderr.on("data", onData);
    pushflow.on("exit", (code) => reject(new Error(`pushflow exited (${code}) before listening:\n${log}`)));
  });
  return { port, exited };
}

// Width and height from a JPEG's start-of-frame marker.
function jpegSize(bytes) {
  if (bytes[0] !== 0xff || bytes[1] !== 0xd8) return null;
  for (let i = 2; i + 9 < bytes.length;) {
    if (bytes[i] !== 0xff) return null;
    const marker = bytes[i + 1];
    const length = (bytes[i + 2] << 8) | bytes[i + 3];
    if (marker >= 0xc0 && marker <= 0xc3) {
      return { height: (bytes[i + 5] << 8) | bytes[i + 6], width: (bytes[i + 7] << 8) | bytes[i + 8] };
    }
    i += 2 + length;
  }
  return null;
}

function yaw(q) {
  return Math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z));
}

const { port, exited } = startGraph();
const listening = await port.catch((error) => fail(error.message));

const expectedTopics = ["/camera/image", "/camera/annotations", "/scene", "/tf", "/metrics", "/pushflow/estimate",
  "/pushflow/truth", "/pushflow/prediction", "/pushflow/robot_pose"];
const client = new FoxgloveClient({
  ws: new WebSocket(`ws://127.0.0.1:${listening}`, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]),
});
const decoders = new Map();  // subscription id -> { topic, decode }
const received = new Map(expectedTopics.map((t) => [t, []]));
const statuses = [];
let serverInfo = null;

client.on("error", (error) => fail(`client error: ${error?.message ?? error}`));
client.on("serverInfo", (info) => { serverInfo = info; });
client.on("status", (status) => statuses.push(status));
client.on("advertise", (channels) => {
  const topics = channels.map((c) => c.topic);
  for (const t of expectedTopics) if (!topics.includes(t)) fail(`channel ${t} not advertised (got ${topics})`);
  for (const channel of channels) {
    let decode;
    if (channel.encoding === "protobuf") {
      const root = protobuf.Root.fromDescriptor(Buffer.from(channel.schema, "base64"));
      const type = root.lookupType(channel.schemaName);
      decode = (bytes) => type.toObject(type.decode(bytes), { longs: Number, defaults: true, bytes: Buffer });
    } else if (channel.encoding === "json" && channel.schemaEncoding === "jsonschema") {
      JSON.parse(channel.schema);
      decode = (bytes) => JSON.parse(Buffer.from(bytes).toString("utf8"));
    } else {
      fail(`channel ${channel.topic}: unexpected encoding ${channel.encoding}`);
    }
    const id = client.subscribe(channel.id);
    decoders.set(id, { topic: channel.topic, decode });
  }
});
client.on("message", ({ subscriptionId, timestamp, data }) => {
  const sub = decoders.get(subscriptionId);
  if (!sub) fail(`message for unknown subscription ${subscriptionId}`);
  const bytes = new Uint8Array(data.buffer, data.byteOffset, data.byteLength);
  received.get(sub.topic)?.push({ logTime: timestamp, message: sub.decode(bytes) });
});

// A second, raw connection sends what FoxgloveClient never would: a malformed message, to be answered with an
// error status.
const raw = new WebSocket(`ws://127.0.0.1:${listening}`, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
const rawStatus = new Promise((resolve) => {
  raw.on("message", (data, isBinary) => {
    if (isBinary) return;
    const message = JSON.parse(data.toString());
    if (message.op === "status") resolve(message);
  });
});
raw.on("open", () => raw.send("{ this is not json"));

const { code, log } = await exited;
client.close();
raw.close();
if (code !== 0) fail(`pushflow exited with ${code}:\n${log}`);

// --- checks ---
if (!serverInfo || !serverInfo.capabilities.includes("time")) fail(`serverInfo without the time capability`);
const status = await Promise.race([rawStatus, new Promise((resolve) => setTimeout(() => resolve(null), 1000))]);
if (!status || status.level !== 2) fail(`no error status for a malformed message (got ${JSON.stringify(status)})`);
if (statuses.length) fail(`the well-behaved client got status messages: ${JSON.stringify(statuses)}`);

const images = received.get("/camera/image");
if (images.length < kMinMessages) fail(`${images.length} camera images, expected ${kMinMessages} at least`);
for (const { message } of images) {
  const size = jpegSize(message.data);
  if (message.format !== "jpeg" || !size || size.width !== 640 || size.height !== 360)
    fail(`camera image is not a 640x360 JPEG: format ${message.format}, size ${JSON.stringify(size)}`);
}

const robotPoses = received.get("/pushflow/robot_pose");
if (robotPoses.length < kMinMessages) fail(`${robotPoses.length} robot poses, expected ${kMinMessages} at least`);
for (const { logTime, message } of robotPoses)
  if (BigInt(message.header.stamp_ns) !== logTime) fail(`robot pose log time ${logTime} != stamp ${message.header.stamp_ns}`);

const csvRows = fs.readFileSync(path.join(outDir, "trajectory.csv"), "utf8").trim().split("\n").slice(1)
  .map((line) => line.split(",").map(Number));
let matched = 0;
for (const { message } of robotPoses) {
  const t_s = message.header.stamp_ns * 1e-9;
  const row = csvRows.find((r) => Math.abs(r[0] - t_s) < 0.0005);
  if (!row) continue;
  const p = message.position;
  const dTheta = Math.abs(Math.atan2(Math.sin(yaw(message.orientation) - row[3]), Math.cos(yaw(message.orientation) - row[3])));
  if (Math.abs(p.x - row[1]) > 1e-4 || Math.abs(p.y - row[2]) > 1e-4 || dTheta > 1e-4)
    fail(`robot pose at ${t_s} s: (${p.x}, ${p.y}, ${yaw(message.orientation)}) but the graph's was (${row.slice(1, 4)})`);
  ++matched;
}
if (matched < 5) fail(`only ${matched} robot poses matched the trajectory CSV's samples by stamp`);

const estimates = received.get("/pushflow/estimate");
if (estimates.length < kMinMessages) fail(`${estimates.length} estimates, expected ${kMinMessages} at least`);
for (const { message } of estimates) {
  const p = message.position;
  if (![p.x, p.y, p.z].every(Number.isFinite) || Math.abs(p.y) > 3 || p.x < -2 || p.x > 8 || Math.abs(p.z - 0.1825) > 0.1)
    fail(`estimate out of range: ${JSON.stringify(p)}`);
}

const scene = received.get("/scene");
const ids = new Set(scene.flatMap(({ message }) => message.entities.map((e) => e.id)));
for (const id of ["robot_pose", "robot_pose_path", "estimate", "truth", "goal"])
  if (!ids.has(id)) fail(`no scene entity '${id}' (got ${[...ids]})`);
const frames = new Set(received.get("/tf").map(({ message }) => `${message.parent_frame_id}->${message.child_frame_id}`));
for (const f of ["W->R", "R->C", "W->O"]) if (!frames.has(f)) fail(`no transform ${f} (got ${[...frames]})`);
const metrics = received.get("/metrics");
if (!metrics.length || !(metrics.at(-1).message.clients >= 1) || !(metrics.at(-1).message.rate_hz.image > 0))
  fail(`metrics missing or wrong: ${JSON.stringify(metrics.at(-1)?.message)}`);
// The graph's own figures: the CNN's compute time and the profiler's camera-to-pose latency (the nodes' recorded
// figures come mostly at the end of a trial, so none is asked for here).
const last = metrics.at(-1).message;
if (!(last.compute_ms?.codes?.p50 > 0.5) || !(last.latency_ms?.["world -> pnp"]?.p99 > 0))
  fail(`the graph's figures are missing from /metrics: ${JSON.stringify(last).slice(0, 1500)}`);
// On the image: the RoI (yellow), the true box (red, from the truth and the frame's T_W_C) and the estimated box
// (green); the two boxes' outlines lie within a few pixels of each other where the estimate is good.
const annotations = received.get("/camera/annotations");
if (!annotations.length) fail("no image annotations");
const colourOf = (a) => [a.outline_color.r, a.outline_color.g, a.outline_color.b].map((c) => c.toFixed(2)).join(",");
const centre = (a) => [a.points.reduce((s, p) => s + p.x, 0) / a.points.length,
  a.points.reduce((s, p) => s + p.y, 0) / a.points.length];
let bothBoxes = 0, closeBoxes = 0;
for (const { message } of annotations) {
  const truth = message.points.find((a) => colourOf(a) === "0.90,0.20,0.20");
  const estimate = message.points.find((a) => colourOf(a) === "0.10,0.80,0.20");
  if (!truth || !estimate) continue;
  ++bothBoxes;
  const [tc, ec] = [centre(truth), centre(estimate)];
  if (Math.hypot(tc[0] - ec[0], tc[1] - ec[1]) < 15) ++closeBoxes;
}
if (bothBoxes < 10 || closeBoxes < 0.8 * bothBoxes)
  fail(`true and estimated box outlines: ${bothBoxes} frames with both, ${closeBoxes} within 15 px of each other`);

// The shipped layout's panels read topics and /metrics paths the bridge serves.
const layout = JSON.parse(fs.readFileSync(path.join(sourceDir, "plugins/taps/foxglove_bridge/assets/foxglove_layout.json"), "utf8"));
const layoutText = JSON.stringify(layout.configById);
for (const topic of layoutText.match(/"\/[a-z_/]+"/g).map((t) => JSON.parse(t)))
  if (!expectedTopics.includes(topic)) fail(`the layout names topic ${topic}, which the bridge does not advertise`);
for (const { value } of layout.configById["Plot!pfmetrics"].paths) {
  const keys = value.replace(/^\/metrics\./, "").split(".");
  if (keys.reduce((o, k) => o?.[k], last) === undefined) fail(`the layout plots ${value}, which /metrics does not hold`);
}

console.log(`ok: ${images.length} images, ${robotPoses.length} robot poses (${matched} equal to the CSV's), ` +
  `${estimates.length} estimates, ${scene.length} scene updates, ${metrics.length} metrics ` +
  `(codes ${last.compute_ms.codes.p50.toFixed(1)} ms, world -> pnp p99 ${last.latency_ms["world -> pnp"].p99.toFixed(1)} ms), ` +
  `${closeBoxes} of ${bothBoxes} annotated frames with the true and estimated box within 15 px, on port ${listening}`);
fs.rmSync(outDir, { recursive: true, force: true });
process.exit(0);
