// The viewer page beyond straight lines (issue 18), in headless Chromium on a set of four objects
// (cube, sphere, cone, cylinder): `view --inbetween sphere=cone@0.4` starts with that table (and
// `--blend-method rigid --inbetween-path smooth` with those); the
// page's relative-form coefficients equal the library's (recovered from `blend --inbetween`'s
// output) within 1e-9 and its positions are blend's within 1e-5 of the diagonal, on the linear
// and the smooth path, in every mode, below, between and beyond the in-betweens; a table that is
// not right shows the library's message inline and keeps the last right shape, with no error on
// the page; the exports and settings files carry the table (byte for byte the CLI's) and the
// CLI's settings load into it; the rigid switch shows `blend --method rigid`'s positions (1e-6 of
// the diagonal) and normals, coalesces a drag into few requests that end at the last weights, and
// the switch back restores the linear blend.
// Usage: node paths.mjs MULTIMORPH SET.glb WORK_DIR
import { execFileSync, spawnSync } from "node:child_process";
import { copyFileSync, readFileSync, readdirSync, writeFileSync } from "node:fs";
import { join } from "node:path";
import { startView, openPage, checklist } from "./view_server.mjs";

const TOLERANCE = 1e-5;        // of the diagonal: the GPU's float32 deltas (as browser.mjs)
const RIGID_TOLERANCE = 1e-6;  // of the diagonal: the server's float32 positions
const COEFFICIENTS = 1e-9;     // relative to the largest coefficient
const [mm, set, work] = process.argv.slice(2);
const { check, finish } = checklist();
const names = ["cube", "sphere", "cone", "cylinder"];

const readObj = (file) => readFileSync(file, "utf8").split("\n").filter((l) => l.startsWith("v "))
  .map((l) => l.split(/\s+/).slice(1, 4).map(Number));
const objNormals = (file) => {  // the normal of every corner, in face order
  const lines = readFileSync(file, "utf8").split("\n");
  const vn = lines.filter((l) => l.startsWith("vn ")).map((l) => l.split(/\s+/).slice(1, 4).map(Number));
  return lines.filter((l) => l.startsWith("f ")).flatMap((l) => l.split(/\s+/).slice(1, 4).map((c) => vn[Number(c.split("//")[1]) - 1]));
};
const diagonal = (v) => {
  const lo = [0, 1, 2].map((k) => Math.min(...v.map((p) => p[k])));
  const hi = [0, 1, 2].map((k) => Math.max(...v.map((p) => p[k])));
  return Math.hypot(...hi.map((h, k) => h - lo[k]));
};
const worstDifference = (ref, mine) => {
  let worst = ref.length * 3 === mine.length ? 0 : Infinity;
  ref.forEach((p, v) => p.forEach((x, k) => { worst = Math.max(worst, Math.abs(x - mine[3 * v + k])); }));
  return worst;
};
let outputs = 0;
// `multimorph blend SET --weights W ARGS -o x.obj`: its positions (and the file).
const cliBlend = (weights, args, normals = false) => {
  const out = join(work, `blend_${outputs++}.obj`);
  execFileSync(mm, ["blend", set, "--weights", weights.join(","), ...args, ...(normals ? [] : ["--no-normals"]), "-o", out],
               { encoding: "utf8" });
  return { positions: readObj(out), file: out };
};
// The objects themselves (one-hot weights: each bit for bit), for recovering coefficients.
const shapes = names.map((_, i) => cliBlend(names.map((_, j) => (i === j ? 1 : 0)), []).positions);
const diag = diagonal(shapes[0]);
// The relative-form coefficients c (c_base = 0) of positions p = B + Σ c_i (T_i − B): least
// squares over every coordinate (normal equations, 3 unknowns, solved by elimination). For blend's
// output, written in shortest round-trip decimals, this recovers the library's c to ~1e-13.
const coefficientsOf = (p, base = 0) => {
  const others = names.map((_, i) => i).filter((i) => i !== base);
  const m = others.length, A = Array.from({ length: m }, () => new Array(m + 1).fill(0));
  p.forEach((x, v) => x.forEach((xk, k) => {
    const row = others.map((i) => shapes[i][v][k] - shapes[base][v][k]), r = xk - shapes[base][v][k];
    for (let a = 0; a < m; ++a) {
      for (let b = 0; b < m; ++b) A[a][b] += row[a] * row[b];
      A[a][m] += row[a] * r;
    }
  }));
  for (let col = 0; col < m; ++col) {
    const piv = A.slice(col).reduce((best, row, i) => (Math.abs(row[col]) > Math.abs(A[best][col]) ? col + i : best), col);
    [A[col], A[piv]] = [A[piv], A[col]];
    for (let r = 0; r < m; ++r) {
      if (r === col) continue;
      const f = A[r][col] / A[col][col];
      for (let k = col; k <= m; ++k) A[r][k] -= f * A[col][k];
    }
  }
  const c = new Array(names.length).fill(0);
  others.forEach((i, a) => { c[i] = A[a][m] / A[a][a]; });
  return c;
};
// The page asks for /originals.glb, which a set file does not have: that 404 is expected.
const unexpected = (list) => list.filter((e) => !/status of 404/.test(e));
const relativeGap = (a, b) => {
  const scale = Math.max(...a.map(Math.abs), 1e-300);
  return Math.max(...a.map((x, i) => Math.abs(x - b[i]))) / scale;
};

const server = await startView(mm, [set, "--inbetween", "sphere=cone@0.4"]);
const { browser, page, errors } = await openPage(server.url);
// A screenshot to WORK_DIR (and to MM_VIEW_SCREENSHOTS when set, e.g. docs/).
const screenshot = async (name) => {
  const file = join(work, `view_${name}.png`);
  await page.screenshot({ path: file });
  if (process.env.MM_VIEW_SCREENSHOTS) copyFileSync(file, join(process.env.MM_VIEW_SCREENSHOTS, `view_${name}.png`));
};
const mmState = () => page.evaluate(() => window.__mm.state());
const rows = () => page.evaluate(() => window.__mm.inbetweenTable.rows());
// Sets every slider's weight (the in-betweens' stay 0) through the page's inputs.
const setWeights = async (weights) => {
  await page.setChecked("#allow-more", weights.some((w) => w < 0 || w > 1));
  for (const [i, w] of weights.entries())
    if (await page.locator(`#sliders input[data-object="${i}"]`).isVisible())
      await page.locator(`#sliders input[data-object="${i}"]`).fill(String(100 * w));
  return (await mmState()).weights;
};
const editRow = async (row, { target, object, weight }) => {
  const at = `#inbetweens tbody tr[data-row="${row}"]`;
  if (target !== undefined) await page.selectOption(`${at} select.target`, String(target));
  if (object !== undefined) await page.selectOption(`${at} select.object`, String(object));
  if (weight !== undefined) { await page.fill(`${at} input.weight`, String(weight)); await page.locator(`${at} input.weight`).dispatchEvent("change"); }
};
const inlineError = async () => (await page.locator("#inbetween-error").isVisible() ? page.locator("#inbetween-error").textContent() : "");
const cliInbetweens = (table) => table.flatMap((b) => ["--inbetween", `${names[b.object]}=${names[b.target]}@${b.weight}`]);
const download = async (selector) => {
  const [file] = await Promise.all([page.waitForEvent("download", { timeout: 60000 }), page.click(selector)]);
  return { name: file.suggestedFilename(), bytes: readFileSync(await file.path()) };
};
// The page's shape and coefficients against `blend` with the page's weights and table.
const compareWithBlend = async (label, extra = []) => {
  const s = await mmState();
  const { mode, base } = s.interpretation;
  const args = ["--mode", mode, "--base", names[base], ...cliInbetweens(s.inbetweens), "--inbetween-path", s.inbetweenPath, ...extra];
  const cli = cliBlend(s.weights, args);
  const c = await page.evaluate(() => window.__mm.coefficients());
  const gap = relativeGap(coefficientsOf(cli.positions, base), c);
  check(`coefficients = blend's (${label})`, gap <= COEFFICIENTS, `relative gap ${gap.toExponential(2)}, page ${c.map((x) => x.toFixed(4)).join(",")}`);
  const worst = worstDifference(cli.positions, await page.evaluate(() => window.__mm.blendedPositions()));
  check(`positions = blend's (${label})`, worst <= TOLERANCE * diag, `max |Δ| ${(worst / diag).toExponential(2)} × diagonal`);
};

try {
  check("the page loads the set", await page.evaluate(() => document.body.dataset.ready) === "true", errors.join("; "));
  // ---- the table view was started with
  check("the table holds view's --inbetween", JSON.stringify(await rows()) === JSON.stringify([{ target: 2, object: 1, weight: 0.4 }]),
        JSON.stringify(await rows()));
  check("the in-between has no slider of its own", !(await page.locator('#sliders input[data-object="1"]').isVisible()) &&
        /in-between of cone at 0.4/.test(await page.locator("#sliders label").nth(1).textContent()));
  check("with in-betweens the morphing space gives way to the sliders", await page.locator("#space-note").isVisible() &&
        !(await page.locator("#space").isVisible()));

  // ---- the page's blend = blend --inbetween, both paths, every mode, below / between / beyond
  for (const [path, mode, weights] of [["linear", "relative", [0, 0, 0.2, 0]], ["linear", "relative", [0, 0, 0.7, 0.3]],
                                       ["linear", "relative", [0, 0, 1.3, -0.2]], ["smooth", "relative", [0, 0, 0.25, 0.5]],
                                       ["smooth", "relative", [0, 0, 1.4, 0]], ["smooth", "relative", [0, 0, -0.3, 0.2]],
                                       ["linear", "average", [0.5, 0, 0.3, 0.2]], ["smooth", "average", [0.2, 0, 0.6, 0.2]],
                                       ["smooth", "mean", [0, 0, 0, 0]]]) {
    await page.selectOption("#inbetween-path", path);
    await page.selectOption("#mode", mode);
    await setWeights(weights);
    await compareWithBlend(`${path} path, ${mode}, ${weights.join("/")}`);
  }
  await page.selectOption("#mode", "relative");
  await page.selectOption("#inbetween-path", "linear");
  await setWeights([0, 0, 0.4, 0]);
  const atInbetween = worstDifference(shapes[1], await page.evaluate(() => window.__mm.blendedPositions()));
  check("at the in-between's weight the shape is the in-between", atInbetween <= TOLERANCE * diag, `${(atInbetween / diag).toExponential(2)} × diagonal`);

  // ---- editing the table: wrong tables say why inline and keep the shape; right ones blend
  await setWeights([0, 0, 0.7, 0]);
  await page.click("#add-inbetween");
  check("add in-between adds a row (the next free object on the table's target)",
        JSON.stringify((await rows())[1]) === JSON.stringify({ target: 2, object: 3, weight: 0.5 }), JSON.stringify(await rows()));
  const before = await page.evaluate(() => window.__mm.blendedPositions());
  await editRow(1, { weight: 0.4 });
  const same = await inlineError();
  check("two in-betweens at one weight of a target: the message inline", /both at weight 0.400000 of cone/.test(same), same);
  const after = await page.evaluate(() => window.__mm.blendedPositions());
  check("a wrong table keeps the last right shape", after.every((x, i) => x === before[i]));
  for (const [weight, pattern] of [[1, /not strictly between 0 and 1/], [0, /not strictly between 0 and 1/], [1.5, /not strictly between/],
                                   ["", /not strictly between/]]) {
    await editRow(1, { weight });
    const e = await inlineError();
    check(`an in-between at weight '${weight}' is refused inline`, pattern.test(e), e);
  }
  await editRow(1, { weight: 0.8, object: 0 });
  const base = await inlineError();
  check("the base as an in-between is refused inline", /the base \(cube\) is neither a target nor an in-between/.test(base), base);
  await editRow(1, { object: 2 });
  const own = await inlineError();
  check("an object that is its own target is refused inline", /cone is its own target/.test(own), own);
  await editRow(1, { object: 3 });
  check("a right table clears the message", await inlineError() === "", await inlineError());
  await page.locator("#inbetweens").scrollIntoViewIfNeeded();
  await screenshot("inbetweens");
  const two = (await mmState()).inbetweens;
  check("the new in-between has no slider", two.length === 2 && !(await page.locator('#sliders input[data-object="3"]').isVisible()));
  for (const path of ["linear", "smooth"]) {
    await page.selectOption("#inbetween-path", path);
    for (const w of [0.6, 0.9, 1.2]) {
      await setWeights([0, 0, w, 0]);
      await compareWithBlend(`two in-betweens, ${path} path, cone ${w}`);
    }
  }
  await page.selectOption("#base", "2");
  const baseTarget = await inlineError();
  check("a base that is a target is refused inline", /the base \(cone\)/.test(baseTarget), baseTarget);
  await page.selectOption("#base", "0");
  check("the base back: the table is right again", await inlineError() === "");
  await page.click('#inbetweens tbody tr[data-row="1"] button.remove');
  check("× removes a row; its object has its slider back", (await rows()).length === 1 &&
        await page.locator('#sliders input[data-object="3"]').isVisible());
  await page.selectOption("#inbetween-path", "smooth");
  await setWeights([0, 0, 0.7, 0.3]);

  // ---- exports and settings carry the table
  const s = await mmState();
  const ibArgs = [...cliInbetweens(s.inbetweens), "--inbetween-path", "smooth"];
  for (const format of ["obj", "glb"]) {
    const file = await download(`#export-${format}`);
    const out = join(work, `blend.${format}`);
    execFileSync(mm, ["blend", set, "--weights", s.weights.join(","), ...ibArgs, "-o", out], { encoding: "utf8" });
    check(`shape ${format.toUpperCase()} export = blend --inbetween's file, byte for byte`, file.bytes.equals(readFileSync(out)), file.name);
  }
  await setWeights([0, 0, 0.7, 0]);  // (the cylinder becomes an in-between in a settings file below)
  await page.fill("#key-time", "0");
  await page.click("#add-key");
  await setWeights([0, 0, 1, 0]);
  await page.fill("#key-time", "1");
  await page.click("#add-key");
  const pageSettings = join(work, "page_settings.json");
  writeFileSync(pageSettings, JSON.stringify(await page.evaluate(() => window.__mm.settings())));
  for (const format of ["xml", "json"]) {
    const saved = await download(`#save-${format}`);
    const cliSaved = join(work, `cli_settings.${format}`);
    execFileSync(mm, ["animate", set, "--keys", pageSettings, "--save-settings", cliSaved], { encoding: "utf8" });
    const text = saved.bytes.toString();
    check(`settings ${format.toUpperCase()} = animate --save-settings's, with the table`,
          saved.bytes.equals(readFileSync(cliSaved)) && /inbetween/.test(text) && /smooth/.test(text), saved.name);
  }
  // The page's shape at animate's frame times, in-betweens and smooth path included.
  {
    const dir = join(work, "frames");
    execFileSync(mm, ["animate", set, "--keys", pageSettings, "--fps", "4", "--frames", dir], { encoding: "utf8" });
    const frames = readdirSync(dir).filter((f) => f.endsWith(".obj")).sort();
    let worst = frames.length === 5 ? 0 : Infinity;
    for (const [f, file] of frames.entries()) {
      const mine = await page.evaluate((t) => { window.__mm.animation.seek(t); return window.__mm.blendedPositions(); }, f / 4);
      worst = Math.max(worst, worstDifference(readObj(join(dir, file)), mine));
    }
    check(`page = animate --frames with the table (${frames.length} frames)`, worst <= TOLERANCE * diag, `${(worst / diag).toExponential(2)} × diagonal`);
  }
  // A settings file the CLI writes loads into the table.
  const cliXml = join(work, "cli_table.xml");
  execFileSync(mm, ["animate", set, "--keys", pageSettings, "--inbetween", "cylinder=cone@0.75", "--inbetween-path", "linear",
                    "--save-settings", cliXml], { encoding: "utf8" });
  await page.setInputFiles("#load-settings", cliXml);
  await page.waitForFunction(() => window.__mm.inbetweenTable.rows().length === 2);
  const loaded = await mmState();
  check("a CLI settings file loads its in-betweens and path into the table",
        JSON.stringify(loaded.inbetweens) === JSON.stringify([{ target: 2, object: 1, weight: 0.4 }, { target: 2, object: 3, weight: 0.75 }]) &&
        loaded.inbetweenPath === "linear" && await page.locator("#inbetween-path").inputValue() === "linear", JSON.stringify(loaded.inbetweens));
  await page.click('#inbetweens tbody tr[data-row="1"] button.remove');

  // ---- rigid: the server's blend = blend --method rigid; normals recomputed; the switch back
  await setWeights([0, 0, 0.7, 0.3]);
  await page.check('input[name="method"][value="rigid"]');
  await page.evaluate(() => window.__mm.rigidIdle());
  {
    const st = await mmState();
    const cli = cliBlend(st.weights, ["--method", "rigid", ...cliInbetweens(st.inbetweens), "--inbetween-path", st.inbetweenPath], true);
    const worst = worstDifference(cli.positions, await page.evaluate(() => window.__mm.blendedPositions()));
    check("rigid with the table: positions = blend --method rigid --inbetween's", worst <= RIGID_TOLERANCE * diag,
          `max |Δ| ${(worst / diag).toExponential(2)} × diagonal`);
    const corners = objNormals(cli.file), mine = await page.evaluate(() => window.__mm.cornerNormals());
    let n = corners.length * 3 === mine.length ? 0 : Infinity;
    corners.forEach((v, c) => v.forEach((x, k) => { n = Math.max(n, Math.abs(x - mine[3 * c + k])); }));
    check("rigid: the shape's normals are blend's corner normals", n < 1e-4, `max |Δ| ${n.toExponential(2)}`);
    const file = await download("#export-obj");
    const out = join(work, "rigid_blend.obj");
    execFileSync(mm, ["blend", set, "--weights", st.weights.join(","), "--method", "rigid", ...cliInbetweens(st.inbetweens),
                      "--inbetween-path", st.inbetweenPath, "-o", out]);
    check("rigid shape OBJ export = blend --method rigid's file, byte for byte", file.bytes.equals(readFileSync(out)));
  }
  await page.click('#inbetweens tbody tr[data-row="0"] button.remove');  // rigid without in-betweens
  await page.evaluate(() => window.__mm.rigidIdle());
  for (const [mode, base, weights] of [["relative", 0, [0, 0.3, 0.5, 0.6]], ["relative", 1, [0.2, 0, 1.2, -0.1]], ["average", 0, [0.1, 0.2, 0.3, 0.4]]]) {
    await page.selectOption("#mode", mode);
    await page.selectOption("#base", String(base));
    await setWeights(weights);
    await page.evaluate(() => window.__mm.rigidIdle());
    const cli = cliBlend(weights, ["--method", "rigid", "--mode", mode, "--base", names[base]]);
    const worst = worstDifference(cli.positions, await page.evaluate(() => window.__mm.blendedPositions()));
    check(`rigid positions = blend --method rigid's (${mode}, base ${names[base]})`, worst <= RIGID_TOLERANCE * diag,
          `max |Δ| ${(worst / diag).toExponential(2)} × diagonal`);
  }
  await page.selectOption("#mode", "relative");
  await page.selectOption("#base", "0");
  // A drag: twenty new weights at once; at most one request in flight, the last weights shown:
  // the first is sent, the other nineteen wait and only the last of them is sent.
  await page.evaluate(() => window.__mm.rigidIdle());
  const answered = (await page.evaluate(() => window.__mm.rigidTimes())).length;
  await page.evaluate(() => {
    const slider = document.querySelector('#sliders input[data-object="2"]');
    for (let k = 1; k <= 20; ++k) {
      slider.value = String(2 * k);
      slider.dispatchEvent(new Event("input"));
    }
  });
  await page.evaluate(() => window.__mm.rigidIdle());
  const dragged = (await page.evaluate(() => window.__mm.rigidTimes())).length - answered;
  const last = await mmState();
  const lastCli = cliBlend(last.weights, ["--method", "rigid"]);
  const lastWorst = worstDifference(lastCli.positions, await page.evaluate(() => window.__mm.blendedPositions()));
  check("a drag is coalesced: two requests, the last weights shown", dragged === 2 &&
        Math.abs(last.weights[2] - 0.4) < 1e-12 && lastWorst <= RIGID_TOLERANCE * diag,
        `${dragged} answers for 20 changes, max |Δ| ${(lastWorst / diag).toExponential(2)} × diagonal`);
  const times = await page.evaluate(() => window.__mm.rigidTimes());
  check("every answer carries the server's time", times.every((t) => t.serverMs >= 0 && t.roundTripMs >= t.serverMs),
        JSON.stringify(times.slice(-2)));
  check("the status line shows the times", /ms on the server, .* ms round trip/.test(await page.locator("#rigid-status").textContent()));
  await setWeights([0, 0, 0.7, 0.3]);
  await page.evaluate(() => window.__mm.rigidIdle());
  await page.check('input[name="method"][value="linear"]');
  const back = await page.evaluate(() => window.__mm.blendedPositions());
  const linearCli = cliBlend([0, 0, 0.7, 0.3], []), rigidCli = cliBlend([0, 0, 0.7, 0.3], ["--method", "rigid"]);
  const backWorst = worstDifference(linearCli.positions, back), apart = worstDifference(rigidCli.positions, back);
  check("the switch back to linear restores the linear blend (the rigid one is far from it)",
        backWorst <= TOLERANCE * diag && apart > 100 * TOLERANCE * diag,
        `max |Δ| ${(backWorst / diag).toExponential(2)} × diagonal, rigid ${(apart / diag).toExponential(2)} away`);
  check("no errors on the page", unexpected(errors).length === 0, unexpected(errors).join("; "));
} finally {
  await browser.close();
  await server.stop();
}

// ---- view's own options: the page starts rigid on the smooth path; bad options are blend's errors
// (view's blend method is --blend-method: its -m/--method is compat's, remesh or overlay)
{
  const v = await startView(mm, [set, "--blend-method", "rigid", "--inbetween", "cylinder=cone@0.5", "--inbetween-path", "smooth"]);
  const { browser: b, page: p, errors: e } = await openPage(v.url);
  try {
    await p.evaluate(() => window.__mm.rigidIdle());
    const st = await p.evaluate(() => window.__mm.state());
    check("view --blend-method rigid --inbetween-path smooth: the page starts so", st.method === "rigid" && st.inbetweenPath === "smooth" &&
          await p.locator('input[name="method"][value="rigid"]').isChecked() && st.inbetweens.length === 1, JSON.stringify(st.inbetweens));
    const worst = worstDifference(shapes[0], await p.evaluate(() => window.__mm.blendedPositions()));
    check("the rigid start shows the base (weights 1, 0, 0, 0)", worst <= RIGID_TOLERANCE * diag, `${(worst / diag).toExponential(2)} × diagonal`);
    check("no errors on the rigid page", unexpected(e).length === 0, unexpected(e).join("; "));
  } finally {
    await b.close();
    await v.stop();
  }
}
for (const args of [["--inbetween", "sphere=cone@1"], ["--inbetween", "cube=cone@0.5"], ["--inbetween", "nobody=cone@0.5"],
                    ["--inbetween", "sphere=cone"], ["--inbetween", "sphere=cone@0.5", "--inbetween", "cylinder=cone@0.5"],
                    ["--method", "curvy"], ["--inbetween-path", "wiggly"]]) {
  const viewArgs = args.map((a) => (a === "--method" ? "--blend-method" : a));
  const v = spawnSync(mm, ["view", set, ...viewArgs], { encoding: "utf8", timeout: 10000 });
  const b = spawnSync(mm, ["blend", set, "--weights", "1,0,0,0", ...args, "-o", join(work, "refused.obj")], { encoding: "utf8" });
  // (a parse error names the command whose --help lists the options)
  const same = v.stderr.replace("(multimorph view --help", "(multimorph blend --help").replace("--blend-method", "--method") === b.stderr;
  check(`view ${viewArgs.join(" ")}: blend's error and exit code 2`, v.status === 2 && b.status === 2 && same &&
        v.stderr.trim().split("\n").length === 1, `view ${v.status} '${v.stderr.trim()}', blend ${b.status} '${b.stderr.trim()}'`);
}
// Meshes that compat must make compatible first: a wrong in-between is refused before compat runs
// (nothing of compat's report on stdout), with the same error as after it.
execFileSync(mm, ["shapes", "cube", "sphere", "-r", "8", "-o", join(work, "meshes")]);
for (const inbetween of ["cube=nobody@0.5", "sphere=cube@1.5"]) {
  const meshes = ["cube", "sphere"].map((n) => join(work, "meshes", `${n}.obj`));
  const v = spawnSync(mm, ["view", ...meshes, "--inbetween", inbetween], { encoding: "utf8", timeout: 60000 });
  check(`view cube.obj sphere.obj --inbetween ${inbetween}: exit 2 before compat`,
        v.status === 2 && v.stdout === "" && v.stderr.trim().split("\n").length === 1,
        `${v.status} stdout '${v.stdout.slice(0, 80)}' stderr '${v.stderr.trim()}'`);
}
finish();
