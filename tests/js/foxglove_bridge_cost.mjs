// What the Foxglove bridge costs the loop: the latency percentiles `pushflow run` prints for the profiler's pairs
// (world -> pnp, estimator, mppi), in three WALL-clock runs of the demo push of RUN_S seconds each, its camera at
// 30 Hz:
//   1. graphs/demo.pbtxt on the WALL clock, no bridge
//   2. graphs/demo_live.pbtxt with one client subscribed to every channel, reading
//   3. graphs/demo_live.pbtxt with one client subscribed to every channel that stops reading (its socket paused)
//      for STALL_S seconds once subscribed: the bridge must drop for it (counted) and the loop not notice
//   4. graphs/demo_live.pbtxt with 8 clients that connect, subscribe to everything, stay 0.1-1.5 s and leave, again
//      and again, at random (a seeded generator): the loop must not notice either
// Not a ctest (it takes a minute and its figures are machine-dependent); it fails only when a run fails, the
// stalled client causes no drop, or a run's loop produced no latency samples.
//
//   node tests/js/foxglove_bridge_cost.mjs build/release/bin/pushflow . [RUN_S=15] [STALL_S=5]
import foxgloveProtocol from "@foxglove/ws-protocol";
import WebSocket from "ws";

import { spawn } from "node:child_process";
import crypto from "node:crypto";
import fs from "node:fs";
import net from "node:net";
import os from "node:os";
import path from "node:path";

const { FoxgloveClient } = foxgloveProtocol;
const [cli, sourceDir, runArg, stallArg] = process.argv.slice(2);
const runSeconds = Number(runArg ?? 15);
const stallSeconds = Number(stallArg ?? 5);
const outDir = fs.mkdtempSync(path.join(os.tmpdir(), "foxglove_bridge_cost_"));
let child = null;

function fail(message) {
  console.error(`FAIL: ${message}`);
  process.exit(1);
}
process.on("exit", () => {
  if (child && child.exitCode === null) child.kill("SIGKILL");
});
setTimeout(() => fail("no result within the hard timeout"), (runSeconds + 30) * 4 * 1000).unref();

// Runs one graph; `onListening(port)` is called once the bridge logs its port. Resolves with the run's output.
function run(graph, extraArgs, onListening) {
  child = spawn(cli, [
    "run", path.join(sourceDir, "graphs", graph), "--duration", String(runSeconds),
    "--set", "executor.clock=WALL", "--set", "world.camera_hz=30", "--set", `plot.out_dir=${outDir}`, "--set", `overlay.out_dir=${outDir}/overlays`,
    ...extraArgs,
  ], { stdio: ["ignore", "pipe", "pipe"] });
  let log = "";
  let announced = false;
  const onData = (chunk) => {
    log += chunk.toString();
    const match = /foxglove_bridge listening on ws:\/\/[0-9.]+:(\d+)/.exec(log);
    if (match && !announced && onListening) {
      announced = true;
      onListening(Number(match[1]));
    }
  };
  child.stdout.on("data", onData);
  child.stderr.on("data", onData);
  return new Promise((resolve) => child.on("exit", (code) => resolve({ code, log })));
}

// Foxglove's client, subscribed to every channel, reading all the time.
function readingClient(port) {
  const ws = new WebSocket(`ws://127.0.0.1:${port}`, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
  const client = new FoxgloveClient({ ws });
  const counts = { messages: 0 };
  client.on("advertise", (channels) => channels.forEach((c) => client.subscribe(c.id)));
  client.on("message", () => ++counts.messages);
  client.on("error", () => {});
  return counts;
}

// 8 Foxglove clients that come and go at random until the run ends: each connects, subscribes to every channel,
// stays 0.1-1.5 s, closes, waits 0-0.5 s and comes again. The generator is seeded (an LCG), so runs repeat.
function churningClients(port) {
  const counts = { messages: 0, connections: 0 };
  let state = 12345;
  const random = () => (state = (state * 1103515245 + 12345) % 2147483648) / 2147483648;
  const visit = () => {
    if (!child || child.exitCode !== null) return;
    ++counts.connections;
    const ws = new WebSocket(`ws://127.0.0.1:${port}`, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
    const client = new FoxgloveClient({ ws });
    client.on("advertise", (channels) => channels.forEach((c) => client.subscribe(c.id)));
    client.on("message", () => ++counts.messages);
    client.on("error", () => {});
    setTimeout(() => {
      client.close();
      setTimeout(visit, 500 * random());
    }, 100 + 1400 * random());
  };
  for (let i = 0; i < 8; ++i) visit();
  return counts;
}

// A client on a plain TCP socket, which really stops reading when paused (the `ws` package resumes a paused socket
// of its own): it does the WebSocket handshake, reads the server's frames up to the advertise message, subscribes
// to every channel and then reads nothing for stallSeconds, after which it reads and discards. It stops at once:
// a socket that has been read from fast gets a receive buffer autotuned to megabytes (tcp_rmem), which would hold
// seconds of the stream before the server saw any back-pressure.
function stalledClient(port) {
  const socket = net.connect(port, "127.0.0.1");
  socket.on("error", () => {});
  socket.write(`GET / HTTP/1.1\r\nHost: 127.0.0.1:${port}\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n` +
    `Sec-WebSocket-Key: ${crypto.randomBytes(16).toString("base64")}\r\nSec-WebSocket-Version: 13\r\n` +
    `Sec-WebSocket-Protocol: ${FoxgloveClient.SUPPORTED_SUBPROTOCOL}\r\n\r\n`);
  let buffer = Buffer.alloc(0);
  let upgraded = false;
  let subscribed = false;
  socket.on("data", (chunk) => {
    if (subscribed) return;
    buffer = Buffer.concat([buffer, chunk]);
    if (!upgraded) {
      const end = buffer.indexOf("\r\n\r\n");
      if (end < 0) return;
      buffer = buffer.subarray(end + 4);
      upgraded = true;
    }
    while (buffer.length >= 2) {  // server frames: unmasked, FIN set (websocketpp does not fragment these)
      let length = buffer[1] & 0x7f;
      let offset = 2;
      if (length === 126) [length, offset] = [buffer.length >= 4 ? buffer.readUInt16BE(2) : Infinity, 4];
      if (length === 127) [length, offset] = [buffer.length >= 10 ? Number(buffer.readBigUInt64BE(2)) : Infinity, 10];
      if (buffer.length < offset + length) return;
      const text = (buffer[0] & 0x0f) === 1 ? buffer.subarray(offset, offset + length).toString() : null;
      buffer = buffer.subarray(offset + length);
      if (text && JSON.parse(text).op === "advertise") {
        const subscriptions = JSON.parse(text).channels.map((c) => ({ id: c.id, channelId: c.id }));
        socket.write(maskedTextFrame(JSON.stringify({ op: "subscribe", subscriptions })));
        subscribed = true;
        socket.pause();
        setTimeout(() => socket.resume(), stallSeconds * 1000);
        return;
      }
    }
  });
  return null;
}

// A client's text frame (clients mask theirs, RFC 6455 5.3).
function maskedTextFrame(text) {
  const payload = Buffer.from(text);
  const mask = crypto.randomBytes(4);
  const header = payload.length < 126 ? Buffer.from([0x81, 0x80 | payload.length])
    : Buffer.from([0x81, 0x80 | 126, payload.length >> 8, payload.length & 0xff]);
  return Buffer.concat([header, mask, payload.map((b, i) => b ^ mask[i % 4])]);
}

function latencies(log) {
  const rows = {};
  for (const m of log.matchAll(/^\s*(world -> \w+): n=(\d+) p50 ([\d.]+) ms, p90 ([\d.]+) ms, p99 ([\d.]+) ms/gm))
    rows[m[1]] = { n: Number(m[2]), p50: Number(m[3]), p99: Number(m[5]) };
  return rows;
}

function metric(log, name) {
  const m = new RegExp(`live\\.${name}\\s+([\\d.e+-]+)`).exec(log);
  return m ? Number(m[1]) : null;
}

const results = [];
const clientsOf = { reading: readingClient, stalled: stalledClient, churning: churningClients };
for (const [label, graph, clients] of [["no bridge", "demo.pbtxt", null], ["bridge, 1 client", "demo_live.pbtxt", "reading"],
  ["bridge, 1 stalled client", "demo_live.pbtxt", "stalled"],
  ["bridge, 8 clients coming and going", "demo_live.pbtxt", "churning"]]) {
  let counts = null;
  const bridgeArgs = clients === null ? [] : ["--set", "live.port=0"];
  const { code, log } = await run(graph, bridgeArgs, (port) => {
    counts = clientsOf[clients](port);
  });
  if (code !== 0) fail(`${label}: pushflow exited with ${code}:\n${log}`);
  const rows = latencies(log);
  if (!Object.keys(rows).length) fail(`${label}: no latency rows in the output:\n${log}`);
  results.push({ label, rows, received: counts?.messages ?? null, connections: counts?.connections ?? null,
    dropped: metric(log, "live_dropped_messages"), clients: metric(log, "live_clients_max") });
}

const pairs = Object.keys(results[0].rows);
console.log(`latency p50 / p99 in ms, WALL clock, camera 30 Hz, ${runSeconds} s per run, stall ${stallSeconds} s`);
console.log(["run", ...pairs, "messages received", "connections", "bridge drops"].join(" | "));
for (const r of results) {
  const cells = pairs.map((p) => (r.rows[p] ? `${r.rows[p].p50} / ${r.rows[p].p99} (n=${r.rows[p].n})` : "-"));
  console.log([r.label, ...cells, r.received ?? "-", r.connections ?? "-", r.dropped ?? "-"].join(" | "));
}
if (!(results[2].dropped > 0)) fail("the stalled client caused no counted drop");
if (!(results[3].connections > 16 && results[3].received > 0)) fail("the churning clients did not come and go");
fs.rmSync(outDir, { recursive: true, force: true });
process.exit(0);
