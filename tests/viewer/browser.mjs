// The viewer page in headless Chromium (Debian's, driven by playwright-core): it loads the set;
// a click in the morphing polygon shows weights that sum to 100 % and agree with
// `multimorph blend --polygon` for the same point, and changes the picture; the page's blended
// positions equal blend's output (within 1e-5 of the diagonal) in every interpretation.
// Screenshots of the main states go to WORK_DIR (and to MM_VIEW_SCREENSHOTS when set, e.g. docs/).
// Usage: node browser.mjs MULTIMORPH SET.glb WORK_DIR
import { execFileSync } from "node:child_process";
import { copyFileSync, readFileSync } from "node:fs";
import { join } from "node:path";
import { startView, openPage, checklist } from "./view_server.mjs";

const TOLERANCE = 1e-5;  // of the bounding-box diagonal: float32 deltas on the GPU's side
const [mm, set, work] = process.argv.slice(2);
const { check, finish } = checklist();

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
// Clicks the polygon at the space point p ([x, y], y up).
const clickSpace = async ([x, y]) => {
  const at = await page.evaluate(([x, y]) => {
    const svg = document.getElementById("space");
    const s = new DOMPoint(x, -y).matrixTransform(svg.getScreenCTM());
    return [s.x, s.y];
  }, [x, y]);
  await page.mouse.click(at[0], at[1]);
};
const readObj = (file) => readFileSync(file, "utf8").split("\n").filter((l) => l.startsWith("v "))
  .map((l) => l.split(/\s+/).slice(1, 4).map(Number));
// `multimorph blend` for the page's current point and interpretation: its printed weights and positions.
const cliBlend = (state, names, tag) => {
  const out = join(work, `blend_${tag}.obj`);
  const { mode, base, baseWeightCounts } = state.interpretation;
  const args = ["blend", set, "--polygon", state.point.join(","), "--mode", mode, "--no-normals", "-o", out];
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
  const names = await page.evaluate(() => window.__mm.names);
  check("the objects' names are at the polygon's vertices",
        JSON.stringify(await page.locator("#space text").allTextContents()) === JSON.stringify(names), names.join(","));
  await changedPixels();
  await screenshot("start");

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

  // The same point in every interpretation: the page's positions are blend's.
  const diag = diagonal(cli.positions);
  for (const [mode, base, counts] of [["relative", 0, false], ["relative", 1, false], ["relative", 2, true], ["average", 0, false], ["mean", 0, false]]) {
    await page.selectOption("#mode", mode);
    if (mode !== "mean") await page.selectOption("#base", String(base));
    if (mode === "relative") await page.setChecked("#base-weight-counts", counts);
    const s = await page.evaluate(() => window.__mm.state());
    const mine = await page.evaluate(() => window.__mm.blendedPositions());
    const ref = cliBlend(s, names, `${mode}_${base}`).positions;
    let worst = ref.length * 3 === mine.length ? 0 : Infinity;
    ref.forEach((p, v) => p.forEach((x, k) => { worst = Math.max(worst, Math.abs(x - mine[3 * v + k])); }));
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

  await page.keyboard.press("F12");
  const wirePixels = await changedPixels();
  check("F12 toggles the wireframe", await page.locator("#wireframe.on").count() === 1 && wirePixels > 500, `${wirePixels} pixels changed`);
  await screenshot("wireframe");
  await page.keyboard.press("F12");
  await page.keyboard.press("F11");
  check("F11 shows the help", await page.locator("#help").isVisible());
  await screenshot("help");
  await page.keyboard.press("F11");

  const ms = await page.evaluate(() => window.__mm.frameTime(30));
  console.log(`# frame time (drag in the polygon, ${await page.evaluate(() => window.__mm.vertexCount)} vertices, software GL): ${ms.toFixed(2)} ms`);
  check("no errors on the page", errors.length === 0, errors.join("; "));
} finally {
  await browser.close();
  await server.stop();
}
finish();
