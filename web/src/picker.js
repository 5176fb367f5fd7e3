// The morphing space: the n-gon (a segment for two objects) with the objects' names at its
// vertices; click or drag a point. Space coordinates have y up; SVG's y points down.
import { morphingSpace } from "./weights.js";

const SVG = "http://www.w3.org/2000/svg";
const LABEL_RADIUS = 1.16;
const HALF_WIDTH = 1.33;  // of the view box (index.html), less a margin
const CHAR_WIDTH = 0.075;  // of a name's letter at the 0.13 font size (style.css), about

function element(name, attributes, parent) {
  const e = document.createElementNS(SVG, name);
  for (const [k, v] of Object.entries(attributes)) e.setAttribute(k, v);
  parent.append(e);
  return e;
}

//! Draws the space for `names` into `svg`; onPick([x, y]) is called for each click or drag step.
export function createPicker(svg, names, onPick) {
  const q = morphingSpace(names.length);
  const points = q.map(([x, y]) => `${x},${-y}`).join(" ");
  element(names.length === 2 ? "polyline" : "polygon", { points, class: "space" }, svg);
  q.forEach(([x, y], i) => {
    element("circle", { cx: x, cy: -y, r: 0.035, class: "corner" }, svg);
    // Centred outside the corner where it fits in the view box; a long name at a side corner
    // (a square's left and right) goes just above the corner, running inward, instead of being cut.
    const fits = Math.abs(x * LABEL_RADIUS) + (CHAR_WIDTH * names[i].length) / 2 < HALF_WIDTH;
    const at = fits ? { x: x * LABEL_RADIUS, y: -y * LABEL_RADIUS + 0.04, "text-anchor": "middle" }
      : { x, y: -y - 0.07, "text-anchor": x < 0 ? "start" : "end" };
    const label = element("text", { ...at, class: "name" }, svg);
    label.textContent = names[i];
  });
  const marker = element("circle", { r: 0.05, class: "marker", visibility: "hidden" }, svg);

  const toSpace = (event) => {
    const m = svg.getScreenCTM().inverse();
    const p = new DOMPoint(event.clientX, event.clientY).matrixTransform(m);
    return [p.x, -p.y];
  };
  let dragging = false;
  svg.addEventListener("pointerdown", (event) => {
    dragging = true;
    svg.setPointerCapture(event.pointerId);
    onPick(toSpace(event));
  });
  svg.addEventListener("pointermove", (event) => { if (dragging) onPick(toSpace(event)); });
  svg.addEventListener("pointerup", () => { dragging = false; });

  return {
    //! Shows the marker at the point used ([x, y]), or hides it (null: independent weights).
    show(point) {
      marker.setAttribute("visibility", point ? "visible" : "hidden");
      if (point) {
        marker.setAttribute("cx", point[0]);
        marker.setAttribute("cy", -point[1]);
      }
    },
  };
}
