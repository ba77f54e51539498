// The playground's performance in headless Chromium (WebGL2 on SwiftShader): time from
// navigation to the first frame, frame time at 1280×720 and the app's CPU per frame part by
// part, the cost of a 5 ms tick under each controller (the open-loop CPG, physics and CPG
// only, is the baseline of the same run) and the gzipped size of the bundle. Given several
// bundles (a baseline first), it measures them in alternating rounds and prints each
// figure's ratio to the first bundle's.
//
// usage: FTCPG_TOOLS=<dir with node_modules> node bench-web.mjs LABEL=URL=BUNDLE_DIR...
//   FTCPG_ROUNDS=n (default 3 with a baseline, else 1), FTCPG_VIEWPORT=640x360 (the frame
//   time's share that scales with pixels), FTCPG_BENCH_OUT=file.json (the figures as JSON).
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import zlib from "node:zlib";
import { launchChromium } from "./chromium.mjs";

const bundles = process.argv.slice(2).map((arg) => {
  const [label, url, dir] = arg.split("=");
  if (!label || !url || !dir) throw new Error(`expected LABEL=URL=BUNDLE_DIR, got ${arg}`);
  return { label, url, dir };
});
if (bundles.length === 0) throw new Error("usage: bench-web.mjs LABEL=URL=BUNDLE_DIR...");
const ROUNDS = Number(process.env.FTCPG_ROUNDS || (bundles.length > 1 ? 3 : 1));
const TICKS = 2000;
const SAMPLE_SECONDS = 10;
const [width, height] = (process.env.FTCPG_VIEWPORT || "1280x720").split("x").map(Number);
const PARTS = ["input", "physics", "top_bar", "left_panel", "right_panel", "timeline", "view_3d", "snapshot", "scene_gpu"];

const median = (v) => {
  const s = v.filter((x) => x != null && Number.isFinite(x)).sort((a, b) => a - b);
  return s.length ? s[Math.floor(s.length / 2)] : NaN;
};

async function measure(browser, bundle) {
  const context = await browser.newContext({ viewport: { width, height } });
  const page = await context.newPage();
  page.on("pageerror", (e) => console.log(`[page error] ${e}`));
  try {
    const t0 = Date.now();
    await page.goto(bundle.url);
    await page.waitForFunction(
      () => window.ftcpg && (window.ftcpg.error || window.ftcpg.state().frames >= 1),
      null, { timeout: 180_000, polling: 10 });
    const firstFrame = (Date.now() - t0) / 1000;
    const error = await page.evaluate(() => window.ftcpg.error);
    if (error) throw new Error(`the page reported: ${error}`);
    const state = () => page.evaluate(() => window.ftcpg.state());

    // FT-CPG walks at 0.5 m/s with the velocity plots open (the page's defaults) while frames
    // are counted over SAMPLE_SECONDS, after a settling second.
    await page.keyboard.down("w");
    await page.waitForTimeout(1000);
    const a = await state();
    const ta = Date.now();
    const cpu = [];
    for (let i = 0; i < SAMPLE_SECONDS * 2; i++) {
      await page.waitForTimeout(500);
      cpu.push((await state()).frame_cpu_ms);
    }
    const b = await state();
    await page.keyboard.up("w");
    const seconds = (Date.now() - ta) / 1000;
    const result = {
      first_frame_s: firstFrame,
      fps: (b.frames - a.frames) / seconds,
      real_time: (b.time - a.time) / seconds,
      frame_cpu_ms: median(cpu),
      // Older bundles do not report their parts.
      parts_ms: b.frame_parts_ms ?? null,
      // Of the physics steps in the window, the share the page ran between frames.
      between_frames: b.steps_between_frames == null ? null
        : (b.steps_between_frames - a.steps_between_frames) / Math.max(1, Math.round((b.time - a.time) / 0.005)),
      ticks: {},
    };

    const labels = { "open-loop": "open-loop CPG", healthy: "healthy policy", "ft-cpg": "FT-CPG" };
    for (const [controller, label] of Object.entries(labels)) {
      await page.evaluate((c) => window.ftcpg.setController(c), controller);
      await page.waitForFunction((l) => window.ftcpg.state().controller === l, label, { timeout: 10_000 });
      await page.waitForTimeout(300);
      await page.evaluate((n) => window.ftcpg.measureTicks(n), TICKS);
      await page.waitForFunction(
        (l) => { const t = window.ftcpg.state().tick_cost; return t && t.controller === l; },
        label, { timeout: 120_000, polling: 100 });
      result.ticks[controller] = (await state()).tick_cost.us_per_tick;
    }
    const panic = await page.evaluate(() => window.ftcpg.panicMessage());
    if (panic) throw new Error(`the app panicked: ${panic}`);
    return result;
  } finally {
    await context.close();
  }
}

function bundleSize(dir) {
  const files = fs.readdirSync(dir).filter((f) => f.endsWith(".wasm") || f.endsWith(".js"));
  const raw = files.reduce((s, f) => s + fs.statSync(path.join(dir, f)).size, 0);
  const gz = files.reduce((s, f) => s + zlib.gzipSync(fs.readFileSync(path.join(dir, f)), { level: 9 }).length, 0);
  return { files, raw_mb: raw / 1e6, gzipped_mb: gz / 1e6 };
}

const browser = await launchChromium();
const runs = Object.fromEntries(bundles.map((b) => [b.label, []]));
try {
  for (let round = 0; round < ROUNDS; round++) {
    const order = round % 2 === 0 ? bundles : [...bundles].reverse();
    for (const bundle of order) {
      const r = await measure(browser, bundle);
      runs[bundle.label].push(r);
      console.log(`round ${round + 1}, ${bundle.label}: ${r.frame_cpu_ms.toFixed(1)} ms app CPU per frame, ${r.fps.toFixed(1)} fps, ${r.real_time.toFixed(3)}x real time, first frame ${r.first_frame_s.toFixed(2)} s`);
    }
  }
} finally {
  await browser.close();
}

// Each figure: the median over rounds.
const summary = bundles.map((b) => {
  const rs = runs[b.label];
  const m = (f) => median(rs.map(f));
  const parts = rs[rs.length - 1].parts_ms;
  return {
    label: b.label,
    first_frame_s: m((r) => r.first_frame_s),
    fps: m((r) => r.fps),
    real_time: m((r) => r.real_time),
    frame_cpu_ms: m((r) => r.frame_cpu_ms),
    between_frames: m((r) => r.between_frames),
    parts_ms: parts && Object.fromEntries([...PARTS, "app", "ticks"].map((p) => [p, m((r) => r.parts_ms[p])])),
    us_per_tick: Object.fromEntries(["open-loop", "healthy", "ft-cpg"].map((c) => [c, m((r) => r.ticks[c])])),
    bundle: bundleSize(b.dir),
  };
});

const cpuModel = os.cpus()[0]?.model ?? "unknown CPU";
console.log(`bench-web: Chromium headless, WebGL2 on SwiftShader, ${width}x${height}, ${os.cpus().length} x ${cpuModel}, ${ROUNDS} round(s), medians over rounds`);
const base = summary[0];
const ratio = (x, y) => (bundles.length > 1 ? ` (${(x / y).toFixed(2)}x ${base.label})` : "");
for (const s of summary) {
  console.log(`${s.label}:`);
  console.log(`  navigation to first frame: ${s.first_frame_s.toFixed(2)} s${ratio(s.first_frame_s, base.first_frame_s)} (target <= 2 s)`);
  console.log(`  ${s.fps.toFixed(1)} fps = ${(1000 / s.fps).toFixed(1)} ms per frame with FT-CPG walking and the velocity plots open${ratio(s.fps, base.fps)}; simulation kept ${s.real_time.toFixed(3)}x real time (target 1.0)`);
  console.log(`  the app's CPU per frame (eframe's measure: the app, tessellation, uploads and draw calls): median ${s.frame_cpu_ms.toFixed(2)} ms${ratio(s.frame_cpu_ms, base.frame_cpu_ms)} (target <= 8 ms)`);
  if (s.parts_ms) {
    const p = s.parts_ms;
    const listed = PARTS.map((k) => `${k} ${p[k].toFixed(2)}`).join(", ");
    console.log(`    of which, in ms (interquartile means over the last frames): ${listed}; the app's own ${p.app.toFixed(2)}, ${p.ticks.toFixed(1)} physics steps per frame; the rest, eframe's (tessellation, the UI's uploads and draw calls) ${(s.frame_cpu_ms - p.app).toFixed(2)}`);
  }
  if (Number.isFinite(s.between_frames)) {
    console.log(`    physics steps run between frames, off the render path: ${(100 * s.between_frames).toFixed(1)} % (their cost is the tick's below, ${(100 * s.us_per_tick["ft-cpg"] / 5000).toFixed(1)} % of a core under FT-CPG)`);
  }
  const t = s.us_per_tick;
  for (const c of ["open-loop", "healthy", "ft-cpg"]) {
    console.log(`  tick (${c}): ${t[c].toFixed(1)} us per 5 ms tick = ${(5000 / t[c]).toFixed(1)}x real time, ${(t[c] / t["open-loop"]).toFixed(2)}x the open-loop CPG's${ratio(t[c], base.us_per_tick[c])}`);
  }
  const z = s.bundle;
  console.log(`  bundle: ${z.files.join(" + ")} = ${z.raw_mb.toFixed(2)} MB, gzipped ${z.gzipped_mb.toFixed(2)} MB (target <= 4 MB)`);
}
if (process.env.FTCPG_BENCH_OUT) {
  const record = { date: new Date().toISOString(), cpu: cpuModel, cores: os.cpus().length, viewport: [width, height], rounds: ROUNDS, bundles: summary, runs };
  fs.writeFileSync(process.env.FTCPG_BENCH_OUT, JSON.stringify(record, null, 2) + "\n");
}
