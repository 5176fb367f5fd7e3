// The viewer's HTTP API (issue 9): every export equals, byte for byte, what the CLI writes for
// the same set and settings (blend, animate -o, animate --save-settings), in-betweens and the rigid
// method included; /api/positions gives blend's positions as float32 (issue 18); bad requests are
// 400 with a one-line message, a foreign Origin is 403, a large body 413; /originals.glb exists only
// when `view` made plain meshes compatible itself, with one node per input.
// Usage: node api.mjs MULTIMORPH SET.glb WORK_DIR (WORK_DIR/shapes holds the set's input meshes)
import http from "node:http";
import { spawnSync } from "node:child_process";
import { mkdirSync, readFileSync, writeFileSync } from "node:fs";
import { startView, checklist } from "./view_server.mjs";

const [mm, set, work] = process.argv.slice(2);
const { check, finish } = checklist();
const cli = `${work}/cli`;
mkdirSync(cli, { recursive: true });

function run(...args) {
  const r = spawnSync(mm, args, { encoding: "utf8" });
  if (r.status !== 0) throw new Error(`multimorph ${args.join(" ")}: exit ${r.status}: ${r.stderr}`);
}

// A request to `server`; Host is the server's own unless given (null: none).
function request(server, { path, method = "POST", headers = {}, body = null }) {
  const all = { Host: `127.0.0.1:${server.port}`, ...headers };
  if (body !== null) all["Content-Length"] = Buffer.byteLength(body);
  return new Promise((resolve, reject) => {
    const req = http.request({ host: "127.0.0.1", port: server.port, path, method, headers: all, setHost: false }, (res) => {
      const chunks = [];
      res.on("data", (c) => chunks.push(c));
      res.on("end", () => resolve({ status: res.statusCode, headers: res.headers, body: Buffer.concat(chunks) }));
    });
    req.on("error", (e) => (e.code === "EPIPE" || e.code === "ECONNRESET" ? null : reject(e)));  // refused mid-upload
    if (body !== null) req.write(body);
    req.end();
  });
}

// A 400 whose body is one line of text that matches `pattern`.
function badRequest(r, pattern) {
  const text = r.body.toString();
  return r.status === 400 && r.headers["content-type"].startsWith("text/plain") && /^[^\n]+\n$/.test(text) && pattern.test(text);
}

// The JSON chunk of a .glb.
function glbJson(bytes) {
  return JSON.parse(bytes.subarray(20, 20 + bytes.readUInt32LE(12)).toString());
}

const server = await startView(mm, set);

// ---- blend: the same bytes as `multimorph blend -o blend.FORMAT` (the file's stem names a glTF mesh)
const blends = [
  { format: "obj", body: { weights: [0.2, 0.3, 0.5], mode: "relative", base: 0 }, args: ["--mode", "relative", "--base", "cube"] },
  { format: "obj", body: { weights: [0.2, 0.3, 0.5], mode: "average" }, args: ["--mode", "average"] },
  { format: "glb", body: { weights: [0.25, 1, 0.5], mode: "relative", base: 1, base_weight_counts: true, normals: false },
    args: ["--mode", "relative", "--base", "sphere", "--base-weight-counts", "--no-normals"] },
  { format: "glb", body: { weights: [0.1, 0.6, 0.3], mode: "average" }, args: ["--mode", "average"] },
  { format: "ply", body: { weights: [0, 0, 0], mode: "mean" }, args: ["--mode", "mean"] },
  { format: "obj", body: { weights: [1, 2, 1], mode: "average", base: null, base_weight_counts: null }, args: ["--mode", "average"] },
  { format: "stl", body: { weights: [0.5, -0.25, 0.75] }, args: [] },
];
for (const [i, b] of blends.entries()) {
  const dir = `${cli}/blend${i}`;
  mkdirSync(dir, { recursive: true });
  run("blend", set, "--weights", b.body.weights.join(","), ...b.args, "-o", `${dir}/blend.${b.format}`);
  const r = await request(server, { path: `/api/blend?format=${b.format}`, body: JSON.stringify(b.body) });
  check(`blend ${b.format} ${JSON.stringify(b.body)} equals the CLI's file`,
        r.status === 200 && r.body.equals(readFileSync(`${dir}/blend.${b.format}`)), `${r.status} ${r.body.length} bytes`);
  if (i === 0 || i === 2)
    check(`blend ${b.format} is a download with its type`,
          r.headers["content-disposition"] === `attachment; filename="blend.${b.format}"` &&
          r.headers["content-type"] === (b.format === "obj" ? "model/obj" : "model/gltf-binary"),
          `${r.headers["content-disposition"]} ${r.headers["content-type"]}`);
}
for (const [what, path, body, pattern] of [
  ["a wrong weight count", "/api/blend?format=obj", { weights: [1, 0] }, /weights: 2 values for 3 objects/],
  ["a base out of range", "/api/blend?format=obj", { weights: [1, 0, 0], base: 3 }, /base/],
  ["an unknown mode", "/api/blend?format=obj", { weights: [1, 0, 0], mode: "median" }, /mode 'median'/],
  ["average weights summing to 0", "/api/blend?format=obj", { weights: [1, -1, 0], mode: "average" }, /sum/],
  ["an unknown format", "/api/blend?format=docx", { weights: [1, 0, 0] }, /format 'docx'/],
  ["no format", "/api/blend", { weights: [1, 0, 0] }, /format/],
]) {
  const r = await request(server, { path, body: JSON.stringify(body) });
  check(`blend with ${what} is 400`, badRequest(r, pattern), `${r.status} ${r.body.toString().trim()}`);
}
const notJson = await request(server, { path: "/api/blend?format=obj", body: "{weights" });
check("blend with a body that is not JSON is 400", badRequest(notJson, /not valid JSON/), `${notJson.status} ${notJson.body.toString().trim()}`);

// ---- in-betweens and the rigid method: blend's bytes; /api/positions: blend's positions as float32
const ib = [{ object: 1, target: 2, weight: 0.4 }];
const paths = [
  { format: "obj", body: { weights: [0, 0, 0.7], inbetweens: ib }, args: ["--inbetween", "sphere=cone@0.4"] },
  { format: "obj", body: { weights: [0, 0, 1.2], inbetweens: ib, inbetween_path: "smooth" },
    args: ["--inbetween", "sphere=cone@0.4", "--inbetween-path", "smooth"] },
  { format: "glb", body: { weights: [0.2, 0, 0.5], mode: "average", inbetweens: ib, inbetween_path: "smooth" },
    args: ["--mode", "average", "--inbetween", "sphere=cone@0.4", "--inbetween-path", "smooth"] },
  { format: "obj", body: { weights: [0, 0.3, 0.6], method: "rigid" }, args: ["--method", "rigid"] },
  { format: "obj", body: { weights: [0.5, 0, 0.6], base: 1, method: "rigid" }, args: ["--method", "rigid", "--base", "sphere"] },
  { format: "obj", body: { weights: [0, 0, 0.7], method: "rigid", inbetweens: ib }, args: ["--method", "rigid", "--inbetween", "sphere=cone@0.4"] },
];
const floats = (bytes) => new Float32Array(bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.length));
const objPositions = (file) => readFileSync(file, "utf8").split("\n").filter((l) => l.startsWith("v "))
  .flatMap((l) => l.split(/\s+/).slice(1, 4).map(Number));
for (const [i, b] of paths.entries()) {
  const dir = `${cli}/paths${i}`;
  mkdirSync(dir, { recursive: true });
  run("blend", set, "--weights", b.body.weights.join(","), ...b.args, "-o", `${dir}/blend.${b.format}`);
  const r = await request(server, { path: `/api/blend?format=${b.format}`, body: JSON.stringify(b.body) });
  check(`blend ${b.format} ${JSON.stringify(b.body)} equals the CLI's file`,
        r.status === 200 && r.body.equals(readFileSync(`${dir}/blend.${b.format}`)), `${r.status} ${r.body.toString().slice(0, 200).trim()}`);
  if (b.format !== "obj") continue;
  // The CLI's positions are the double blend in shortest decimals; the server's their float32.
  run("blend", set, "--weights", b.body.weights.join(","), ...b.args, "--no-normals", "-o", `${dir}/positions.obj`);
  const ref = objPositions(`${dir}/positions.obj`);
  const p = await request(server, { path: "/api/positions", body: JSON.stringify(b.body) });
  const mine = p.status === 200 ? floats(p.body) : new Float32Array();
  const exact = mine.length === ref.length && ref.every((x, k) => Math.fround(x) === mine[k]);
  check(`positions ${JSON.stringify(b.body)} are blend's, rounded to float32`, p.status === 200 && exact &&
        p.headers["content-type"] === "application/octet-stream" && /^app;dur=[0-9.]+$/.test(p.headers["server-timing"] ?? ""),
        `${p.status} ${mine.length}/${ref.length} values ${p.headers["server-timing"]}`);
}
for (const [what, body, pattern] of [
  ["a wrong weight count", { weights: [1, 0] }, /weights: 2 values for 3 objects/],
  ["NaN (not JSON)", '{"weights": [NaN, 0, 0]}', /not valid JSON/],
  ["a weight that overflows to infinity", '{"weights": [1e999, 0, 0], "method": "rigid"}', /weight 0 is not finite|not valid JSON/],
  ["a weight that is null", { weights: [null, 0, 0] }, /weights: expected a list of numbers/],
  ["a weight that is a string", { weights: ["1", 0, 0] }, /weights: expected a list of numbers/],
  ["an unknown base", { weights: [1, 0, 0], base: 3, method: "rigid" }, /base: expected an object index from 0 to 2/],
  ["a base by name", { weights: [1, 0, 0], base: "cube" }, /base: expected an object index/],
  ["an unknown method", { weights: [1, 0, 0], method: "curvy" }, /unknown blend method 'curvy'/],
  ["a method that is not a string", { weights: [1, 0, 0], method: 1 }, /method: expected linear or rigid/],
  ["an unknown in-between path", { weights: [1, 0, 0], inbetweens: ib, inbetween_path: "wiggly" }, /unknown in-between path 'wiggly'/],
  ["in-betweens that are not a list", { weights: [1, 0, 0], inbetweens: { object: 1 } }, /inbetweens: expected a list/],
  ["an in-between without a weight", { weights: [1, 0, 0], inbetweens: [{ object: 1, target: 2 }] }, /inbetweens\[0\]\.weight: expected a number/],
  ["an in-between of an unknown object", { weights: [1, 0, 0], inbetweens: [{ object: 7, target: 2, weight: 0.5 }] },
    /inbetweens\[0\]\.object: expected an object index from 0 to 2/],
  ["an in-between at weight 1", { weights: [1, 0, 0], inbetweens: [{ object: 1, target: 2, weight: 1 }] }, /not strictly between 0 and 1/],
  ["an in-between at weight 0", { weights: [1, 0, 0], inbetweens: [{ object: 1, target: 2, weight: 0 }] }, /not strictly between 0 and 1/],
  ["the base as an in-between", { weights: [1, 0, 0], inbetweens: [{ object: 0, target: 2, weight: 0.5 }] }, /the base \(object 0\)/],
  ["the base as a target", { weights: [1, 0, 0], method: "rigid", inbetweens: [{ object: 1, target: 0, weight: 0.5 }] }, /the base \(object 0\)/],
  ["an in-between given twice", { weights: [1, 0, 0], inbetweens: [ib[0], { ...ib[0], weight: 0.6 }] }, /object 1 is given twice/],
  ["a weight on an in-between", { weights: [0, 0.5, 0.5], inbetweens: ib }, /takes no weight of its own/],
  ["average weights summing to 0", { weights: [1, 0, -1], mode: "average", method: "rigid" }, /sum/],
]) {
  const r = await request(server, { path: "/api/positions", body: typeof body === "string" ? body : JSON.stringify(body) });
  check(`positions with ${what} is 400`, badRequest(r, pattern), `${r.status} ${r.body.toString().trim()}`);
}
const startSettings = await request(server, { path: "/settings.json", method: "GET" });
const start = startSettings.status === 200 ? JSON.parse(startSettings.body) : {};
check("/settings.json: settings without keys, method linear, no in-betweens (view without options)",
      startSettings.headers["content-type"]?.startsWith("application/json") && start.objects === 3 && start.keys?.length === 0 &&
      start.method === undefined && start.inbetweens === undefined, `${startSettings.status} ${startSettings.body.toString().trim()}`);

// ---- animation and settings: the same bytes as `animate -o` and `animate --save-settings`
const keys = {
  multimorph_animation: 1, objects: 3, interpolation: "cubic", mode: "relative", base: 0,
  keys: [{ time: 0, weights: [1, 0, 0] }, { time: 1.5, point: [0.1, -0.2] }],
};
writeFileSync(`${cli}/keys.json`, JSON.stringify(keys));
run("animate", set, "--keys", `${cli}/keys.json`, "-o", `${cli}/anim.glb`, "--save-settings", `${cli}/animation.xml`);
run("animate", set, "--keys", `${cli}/keys.json`, "--save-settings", `${cli}/animation.json`);
const anim = await request(server, { path: "/api/animation", body: JSON.stringify(keys) });
check("animation equals `animate -o` for two keys", anim.status === 200 && anim.body.equals(readFileSync(`${cli}/anim.glb`)) &&
      anim.headers["content-type"] === "model/gltf-binary", `${anim.status} ${anim.body.length} bytes`);
for (const format of ["xml", "json"]) {
  const r = await request(server, { path: `/api/settings?format=${format}`, body: JSON.stringify(keys) });
  check(`settings as ${format} equal \`animate --save-settings animation.${format}\``,
        r.status === 200 && r.body.equals(readFileSync(`${cli}/animation.${format}`)) &&
        r.headers["content-disposition"] === `attachment; filename="animation.${format}"`, `${r.status} ${r.body.toString().trim()}`);
}
const parsed = await request(server, { path: "/api/settings/parse", body: readFileSync(`${cli}/animation.xml`) });
const p = parsed.status === 200 ? JSON.parse(parsed.body) : {};
const pointKey = p.keys?.[1] ?? {};
check("parse of an XML file gives its settings as JSON with every key's weights",
      parsed.headers["content-type"]?.startsWith("application/json") && p.interpolation === "cubic" && p.keys.length === 2 &&
      JSON.stringify(p.keys[0].weights) === "[1,0,0]" && pointKey.time === 1.5 &&
      JSON.stringify(pointKey.point) === "[0.1,-0.2]" && pointKey.weights?.length === 3 &&
      Math.abs(pointKey.weights.reduce((a, b) => a + b, 0) - 1) < 1e-12, `${parsed.status} ${JSON.stringify(pointKey)}`);
// Sent back as the page sends keys: a point key by its point alone.
const back = { ...p, keys: p.keys?.map((k) => (k.point ? { time: k.time, point: k.point } : k)) };
const again = await request(server, { path: "/api/settings?format=xml", body: JSON.stringify(back) });
check("the parsed JSON saves back as the same XML file", again.status === 200 && again.body.equals(readFileSync(`${cli}/animation.xml`)));

const duplicate = { ...keys, keys: [{ time: 1, weights: [1, 0, 0] }, { time: 1, weights: [0, 1, 0] }] };
for (const path of ["/api/settings/parse", "/api/settings?format=json", "/api/animation"]) {
  const r = await request(server, { path, body: JSON.stringify(duplicate) });
  check(`${path} refuses a duplicate key time (400)`, badRequest(r, /^settings: key 2: .*exists already/), `${r.status} ${r.body.toString().trim()}`);
}
const four = await request(server, { path: "/api/settings/parse", body: JSON.stringify({ ...keys, objects: 4, keys: [] }) });
check("settings for another object count are 400", badRequest(four, /settings for 4 objects, the set has 3/), `${four.status} ${four.body.toString().trim()}`);
const oneKey = await request(server, { path: "/api/animation", body: JSON.stringify({ ...keys, keys: keys.keys.slice(0, 1) }) });
check("an animation of one key is 400", badRequest(oneKey, /at least two keys/), `${oneKey.status} ${oneKey.body.toString().trim()}`);
const garbage = await request(server, { path: "/api/settings/parse", body: "keys: none" });
check("settings that are neither XML nor JSON are 400", badRequest(garbage, /neither XML nor JSON/), `${garbage.status} ${garbage.body.toString().trim()}`);

// ---- the guards apply to the API
const body = JSON.stringify({ weights: [1, 0, 0] });
const foreign = await request(server, { path: "/api/blend?format=obj", headers: { Origin: "http://evil.example" }, body });
check("a POST from a foreign Origin is 403", foreign.status === 403, String(foreign.status));
const own = await request(server, { path: "/api/blend?format=obj", headers: { Origin: `http://127.0.0.1:${server.port}` }, body });
check("a POST from its own Origin is served", own.status === 200, String(own.status));
const big = await request(server, { path: "/api/settings/parse", body: Buffer.alloc((1 << 20) + 1, 32) });
check("a body over 1 MiB is 413", big.status === 413, String(big.status));
const fits = await request(server, { path: "/api/settings/parse", body: " ".repeat(1 << 19) + JSON.stringify(keys) });
check("a settings body under 1 MiB is read", fits.status === 200, String(fits.status));
const originals = await request(server, { path: "/originals.glb", method: "GET" });
check("/originals.glb is 404 for a set file", originals.status === 404, String(originals.status));
const { code } = await server.stop();
check("view on the set stops with exit code 0", code === 0, `exit ${code}`);

// ---- view's --blend-method, --inbetween and --inbetween-path: the settings the page starts with
{
  const v = await startView(mm, [set, "--blend-method", "rigid", "--inbetween", "sphere=cone@0.4", "--inbetween-path", "smooth"]);
  const r = await request(v, { path: "/settings.json", method: "GET" });
  const j = r.status === 200 ? JSON.parse(r.body) : {};
  check("view --blend-method rigid --inbetween sphere=cone@0.4 --inbetween-path smooth: /settings.json holds them",
        j.method === "rigid" && j.inbetween_path === "smooth" && JSON.stringify(j.inbetweens) === '[{"object":1,"target":2,"weight":0.4}]',
        r.body.toString().trim());
  await v.stop();
}

// ---- view on plain meshes: made compatible as `compat` makes them, originals served
const meshes = [`${work}/shapes/cube.obj`, `${work}/shapes/sphere.obj`];
const options = ["-g", "octa:16", "--no-measure"];
run("compat", ...meshes, ...options, "-o", `${cli}/compat`);
const plain = await startView(mm, [...meshes, ...options]);
const plainSet = await request(plain, { path: "/set.glb", method: "GET" });
check("view on plain meshes serves the set `compat` writes with the same options",
      plainSet.status === 200 && plainSet.body.equals(readFileSync(`${cli}/compat/set.glb`)), `${plainSet.status}`);
const orig = await request(plain, { path: "/originals.glb", method: "GET" });
let detail = String(orig.status);
let ok = orig.status === 200 && orig.headers["content-type"] === "model/gltf-binary";
if (ok) {
  const j = glbJson(orig.body);
  detail = JSON.stringify(j.nodes);
  ok = j.nodes.length === 2 && j.nodes[0].name === "cube" && j.nodes[1].name === "sphere" &&
       JSON.stringify(j.scenes[0].nodes) === "[0,1]";
  // Each node's mesh: its input's own vertices and triangles, in its own coordinates.
  for (const [i, file] of meshes.entries()) {
    const lines = readFileSync(file, "utf8").split("\n");
    const v = lines.filter((l) => l.startsWith("v ")).map((l) => l.split(/\s+/).slice(1, 4).map(Number));
    const f = lines.filter((l) => l.startsWith("f ")).length;
    const prim = j.meshes[j.nodes[i].mesh].primitives[0];
    const pos = j.accessors[prim.attributes.POSITION];
    const lo = [0, 1, 2].map((k) => Math.fround(Math.min(...v.map((x) => x[k]))));
    ok &&= pos.count === v.length && j.accessors[prim.indices].count === 3 * f &&
           JSON.stringify(pos.min) === JSON.stringify(lo);
    detail += ` ${i}: ${pos.count}/${v.length} vertices, ${j.accessors[prim.indices].count / 3}/${f} faces`;
  }
}
check("/originals.glb holds each input's own mesh, one named node per object", ok, detail);
await plain.stop();

const setWithOptions = spawnSync(mm, ["view", set, "-g", "octa:4"], { encoding: "utf8", timeout: 10000 });
check("compat options with a set file are a usage error (exit 2)", setWithOptions.status === 2 &&
      setWithOptions.stderr.trim().split("\n").length === 1, `exit ${setWithOptions.status}: ${setWithOptions.stderr.trim()}`);
for (const [args, what] of [[["--simplify", "100"], "usage"], [[], "file"]]) {
  const inputs = what === "file" ? [meshes[0], `${work}/missing.obj`] : meshes;
  const c = spawnSync(mm, ["compat", ...inputs, ...args, "-o", `${cli}/refused`], { encoding: "utf8" });
  const v = spawnSync(mm, ["view", ...inputs, ...args], { encoding: "utf8", timeout: 10000 });
  check(`a ${what} error of view on meshes is compat's (same message and exit code)`,
        v.status === c.status && v.status !== 0 && v.stderr === c.stderr, `view ${v.status} '${v.stderr.trim()}', compat ${c.status}`);
}
finish();
