// The playground's performance in headless Chromium (WebGL2 on SwiftShader): time from
// navigation to the first frame, frame time at 1280×720, the cost of a 5 ms tick under each
// controller (the open-loop CPG, physics and CPG only, is the baseline of the same run) and
// the gzipped size of the bundle.
//
// usage: FTCPG_TOOLS=<dir with node_modules> node bench-web.mjs <url> <bundle dir>
import fs from "node:fs";
import path from "node:path";
import zlib from "node:zlib";
import { launchChromium } from "./chromium.mjs";

const [url, bundle] = process.argv.slice(2);
const TICKS = 2000;
// FTCPG_VIEWPORT=640x360 to see how the frame time scales with the pixels drawn.
const [width, height] = (process.env.FTCPG_VIEWPORT || "1280x720").split("x").map(Number);

const browser = await launchChromium();
try {
  const page = await browser.newPage({ viewport: { width, height } });
  page.on("pageerror", (e) => console.log(`[page error] ${e}`));
  const t0 = Date.now();
  await page.goto(url);
  await page.waitForFunction(
    () => window.ftcpg && (window.ftcpg.error || window.ftcpg.state().frames >= 1),
    null, { timeout: 180_000, polling: 10 });
  const firstFrame = (Date.now() - t0) / 1000;
  const error = await page.evaluate(() => window.ftcpg.error);
  if (error) throw new Error(`the page reported: ${error}`);
  const state = () => page.evaluate(() => window.ftcpg.state());

  // Frame time: frames drawn over 10 s of wall clock while FT-CPG walks, after a settling second.
  await page.waitForTimeout(1000);
  const a = await state();
  const ta = Date.now();
  const cpu = [];
  for (let i = 0; i < 20; i++) {
    await page.waitForTimeout(500);
    const c = (await state()).frame_cpu_ms;
    if (c != null) cpu.push(c);
  }
  const b = await state();
  cpu.sort((x, y) => x - y);
  const cpuMedian = cpu.length ? cpu[Math.floor(cpu.length / 2)] : NaN;
  const seconds = (Date.now() - ta) / 1000;
  const fps = (b.frames - a.frames) / seconds;
  const realTime = (b.time - a.time) / seconds;

  // Tick cost under each controller, ticks back to back inside one frame.
  const costs = {};
  const labels = { "open-loop": "open-loop CPG", healthy: "healthy policy", "ft-cpg": "FT-CPG" };
  for (const [controller, label] of Object.entries(labels)) {
    await page.evaluate((c) => window.ftcpg.setController(c), controller);
    await page.waitForFunction((l) => window.ftcpg.state().controller === l, label, { timeout: 10_000 });
    await page.waitForTimeout(300);
    await page.evaluate((n) => window.ftcpg.measureTicks(n), TICKS);
    await page.waitForFunction(
      (l) => { const t = window.ftcpg.state().tick_cost; return t && t.controller === l; },
      label, { timeout: 120_000, polling: 100 });
    costs[controller] = (await state()).tick_cost;
  }

  const gz = (f) => zlib.gzipSync(fs.readFileSync(path.join(bundle, f)), { level: 9 }).length;
  const files = fs.readdirSync(bundle).filter((f) => f.endsWith(".wasm") || f.endsWith(".js"));
  const raw = files.reduce((s, f) => s + fs.statSync(path.join(bundle, f)).size, 0);
  const gzipped = files.reduce((s, f) => s + gz(f), 0);

  const base = costs["open-loop"].us_per_tick;
  console.log(`bench-web: Chromium headless, WebGL2 on SwiftShader, ${width}x${height}`);
  console.log(`  navigation to first frame: ${firstFrame.toFixed(2)} s (target <= 3 s)`);
  console.log(`  frames: ${fps.toFixed(1)} fps = ${(1000 / fps).toFixed(1)} ms per frame over ${seconds.toFixed(1)} s with FT-CPG walking (target 60 fps); simulation kept ${realTime.toFixed(2)}x real time`);
  console.log(`  of a frame, the app's CPU time (simulation, UI, tessellation): median ${cpuMedian.toFixed(1)} ms; the rest is the browser's and SwiftShader's`);
  for (const [name, c] of Object.entries(costs)) {
    console.log(`  tick (${c.controller}): ${c.us_per_tick.toFixed(1)} us per 5 ms tick = ${c.real_time_factor.toFixed(1)}x real time, ${(c.us_per_tick / base).toFixed(2)}x the open-loop CPG's cost (${c.ticks} ticks)`);
  }
  console.log(`  bundle: ${files.join(" + ")} = ${(raw / 1e6).toFixed(2)} MB, gzipped ${(gzipped / 1e6).toFixed(2)} MB (target <= 4 MB)`);
  const panic = await page.evaluate(() => window.ftcpg.panicMessage());
  if (panic) throw new Error(`the app panicked: ${panic}`);
} finally {
  await browser.close();
}
