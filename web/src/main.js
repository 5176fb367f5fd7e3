// multimorph view: the page. Wires the morphing space, the sliders and the interpretation to
// the canvas; window.__mm is the hook the end-to-end tests read (tests/viewer).
import { createScene } from "./scene.js";
import { createPicker } from "./picker.js";
import { createSliders, showWeights, createInterpretation } from "./ui.js";
import { spaceWeights, relativeCoefficients, influences } from "./weights.js";

const $ = (id) => document.getElementById(id);

async function main() {
  const view = await createScene($("canvas"), "set.glb");
  const { names } = view;
  const n = names.length;
  document.title = `multimorph view: ${names.join(", ")}`;
  const state = { weights: names.map((_, i) => (i === 0 ? 1 : 0)), point: null, interpretation: null };

  const update = () => {
    let c;
    try {
      c = relativeCoefficients(state.weights, state.interpretation);
      $("status").textContent = "";
    } catch (e) {
      $("status").textContent = e.message;  // keeps the last shape
      return;
    }
    view.setInfluences(influences(c, state.interpretation.base));
    showWeights($("weights"), names, state.weights);
    sliders.show(state.weights);
    picker.show(state.point);
  };
  const pick = (p) => {
    const r = spaceWeights(n, p);
    state.weights = r.weights;
    state.point = r.point;
    update();
  };
  const picker = createPicker($("space"), names, pick);
  const sliders = createSliders($("sliders"), $("allow-more"), names, (i, w) => {
    state.weights[i] = w;
    state.point = null;  // independent weights: no point of the space
    update();
  });
  state.interpretation = createInterpretation(
    { mode: $("mode"), base: $("base"), baseWeightCounts: $("base-weight-counts") }, names,
    (interpretation) => { state.interpretation = interpretation; update(); })();

  const toggleWireframe = () => $("wireframe").classList.toggle("on", view.toggleWireframe());
  const toggleHelp = () => { $("help").hidden = !$("help").hidden; };
  $("wireframe").addEventListener("click", toggleWireframe);
  $("help-button").addEventListener("click", toggleHelp);
  $("help-close").addEventListener("click", toggleHelp);
  window.addEventListener("keydown", (event) => {
    const action = { F12: toggleWireframe, F11: toggleHelp, "+": () => view.zoom(true), "=": () => view.zoom(true),
                     "-": () => view.zoom(false) }[event.key];
    if (!action) return;
    event.preventDefault();
    action();
  });
  update();

  window.__mm = {
    names,
    vertexCount: view.vertexCount,
    state: () => structuredClone(state),
    pick,
    blendedPositions: () => Array.from(view.blendedPositions()),
    //! Mean milliseconds per frame over `frames` frames, each with new weights (a drag).
    frameTime(frames) {
      const t0 = performance.now();
      for (let f = 0; f < frames; ++f) {
        const a = (2 * Math.PI * f) / frames;
        pick([0.5 * Math.cos(a), 0.5 * Math.sin(a)]);
        view.renderNow();
      }
      return (performance.now() - t0) / frames;
    },
  };
  document.body.dataset.ready = "true";
}

main().catch((e) => {
  $("status").textContent = `cannot show the set: ${e.message}`;
  document.body.dataset.ready = "error";
  throw e;
});
