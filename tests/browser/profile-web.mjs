// Where the playground's main thread spends a frame, by function: FT-CPG walking at 0.5 m/s
// with the velocity plots open at 1280×720 (as bench-web measures it), sampled every 100 µs by
// the DevTools profiler for SAMPLE_SECONDS. Prints the functions with the most self time and
// with the most inclusive time, both in ms per frame; wasm names need a bundle that kept its
// name section (`cargo xtask profile-web` builds one).
//
// usage: FTCPG_TOOLS=<dir with node_modules> node profile-web.mjs URL
//   FTCPG_PROFILE_OUT=file.json (the summary and the raw profile as JSON; `python3
//   tests/browser/profile_tree.py file.json FUNCTION` prints the call tree under a function),
//   FTCPG_TOP=n (30)
import fs from "node:fs";
import os from "node:os";
import { launchChromium } from "./chromium.mjs";

const url = process.argv[2];
if (!url) throw new Error("usage: profile-web.mjs URL");
const SAMPLE_SECONDS = 8;
const TOP = Number(process.env.FTCPG_TOP || 30);

// Self and inclusive µs per function (name and script), from a CDP Profiler.Profile.
function summarise(profile) {
  const byId = new Map(profile.nodes.map((n) => [n.id, n]));
  const parent = new Map();
  for (const n of profile.nodes) for (const c of n.children ?? []) parent.set(c, n.id);
  const key = (n) => {
    const f = n.callFrame;
    const where = f.url.startsWith("wasm://") ? "wasm" : f.url.split("/").pop() || "";
    return `${f.functionName || "(anonymous)"}${where ? ` [${where}]` : ""}`;
  };
  const self = new Map();
  const inclusive = new Map();
  let total = 0;
  const { samples, timeDeltas } = profile;
  for (let i = 0; i < samples.length; i++) {
    // A sample's time is the gap to the next one.
    const dt = i + 1 < timeDeltas.length ? timeDeltas[i + 1] : 0;
    total += dt;
    let node = byId.get(samples[i]);
    self.set(key(node), (self.get(key(node)) ?? 0) + dt);
    const seen = new Set();
    for (let id = samples[i]; id != null; id = parent.get(id)) {
      const k = key(byId.get(id));
      if (!seen.has(k)) {
        seen.add(k);
        inclusive.set(k, (inclusive.get(k) ?? 0) + dt);
      }
    }
  }
  return { total, self, inclusive };
}

const browser = await launchChromium();
try {
  const context = await browser.newContext({ viewport: { width: 1280, height: 720 } });
  const page = await context.newPage();
  page.on("pageerror", (e) => console.log(`[page error] ${e}`));
  await page.goto(url);
  await page.waitForFunction(
    () => window.ftcpg && (window.ftcpg.error || window.ftcpg.state().frames >= 1),
    null, { timeout: 180_000, polling: 10 });
  const error = await page.evaluate(() => window.ftcpg.error);
  if (error) throw new Error(`the page reported: ${error}`);
  const state = () => page.evaluate(() => window.ftcpg.state());
  await page.keyboard.down("w");
  await page.waitForTimeout(2000);
  const cdp = await context.newCDPSession(page);
  await cdp.send("Profiler.enable");
  await cdp.send("Profiler.setSamplingInterval", { interval: 100 });
  const a = await state();
  await cdp.send("Profiler.start");
  await page.waitForTimeout(SAMPLE_SECONDS * 1000);
  const { profile } = await cdp.send("Profiler.stop");
  const b = await state();
  await page.keyboard.up("w");
  const panic = await page.evaluate(() => window.ftcpg.panicMessage());
  if (panic) throw new Error(`the app panicked: ${panic}`);

  const frames = b.frames - a.frames;
  const { total, self, inclusive } = summarise(profile);
  const perFrame = (us) => us / 1000 / Math.max(1, frames);
  const idle = (self.get("(idle)") ?? 0) + (self.get("(program)") ?? 0);
  const cpu = `${os.cpus().length} x ${os.cpus()[0]?.model ?? "unknown CPU"}`;
  console.log(`profile-web: ${frames} frames in ${(total / 1e6).toFixed(1)} s sampled (${cpu}); busy ${perFrame(total - idle).toFixed(2)} ms per frame, idle or outside JS/wasm ${perFrame(idle).toFixed(2)}; eframe's frame_cpu_ms ${b.frame_cpu_ms?.toFixed(2)}, the app's parts ${b.frame_parts_ms?.app?.toFixed(2)}`);
  const table = (title, m) => {
    console.log(`${title} (ms per frame):`);
    const rows = [...m.entries()].filter(([k]) => k !== "(idle)" && k !== "(root)").sort((x, y) => y[1] - x[1]);
    for (const [k, us] of rows.slice(0, TOP)) console.log(`  ${perFrame(us).toFixed(3).padStart(8)}  ${k.slice(0, 150)}`);
  };
  table("self time", self);
  table("inclusive time", inclusive);
  if (process.env.FTCPG_PROFILE_OUT) {
    const obj = (m) => Object.fromEntries([...m.entries()].map(([k, us]) => [k, perFrame(us)]));
    const record = { date: new Date().toISOString(), cpu, frames, sampled_s: total / 1e6,
      frame_cpu_ms: b.frame_cpu_ms, frame_parts_ms: b.frame_parts_ms,
      self_ms_per_frame: obj(self), inclusive_ms_per_frame: obj(inclusive), profile };
    fs.writeFileSync(process.env.FTCPG_PROFILE_OUT, JSON.stringify(record) + "\n");
  }
} finally {
  await browser.close();
}
