// Frame times of the viewer while a point is dragged in the morphing space (every frame new
// weights, blended by the GPU's morph targets), in headless Chromium. Prints them; asserts
// nothing (STYLE.md: speed is measured, not tested).
// Usage: node frame_time.mjs MULTIMORPH SET.glb [FRAMES] [WIDTHxHEIGHT]...
import { startView, openPage } from "./view_server.mjs";

const [mm, set, frames = "60", ...sizes] = process.argv.slice(2);
const server = await startView(mm, set);
const t0 = performance.now();
const { browser, page } = await openPage(server.url);
console.log(`load: ${((performance.now() - t0) / 1000).toFixed(1)} s`);
try {
  const info = await page.evaluate(() => ({ vertices: window.__mm.vertexCount, objects: window.__mm.names.length,
    renderer: (() => { const gl = document.createElement("canvas").getContext("webgl2");
      const ext = gl.getExtension("WEBGL_debug_renderer_info");
      return ext ? gl.getParameter(ext.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER); })() }));
  console.log(`${info.vertices} vertices, ${info.objects} objects; WebGL renderer: ${info.renderer}`);
  for (const size of sizes.length ? sizes : ["1100x700", "320x240"]) {
    const [width, height] = size.split("x").map(Number);
    await page.setViewportSize({ width, height });
    await page.evaluate(() => window.__mm.frameTime(2));  // warm-up: shaders, morph texture
    const ms = await page.evaluate((n) => window.__mm.frameTime(n), Number(frames));
    console.log(`page ${size}: ${ms.toFixed(1)} ms per frame (${(1000 / ms).toFixed(1)} fps)`);
  }
} finally {
  await browser.close();
  await server.stop();
}
