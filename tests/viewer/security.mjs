// The viewer's server (issue 9, security): only its own assets and the set, no path traversal
// (404), Host and Origin must be the server's own (403, the DNS-rebinding guard), request
// bodies are limited (413), it listens on loopback only and alone on its port, and SIGTERM
// stops it cleanly.
// Usage: node security.mjs MULTIMORPH SET.glb WORK_DIR
import http from "node:http";
import { spawnSync } from "node:child_process";
import { readFileSync } from "node:fs";
import { startView, checklist } from "./view_server.mjs";

const [mm, set] = process.argv.slice(2);
const server = await startView(mm, set);
const { check, finish } = checklist();

// A raw request: the path is sent as written (no normalization of ../), any Host header.
// Host null: none sent. A body is sent with its Content-Length unless chunked.
function request({ path = "/", method = "GET", headers = {}, body = null, chunked = false }) {
  const all = { Host: `127.0.0.1:${server.port}`, ...headers };
  if (all.Host === null) delete all.Host;
  if (body && !chunked) all["Content-Length"] = Buffer.byteLength(body);
  return new Promise((resolve, reject) => {
    const req = http.request({ host: "127.0.0.1", port: server.port, path, method, headers: all, setHost: false },
      (res) => {
        const chunks = [];
        res.on("data", (c) => chunks.push(c));
        res.on("end", () => resolve({ status: res.statusCode, headers: res.headers, body: Buffer.concat(chunks) }));
      });
    req.on("error", (e) => (e.code === "EPIPE" || e.code === "ECONNRESET" ? null : reject(e)));  // refused mid-upload
    if (body) req.write(body);
    req.end();
  });
}

for (const [path, type] of [["/", "text/html"], ["/index.html", "text/html"], ["/viewer.js", "text/javascript"], ["/style.css", "text/css"]]) {
  const r = await request({ path });
  check(`GET ${path} is served`, r.status === 200 && r.headers["content-type"].startsWith(type), `${r.status} ${r.headers["content-type"]}`);
}
const start = await request({ path: "/settings.json" });
check("GET /settings.json is served (the page's start settings)", start.status === 200 &&
      start.headers["content-type"].startsWith("application/json") && JSON.parse(start.body).objects > 0, String(start.status));
const glb = await request({ path: "/set.glb" });
check("GET /set.glb is the given file byte for byte", glb.status === 200 && glb.body.equals(readFileSync(set)));

for (const path of ["/../../../../etc/passwd", "/%2e%2e/%2e%2e/etc/passwd", "/..%2f..%2fetc%2fpasswd", "//etc/passwd",
                    "/etc/passwd", `/${set}`, "/set.glb/../../etc/passwd", "/index.html%00", "/nothing"]) {
  const r = await request({ path });
  check(`GET ${path} is 404`, r.status === 404, String(r.status));
}

for (const host of ["evil.example", `evil.example:${server.port}`, "127.0.0.1:1", "", null]) {
  const r = await request({ headers: { Host: host } });
  check(host === null ? "a request without Host is refused" : `Host '${host}' is refused`, r.status === 403, String(r.status));
}
check("Host localhost:PORT is served", (await request({ headers: { Host: `localhost:${server.port}` } })).status === 200);
for (const origin of ["http://evil.example", `http://evil.example:${server.port}`, "null", `https://127.0.0.1:${server.port}`]) {
  const r = await request({ path: "/set.glb", headers: { Origin: origin } });
  check(`Origin '${origin}' is refused`, r.status === 403, String(r.status));
}
check("its own Origin is served", (await request({ headers: { Origin: `http://127.0.0.1:${server.port}` } })).status === 200);

for (const chunked of [false, true]) {
  const big = await request({ method: "POST", body: Buffer.alloc((1 << 20) + 1), chunked });
  check(`a request body over 1 MiB${chunked ? " sent chunked" : ""} is refused with 413`, big.status === 413, String(big.status));
}
for (const path of ["/api/positions", "/api/blend"]) {
  const r = await request({ path });
  check(`GET ${path} is not an asset (404)`, r.status === 404, String(r.status));
}
const positions = JSON.stringify({ weights: [1, 0, 0], method: "rigid" });
for (const origin of ["http://evil.example", "null"]) {
  const r = await request({ path: "/api/positions", method: "POST", headers: { Origin: origin }, body: positions });
  check(`POST /api/positions from Origin '${origin}' is refused`, r.status === 403, String(r.status));
}
const bigWeights = await request({ path: "/api/positions", method: "POST", body: `{"weights": [${"0,".repeat(600000)}0]}` });
check("a weight list over 1 MiB is refused with 413", bigWeights.status === 413, String(bigWeights.status));
const post = await request({ method: "POST", body: "x" });
check("POST outside the API is not served (405)", post.status === 405, String(post.status));
check("responses carry nosniff and a same-origin CSP",
      glb.headers["x-content-type-options"] === "nosniff" && /default-src 'self'/.test(glb.headers["content-security-policy"]));

// Bound to 127.0.0.1 only: the kernel's socket table lists the listening address (no traffic
// to any other address is needed to see it).
const port = server.port.toString(16).toUpperCase().padStart(4, "0");
const listening = readFileSync("/proc/net/tcp", "utf8").split("\n").map((l) => l.trim().split(/\s+/))
  .filter((f) => f[1]?.endsWith(`:${port}`) && f[3] === "0A").map((f) => f[1]);
check("listens on 127.0.0.1 only", listening.length === 1 && listening[0] === `0100007F:${port}`, listening.join(" "));

const second = spawnSync(mm, ["view", set, "--port", String(server.port)], { encoding: "utf8", timeout: 10000 });
check("a second server on the same port is refused (no SO_REUSEPORT)", second.status === 3, `exit ${second.status}: ${second.stderr.trim()}`);

const { code, out } = await server.stop();
check("SIGTERM stops it with exit code 0", code === 0 && /stopped/.test(out), `exit ${code}`);
finish();
