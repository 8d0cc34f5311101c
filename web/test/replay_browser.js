// The replay page in a real browser (Debian's chromium, headless, software WebGL):
//   - a run of the export test world, `cmasim view`, the page loaded from file://;
//   - paused, seeked to t = 2 s, screenshot: every drone's exact community colour is found where
//     the page's camera projects the drone's position from trajectory.csv (projected here, from
//     the camera matrices), and nowhere else on the canvas; the HUD counts the contacts of
//     events.csv by kind;
//   - the follow camera puts its drone at the middle; play advances time; the clock and the
//     world name are on screen; no console errors or exceptions;
//   - the default world's page (a full run) is at most 5 MB and loads without errors too.
// Usage: node replay_browser.js CMASIM SOURCE_DIR WORK_DIR   (exit 77: no chromium, skipped)
"use strict";
const { execFileSync } = require("node:child_process");
const fs = require("node:fs");
const path = require("node:path");
const { launch } = require("./cdp.js");
const { decodePng } = require("./png.js");

const [cmasim, src, work] = process.argv.slice(2);
const chromium = ["/usr/bin/chromium", "/usr/bin/chromium-browser"].find((p) => fs.existsSync(p));
if (!chromium) {
  console.log("chromium is not installed: skipped");
  process.exit(77);
}
const failures = [];
const fail = (m) => { failures.push(m); console.error("FAIL " + m); };
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

function run(args) {
  return execFileSync(cmasim, args, { encoding: "utf8", env: { ...process.env, GALLIUM_DRIVER: "llvmpipe" } });
}

async function openPage(browser, file, errors) {
  browser.on((m) => {
    if (m.method === "Runtime.exceptionThrown") errors.push("exception: " + JSON.stringify(m.params.exceptionDetails).slice(0, 300));
    if (m.method === "Runtime.consoleAPICalled" && (m.params.type === "error" || m.params.type === "assert"))
      errors.push("console." + m.params.type + ": " + m.params.args.map((a) => a.value ?? a.description).join(" "));
    if (m.method === "Log.entryAdded" && m.params.entry.level === "error")
      errors.push("log: " + m.params.entry.text + " " + (m.params.entry.url ?? ""));
  });
  await browser.send("Runtime.enable");
  await browser.send("Log.enable");
  await browser.send("Page.enable");
  await browser.send("Page.navigate", { url: "file://" + path.resolve(file) + "?paused" });
  for (let i = 0; i < 200; i++) {
    const r = await browser.send("Runtime.evaluate", { expression: "!!(window.cmasimReplay && window.cmasimReplay.ready)", returnByValue: true });
    if (r.result.value === true) return true;
    await sleep(100);
  }
  return false;
}

const evaluate = async (browser, expression) => {
  const r = await browser.send("Runtime.evaluate", { expression, returnByValue: true, awaitPromise: true });
  if (r.exceptionDetails) throw new Error("evaluate: " + JSON.stringify(r.exceptionDetails).slice(0, 300));
  return r.result.value;
};

function project(cam, p) {
  // three.js matrices are column-major: m[col * 4 + row].
  const mul = (m, v) => [0, 1, 2, 3].map((r) => m[r] * v[0] + m[4 + r] * v[1] + m[8 + r] * v[2] + m[12 + r] * v[3]);
  const clip = mul(cam.projection, mul(cam.view, [p[0], p[1], p[2], 1]));
  const nx = clip[0] / clip[3], ny = clip[1] / clip[3];
  return [cam.left + (nx + 1) / 2 * cam.width, cam.top + (1 - ny) / 2 * cam.height];
}

async function main() {
  fs.rmSync(work, { recursive: true, force: true });
  fs.mkdirSync(work, { recursive: true });
  const dir = path.join(work, "run");
  run(["run", path.join(src, "tests/export/data/export_world.yaml"), "--out", dir]);
  run(["view", dir]);
  const T = 2.0;
  const traj = fs.readFileSync(path.join(dir, "trajectory.csv"), "utf8").trim().split("\n").map((l) => l.split(","));
  const rows = traj.slice(1).filter((r) => Math.abs(Number(r[0]) - T) < 1e-6);
  const scene = JSON.parse(fs.readFileSync(path.join(dir, "scene.json"), "utf8"));
  if (rows.length !== scene.drones.length) fail(`trajectory.csv has ${rows.length} rows at t = ${T}`);

  const browser = await launch(chromium, { width: 1000, height: 700 });
  const errors = [];
  try {
    if (!(await openPage(browser, path.join(dir, "replay.html"), errors))) fail("page never became ready");
    await evaluate(browser, `cmasimReplay.pause(); cmasimReplay.seek(${T}); true`);
    await sleep(300);
    const cam = await evaluate(browser, "cmasimReplay.camera()");
    const legend = await evaluate(browser, "(() => { const r = document.getElementById('legend').getBoundingClientRect(); return [r.left, r.top, r.right, r.bottom]; })()");
    const hud = await evaluate(browser, "[document.getElementById('clock').textContent, document.getElementById('title').textContent]");
    if (!hud[0].startsWith(`t = ${T.toFixed(2)} s`)) fail(`clock shows '${hud[0]}'`);
    if (!hud[1].includes(scene.world)) fail(`title '${hud[1]}' lacks the world name`);
    // The drone contacts by kind and the obstacles' own, as events.csv counts them.
    const kinds = fs.readFileSync(path.join(dir, "events.csv"), "utf8").trim().split("\n").slice(1).map((l) => l.split(",")[1]);
    const n = (k) => kinds.filter((x) => x === k).length;
    const status = await evaluate(browser, "document.getElementById('status').textContent");
    const want = `drone contacts: ${n("drone-obstacle")} drone\u2013obstacle, ${n("drone-drone")} drone\u2013drone, ` +
      `${n("drone-arena")} drone\u2013arena; ${n("obstacle-obstacle") + n("obstacle-arena")} obstacle contacts`;
    if (!status.includes(want)) fail(`status '${status}' lacks '${want}'`);
    const shot = await browser.send("Page.captureScreenshot", { format: "png" });
    const png = Buffer.from(shot.data, "base64");
    fs.writeFileSync(path.join(work, "replay_t2.png"), png);
    const img = decodePng(png);
    const colors = scene.communities.map((c) => c.color.map((v) => Math.round(255 * v)));
    const isColor = (x, y, c) => {
      const i = (y * img.width + x) * 4;
      return Math.abs(img.rgba[i] - c[0]) <= 3 && Math.abs(img.rgba[i + 1] - c[1]) <= 3 && Math.abs(img.rgba[i + 2] - c[2]) <= 3;
    };
    const projected = rows.map((r) => project(cam, [Number(r[3]), Number(r[4]), Number(r[5])]));
    // Each drone: its colour within 3 px of its projection.
    projected.forEach(([px, py], i) => {
      const c = colors[scene.drones[i].community];
      let found = false;
      for (let dy = -3; dy <= 3 && !found; dy++)
        for (let dx = -3; dx <= 3 && !found; dx++) found = isColor(Math.round(px) + dx, Math.round(py) + dy, c);
      if (!found) fail(`drone ${i}: no ${c} pixel near its projection (${px.toFixed(1)}, ${py.toFixed(1)})`);
    });
    // Every pixel of a community's exact colour on the canvas lies near one of its drones.
    const inLegend = (x, y) => x >= legend[0] - 1 && x <= legend[2] + 1 && y >= legend[1] - 1 && y <= legend[3] + 1;
    let stray = 0, counted = 0;
    for (let y = Math.ceil(cam.top); y < Math.min(img.height, cam.top + cam.height); y++) {
      for (let x = Math.ceil(cam.left); x < Math.min(img.width, cam.left + cam.width); x++) {
        if (inLegend(x, y)) continue;
        colors.forEach((c, ci) => {
          if (!isColor(x, y, c)) return;
          counted++;
          const near = projected.some(([px, py], i) => scene.drones[i].community === ci && Math.hypot(px - x, py - y) < 16);
          if (!near) stray++;
        });
      }
    }
    if (counted < rows.length * 10) fail(`only ${counted} drone-coloured pixels`);
    if (stray > 0) fail(`${stray} drone-coloured pixels away from every drone's projection`);
    console.log(`t = ${T}: ${rows.length} drones found at their projections, ${counted} drone pixels, ${stray} stray`);

    // Follow camera: drone 0 in the middle of the canvas.
    await evaluate(browser, "cmasimReplay.setCamera(0); true");
    const fcam = await evaluate(browser, "cmasimReplay.camera()");
    const [fx, fy] = project(fcam, [Number(rows[0][3]), Number(rows[0][4]), Number(rows[0][5])]);
    if (Math.hypot(fx - (fcam.left + fcam.width / 2), fy - (fcam.top + fcam.height / 2)) > 2) fail(`follow camera: drone 0 at ${fx}, ${fy}`);
    // Play advances the clock.
    await evaluate(browser, "cmasimReplay.setCamera('orbit'); cmasimReplay.seek(0.5); document.getElementById('play').click(); true");
    await sleep(700);
    const t = await evaluate(browser, "cmasimReplay.time()");
    if (!(t > 0.6)) fail(`playing did not advance time (t = ${t})`);
  } finally {
    await browser.close();
  }
  if (errors.length) errors.forEach((e) => fail("console: " + e));

  // The default world: a full run, its page size, and a clean load.
  const room = path.join(work, "room");
  run(["run", "--out", room]);
  run(["view", room]);
  const size = fs.statSync(path.join(room, "replay.html")).size;
  console.log(`default world page: ${(size / 1e6).toFixed(2)} MB`);
  if (size > 5 * 1024 * 1024) fail(`default world's page is ${size} bytes (> 5 MB)`);
  const b2 = await launch(chromium, { width: 800, height: 600 });
  const errors2 = [];
  try {
    if (!(await openPage(b2, path.join(room, "replay.html"), errors2))) fail("default world page never became ready");
    await evaluate(b2, "cmasimReplay.seek(30); true");
    await sleep(200);
    const shot = await b2.send("Page.captureScreenshot", { format: "png" });
    fs.writeFileSync(path.join(work, "room_t30.png"), Buffer.from(shot.data, "base64"));
  } finally {
    await b2.close();
  }
  errors2.forEach((e) => fail("default world console: " + e));

  // The largest arena scene.json allows (1e6 m a side, issue 26: a 1e9 m one left a blank page)
  // loads cleanly with a finite camera; a page with fewer frames than recorded says so.
  const wide = path.join(work, "wide");
  fs.cpSync(dir, wide, { recursive: true });
  const wideScene = JSON.parse(fs.readFileSync(path.join(wide, "scene.json"), "utf8"));
  wideScene.arena.size = [1e6, 1e6, 1e6];
  fs.writeFileSync(path.join(wide, "scene.json"), JSON.stringify(wideScene));
  run(["view", wide, "--rate", "4"]);
  const b3 = await launch(chromium, { width: 800, height: 600 });
  const errors3 = [];
  try {
    if (!(await openPage(b3, path.join(wide, "replay.html"), errors3))) fail("1e6 m arena page never became ready");
    const cam = await evaluate(b3, "cmasimReplay.camera()");
    if (![...cam.view, ...cam.projection].every(Number.isFinite)) fail("1e6 m arena: a camera matrix that is not finite");
    const status = await evaluate(b3, "document.getElementById('status').textContent");
    if (!/13 of 91 recorded frames shown \(at most 4 per second\)/.test(status)) fail(`thinned page's status '${status}'`);
    // The arena's floor centre and far corner lie inside the camera's depth range.
    for (const p of [[5e5, 5e5, 0], [1e6, 1e6, 1e6], [0, 0, 0]]) {
      const mul = (m, v) => [0, 1, 2, 3].map((r) => m[r] * v[0] + m[4 + r] * v[1] + m[8 + r] * v[2] + m[12 + r] * v[3]);
      const clip = mul(cam.projection, mul(cam.view, [...p, 1]));
      if (!(clip[3] > 0 && Math.abs(clip[2] / clip[3]) <= 1)) fail(`1e6 m arena: (${p}) is outside the camera's depth range`);
    }
  } finally {
    await b3.close();
  }
  errors3.forEach((e) => fail("1e6 m arena console: " + e));
  if (failures.length) process.exit(1);
  console.log("replay page: all checks passed");
}

main().catch((e) => { console.error("FAIL " + (e.stack ?? e)); process.exit(1); });
