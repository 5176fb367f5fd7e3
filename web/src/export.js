// Export through the server (the same writers as the CLI, so the files are the CLI's): the
// current shape (POST /api/blend), the animation (POST /api/animation), settings files (POST
// /api/settings, /api/settings/parse); the PNG is the canvas itself. Downloads go through a
// Blob link: no file is written by the server.

//! POSTs `body` (an object is sent as JSON) and returns the response as a Blob; a refusal
//! throws the server's one-line message.
async function post(url, body) {
  const json = typeof body !== "string";
  const response = await fetch(url, {
    method: "POST",
    headers: { "Content-Type": json ? "application/json" : "text/plain" },
    body: json ? JSON.stringify(body) : body,
  });
  if (!response.ok) throw new Error((await response.text()).trim() || `HTTP ${response.status}`);
  return response.blob();
}

//! Offers `blob` as a download named `name`.
export function download(blob, name) {
  const a = document.createElement("a");
  a.href = URL.createObjectURL(blob);
  a.download = name;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 60000);  // the download has read it by then
}

//! The current shape as `multimorph blend ... -o blend.FORMAT` writes it (a glTF's mesh is
//! named after the file: "blend"); format obj, glb, ply or stl.
//! body: /api/blend's { weights, mode, base, base_weight_counts, normals, method, inbetweens, inbetween_path }.
export async function exportShape(format, body) {
  download(await post(`api/blend?format=${format}`, body), `blend.${format}`);
}

//! The canvas as PNG (the renderer keeps its drawing buffer, so this is the last frame shown).
export function exportPng(canvas) {
  return new Promise((resolve, reject) => canvas.toBlob((blob) => {
    if (!blob) return reject(new Error("the canvas cannot be read as PNG"));
    download(blob, "view.png");
    resolve();
  }, "image/png"));
}

//! The animated GLB of `multimorph animate SET --keys SETTINGS -o anim.glb`.
export async function exportAnimation(settings) {
  download(await post("api/animation", settings), "anim.glb");
}

//! A settings file (format xml or json) as the CLI writes it.
export async function saveSettings(settings, format) {
  download(await post(`api/settings?format=${format}`, settings), `settings.${format}`);
}

//! The settings JSON of a settings file's text (XML or JSON), every key with its weights.
export async function parseSettings(text) {
  return JSON.parse(await (await post("api/settings/parse", text)).text());
}
