// The side panel: weights shown live, independent sliders, the interpretation, the help.

const percent = (w) => `${(100 * w).toFixed(1)} %`;

//! One slider per object (0–100 %, or −100–200 % with "allow more"); onSlide(i, weight).
export function createSliders(container, allowMore, names, onSlide) {
  const notes = [];
  const inputs = names.map((name, i) => {
    const label = document.createElement("label");
    label.className = "slider";
    const text = document.createElement("span");
    text.textContent = name;
    const input = document.createElement("input");
    Object.assign(input, { type: "range", min: 0, max: 100, step: 0.1, value: 0 });
    input.dataset.object = i;
    input.addEventListener("input", () => onSlide(i, Number(input.value) / 100));
    const note = document.createElement("span");  // in place of the slider of an in-between
    note.className = "inbetween-note";
    note.hidden = true;
    notes.push(note);
    label.append(text, input, note);
    container.append(label);
    return input;
  });
  const setRange = () => {
    for (const input of inputs) Object.assign(input, allowMore.checked ? { min: -100, max: 200 } : { min: 0, max: 100 });
  };
  allowMore.addEventListener("change", setRange);
  return {
    show(weights) { weights.forEach((w, i) => { inputs[i].value = 100 * w; }); },
    //! An object used as an in-between has no slider of its own: its target's weight moves along it.
    markInbetweens(inbetweens) {
      inputs.forEach((input, i) => {
        const b = inbetweens.find((x) => x.object === i);
        input.hidden = Boolean(b);
        notes[i].hidden = !b;
        if (b) notes[i].textContent = `in-between of ${names[b.target]} at ${b.weight}`;
      });
    },
  };
}

//! The weights as text: "name 33.3 %" per object and their sum.
export function showWeights(output, names, weights) {
  output.replaceChildren(...names.map((name, i) => {
    const row = document.createElement("div");
    row.dataset.object = i;
    row.textContent = `${name} ${percent(weights[i])}`;
    return row;
  }));
  const sum = document.createElement("div");
  sum.className = "sum";
  sum.textContent = `Σ ${percent(weights.reduce((s, w) => s + w, 0))}`;
  output.append(sum);
}

//! Mode, base and "the base's weight counts"; onChange({ mode, base, baseWeightCounts }).
export function createInterpretation({ mode, base, baseWeightCounts }, names, onChange) {
  base.replaceChildren(...names.map((name, i) => new Option(name, i)));
  const read = () => ({ mode: mode.value, base: Number(base.value),
                       baseWeightCounts: mode.value === "relative" && baseWeightCounts.checked });
  const update = () => {
    base.disabled = mode.value === "mean";
    baseWeightCounts.disabled = mode.value !== "relative";
    onChange(read());
  };
  for (const e of [mode, base, baseWeightCounts]) e.addEventListener("change", update);
  return read;
}
