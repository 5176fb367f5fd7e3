// The animation panel: the key table (add the current weights at a time, remove, click a row
// to show the key), the interpolation, play/pause and the scrub slider over [first, last key].
// The keys and their evaluation are keys.js's; this module only keeps the table and the clock.
import { evaluate, insertKey } from "./keys.js";

const percent = (w) => `${(100 * w).toFixed(1)}`;
const seconds = (t) => `${Number(t.toFixed(3))} s`;

//! el: { time, add, tbody, interpolation, play, scrub, clock } elements. current() gives the
//! key to store ({ weights, point, tetra }); show(key) shows weights (a key's, or the
//! animation's at a time: then key is { weights }); status(message) reports a refusal.
export function createAnimation(el, names, { current, show, status }) {
  el.tbody.parentElement.querySelector("th.weights").textContent = `weights % (${names.join(" / ")})`;
  let keys = [];
  let playing = false;
  let time = 0;
  let last = null;  // timestamp of the previous frame while playing
  let selected = -1;

  const span = () => [keys[0].time, keys[keys.length - 1].time];
  const playable = () => keys.length >= 2;

  const render = () => {
    el.tbody.replaceChildren(...keys.map((k, i) => {
      const row = document.createElement("tr");
      row.dataset.key = i;
      row.classList.toggle("current", i === selected);
      const t = document.createElement("td");
      t.textContent = seconds(k.time);
      const w = document.createElement("td");
      w.textContent = k.weights.map(percent).join(" / ");
      w.title = names.map((n, j) => `${n} ${percent(k.weights[j])} %`).join(", ");
      const remove = document.createElement("button");
      Object.assign(remove, { type: "button", textContent: "×", title: "remove this key" });
      remove.className = "remove";
      remove.addEventListener("click", (event) => {
        event.stopPropagation();  // not also a click on the row
        removeKey(i);
      });
      const r = document.createElement("td");
      r.append(remove);
      row.append(t, w, r);
      row.addEventListener("click", () => selectKey(i));
      return row;
    }));
    el.play.disabled = el.scrub.disabled = !playable();
    if (!playable()) pause();
    else Object.assign(el.scrub, { min: span()[0], max: span()[1] });
    el.play.textContent = playing ? "pause" : "play";
    el.clock.textContent = playable() ? seconds(time) : "–";
  };

  //! Shows the animation at time t (clamped to the keys' range).
  const seek = (t) => {
    if (!playable()) return;
    const [t0, t1] = span();
    time = Math.min(t1, Math.max(t0, t));
    el.scrub.value = time;
    el.clock.textContent = seconds(time);
    if (selected >= 0) {  // between keys now: no row is the shown one
      selected = -1;
      el.tbody.querySelector(".current")?.classList.remove("current");
    }
    show({ weights: evaluate(keys, el.interpolation.value, time) });
  };

  const frame = (timestamp) => {
    if (!playing) return;
    const [t0, t1] = span();
    if (last !== null) {
      const t = time + (timestamp - last) / 1000;
      seek(t > t1 ? t0 + ((t - t0) % (t1 - t0)) : t);  // loops
    }
    last = timestamp;
    requestAnimationFrame(frame);
  };
  const play = () => {
    if (!playable() || playing) return;
    playing = true;
    last = null;
    if (time >= span()[1]) time = span()[0];
    el.play.textContent = "pause";
    seek(time);
    requestAnimationFrame(frame);
  };
  function pause() {
    playing = false;
    el.play.textContent = "play";
  }

  //! Adds the current weights at `t`; a time already in the table is refused (keyframes.cpp).
  const addKey = (t) => {
    try {
      keys = insertKey(keys, { time: t, ...current() });
    } catch (e) {
      status(e.message);
      return false;
    }
    selected = keys.findIndex((k) => k.time === t);
    // Next suggestion: one second after the last key, so that repeated clicks make a sequence.
    el.time.value = keys[keys.length - 1].time + 1;
    render();
    status("");
    return true;
  };
  function removeKey(i) {
    keys = keys.filter((_, j) => j !== i);
    selected = -1;
    render();
  }
  function selectKey(i) {
    pause();
    selected = i;
    time = keys[i].time;
    if (playable()) el.scrub.value = time;
    render();
    show(keys[i]);
  }

  const addTyped = () => addKey(el.time.value === "" ? NaN : Number(el.time.value));
  el.add.addEventListener("click", addTyped);
  el.time.addEventListener("keydown", (event) => { if (event.key === "Enter") addTyped(); });
  el.play.addEventListener("click", () => (playing ? pause() : play()));
  el.scrub.addEventListener("input", () => { pause(); seek(Number(el.scrub.value)); });
  el.interpolation.addEventListener("change", () => { if (!playable() || selected >= 0) return; seek(time); });
  render();

  return {
    keys: () => structuredClone(keys),
    interpolation: () => el.interpolation.value,
    //! Replaces the table (a loaded settings file).
    load(newKeys, interpolation) {
      pause();
      keys = [];
      for (const k of newKeys) keys = insertKey(keys, k);
      el.interpolation.value = interpolation;
      selected = -1;
      time = keys.length ? keys[0].time : 0;
      el.time.value = keys.length ? keys[keys.length - 1].time + 1 : 0;
      render();
      if (playable()) seek(time);
    },
    addKey, removeKey, selectKey, seek, play, pause,
    toggle: () => (playing ? pause() : play()),
    playing: () => playing,
    //! Called when the user picks new weights: the table no longer shows a key or a time.
    leave() {
      if (!playing && selected < 0) return;  // nothing to clear: no table rebuild per drag step
      pause();
      selected = -1;
      render();
    },
  };
}
