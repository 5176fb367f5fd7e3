// Khronos glTF-Validator on each file given: fails unless every one reports 0 errors and
// 0 warnings (infos and hints are printed, not failed).
// Usage: node gltf_validator.mjs FILE.glb...
import { readFileSync } from "node:fs";
import { readFile } from "node:fs/promises";
import { basename, dirname, resolve } from "node:path";
import { clientRequire } from "./clients.mjs";

const validator = clientRequire("gltf-validator");
const files = process.argv.slice(2);
if (files.length === 0) throw new Error("usage: node gltf_validator.mjs FILE.glb...");

let failed = 0;
for (const file of files) {
  const report = await validator.validateBytes(new Uint8Array(readFileSync(file)), {
    uri: basename(file),
    maxIssues: 0,  // no limit
    externalResourceFunction: async (uri) => new Uint8Array(await readFile(resolve(dirname(file), decodeURIComponent(uri)))),
  });
  const { numErrors, numWarnings, numInfos, numHints, messages } = report.issues;
  const bad = numErrors + numWarnings > 0;
  console.log(`${bad ? "FAIL" : "ok  "} ${file}: ${numErrors} errors, ${numWarnings} warnings, ${numInfos} infos, ${numHints} hints`);
  const severity = ["error", "warning", "info", "hint"];
  for (const m of messages.slice(0, 20))
    console.log(`       ${severity[m.severity]} ${m.code} at ${m.pointer ?? m.offset ?? "?"}: ${m.message}`);
  if (messages.length > 20) console.log(`       ... ${messages.length - 20} more`);
  if (bad) ++failed;
}
console.log(`${files.length - failed} passed, ${failed} failed`);
process.exit(failed ? 1 : 0);
