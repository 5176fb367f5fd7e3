// The viewer under load (issue 17): 200 requests of every kind (the page, the set, a blend, an
// animation, a settings file), 20 at a time from a bounded client on loopback: every answer is
// the bytes a single request gets, the server stays up, and a second round leaves its memory
// where the first left it (no growth per request). Then 50 clients that hang up mid-download:
// the server answers the next request as before and leaves no file behind.
// Usage: node load.mjs MULTIMORPH SET.glb WORK_DIR
import http from "node:http";
import net from "node:net";
import { readFileSync, readdirSync } from "node:fs";
import { tmpdir } from "node:os";
import { startView, checklist } from "./view_server.mjs";

const [mm, set] = process.argv.slice(2);
const { check, finish } = checklist();

const agent = new http.Agent({ keepAlive: false, maxSockets: 20 });  // the bound: 20 at a time
function request(server, { path, method = "GET", body = null }) {
  const headers = { Host: `127.0.0.1:${server.port}` };
  if (body !== null) headers["Content-Length"] = Buffer.byteLength(body);
  return new Promise((resolve, reject) => {
    const req = http.request({ host: "127.0.0.1", port: server.port, path, method, headers, agent, setHost: false }, (res) => {
      const chunks = [];
      res.on("data", (c) => chunks.push(c));
      res.on("end", () => resolve({ status: res.statusCode, body: Buffer.concat(chunks) }));
    });
    req.on("error", reject);
    if (body !== null) req.write(body);
    req.end();
  });
}

// The server's resident memory (kB).
const rss = (pid) => Number(readFileSync(`/proc/${pid}/status`, "utf8").match(/VmRSS:\s+(\d+)/)[1]);
const scratch = () => readdirSync(tmpdir()).filter((f) => f.startsWith("multimorph-view-")).length;

const keys = JSON.stringify({
  multimorph_animation: 1, objects: 3, interpolation: "cubic", mode: "average",
  keys: [{ time: 0, weights: [1, 0, 0] }, { time: 1, weights: [0, 2, 0] }, { time: 2, weights: [0, 0, 1] }],
});
const kinds = [
  { name: "page", path: "/" },
  { name: "set", path: "/set.glb" },
  { name: "blend", path: "/api/blend?format=glb", method: "POST", body: JSON.stringify({ weights: [0.2, 0.3, 0.5], mode: "average" }) },
  { name: "animation", path: "/api/animation", method: "POST", body: keys },
  { name: "settings", path: "/api/settings?format=xml", method: "POST", body: keys },
];

const scratchBefore = scratch();
const server = await startView(mm, set);
const expected = {};
for (const k of kinds) {
  const r = await request(server, k);
  check(`${k.name}: a single request is answered`, r.status === 200 && r.body.length > 0, `${r.status}`);
  expected[k.name] = r.body;
}

const before = rss(server.pid);

// One round: 200 of every kind, interleaved, at most 20 open at once (the agent queues the rest).
async function round() {
  const all = [];
  for (let i = 0; i < 200; ++i) for (const k of kinds) all.push(request(server, k).then((r) => ({ k, r }), (e) => ({ k, e })));
  const results = await Promise.all(all);
  const wrong = results.filter(({ k, r }) => !r || r.status !== 200 || !r.body.equals(expected[k.name]));
  return { count: results.length, wrong: wrong.length, first: wrong[0] };
}
const first = await round();
check(`round 1: ${first.count} answers, every one as a single request's`, first.wrong === 0,
      first.first ? `${first.wrong} wrong, e.g. ${first.first.k.name}: ${first.first.e ?? first.first.r.status}` : "");
const afterFirst = rss(server.pid);
const second = await round();
check(`round 2: ${second.count} answers, every one as a single request's`, second.wrong === 0, `${second.wrong} wrong`);
const afterSecond = rss(server.pid);
check("memory after a second round is where the first left it (within 10 % + 16 MB)",
      afterSecond <= afterFirst * 1.1 + 16384, `${before} kB before, ${afterFirst} kB -> ${afterSecond} kB`);

// Clients that hang up mid-download: each asks for 20 animations on one connection (pipelined, so
// the server is still writing when the client goes), reads the first bytes and closes.
let cut = 0;
const ask = `POST /api/animation HTTP/1.1\r\nHost: 127.0.0.1:${server.port}\r\nContent-Type: application/json\r\n` +
            `Content-Length: ${Buffer.byteLength(keys)}\r\n\r\n${keys}`;
await Promise.all(Array.from({ length: 50 }, () => new Promise((resolve) => {
  const socket = net.connect(server.port, "127.0.0.1", () => socket.write(ask.repeat(20)));
  socket.once("data", () => { ++cut; socket.destroy(); resolve(); });
  socket.on("error", resolve);
  socket.on("close", resolve);
})));
check("50 clients hung up mid-download", cut === 50, `${cut}`);
const after = await request(server, kinds[3]);
check("the next request is answered as before", after.status === 200 && after.body.equals(expected.animation), `${after.status}`);
const stopped = await server.stop();
check("the server stops cleanly (SIGTERM: exit 0)", stopped.code === 0, `${stopped.code} ${stopped.signal}`);
check("no file left behind in the temporary folder", scratch() === scratchBefore, `${scratchBefore} -> ${scratch()}`);
finish();
