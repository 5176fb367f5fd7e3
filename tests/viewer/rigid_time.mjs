// Times of the viewer's rigid method (POST /api/positions, the server's RigidBlender) in headless
// Chromium, with the yardsticks of the same run: the same requests for the linear method (the same
// answer size, the server's double blend) and the page's own linear frame (GPU morph targets and
// CPU normals). Prints them; asserts nothing (STYLE.md: speed is measured, not tested).
//   first:  the switch to rigid, until the shape is shown (the preparation: factorization, rotations)
//   each:   REQUESTS weight vectors one after another, each waited for: the server's time
//           (Server-Timing) and the round trip (fetch to the last byte)
//   drag:   DRAG new weights 16 ms apart (60 Hz), coalesced: how many answers, and the time from
//           the last change to its shape
// Usage: node rigid_time.mjs MULTIMORPH SET.glb [REQUESTS] [DRAG]
import { startView, openPage } from "./view_server.mjs";

const [mm, set, requests = "20", drag = "60"] = process.argv.slice(2);
const server = await startView(mm, set);
const { browser, page } = await openPage(server.url, { width: 320, height: 240 });
const stats = (xs) => {
  const s = xs.slice().sort((a, b) => a - b);
  const at = (q) => s[Math.min(s.length - 1, Math.floor(q * s.length))];
  return `median ${at(0.5).toFixed(1)} ms (min ${s[0].toFixed(1)}, p90 ${at(0.9).toFixed(1)}, n ${s.length})`;
};
try {
  const info = await page.evaluate(() => ({ vertices: window.__mm.vertexCount, objects: window.__mm.names.length }));
  console.log(`${info.vertices} vertices, ${info.objects} objects`);
  // Every target's weight changes in every request (as bench_rigid's weights do).
  const weightsAt = (k, n) => Array.from({ length: n }, (_, i) => (i === 0 ? 0 : 0.05 * i + 0.01 * (k % 7)));
  const first = await page.evaluate(async () => {
    const t0 = performance.now();
    window.__mm.setMethod("rigid");
    await window.__mm.rigidIdle();
    return performance.now() - t0;
  });
  console.log(`first rigid answer (preparation included): ${first.toFixed(0)} ms`);
  for (const method of ["rigid", "linear"]) {  // linear: the same request and answer, the blend a linear one
    const times = await page.evaluate(async ({ n, method, vectors }) => {
      const out = [];
      for (let k = 0; k < n; ++k) {
        const t0 = performance.now();
        const r = await fetch("api/positions", { method: "POST", headers: { "Content-Type": "application/json" },
                                                 body: JSON.stringify({ weights: vectors[k], method }) });
        const bytes = await r.arrayBuffer();
        const roundTrip = performance.now() - t0;
        if (!r.ok || bytes.byteLength !== 12 * window.__mm.vertexCount) throw new Error(`answer ${r.status}`);
        out.push({ server: Number(/dur=([0-9.]+)/.exec(r.headers.get("Server-Timing"))[1]), roundTrip });
      }
      return out;
    }, { n: Number(requests), method, vectors: Array.from({ length: Number(requests) }, (_, k) => weightsAt(k, info.objects)) });
    console.log(`${method} /api/positions: server ${stats(times.map((t) => t.server))}; round trip ${stats(times.map((t) => t.roundTrip))}`);
  }
  // The page itself: each new weight vector through the sliders' path (request, positions into
  // the mesh, normals, drawn), waited for.
  const shown = await page.evaluate(async ({ n, vectors }) => {
    const out = [];
    for (let k = 0; k < n; ++k) {
      const slider = document.querySelector(`#sliders input[data-object="${1 + (k % (vectors[0].length - 1))}"]`);
      const t0 = performance.now();
      slider.value = String(20 + (k % 50));
      slider.dispatchEvent(new Event("input"));
      await window.__mm.rigidIdle();
      await new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));  // normals and the draw
      out.push(performance.now() - t0);
    }
    return out;
  }, { n: Number(requests), vectors: [weightsAt(0, info.objects)] });
  console.log(`rigid slider step until drawn: ${stats(shown)}`);
  const dragged = await page.evaluate(async (n) => {
    const before = window.__mm.rigidTimes().length;
    const slider = document.querySelector('#sliders input[data-object="1"]');
    for (let k = 0; k < n; ++k) {
      slider.value = String((k * 97) % 100);
      slider.dispatchEvent(new Event("input"));
      await new Promise((r) => setTimeout(r, 16));
    }
    const t0 = performance.now();
    await window.__mm.rigidIdle();
    return { answers: window.__mm.rigidTimes().length - before, tail: performance.now() - t0 };
  }, Number(drag));
  console.log(`rigid drag: ${drag} changes at 60 Hz, ${dragged.answers} answers, the last shown ${dragged.tail.toFixed(0)} ms after the last change`);
  await page.evaluate(() => window.__mm.setMethod("linear"));
  await page.evaluate(() => window.__mm.frameTime(2));
  const linear = await page.evaluate((n) => window.__mm.frameTime(n), Number(requests));
  console.log(`linear page frame (GPU morph targets, CPU normals, drawn; yardstick): ${linear.toFixed(1)} ms`);
} finally {
  await browser.close();
  await server.stop();
}
