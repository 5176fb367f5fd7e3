// Writes a compatible set whose targets move only part of the base (so that `animate` stores
// them as sparse accessors) as a plain dense set.glb: objects "block" (the OBJ given),
// "stretched" (x > 0 pushed out by 0.3 x) and "lifted" (y > 0.25 raised by 0.2 + 0.1 x, tilting the top).
// Usage: node partial_set.mjs BASE.obj OUT.glb
import { readFileSync, writeFileSync } from "node:fs";

const [objPath, outPath] = process.argv.slice(2);
const v = [], f = [];
for (const line of readFileSync(objPath, "utf8").split("\n")) {
  const w = line.trim().split(/\s+/);
  if (w[0] === "v") v.push(w.slice(1, 4).map(Number));
  if (w[0] === "f") f.push(...w.slice(1, 4).map((s) => parseInt(s, 10) - 1));
}
if (v.length === 0 || f.length === 0) throw new Error(`${objPath}: no triangles`);

const shapes = [v, v.map(([x, y, z]) => [x > 0 ? 1.3 * x : x, y, z]), v.map(([x, y, z]) => [x, y > 0.25 ? y + 0.2 + 0.1 * x : y, z])];
const names = ["block", "stretched", "lifted"];
const parts = [], views = [], accessors = [];
let offset = 0;
const add = (array, extra, target = 34962) => {
  const bytes = Buffer.from(array.buffer);
  views.push({ buffer: 0, byteOffset: offset, byteLength: bytes.length, target });
  parts.push(bytes);
  offset += bytes.length;
  accessors.push({ bufferView: views.length - 1, ...extra });
  return accessors.length - 1;
};
const vec3 = (points) => {
  const a = new Float32Array(points.flat());
  const min = [0, 1, 2].map((k) => Math.min(...points.map((p) => Math.fround(p[k]))));
  const max = [0, 1, 2].map((k) => Math.max(...points.map((p) => Math.fround(p[k]))));
  return add(a, { componentType: 5126, type: "VEC3", count: points.length, min, max });
};
const position = vec3(shapes[0]);
const indices = add(new Uint32Array(f), { componentType: 5125, type: "SCALAR", count: f.length }, 34963);
const targets = shapes.slice(1).map((s) => ({ POSITION: vec3(s.map((p, i) => p.map((x, k) => x - v[i][k]))) }));
const gltf = {
  asset: { version: "2.0", generator: "multimorph tests/clients/partial_set.mjs" },
  scene: 0, scenes: [{ nodes: [0] }], nodes: [{ name: names[0], mesh: 0 }],
  meshes: [{ name: names[0], primitives: [{ attributes: { POSITION: position }, indices, targets }],
             weights: [0, 0], extras: { targetNames: names.slice(1) } }],
  accessors, bufferViews: views, buffers: [{ byteLength: offset }],
};
let json = Buffer.from(JSON.stringify(gltf));
json = Buffer.concat([json, Buffer.alloc((4 - (json.length % 4)) % 4, 0x20)]);
const bin = Buffer.concat(parts);  // every part is a multiple of 4 bytes
const u32 = (x) => { const b = Buffer.alloc(4); b.writeUInt32LE(x); return b; };
writeFileSync(outPath, Buffer.concat([Buffer.from("glTF"), u32(2), u32(28 + json.length + bin.length),
  u32(json.length), Buffer.from("JSON"), json, u32(bin.length), Buffer.from("BIN\0"), bin]));
