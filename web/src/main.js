// multimorph view: the page. Wires the morphing space (n-gon, or tetrahedron for four objects),
// the sliders, the in-between table, the interpretation, the method (linear on the GPU, rigid
// from the server), the animation and the exports to the canvas; window.__mm is the hook the
// end-to-end tests read (tests/viewer).
import { createScene } from "./scene.js";
import { createPicker } from "./picker.js";
import { createSliders, showWeights, createInterpretation } from "./ui.js";
import { createInbetweenTable } from "./inbetween_table.js";
import { checkInbetweens } from "./inbetweens.js";
import { createRigidClient } from "./rigid.js";
import { spaceWeights, relativeCoefficients, influences } from "./weights.js";
import { slicePoint, tetraWeights, SLICE_RANGE } from "./tetra.js";
import { settingsJson } from "./keys.js";
import { createAnimation } from "./animation.js";
import { exportShape, exportPng, exportAnimation, saveSettings, parseSettings } from "./export.js";
import { loadOriginals, soleObject } from "./overlay.js";

const $ = (id) => document.getElementById(id);

//! Shows `message` (what went wrong) in the status line; "" clears it.
function status(message) {
  $("status").textContent = message;
}

async function main() {
  const view = await createScene($("canvas"), "set.glb");
  const { names } = view;
  if (view.glError) {  // the panel works; the canvas area says why it stays empty
    $("gl-error").textContent = `No 3D view: ${view.glError}. The weights, the animation and the exports still work.`;
    $("gl-error").hidden = false;
  }
  const n = names.length;
  const objectName = (i) => names[i] ?? `object ${i}`;
  document.title = `multimorph view: ${names.join(", ")}`;
  // weights: #N shown; point: the n-gon point they came from (or null); tetra: the slice
  // { z, uv, point } they came from (or null); animated: they are the animation's (its
  // interpretation ignores "the base's weight counts", as settings files have no such field);
  // method: linear or rigid; inbetweens: the in-between table as last checked right, and its path;
  // coefficients: the relative-form coefficients of the shape shown.
  const state = { weights: names.map((_, i) => (i === 0 ? 1 : 0)), point: null, tetra: null, interpretation: null,
                  animated: false, method: "linear", inbetweens: [], inbetweenPath: "linear", coefficients: null };
  let originals = null, overlayOn = false;

  // How the shape is blended now: the interpretation, the in-betweens and their path.
  const blendOptions = () => ({ ...state.interpretation, ...(state.animated ? { baseWeightCounts: false } : {}),
                                inbetweens: state.inbetweens, inbetweenPath: state.inbetweenPath });
  // The body of /api/blend and /api/positions for the shape shown (the server's names).
  const requestBody = () => {
    const o = blendOptions();
    return { weights: state.weights, mode: o.mode, base: o.base, base_weight_counts: o.baseWeightCounts,
             method: state.method, inbetweens: o.inbetweens, inbetween_path: o.inbetweenPath };
  };
  const rigid = createRigidClient({
    onPositions: (p, { serverMs, roundTripMs }) => {
      if (state.method !== "rigid") return;
      view.setPositions(p);
      $("rigid-status").textContent = `rigid: ${serverMs.toFixed(1)} ms on the server, ${roundTripMs.toFixed(1)} ms round trip`;
    },
    onError: status,
  });

  const update = () => {
    const options = blendOptions();
    let c;
    try {
      c = relativeCoefficients(state.weights, options, objectName);
      status("");
    } catch (e) {
      status(e.message);  // keeps the last shape
      return;
    }
    state.coefficients = c;
    const a = influences(c, options.base);
    if (state.method === "rigid") {
      rigid.request(requestBody());  // shown when the server answers (the last shape until then)
    } else {
      rigid.cancel();
      view.setInfluences(a);
    }
    showWeights($("weights"), names, state.weights);
    sliders.show(state.weights);
    picker.show(state.point);
    tetraPicker?.show(state.tetra?.uv ?? null);
    if (state.tetra) $("height").value = state.tetra.z;
    $("height-value").textContent = Number($("height").value).toFixed(3);
    showOverlay([1 - a.reduce((s, x) => s + x, 0), ...a]);
  };
  const showOverlay = (coefficients) => {
    if (!originals) return;
    const k = overlayOn ? soleObject(coefficients) : -1;
    originals.forEach((o, i) => { o.visible = i === k; });
    $("overlay-note").hidden = !overlayOn;
    $("overlay-note").textContent = k >= 0 ? `blue: the original ${names[k]}`
      : "the original is drawn when the shape is one object at 100 % (a corner)";
    view.redraw();
  };
  // New weights picked by the user: the animation no longer shows a key or a time.
  const userWeights = (weights, point, tetra) => {
    Object.assign(state, { weights, point, tetra, animated: false });
    anim.leave();
    update();
  };
  const pick = (p) => {
    const r = spaceWeights(n, p);
    userWeights(r.weights, r.point, null);
  };
  const pickTetra = (z, uv) => {
    const r = slicePoint(z, uv);
    userWeights(tetraWeights(r.point), null, r);
  };

  const picker = createPicker($("space"), names, pick);
  let tetraPicker = null;
  if (n === 4) {
    // The thesis's 3D picker: the slider picks a horizontal slice, the triangle a point in it.
    $("space-choice").hidden = false;
    $("apex-name").textContent = names[0];
    Object.assign($("height"), { min: SLICE_RANGE[0], max: SLICE_RANGE[1], value: SLICE_RANGE[0] });
    tetraPicker = createPicker($("slice"), names.slice(1), (uv) => pickTetra(Number($("height").value), uv));
    $("height").addEventListener("input", () => pickTetra(Number($("height").value), state.tetra?.uv ?? [0, 0]));
    for (const radio of document.querySelectorAll('input[name="space"]'))
      radio.addEventListener("change", () => showSpace(radio.value));
  }
  const showSpace = (space) => {
    if (n !== 4) space = "polygon";
    // A point of the space gives every object a weight, and an in-between takes none: with
    // in-betweens the weights come from the sliders (as `blend --inbetween` takes --weights).
    const none = state.inbetweens.length > 0;
    $("space-note").hidden = !none;
    $("space-choice").hidden = n !== 4 || none;
    $("polygon").hidden = none || space !== "polygon";  // (an SVG element has no hidden attribute)
    $("tetra").hidden = none || space !== "tetra";
    document.querySelector(`input[name="space"][value="${space}"]`).checked = true;
  };
  const sliders = createSliders($("sliders"), $("allow-more"), names, (i, w) => {
    const weights = state.weights.slice();
    weights[i] = w;
    userWeights(weights, null, null);  // independent weights: no point of the space
  });
  const readInterpretation = createInterpretation(
    { mode: $("mode"), base: $("base"), baseWeightCounts: $("base-weight-counts") }, names,
    (interpretation) => { state.interpretation = interpretation; readTable(); });  // the base decides what the table may hold
  state.interpretation = readInterpretation();

  // The in-between table: checked on every edit; a table that is wrong is shown with its message
  // and the shape keeps the last one that was right.
  const table = createInbetweenTable({ tbody: document.querySelector("#inbetweens tbody"), add: $("add-inbetween"),
                                       path: $("inbetween-path"), error: $("inbetween-error") },
                                     names, () => state.interpretation.base, () => readTable());
  function readTable() {
    const rows = table.rows();
    state.inbetweenPath = table.path();
    try {
      checkInbetweens(n, state.interpretation.base, rows, objectName);
      state.inbetweens = rows;
      table.showError("");
    } catch (e) {
      table.showError(`${e.message}. The shape keeps the last table that was right.`);
    }
    // An in-between takes no weight of its own: its target's weight moves along it.
    if (state.inbetweens.some((b) => state.weights[b.object] !== 0)) {
      const weights = state.weights.map((w, i) => (state.inbetweens.some((b) => b.object === i) ? 0 : w));
      Object.assign(state, { weights, point: null, tetra: null });
    }
    sliders.markInbetweens(state.inbetweens);
    showSpace(document.querySelector('input[name="space"]:checked')?.value ?? "polygon");
    update();
  }
  const setMethod = (method, show = true) => {
    state.method = method;
    document.querySelector(`input[name="method"][value="${method}"]`).checked = true;
    $("rigid-status").textContent = method === "rigid" ? "rigid: asking the server…" : "";
    if (show) update();
  };
  for (const radio of document.querySelectorAll('input[name="method"]'))
    radio.addEventListener("change", () => setMethod(radio.value));
  // Settings (a file loaded, or the ones `view` was started with): mode, base, method, in-betweens.
  const applySettings = (s) => {
    $("mode").value = s.mode ?? "relative";
    $("base").value = String(s.base ?? 0);
    $("base-weight-counts").checked = false;
    state.interpretation = readInterpretation();
    table.load(s.inbetweens ?? [], s.inbetween_path ?? "linear");
    setMethod(s.method ?? "linear", false);
    $("mode").dispatchEvent(new Event("change"));  // the interpretation panel reads them, then the table
  };

  const anim = createAnimation(
    { time: $("key-time"), add: $("add-key"), tbody: document.querySelector("#keys tbody"),
      interpolation: $("interpolation"), play: $("play"), scrub: $("scrub"), clock: $("time") },
    names,
    {
      current: () => ({ weights: state.weights.slice(), point: state.point?.slice() ?? null,
                        tetra: state.tetra ? structuredClone(state.tetra) : null }),
      show: (key) => {
        Object.assign(state, { weights: key.weights.slice(), point: key.point ?? null, tetra: key.tetra ?? null, animated: true });
        if (key.point) showSpace("polygon");  // a key shows its point in the picker it came from
        else if (key.tetra) showSpace("tetra");
        update();
      },
      status,
    });
  // The animation settings as settings.h's JSON: the key table, the interpolation, mode and base.
  const settings = () => settingsJson(anim.keys(), { interpolation: anim.interpolation(), mode: state.interpretation.mode,
                                                     base: state.interpretation.base, names, method: state.method,
                                                     inbetweens: state.inbetweens, inbetweenPath: state.inbetweenPath });

  // Exports: a failure (the server's one-line message) goes to the status line, after what failed.
  const guarded = (what, action) => async () => {
    try {
      await action();
      status("");
    } catch (e) {
      status(`${what}: ${e.message}`);
    }
  };
  const blendRequest = () => ({ ...requestBody(), normals: $("export-normals").checked });
  const needKeys = () => { if (anim.keys().length < 2) throw new Error("the animation needs at least two keys"); };
  $("export-obj").addEventListener("click", guarded("OBJ export", () => exportShape("obj", blendRequest())));
  $("export-glb").addEventListener("click", guarded("GLB export", () => exportShape("glb", blendRequest())));
  $("export-png").addEventListener("click", guarded("PNG export", () => { view.renderNow(); return exportPng($("canvas")); }));
  $("export-anim").addEventListener("click", guarded("animation export", () => { needKeys(); return exportAnimation(settings()); }));
  $("save-xml").addEventListener("click", guarded("save settings", () => saveSettings(settings(), "xml")));
  $("save-json").addEventListener("click", guarded("save settings", () => saveSettings(settings(), "json")));
  $("load-settings").addEventListener("change", guarded("load settings", async () => {
    const file = $("load-settings").files[0];
    if (!file) return;
    $("load-settings").value = "";  // the same file can be loaded again
    const s = await parseSettings(await file.text());
    if (s.objects !== n) throw new Error(`${file.name}: settings for ${s.objects} objects, the set has ${n}`);
    if (!s.keys.length) throw new Error(`${file.name}: no keys`);
    applySettings(s);
    anim.load(s.keys.map((k) => ({ time: k.time, weights: k.weights, point: k.point ?? null, tetra: null })), s.interpolation);
  }));

  const toggleWireframe = () => $("wireframe").classList.toggle("on", view.toggleWireframe());
  const toggleHelp = () => { $("help").hidden = !$("help").hidden; };
  const toggleOverlay = () => {
    if (!originals) return;
    overlayOn = !overlayOn;
    $("overlay").classList.toggle("on", overlayOn);
    update();
  };
  $("wireframe").addEventListener("click", toggleWireframe);
  $("overlay").addEventListener("click", toggleOverlay);
  $("help-button").addEventListener("click", toggleHelp);
  $("help-close").addEventListener("click", toggleHelp);
  window.addEventListener("keydown", (event) => {
    const typing = ["INPUT", "SELECT", "TEXTAREA"].includes(event.target.tagName) && event.target.type !== "range";
    // F12 and F11 are the browser's own keys where it keeps them: every action has a plain key too.
    const action = { F12: toggleWireframe, F11: toggleHelp, ...(typing ? {} : {
      "+": () => view.zoom(true), "=": () => view.zoom(true), "-": () => view.zoom(false),
      w: toggleWireframe, W: toggleWireframe, h: toggleHelp, H: toggleHelp, "?": toggleHelp,
      o: toggleOverlay, O: toggleOverlay, " ": () => anim.toggle() }) }[event.key];
    if (!action) return;
    event.preventDefault();
    action();
  });
  showSpace("polygon");
  try {  // the method and in-betweens of view's command line, as settings without keys
    applySettings(await (await fetch("settings.json")).json());
  } catch (e) {
    status(`no start settings: ${e.message}`);
    update();
  }

  try {
    originals = await loadOriginals("originals.glb", names);
  } catch (e) {
    status(`no overlay: ${e.message}`);
  }
  if (originals) {
    for (const o of originals) view.add(o);
    $("overlay").hidden = false;
  }

  window.__mm = {
    names,
    vertexCount: view.vertexCount,
    hasOriginals: originals !== null,
    //! The object whose original is drawn, −1 for none (null: no originals).
    overlay: () => (originals ? originals.findIndex((o) => o.visible) : null),
    state: () => structuredClone(state),
    pick,
    pickTetra,
    showSpace,
    settings,
    animation: anim,
    inbetweenTable: table,
    setMethod,
    //! The relative-form coefficients of the shape shown (#N, 0 at the base).
    coefficients: () => state.coefficients?.slice() ?? null,
    //! Resolves when the rigid blend asked for last is shown (at once for linear).
    rigidIdle: () => rigid.idle(),
    rigidTimes: () => rigid.times(),
    blendedPositions: () => Array.from(view.blendedPositions()),
    cornerNormals: () => Array.from(view.cornerNormals()),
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
  status(`cannot show the set: ${e.message}`);
  document.body.dataset.ready = "error";
  throw e;
});
