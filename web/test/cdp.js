// Chromium driven through the DevTools protocol over --remote-debugging-pipe (fds 3 and 4,
// NUL-terminated JSON messages): no network port, no extra npm package.
"use strict";
const { spawn } = require("node:child_process");
const fs = require("node:fs");
const os = require("node:os");
const path = require("node:path");

async function launch(executable, { width = 1000, height = 700 } = {}) {
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), "cmasim-chromium-"));
  const args = ["--headless", "--no-sandbox", "--disable-gpu", "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader", "--disable-background-networking", "--disable-extensions",
    "--disable-sync", "--disable-default-apps", "--disable-component-update", "--no-first-run",
    "--no-default-browser-check", "--disable-features=Translate,MediaRouter,OptimizationHints",
    "--metrics-recording-only", "--mute-audio", "--hide-scrollbars", "--allow-file-access-from-files",
    `--user-data-dir=${profile}`, `--window-size=${width},${height}`, "--remote-debugging-pipe",
    "about:blank"];
  const proc = spawn(executable, args, { stdio: ["ignore", "ignore", "pipe", "pipe", "pipe"] });
  let stderr = "";
  proc.stderr.on("data", (d) => { stderr += d; });
  const out = proc.stdio[3], inp = proc.stdio[4];
  let nextId = 1, pending = new Map(), listeners = [], buffer = "";
  inp.on("data", (chunk) => {
    buffer += chunk.toString("utf8");
    let i;
    while ((i = buffer.indexOf("\0")) >= 0) {
      const msg = JSON.parse(buffer.slice(0, i));
      buffer = buffer.slice(i + 1);
      if (msg.id && pending.has(msg.id)) {
        const { resolve, reject } = pending.get(msg.id);
        pending.delete(msg.id);
        if (msg.error) reject(new Error(`${msg.error.message} (${msg.error.code})`));
        else resolve(msg.result);
      } else if (msg.method) listeners.forEach((l) => l(msg));
    }
  });
  const exited = new Promise((resolve) => proc.on("exit", resolve));
  const send = (method, params = {}, sessionId) => new Promise((resolve, reject) => {
    const id = nextId++;
    pending.set(id, { resolve, reject });
    out.write(JSON.stringify({ id, method, params, ...(sessionId ? { sessionId } : {}) }) + "\0");
  });
  const close = async () => {
    try { await Promise.race([send("Browser.close"), new Promise((r) => setTimeout(r, 3000))]); } catch { /* gone */ }
    if (proc.exitCode === null) proc.kill("SIGKILL");  // our own child, by its pid
    await exited;
    // Chromium's helper processes can still write into the profile for a moment after the
    // browser exits (seen under ASan: ENOTEMPTY): retry, and never fail a test on clean-up.
    try {
      fs.rmSync(profile, { recursive: true, force: true, maxRetries: 10, retryDelay: 100 });
    } catch (e) {
      console.error(`warning: could not remove ${profile}: ${e.message}`);
    }
  };
  const { targetInfos } = await send("Target.getTargets");
  const page = targetInfos.find((t) => t.type === "page");
  if (!page) throw new Error("chromium: no page target\n" + stderr);
  const { sessionId } = await send("Target.attachToTarget", { targetId: page.targetId, flatten: true });
  return {
    send: (m, p) => send(m, p, sessionId),
    on: (fn) => listeners.push(fn),
    close,
    stderr: () => stderr,
  };
}

module.exports = { launch };
