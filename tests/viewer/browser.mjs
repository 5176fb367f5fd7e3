// The viewer page in headless Chromium (Debian's, driven by playwright-core), on a set of four
// objects: it loads the set; a click in the morphing polygon shows weights that sum to 100 % and
// agree with `multimorph blend --polygon` for the same point, and changes the picture; the
// page's blended positions equal blend's output (within 1e-5 of the diagonal) in every
// interpretation; the tetrahedron picker's weights are `blend --tetra`'s; the key table refuses
// a duplicate time, plays (the picture changes), and its shapes at the frame times are
// `animate --frames`' (linear, step, cubic; relative and average); the exports (shape, PNG, animation GLB, settings saved
// and loaded again) are the CLI's files byte for byte; the original-over-remesh overlay; the
// canvas is `render`'s picture of the base, and a blend shades with `blend`'s corner normals.
// Screenshots of the main states go to WORK_DIR (and to MM_VIEW_SCREENSHOTS when set, e.g. docs/).
// Usage: node browser.mjs MULTIMORPH SET.glb WORK_DIR (WORK_DIR/shapes: the set's plain meshes)
import { execFileSync, spawn } from "node:child_process";
import { copyFileSync, mkdirSync, readFileSync, readdirSync, writeFileSync } from "node:fs";
import { join } from "node:path";
import { startView, openPage, checklist } from "./view_server.mjs";

// `multimorph view ARGS...` on a free port: { url, stop() } once it prints its URL (plain meshes
// are made compatible first, so this may take a while), or null when it exits without one.
function startViewOn(args) {
  const child = spawn(mm, ["view", ...args], { stdio: ["ignore", "pipe", "inherit"] });
  let out = "";
  const exited = new Promise((resolve) => child.on("exit", resolve));
  return new Promise((resolve) => {
    child.on("exit", () => resolve(null));
    child.stdout.on("data", (chunk) => {
      out += chunk;
      const m = out.match(/http:\/\/127\.0\.0\.1:\d+\//);
      if (m) resolve({ url: m[0], stop() { child.kill("SIGTERM"); return exited; } });
    });
  });
}

const TOLERANCE = 1e-5;  // of the bounding-box diagonal: float32 deltas on the GPU's side
const [mm, set, work] = process.argv.slice(2);
const { check, finish } = checklist();
const expectedErrors = [];  // patterns of the errors a check provokes on the page, one each

const server = await startView(mm, set);
const { browser, page, errors } = await openPage(server.url);

const screenshot = async (name) => {
  const file = join(work, `view_${name}.png`);
  await page.screenshot({ path: file });
  if (process.env.MM_VIEW_SCREENSHOTS) copyFileSync(file, join(process.env.MM_VIEW_SCREENSHOTS, `view_${name}.png`));
};
// Waits for two animation frames (the page renders on the next one), then counts the canvas
// pixels that differ from the previous call's picture.
const changedPixels = () => page.evaluate(async () => {
  await new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
  const gl = document.getElementById("canvas");
  const c = Object.assign(document.createElement("canvas"), { width: gl.width, height: gl.height });
  const ctx = c.getContext("2d");
  ctx.drawImage(gl, 0, 0);
  const now = ctx.getImageData(0, 0, c.width, c.height).data;
  const before = window.__testPicture;
  window.__testPicture = now;
  if (!before) return -1;
  let n = 0;
  for (let i = 0; i < now.length; i += 4)
    if (now[i] !== before[i] || now[i + 1] !== before[i + 1] || now[i + 2] !== before[i + 2]) ++n;
  return n;
});
// Clicks the polygon (or another picker's SVG) at the space point p ([x, y], y up), scrolled into
// the panel's view first (the panel scrolls to whatever a check used last).
const clickSpace = async ([x, y], id = "space") => {
  await page.locator(`#${id}`).scrollIntoViewIfNeeded();
  const at = await page.evaluate(([x, y, id]) => {
    const svg = document.getElementById(id);
    const s = new DOMPoint(x, -y).matrixTransform(svg.getScreenCTM());
    return [s.x, s.y];
  }, [x, y, id]);
  await page.mouse.click(at[0], at[1]);
};
// Clicks `selector` and returns the bytes of the download it starts.
const download = async (selector) => {
  const [file] = await Promise.all([page.waitForEvent("download", { timeout: 60000 }), page.click(selector)]);
  return { name: file.suggestedFilename(), bytes: readFileSync(await file.path()) };
};
const statusText = () => page.locator("#status").textContent();
// Whether the server answers POST /`path` (the export API): 404/405 where it has none yet. Asked
// from here, not from the page: a refused fetch would log an error on the page.
const served = async (path) => {
  const r = await fetch(`${server.url}${path}`, { method: "POST", body: "{}", headers: { "Content-Type": "application/json" } });
  return ![404, 405].includes(r.status);
};
const worstDifference = (ref, mine) => {
  let worst = ref.length * 3 === mine.length ? 0 : Infinity;
  ref.forEach((p, v) => p.forEach((x, k) => { worst = Math.max(worst, Math.abs(x - mine[3 * v + k])); }));
  return worst;
};
const readObj = (file) => readFileSync(file, "utf8").split("\n").filter((l) => l.startsWith("v "))
  .map((l) => l.split(/\s+/).slice(1, 4).map(Number));
// `multimorph blend` for the page's current point and interpretation: its printed weights and positions.
const cliBlend = (state, names, tag) => {
  const out = join(work, `blend_${tag}.obj`);
  const { mode, base, baseWeightCounts } = state.interpretation;
  const where = state.tetra ? ["--tetra", state.tetra.point.join(",")] : ["--polygon", state.point.join(",")];
  const args = ["blend", set, ...where, "--mode", mode, "--no-normals", "-o", out];
  if (mode === "relative") args.push("--base", names[base]);
  if (baseWeightCounts) args.push("--base-weight-counts");
  const printed = execFileSync(mm, args, { encoding: "utf8" });
  const weights = names.map((n) => Number(printed.match(new RegExp(`\\b${n}=([-0-9.e+]+)`))[1]));
  return { weights, positions: readObj(out) };
};
const diagonal = (v) => {
  const lo = [0, 1, 2].map((k) => Math.min(...v.map((p) => p[k])));
  const hi = [0, 1, 2].map((k) => Math.max(...v.map((p) => p[k])));
  return Math.hypot(...hi.map((h, k) => h - lo[k]));
};

try {
  check("the page loads the set", await page.evaluate(() => document.body.dataset.ready) === "true", errors.join("; "));
  const icon = await fetch(new URL("favicon.svg", server.url));
  check("the favicon is served", icon.status === 200 && (icon.headers.get("content-type") || "").startsWith("image/svg+xml"),
        `${icon.status} ${icon.headers.get("content-type")}`);
  const names = await page.evaluate(() => window.__mm.names);
  check("the objects' names are at the polygon's vertices",
        JSON.stringify(await page.locator("#space text").allTextContents()) === JSON.stringify(names), names.join(","));
  await changedPixels();
  await screenshot("start");

  // The canvas looks like `multimorph render` of the same shape at its size: the same framing,
  // normals, material and light (antialiasing differs along the silhouette and the edges).
  const size = await page.evaluate(() => { const c = document.getElementById("canvas"); return [c.width, c.height]; });
  const rendered = join(work, "render_start.png");
  execFileSync(mm, ["render", set, "--weights", names.map((_, i) => (i === 0 ? 1 : 0)).join(","), "--size",
                    size.join("x"), "-o", rendered], { encoding: "utf8" });
  const apart = await page.evaluate(async (png) => {
    await new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
    const image = new Image();
    image.src = `data:image/png;base64,${png}`;
    await image.decode();
    const pixels = (source) => {
      const c = Object.assign(document.createElement("canvas"), { width: image.width, height: image.height });
      const ctx = c.getContext("2d");
      ctx.drawImage(source, 0, 0);
      return ctx.getImageData(0, 0, c.width, c.height).data;
    };
    const a = pixels(document.getElementById("canvas")), b = pixels(image);
    let far = 0;
    for (let i = 0; i < a.length; i += 4)
      if (Math.max(Math.abs(a[i] - b[i]), Math.abs(a[i + 1] - b[i + 1]), Math.abs(a[i + 2] - b[i + 2])) > 24) ++far;
    return far / (a.length / 4);
  }, readFileSync(rendered).toString("base64"));
  check("the canvas is render's picture of the base", apart < 0.01, `${(100 * apart).toFixed(2)} % of the pixels differ`);

  await clickSpace([0.2, -0.1]);
  const state = await page.evaluate(() => window.__mm.state());
  const cli = cliBlend(state, names, "click");
  const shown = await page.locator("#weights div[data-object]").allTextContents();
  const shownWeights = shown.map((t) => Number(t.match(/(-?[0-9.]+) %$/)[1]) / 100);
  check("the clicked point is about where the click was",
        Math.hypot(state.point[0] - 0.2, state.point[1] + 0.1) < 0.02, state.point.join(","));
  check("the shown weights are blend's for that point",
        shownWeights.every((w, i) => Math.abs(w - cli.weights[i]) < 6e-4), `${shown.join(" | ")} vs ${cli.weights.join(",")}`);
  const sum = await page.locator("#weights .sum").textContent();
  check("the shown weights sum to 100 %", sum === "Σ 100.0 %" && Math.abs(state.weights.reduce((a, b) => a + b) - 1) < 1e-12, sum);
  const changed = await changedPixels();
  check("the click changes the picture", changed > 500, `${changed} pixels changed`);
  await screenshot("picked");

  // The blend shades with its own crease-angle normals: those of `blend -o .obj` at every corner
  // but around an edge that is a crease in the blend and in none of the objects (the GPU mesh is
  // split at load where some object creases, normals.js; elsewhere it cannot split).
  {
    const out = join(work, "blend_normals.obj");
    execFileSync(mm, ["blend", set, "--polygon", state.point.join(","), "--base", names[0], "-o", out], { encoding: "utf8" });
    const obj = (file) => {
      const lines = readFileSync(file, "utf8").split("\n");
      const rows = (tag) => lines.filter((l) => l.startsWith(tag)).map((l) => l.split(/\s+/).slice(1, 4));
      const faces = rows("f ");
      return { v: rows("v ").map((r) => r.map(Number)), vn: rows("vn ").map((r) => r.map(Number)), faces,
               index: faces.flatMap((f) => f.map((c) => Number(c.split("/")[0]) - 1)) };
    };
    const blend = obj(out);
    const corners = blend.faces.flatMap((f) => f.map((c) => blend.vn[Number(c.split("//")[1]) - 1]));
    const creases = (v, index) => {  // "a b" → is the edge a crease (faces' normals ≥ 30° apart)
      const normal = (f) => {
        const [a, b, c] = [0, 1, 2].map((k) => v[index[3 * f + k]]);
        const u = [0, 1, 2].map((k) => b[k] - a[k]), w = [0, 1, 2].map((k) => c[k] - a[k]);
        const n = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]];
        const len = Math.hypot(...n);
        return len > 0 ? n.map((x) => x / len) : n;
      };
      const faces = new Map();
      for (let f = 0; f < index.length / 3; ++f)
        for (let k = 0; k < 3; ++k) {
          const a = index[3 * f + k], b = index[3 * f + ((k + 1) % 3)], key = `${Math.min(a, b)} ${Math.max(a, b)}`;
          faces.set(key, [...(faces.get(key) ?? []), f]);
        }
      const crease = new Map();
      for (const [key, fs] of faces)
        if (fs.length === 2) {
          const [n, m] = fs.map(normal);
          crease.set(key, n[0] * m[0] + n[1] * m[1] + n[2] * m[2] < Math.cos((30 * Math.PI) / 180));
        }
      return crease;
    };
    const inBlend = creases(blend.v, blend.index);
    const inObjects = names.map((n) => creases(obj(join(set, "..", `${n}.obj`)).v, blend.index));
    const unsplittable = new Set();
    for (const [key, crease] of inBlend)
      if (crease && inObjects.every((c) => !c.get(key))) key.split(" ").forEach((x) => unsplittable.add(Number(x)));
    const mine = await page.evaluate(() => Array.from(window.__mm.cornerNormals()));
    let worst = corners.length * 3 === mine.length ? 0 : Infinity, skipped = 0;
    corners.forEach((n, c) => {
      if (unsplittable.has(blend.index[c])) return void ++skipped;
      n.forEach((x, k) => { worst = Math.max(worst, Math.abs(x - mine[3 * c + k])); });
    });
    check("the blend's normals are blend's corner normals", worst < 1e-4 && skipped < 0.05 * corners.length,
          `max |Δ| ${worst.toExponential(2)} over ${corners.length - skipped} corners (${skipped} around edges that crease in the blend only)`);
  }

  // The same point in every interpretation: the page's positions are blend's.
  const diag = diagonal(cli.positions);
  for (const [mode, base, counts] of [["relative", 0, false], ["relative", 1, false], ["relative", 2, true], ["average", 0, false], ["mean", 0, false]]) {
    await page.selectOption("#mode", mode);
    if (mode !== "mean") await page.selectOption("#base", String(base));
    if (mode === "relative") await page.setChecked("#base-weight-counts", counts);
    const s = await page.evaluate(() => window.__mm.state());
    const mine = await page.evaluate(() => window.__mm.blendedPositions());
    const ref = cliBlend(s, names, `${mode}_${base}`).positions;
    const worst = worstDifference(ref, mine);
    const label = `${mode}${mode === "mean" ? "" : `, base ${names[base]}`}${counts ? ", base weight counts" : ""}`;
    check(`page = blend (${label})`, worst <= TOLERANCE * diag, `max |Δ| ${(worst / diag).toExponential(2)} × diagonal`);
  }
  await page.selectOption("#mode", "relative");
  await page.selectOption("#base", "0");
  await page.setChecked("#base-weight-counts", false);

  // Independent sliders: the point no longer applies; the shape changes.
  await changedPixels();
  await page.locator('#sliders input[data-object="1"]').fill("80");
  const slid = await page.evaluate(() => window.__mm.state());
  check("a slider sets its weight alone", Math.abs(slid.weights[1] - 0.8) < 1e-9 && slid.point === null, slid.weights.join(","));
  const slidPixels = await changedPixels();
  check("the slider changes the picture", slidPixels > 500, `${slidPixels} pixels changed`);

  await page.evaluate(() => document.getElementById("panel").scrollTo(0, 0));  // the screenshots show its top
  await page.keyboard.press("w");
  const wirePixels = await changedPixels();
  check("W toggles the wireframe", await page.locator("#wireframe.on").count() === 1 && wirePixels > 500, `${wirePixels} pixels changed`);
  await screenshot("wireframe");
  await page.keyboard.press("w");
  check("W again takes it off", await page.locator("#wireframe.on").count() === 0);
  await page.keyboard.press("F12");
  check("F12 toggles it too", await page.locator("#wireframe.on").count() === 1);
  await page.keyboard.press("F12");
  await page.keyboard.press("h");
  check("H shows the help", await page.locator("#help").isVisible());
  await screenshot("help");
  await page.keyboard.press("h");
  await page.keyboard.press("?");
  check("? shows the help", await page.locator("#help").isVisible());
  await page.keyboard.press("F11");
  check("F11 hides it", !(await page.locator("#help").isVisible()));

  // ---- the tetrahedron (four objects): a slice height and a point in the slice triangle
  check("four objects offer the tetrahedron", await page.locator("#space-choice").isVisible());
  await page.check('input[name="space"][value="tetra"]');
  check("the tetrahedron replaces the polygon", await page.locator("#slice").isVisible() && !(await page.locator("#space").isVisible()));
  await changedPixels();
  await page.locator("#height").fill("0.2");
  await clickSpace([0.1, -0.2], "slice");
  const tetra = await page.evaluate(() => window.__mm.state());
  const tetraCli = cliBlend(tetra, names, "tetra");
  check("the slice is at the slider's height", tetra.tetra && Math.abs(tetra.tetra.point[2] - 0.2) < 1e-12, JSON.stringify(tetra.tetra));
  check("the tetrahedron's weights are blend --tetra's",
        tetra.weights.every((w, i) => Math.abs(w - tetraCli.weights[i]) <= 1e-6 * Math.max(1, Math.abs(w))),
        `${tetra.weights.join(",")} vs ${tetraCli.weights.join(",")}`);
  const tetraWorst = worstDifference(tetraCli.positions, await page.evaluate(() => window.__mm.blendedPositions()));
  check("page = blend --tetra (positions)", tetraWorst <= TOLERANCE * diag, `max |Δ| ${(tetraWorst / diag).toExponential(2)} × diagonal`);
  const tetraPixels = await changedPixels();
  check("the tetrahedron pick changes the picture", tetraPixels > 500, `${tetraPixels} pixels changed`);
  await screenshot("tetra");
  await page.locator("#height").fill("1");
  const top = await page.evaluate(() => window.__mm.state().weights);
  check("the top of the tetrahedron is the first object alone", top[0] === 1 && top.slice(1).every((w) => w === 0), top.join(","));
  await page.check('input[name="space"][value="polygon"]');

  // ---- animation: keys from two points and a slider setting, a duplicate time refused
  const keyCount = () => page.locator("#keys tbody tr").count();
  const addKey = async (time) => { await page.fill("#key-time", String(time)); await page.click("#add-key"); };
  await clickSpace([0, 0.6]);
  await addKey(0);
  await clickSpace([0.45, -0.35]);
  await addKey(1);
  await page.locator('#sliders input[data-object="3"]').fill("70");
  await addKey(2.5);
  check("three keys in the table", await keyCount() === 3, String(await keyCount()));
  await clickSpace([-0.3, 0]);
  await addKey(1);
  check("a key at an existing time is refused", await keyCount() === 3 && /exists already/.test(await statusText()),
        `${await keyCount()} keys, status '${await statusText()}'`);
  await addKey(-1);
  check("a negative key time is refused", await keyCount() === 3 && /not a finite number/.test(await statusText()), await statusText());
  await addKey(3.5);
  await page.click('#keys tbody tr[data-key="3"] button.remove');
  const times = await page.evaluate(() => window.__mm.animation.keys().map((k) => k.time));
  check("× removes its key", JSON.stringify(times) === "[0,1,2.5]", JSON.stringify(times));
  const keys = await page.evaluate(() => window.__mm.animation.keys());
  await page.click('#keys tbody tr[data-key="1"]');
  const preview = await page.evaluate(() => window.__mm.state());
  check("a click on a row shows its key", JSON.stringify(preview.weights) === JSON.stringify(keys[1].weights) &&
        JSON.stringify(preview.point) === JSON.stringify(keys[1].point), preview.weights.join(","));
  await page.fill("#key-time", "3.5");
  await page.locator("#keys").scrollIntoViewIfNeeded();
  await screenshot("keys");

  await page.click('#keys tbody tr[data-key="0"]');
  await changedPixels();
  await page.click("#play");
  await page.waitForTimeout(700);
  const playedPixels = await changedPixels();
  const playedTime = Number((await page.locator("#time").textContent()).replace(" s", ""));
  await page.click("#play");
  check("play animates the shape", playedPixels > 500 && playedTime > 0, `${playedPixels} pixels changed, t = ${playedTime}`);
  check("pause stops it", !(await page.evaluate(() => window.__mm.animation.playing())));
  await page.evaluate(() => document.activeElement.blur());
  await page.keyboard.press(" ");
  const spacePlays = await page.evaluate(() => window.__mm.animation.playing());
  await page.keyboard.press(" ");
  check("Space plays and pauses", spacePlays && !(await page.evaluate(() => window.__mm.animation.playing())));
  await page.locator("#scrub").fill("1.75");
  const scrubbed = await page.evaluate(() => window.__mm.state());
  check("the scrub slider shows the animation at its time", await page.locator("#time").textContent() === "1.75 s" && scrubbed.animated);

  // The page's shape at `animate`'s frame times equals the frames it writes (each
  // interpolation; average mode normalizes the interpolated weights).
  const fps = 4;
  for (const [interpolation, mode] of [["linear", "relative"], ["step", "relative"], ["cubic", "average"], ["cubic", "relative"]]) {
    await page.selectOption("#interpolation", interpolation);
    await page.selectOption("#mode", mode);
    const settingsFile = join(work, `keys_${interpolation}_${mode}.json`);
    writeFileSync(settingsFile, JSON.stringify(await page.evaluate(() => window.__mm.settings())));
    const dir = join(work, `frames_${interpolation}_${mode}`);
    execFileSync(mm, ["animate", set, "--keys", settingsFile, "--fps", String(fps), "--frames", dir], { encoding: "utf8" });
    const frames = readdirSync(dir).filter((f) => f.endsWith(".obj")).sort();
    let worst = frames.length === 11 ? 0 : Infinity;
    for (const [f, file] of frames.entries()) {
      const t = (2.5 * f) / (frames.length - 1);  // frame_times(): the range split evenly
      const mine = await page.evaluate((t) => { window.__mm.animation.seek(t); return window.__mm.blendedPositions(); }, t);
      worst = Math.max(worst, worstDifference(readObj(join(dir, file)), mine));
    }
    check(`page = animate --frames (${interpolation}, ${mode}, ${frames.length} frames)`, worst <= TOLERANCE * diag,
          `max |Δ| ${(worst / diag).toExponential(2)} × diagonal`);
  }

  // ---- exports: PNG from the canvas; the rest through the server, compared with the CLI's files
  const png = await download("#export-png");
  check("PNG export is a PNG of the canvas", png.name === "view.png" && png.bytes.subarray(1, 4).toString() === "PNG" &&
        png.bytes.readUInt32BE(16) === await page.evaluate(() => document.getElementById("canvas").width), png.name);
  const settingsFile = join(work, "keys_cubic_relative.json");  // the page's settings now
  mkdirSync(join(work, "cli"));
  if (await served("api/animation")) {
    const glb = await download("#export-anim");
    const cliGlb = join(work, "cli", "anim.glb");
    execFileSync(mm, ["animate", set, "--keys", settingsFile, "-o", cliGlb], { encoding: "utf8" });
    check("animation GLB export = animate -o, byte for byte", glb.bytes.equals(readFileSync(cliGlb)), `${glb.bytes.length} vs ${readFileSync(cliGlb).length} bytes`);
  } else console.log("SKIPPED - animation GLB export: the server has no POST /api/animation");
  if (await served("api/blend")) {
    await clickSpace([0.2, -0.1]);
    const s = await page.evaluate(() => window.__mm.state());
    for (const format of ["obj", "glb"]) {
      const file = await download(`#export-${format}`);
      const out = join(work, "cli", `blend.${format}`);  // a glTF's mesh is named after the file
      execFileSync(mm, ["blend", set, "--weights", s.weights.join(","), "-o", out], { encoding: "utf8" });
      check(`shape ${format.toUpperCase()} export = blend's file, byte for byte`, file.bytes.equals(readFileSync(out)), file.name);
    }
  } else console.log("SKIPPED - shape export: the server has no POST /api/blend");
  if (await served("api/settings") && await served("api/settings/parse")) {
    for (const format of ["xml", "json"]) {
      const saved = await download(`#save-${format}`);
      const cliSaved = join(work, `settings_cli.${format}`);
      execFileSync(mm, ["animate", set, "--keys", settingsFile, "--save-settings", cliSaved], { encoding: "utf8" });
      check(`settings ${format.toUpperCase()} = animate --save-settings's`, saved.bytes.equals(readFileSync(cliSaved)), saved.name);
      const file = join(work, `saved.${format}`);
      writeFileSync(file, saved.bytes);
      while (await keyCount() > 0) await page.click('#keys tbody tr[data-key="0"] button.remove');
      await page.selectOption("#interpolation", "linear");
      await page.setInputFiles("#load-settings", file);
      await page.waitForFunction((n) => document.querySelectorAll("#keys tbody tr").length === n, keys.length);
      const loaded = await page.evaluate(() => ({ keys: window.__mm.animation.keys(), interpolation: window.__mm.animation.interpolation() }));
      check(`settings ${format.toUpperCase()} load again`, loaded.interpolation === "cubic" &&
            loaded.keys.every((k, i) => k.time === keys[i].time && k.weights.every((w, j) => Math.abs(w - keys[i].weights[j]) < 1e-12)),
            JSON.stringify(loaded.keys.map((k) => k.time)));
    }
    await page.setInputFiles("#load-settings", { name: "bad.json", mimeType: "application/json", buffer: Buffer.from("{\"keys\": 3") });
    await page.waitForFunction(() => document.getElementById("status").textContent !== "");
    check("a bad settings file: the server's message in the status line, the keys kept",
          /^load settings: ./.test(await statusText()) && await keyCount() === keys.length, await statusText());
    expectedErrors.push(/status of 400/);  // the refused parse request
  } else console.log("SKIPPED - settings save/load: the server has no POST /api/settings");

  // ---- the overlay: a set file has no originals (no toggle); plain meshes given to view do
  check("a set file shows no overlay toggle", !(await page.locator("#overlay").isVisible()) &&
        !(await page.evaluate(() => window.__mm.hasOriginals)));
  const meshes = ["cube", "sphere", "cone", "cylinder"].map((name) => join(work, "shapes", `${name}.obj`));
  const plain = await startViewOn([...meshes, "-g", "octa:16", "--no-measure"]);
  check("view makes plain meshes compatible", plain !== null);
  if (plain) {
    const { browser: b2, page: p2, errors: e2 } = await openPage(plain.url);
    try {
      const overlay = () => p2.evaluate(() => window.__mm.overlay());
      check("plain meshes show the overlay toggle", await p2.locator("#overlay").isVisible() && await overlay() === -1);
      await p2.keyboard.press("o");
      check("O draws the original of the object shown alone (the start: the first object)", await overlay() === 0 &&
            /original cube/.test(await p2.locator("#overlay-note").textContent()), String(await overlay()));
      await p2.screenshot({ path: join(work, "view_overlay.png") });
      if (process.env.MM_VIEW_SCREENSHOTS) copyFileSync(join(work, "view_overlay.png"), join(process.env.MM_VIEW_SCREENSHOTS, "view_overlay.png"));
      await p2.evaluate(() => window.__mm.pick([0.1, 0.1]));
      check("over a blend no original is drawn, the note says why", await overlay() === -1 &&
            /one object at 100 %/.test(await p2.locator("#overlay-note").textContent()));
      await p2.evaluate(() => window.__mm.pick([-1.25, 0]));  // clamped to the sphere's corner
      check("a corner of the space draws that object's original", await overlay() === 1, String(await overlay()));
      await p2.click("#overlay");
      check("the toggle hides it again", await overlay() === -1 && !(await p2.locator("#overlay-note").isVisible()));
      check("no errors on the page of plain meshes", e2.length === 0, e2.join("; "));
    } finally {
      await b2.close();
      await plain.stop();
    }
  }

  // ---- without WebGL (--disable-3d-apis): the panel still works and the
  // canvas area says why it is empty.
  {
    const { browser: b3, page: p3 } = await openPage(server.url, undefined, ["--disable-3d-apis"]);
    try {
      const message = await p3.locator("#gl-error").isVisible() ? await p3.locator("#gl-error").textContent() : "";
      check("without WebGL the canvas area says so", message.startsWith("No 3D view"), message);
      check("without WebGL the sliders are there", await p3.locator("#sliders input").count() === await page.locator("#sliders input").count());
      await p3.locator('#sliders input[data-object="1"]').fill("60");
      const w = await p3.evaluate(() => window.__mm.state().weights);
      check("without WebGL a slider still sets its weight", Math.abs(w[1] - 0.6) < 1e-9, w.join(","));
    } finally {
      await b3.close();
    }
  }

  const ms = await page.evaluate(() => window.__mm.frameTime(30));
  console.log(`# frame time (drag in the polygon, ${await page.evaluate(() => window.__mm.vertexCount)} vertices, software GL): ${ms.toFixed(2)} ms`);
  // The page asks for /originals.glb, which a set file does not have: that 404 is expected.
  if (!(await page.evaluate(() => window.__mm.hasOriginals))) expectedErrors.push(/status of 404/);
  const unexpected = errors.slice();
  for (const pattern of expectedErrors) {
    const i = unexpected.findIndex((e) => pattern.test(e));
    if (i >= 0) unexpected.splice(i, 1);
  }
  check("no other errors on the page", unexpected.length === 0, unexpected.join("; "));
} finally {
  await browser.close();
  await server.stop();
}
finish();
