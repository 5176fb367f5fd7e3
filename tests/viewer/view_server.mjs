// What the viewer's checks share: starting `multimorph view`, opening its page in headless
// Chromium (Debian's, driven by tools/viewer's playwright-core), counting checks.
import { spawn } from "node:child_process";
import { dirname, resolve } from "node:path";
import { fileURLToPath } from "node:url";

// tests/clients/clients.mjs loads the npm packages of the folder named here (read on import).
process.env.MM_CLIENTS_DIR ??= resolve(dirname(fileURLToPath(import.meta.url)), "../../tools/viewer");
const { clientRequire } = await import("../clients/clients.mjs");

const CHROMIUM = process.env.MM_CHROMIUM ?? "/usr/bin/chromium";

//! Opens `url` in a new headless Chromium (software WebGL: SwiftShader) and waits until the
//! page has loaded its set. Returns { browser, page, errors } (errors: the page's, as text).
//! `args`: Chromium's flags (the default gives it WebGL through SwiftShader).
export async function openPage(url, viewport = { width: 1100, height: 700 },
                               args = ["--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--ignore-gpu-blocklist"]) {
  const { chromium } = clientRequire("playwright-core");
  const browser = await chromium.launch({ executablePath: CHROMIUM, args: ["--no-sandbox", ...args] });
  const page = await browser.newPage({ viewport });
  const errors = [];
  page.on("pageerror", (e) => errors.push(e.message));
  page.on("console", (m) => m.type() === "error" && errors.push(m.text()));
  await page.goto(url);
  await page.waitForFunction(() => document.body.dataset.ready, null, { timeout: 600000 });
  return { browser, page, errors };
}

// Starts `multimorph view SET` (or `view ARGS...` for an array) on a free port and waits for the
// URL it prints.
export function startView(mm, set) {
  const child = spawn(mm, ["view", ...[].concat(set)], { stdio: ["ignore", "pipe", "inherit"] });
  let out = "";
  const exited = new Promise((resolve) => child.on("exit", (code, signal) => resolve({ code, signal, out })));
  return new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error(`no URL from multimorph view after 30 s: ${out}`)), 30000);
    child.on("exit", (code) => reject(new Error(`multimorph view exited with ${code}: ${out}`)));
    child.stdout.on("data", (chunk) => {
      out += chunk;
      const m = out.match(/http:\/\/127\.0\.0\.1:(\d+)\//);
      if (!m) return;
      clearTimeout(timer);
      resolve({
        url: m[0],
        port: Number(m[1]),
        pid: child.pid,
        //! SIGTERM, then the exit status and everything printed.
        stop() { child.kill("SIGTERM"); return exited; },
      });
    });
  });
}

//! Counts failures of named checks; finish() prints "N passed, N failed" and sets the exit code.
export function checklist() {
  let passed = 0, failed = 0;
  return {
    check(name, ok, detail = "") {
      if (ok) ++passed; else ++failed;
      console.log(`${ok ? "ok" : "FAILED"} - ${name}${detail ? `: ${detail}` : ""}`);
    },
    finish() {
      console.log(`${passed} passed, ${failed} failed`);
      process.exitCode = failed ? 1 : 0;
    },
  };
}
