// Loads the npm packages of tools/clients (installed by scripts/setup.sh), or fails saying so.
import { existsSync } from "node:fs";
import { createRequire } from "node:module";
import { dirname, join, resolve } from "node:path";
import { fileURLToPath, pathToFileURL } from "node:url";

export const clientsDir = process.env.MM_CLIENTS_DIR ?? resolve(dirname(fileURLToPath(import.meta.url)), "../../tools/clients");

function packageDir(name) {
  const dir = join(clientsDir, "node_modules", name);
  if (!existsSync(join(dir, "package.json")))
    throw new Error(`${dir} is missing: run scripts/setup.sh (npm ci in tools/clients)`);
  return dir;
}

//! A CommonJS package by name.
export function clientRequire(name) {
  packageDir(name);
  return createRequire(join(clientsDir, "package.json"))(name);
}

//! An ES module file inside a package ("three", "examples/jsm/loaders/GLTFLoader.js").
export function clientImport(name, file) {
  return import(pathToFileURL(join(packageDir(name), file)).href);
}
