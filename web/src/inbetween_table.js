// The in-between table beside the sliders: one row per in-between (target, in-between object,
// weight), added, edited and removed by the user, and the path through them (linear or smooth).
// The table is a draft: main.js checks it (inbetweens.js's checkInbetweens) and shows what is wrong
// with it inline, and blends with the last table that was right.

//! el: { tbody, add, path, error } elements; base() the base object now; onChange() after every
//! edit.
export function createInbetweenTable(el, names, base, onChange) {
  let rows = [];  // { target, object, weight }

  const select = (value, onSelect, label) => {
    const s = document.createElement("select");
    s.replaceChildren(...names.map((name, i) => new Option(name, i)));
    s.value = String(value);
    s.setAttribute("aria-label", label);
    s.addEventListener("change", () => onSelect(Number(s.value)));
    return s;
  };
  const cell = (...children) => {
    const td = document.createElement("td");
    td.append(...children);
    return td;
  };
  const render = () => {
    el.tbody.replaceChildren(...rows.map((r, i) => {
      const row = document.createElement("tr");
      row.dataset.row = i;
      const target = select(r.target, (t) => edit(i, { target: t }), "target");
      target.className = "target";
      const object = select(r.object, (o) => edit(i, { object: o }), "in-between object");
      object.className = "object";
      const weight = document.createElement("input");
      Object.assign(weight, { type: "number", step: "any", value: String(r.weight), className: "weight" });
      weight.setAttribute("aria-label", "weight");
      // An empty or partial number is NaN: refused by the check with its message.
      weight.addEventListener("change", () => edit(i, { weight: weight.value === "" ? NaN : Number(weight.value) }));
      const remove = document.createElement("button");
      Object.assign(remove, { type: "button", textContent: "×", title: "remove this in-between", className: "remove" });
      remove.addEventListener("click", () => removeRow(i));
      row.append(cell(target), cell(object), cell(weight), cell(remove));
      return row;
    }));
    el.add.disabled = names.length < 3;  // a base, a target and an in-between at least
    el.add.title = names.length < 3 ? "an in-between needs a third object besides the base and its target" : "";
  };
  const edit = (i, change) => {
    rows[i] = { ...rows[i], ...change };
    onChange();
  };
  function removeRow(i) {
    rows = rows.filter((_, j) => j !== i);
    render();
    onChange();
  }
  // A new row: the first target that is not the base or an in-between, the first object that is
  // neither the base, nor used, nor that target; weight 0.5.
  const addRow = (row = null) => {
    if (!row) {
      const b = base(), used = new Set(rows.map((r) => r.object)), targets = new Set(rows.map((r) => r.target));
      const free = names.map((_, i) => i).filter((i) => i !== b && !used.has(i));
      const target = free.find((i) => targets.has(i)) ?? free[0] ?? 0;
      const object = free.find((i) => i !== target && !targets.has(i)) ?? 0;
      row = { target, object, weight: 0.5 };
    }
    rows.push({ ...row });
    render();
    onChange();
  };
  el.add.addEventListener("click", () => addRow());
  el.path.addEventListener("change", onChange);
  render();

  return {
    //! The rows as they are (perhaps wrong: main.js checks them).
    rows: () => rows.map((r) => ({ ...r })),
    path: () => el.path.value,
    addRow, removeRow,
    //! Replaces the table and the path (a settings file, or view's command line); no onChange.
    load(inbetweens, path) {
      rows = inbetweens.map(({ target, object, weight }) => ({ target, object, weight }));
      el.path.value = path;
      render();
    },
    //! Shows what is wrong with the table ("" for nothing).
    showError(message) {
      el.error.textContent = message;
      el.error.hidden = !message;
    },
  };
}
