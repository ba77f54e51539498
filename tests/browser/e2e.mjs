// End-to-end test of the served playground in headless Chromium (Playwright):
// first frame; hold W for 3 s and the robot moves forward; click the FL calf joint and it
// locks; a push moves the trunk; a phone-sized page keeps its view clear and a gamepad steers; "copy link" of that run replays in a fresh page to the digest `ftcpg replay` gives;
// the server's models are listed and load; a screenshot that is not blank (kept as an
// artifact); a training job started from the page runs to the end and its model loads.
//
// usage: FTCPG_TOOLS=<dir with node_modules> node e2e.mjs <url> <screenshot.png>

import zlib from "node:zlib";
import { execFileSync } from "node:child_process";
import { launchChromium } from "./chromium.mjs";

const [url, screenshotPath] = process.argv.slice(2);
const fail = (msg) => {
  console.error(`e2e: FAIL: ${msg}`);
  process.exitCode = 1;
  throw new Error(msg);
};

const browser = await launchChromium();
try {
  const page = await browser.newPage({ viewport: { width: 1400, height: 860 } });
  page.on("console", (m) => console.log(`[page ${m.type()}] ${m.text()}`));
  page.on("pageerror", (e) => console.log(`[page error] ${e}`));
  await page.goto(url);
  await page.waitForFunction(
    () => window.ftcpg && (window.ftcpg.error || window.ftcpg.state().frames > 3),
    null, { timeout: 180_000, polling: 250 });
  const state = () => page.evaluate(() => window.ftcpg.state());
  const error = await page.evaluate(() => window.ftcpg.error);
  if (error) fail(`the page reported: ${error}`);
  const first = await state();
  console.log(`e2e: first frames drawn (${first.frames} frames, t = ${first.time.toFixed(2)} s, ${first.controller})`);
  for (const [joint, health] of [["HR_knee", "power"], ["HR_thigh", "broken"]]) {
    const refused = await page.evaluate(([j, h]) => {
      try { window.ftcpg.setJointHealth(j, h); return null; } catch (e) { return String(e); }
    }, [joint, health]);
    if (!refused) fail(`setJointHealth("${joint}", "${health}") was not refused`);
  }

  // Let the robot settle, then drive forward with W held for 3 s of wall clock.
  await page.waitForFunction(() => window.ftcpg.state().time > 0.5, null, { timeout: 60_000 });
  await page.mouse.click(700, 12); // focus the page on the top bar, away from any joint
  const before = await state();
  await page.keyboard.down("w");
  await page.waitForTimeout(3000);
  const during = await state();
  await page.keyboard.up("w");
  const dx = during.base_position[0] - before.base_position[0];
  const dy = during.base_position[1] - before.base_position[1];
  const forward = dx * Math.cos(before.yaw) + dy * Math.sin(before.yaw);
  console.log(`e2e: W held 3 s: command vx ${during.command[0].toFixed(2)}, moved ${forward.toFixed(3)} m forward in ${(during.time - before.time).toFixed(2)} s simulated`);
  if (!(during.command[0] > 0.2)) fail(`holding W did not command vx (command ${during.command})`);
  if (!(forward > 0.1)) fail(`the robot did not move forward (${forward.toFixed(3)} m)`);

  // Stop and pause, so that the stepping legs and the following camera hold still: a frame
  // in SwiftShader takes long enough for a trotting calf to leave its marker between the
  // snapshot and the click. Then click the FL calf where the app says it is on screen.
  await page.keyboard.press(" ");
  await page.keyboard.press("p");
  await page.waitForFunction(() => window.ftcpg.state().paused, null, { timeout: 10_000 });
  // The camera keeps easing towards the trunk after the pause, a few frames a second here:
  // compare positions of consecutive frames, not of consecutive polls of one frame.
  const calfScreen = () => page.evaluate(() => {
    const s = window.ftcpg.state();
    return [s.frames, s.joints.find((j) => j.name === "FL_calf").screen];
  });
  let [frame, calfAt] = await calfScreen();
  for (let i = 0; i < 150; i++) {
    await page.waitForTimeout(200);
    const [nowFrame, now] = await calfScreen();
    if (nowFrame === frame) continue;
    const still = calfAt && now && Math.hypot(now[0] - calfAt[0], now[1] - calfAt[1]) < 0.5;
    [frame, calfAt] = [nowFrame, now];
    if (still) break;
  }
  let s = await state();
  const calf = s.joints.find((j) => j.name === "FL_calf");
  if (!calf || !calf.screen) fail("the FL calf has no screen position");
  if (calf.health !== "healthy") fail(`FL calf starts ${calf.health}`);
  // The default camera looks at the left legs; a link or a nearer marker in front would take
  // the click instead.
  if (!calf.visible) fail(`the FL calf is hidden at (${calf.screen}) in the default view`);
  // Point first, as a user does: the app highlights the joint under the pointer.
  await page.mouse.move(calf.screen[0], calf.screen[1]);
  await page.waitForFunction(() => window.ftcpg.state().hovered === "FL_calf", null,
    { timeout: 10_000, polling: 100 }).catch(async () =>
    fail(`pointing at (${calf.screen}) highlights ${(await state()).hovered}, not the FL calf`));
  await page.mouse.click(calf.screen[0], calf.screen[1]);
  await page.waitForFunction(
    () => window.ftcpg.state().joints.find((j) => j.name === "FL_calf").health === "lock",
    null, { timeout: 20_000, polling: 100 }).catch(async (e) => {
    await page.screenshot({ path: screenshotPath });
    const joints = (await state()).joints.filter((j) => j.health !== "healthy");
    fail(`clicking (${calf.screen}) did not lock the FL calf (${e.message}); ` +
      `faulty joints: ${JSON.stringify(joints)}; screenshot in ${screenshotPath}`);
  });
  console.log(`e2e: clicking (${calf.screen.map((v) => v.toFixed(0))}) locked the FL calf`);
  await page.keyboard.press("p");
  await page.waitForFunction(() => !window.ftcpg.state().paused, null, { timeout: 10_000 });


  // A push to the left (as the left arrow key) moves the trunk sideways; heavier, grippier and
  // weaker in the ranges training drew from, and nothing outside them.
  // A robot lying on the ground hardly slides, so push a standing one. (It stands: natively,
  // FT-CPG survives an FL calf lock at each of 60 moments after a stop; guarding FR meanwhile,
  // as the mirror check below does, fells it at some: docs/benchmarks/e2e_push.)
  const fell = await state();
  if (fell.fallen) {
    console.log(`e2e: the robot fell after the FL calf locked (t = ${fell.time.toFixed(2)} s); R resets it for the push`);
    await page.keyboard.press("r");
    await page.waitForFunction((t) => window.ftcpg.state().time < t, fell.time, { timeout: 30_000, polling: 50 })
      .catch(() => fail("R did not reset the fallen robot"));
    await page.waitForFunction(() => { const s = window.ftcpg.state(); return !s.fallen && s.time > 1.0; },
      null, { timeout: 30_000, polling: 100 }).catch(async () => fail(`the reset robot does not stand: ${JSON.stringify(await state())}`));
  }
  // Standing on a locked calf, the robot drifts sideways by itself (natively 0.02-0.04 m a
  // second to the right; a push adds 0.07-0.18 m to the left in the second after it:
  // docs/benchmarks/e2e_push): measure the drift over the second before the push and count
  // only what the push adds to it.
  const leftwardOf = (from, to) => -(to.base_position[0] - from.base_position[0]) * Math.sin(from.yaw) +
    (to.base_position[1] - from.base_position[1]) * Math.cos(from.yaw);
  const driftFrom = await state();
  await page.waitForFunction((t) => window.ftcpg.state().time > t + 1.0, driftFrom.time, { timeout: 30_000 });
  const pushedFrom = await state();
  const drift = leftwardOf(driftFrom, pushedFrom) / (pushedFrom.time - driftFrom.time);
  await page.evaluate(() => window.ftcpg.push("left"));
  // The next frame applies the push; physics also runs between frames, so that frame's
  // snapshot (not the one before the push) says when the push began.
  await page.waitForFunction((f) => window.ftcpg.state().frames > f, pushedFrom.frames, { timeout: 30_000 });
  const pushedAt = (await state()).time;
  await page.waitForFunction((t) => window.ftcpg.state().time > t + 1.0, pushedAt, { timeout: 30_000 });
  const pushedTo = await state();
  const leftward = leftwardOf(pushedFrom, pushedTo);
  const byThePush = leftward - drift * (pushedTo.time - pushedFrom.time);
  if (!(byThePush > 0.03)) {
    fail(`a push to the left moved the trunk ${leftward.toFixed(3)} m left between t = ` +
      `${pushedFrom.time.toFixed(2)} s and ${pushedTo.time.toFixed(2)} s, ${byThePush.toFixed(3)} m beyond its ` +
      `drift of ${drift.toFixed(3)} m/s over the second before (pushed at ${pushedAt.toFixed(2)} s; ` +
      `fallen before ${pushedFrom.fallen}, after ${pushedTo.fallen}; yaw ${pushedFrom.yaw.toFixed(2)} -> ` +
      `${pushedTo.yaw.toFixed(2)}; paused ${pushedTo.paused}; controller ${pushedTo.controller})`);
  }
  const outside = await page.evaluate(() => {
    try { window.ftcpg.setPhysics(0.1, 0, 1); return null; } catch (e) { return String(e); }
  });
  if (!outside || !outside.includes("training's ranges")) fail(`friction 0.1 was not refused: ${outside}`);
  await page.evaluate(() => window.ftcpg.setPhysics(1.1, 1.0, 0.95));
  await page.waitForFunction(() => window.ftcpg.state().physics.added_trunk_mass === 1.0, null, { timeout: 10_000 });
  console.log(`e2e: a push moved the trunk ${leftward.toFixed(3)} m left, ${byThePush.toFixed(3)} m beyond its drift; physics set to friction 1.1, +1 kg, 0.95 × gains`);

  // The same FT-CPG models guard FR through the left-right mirror; then back to FL.
  for (const leg of ["FR", "FL"]) {
    await page.evaluate((l) => window.ftcpg.setGuardedLeg(l), leg);
    await page.waitForFunction((l) => window.ftcpg.state().guarded_leg === l, leg,
      { timeout: 10_000 }).catch(async () => fail(`FT-CPG does not guard ${leg}: ${(await state()).guarded_leg}`));
  }
  console.log("e2e: FT-CPG guarded FR through the mirror, then FL again");

  // Share the run so far (W, the click, the push, the physics and the guard switches): a fresh page opened on the link
  // replays it step for step, and ends on the digest that `ftcpg replay` of the link prints.
  const link = await page.evaluate(() => window.ftcpg.shareLink());
  if (!link.startsWith(url.split("#")[0] + "#scenario=")) fail(`shareLink gave ${link.slice(0, 80)}…`);
  const fresh = await browser.newPage({ viewport: { width: 1000, height: 700 } });
  fresh.on("pageerror", (e) => console.log(`[fresh page error] ${e}`));
  await fresh.goto(link);
  await fresh.waitForFunction(() => {
    const r = window.ftcpg && window.ftcpg.state && window.ftcpg.state().replay;
    return r && (r.done || r.interrupted);
  }, null, { timeout: 240_000, polling: 500 }).catch(async () =>
    fail(`the link did not replay: ${JSON.stringify(await fresh.evaluate(() => window.ftcpg.state && window.ftcpg.state().message))}`));
  const replayed = (await fresh.evaluate(() => window.ftcpg.state())).replay;
  await fresh.close();
  const native = JSON.parse(execFileSync(process.env.FTCPG_BIN, ["replay", link, "--json"],
    { encoding: "utf8" }));
  if (!replayed.done || replayed.digest !== native.digest) {
    fail(`the page replayed to ${JSON.stringify(replayed)}, ftcpg replay to ${native.digest}`);
  }
  console.log(`e2e: a ${link.length}-character link of ${native.steps} steps replayed in a fresh page to ${replayed.digest}, as ftcpg replay`);

  // The same run said to need a healthy model only some other server has: the page says so,
  // offers the bundled models, and with them replays to the same digest (the run used the
  // bundled π^h).
  const fragment = link.split("#scenario=")[1];
  const shared = JSON.parse(zlib.inflateRawSync(Buffer.from(fragment, "base64url")).toString("utf8"));
  shared.models.healthy = "sha256:" + "ab".repeat(32);
  const missing = url.split("#")[0] + "#scenario="
    + zlib.deflateRawSync(Buffer.from(JSON.stringify(shared)), { level: 9 }).toString("base64url");
  const other = await browser.newPage({ viewport: { width: 1000, height: 700 } });
  other.on("pageerror", (e) => console.log(`[other page error] ${e}`));
  await other.goto(missing);
  await other.waitForFunction(() => window.ftcpg && window.ftcpg.state && window.ftcpg.state().bundled_fallback,
    null, { timeout: 120_000, polling: 250 }).catch(async () =>
    fail(`a link naming a missing model offered no fallback: ${JSON.stringify(await other.evaluate(() => window.ftcpg.state && window.ftcpg.state().message))}`));
  const refusal = (await other.evaluate(() => window.ftcpg.state())).message;
  await other.evaluate(() => window.ftcpg.replayWithBundledModels());
  await other.waitForFunction(() => { const r = window.ftcpg.state().replay; return r && (r.done || r.interrupted); },
    null, { timeout: 240_000, polling: 500 });
  const fallback = (await other.evaluate(() => window.ftcpg.state())).replay;
  await other.close();
  if (!fallback.done || fallback.digest !== native.digest) {
    fail(`with the bundled models the page replayed to ${JSON.stringify(fallback)}, not ${native.digest}`);
  }
  console.log(`e2e: a link naming a missing model said "${refusal}"; with the bundled models it replayed to the same digest`);

  // A phone held upright (390 x 844): the view is not covered by panels, the on-screen stick
  // shows; a gamepad (a stand-in for navigator.getGamepads) steers with its left stick and
  // its A button stops.
  const phone = await browser.newPage({ viewport: { width: 390, height: 844 }, hasTouch: true });
  phone.on("pageerror", (e) => console.log(`[phone page error] ${e}`));
  await phone.addInitScript(() => {
    const released = () => ({ pressed: false, value: 0 });
    window.__pad = { connected: true, axes: [0, 0, 0, 0], buttons: Array.from({ length: 17 }, released) };
    navigator.getGamepads = () => [window.__pad, null, null, null];
  });
  await phone.goto(url);
  await phone.waitForFunction(() => window.ftcpg && window.ftcpg.state && window.ftcpg.state().frames > 3,
    null, { timeout: 180_000, polling: 250 });
  const portrait = await phone.evaluate(() => window.ftcpg.state());
  const [vl, vt, vr, vb] = portrait.view_rect;
  if (!portrait.narrow) fail("a 390 px wide page is not laid out as a phone's");
  if (!(vr - vl > 350 && vb - vt > 600)) fail(`panels cover the portrait view: ${portrait.view_rect}`);
  await phone.screenshot({ path: screenshotPath.replace(/\.png$/, "-portrait.png") });
  // The page polls pads only once the browser announced one, as it does when a pad is used.
  await phone.evaluate(() => { window.__pad.axes = [0, -1, 0, 0]; window.dispatchEvent(new Event("gamepadconnected")); });
  await phone.waitForFunction(() => window.ftcpg.state().command[0] > 0.3, null, { timeout: 30_000 })
    .catch(async () => fail(`the gamepad's left stick did not command v_x: ${(await phone.evaluate(() => window.ftcpg.state())).command}`));
  await phone.evaluate(() => { window.__pad.axes = [0, 0, 0, 0]; window.__pad.buttons[0] = { pressed: true, value: 1 }; });
  await phone.waitForFunction(() => Math.abs(window.ftcpg.state().command[0]) < 0.05, null, { timeout: 30_000 })
    .catch(async () => fail(`the gamepad's A did not stop: ${(await phone.evaluate(() => window.ftcpg.state())).command}`));
  console.log(`e2e: portrait 390 x 844: view ${(vr - vl).toFixed(0)} x ${(vb - vt).toFixed(0)}, screenshot kept; a gamepad stick drove v_x to 0.5 and A stopped it`);
  await phone.close();

  // A sudden fault: armed from a healthy stand, it strikes when the FL foot next lands.
  await page.evaluate(() => window.ftcpg.reset());
  await page.waitForFunction(() => window.ftcpg.state().joints.every((j) => j.health === "healthy"),
    null, { timeout: 10_000 });
  const refused = await page.evaluate(() => {
    try { window.ftcpg.suddenFault("FL", "000"); return null; } catch (e) { return String(e); }
  });
  if (!refused || !refused.includes("no faulty joint")) fail(`a healthy sudden fault was not refused: ${refused}`);
  await page.evaluate(() => window.ftcpg.suddenFault("FL", "002"));
  await page.waitForFunction(() => { const s = window.ftcpg.state().sudden; return s && s.phase !== "armed"; },
    null, { timeout: 20_000 }).catch(async () => fail(`the sudden fault never struck: ${JSON.stringify((await state()).sudden)}`));
  s = await state();
  const calfHealth = s.joints.find((j) => j.name === "FL_calf").health;
  if (calfHealth !== "power") fail(`the sudden fault left the FL calf ${calfHealth}`);
  console.log(`e2e: a sudden FL calf power loss struck at ${s.sudden.struck_at.toFixed(2)} s (${s.sudden.phase})`);
  await page.evaluate(() => window.ftcpg.reset());

  // The page is a client of the server that serves it: it lists the registered models and
  // loads one into the simulation.
  await page.waitForFunction(() => window.ftcpg.state().server_models >= 3, null, { timeout: 30_000 });
  console.log(`e2e: the playground lists ${(await state()).server_models} models of its server`);
  await page.evaluate(() => window.ftcpg.loadServerModel("healthy"));
  await page.waitForFunction(() => window.ftcpg.state().model_names[0] === "healthy", null, { timeout: 30_000 });
  s = await state();
  // FT-CPG was driving: it keeps driving, now with the server's π^h.
  if (s.controller !== "FT-CPG") fail(`loading the server's healthy model switched to ${s.controller}`);
  console.log(`e2e: loaded the server's "healthy" model: ${s.server_message}`);

  // Beyond the paper: the shipped pair for any leg drives FT-CPG on every leg at once.
  for (const name of ["fault_any_leg", "discriminator_any_leg"]) {
    await page.evaluate((n) => window.ftcpg.loadServerModel(n), name);
    await page.waitForFunction((n) => window.ftcpg.state().model_names.includes(n), name,
      { timeout: 30_000 }).catch(async () => fail(`${name} did not load: ${(await state()).server_message}`));
  }
  s = await state();
  if (s.controller !== "FT-CPG" || !s.guarded_leg) {
    fail(`the pair for any leg left ${s.controller} guarding ${s.guarded_leg}: ${s.server_message}`);
  }
  await page.evaluate(() => {
    window.ftcpg.setJointHealth("FL_calf", "healthy");
    window.ftcpg.setJointHealth("HR_thigh", "power");
  });
  await page.waitForTimeout(3000);
  s = await state();
  // What ẑ names depends on the frames the page got: logged, not asserted.
  console.log(`e2e: the pair for any leg drives FT-CPG; 3 s after an HR thigh power loss it shows ` +
    `${s.guarded_leg} ${s.leg_estimate}, ${s.fallen ? "fallen" : "standing"}`);
  // Back to the FL pair and the locked FL calf, as the rest of the test expects.
  await page.evaluate(() => {
    window.ftcpg.setJointHealth("HR_thigh", "healthy");
    window.ftcpg.setJointHealth("FL_calf", "lock");
  });
  for (const name of ["fault_FL", "discriminator_FL"]) {
    await page.evaluate((n) => window.ftcpg.loadServerModel(n), name);
    await page.waitForFunction((n) => window.ftcpg.state().model_names.includes(n), name,
      { timeout: 30_000 }).catch(async () => fail(`${name} did not load: ${(await state()).server_message}`));
  }

  await page.waitForTimeout(500);
  const png = await page.screenshot({ path: screenshotPath });
  // Not blank: the screenshot has many distinct colours (sky, ground, robot, panels).
  const distinct = await page.evaluate(async (b64) => {
    const img = new Image();
    img.src = `data:image/png;base64,${b64}`;
    await img.decode();
    const c = document.createElement("canvas");
    c.width = img.width; c.height = img.height;
    const ctx = c.getContext("2d");
    ctx.drawImage(img, 0, 0);
    const d = ctx.getImageData(0, 0, c.width, c.height).data;
    const seen = new Set();
    for (let i = 0; i < d.length; i += 4 * 37) seen.add((d[i] << 16) | (d[i + 1] << 8) | d[i + 2]);
    return seen.size;
  }, png.toString("base64"));
  console.log(`e2e: screenshot ${screenshotPath} has ${distinct} distinct colours in its samples`);
  if (distinct < 50) fail("the screenshot looks blank");
  // The Train flow, as the Train panel drives it: start a two-iteration job from the quick
  // preset, follow its event stream to the end, and load the model it registered.
  const token = process.env.FTCPG_TOKEN || "e2e-token";
  await page.evaluate((t) => window.ftcpg.startJob(t, "healthy-quick", 2), token);
  await page.waitForFunction(
    () => { const j = window.ftcpg.state().job; return j && !["queued", "running", "evaluating"].includes(j.status); },
    null, { timeout: 240_000, polling: 500 });
  s = await state();
  if (s.job.status !== "succeeded") fail(`the job ended ${s.job.status}: ${s.job.error ?? s.server_message}`);
  if (s.job.metrics < 2) fail(`the page got ${s.job.metrics} metrics events of a 2-iteration job`);
  await page.waitForFunction(() => window.ftcpg.state().job.model_name, null, { timeout: 30_000 });
  const trained = (await state()).job.model_name;
  console.log(`e2e: the page's job ${s.job.id} succeeded (${s.job.metrics} metrics events), registered ${trained}`);
  // A robot still limping on the locked FL calf may fall under a 2-iteration π^h whatever
  // the load did; from a fresh, healthy stand the check is about the load alone.
  await page.evaluate(() => window.ftcpg.reset());
  await page.waitForFunction(() => window.ftcpg.state().joints.every((j) => j.health === "healthy"),
    null, { timeout: 10_000 });
  await page.evaluate(() => window.ftcpg.loadJobModel());
  await page.waitForFunction((n) => window.ftcpg.state().model_names[0] === n, trained, { timeout: 30_000 });
  await page.waitForTimeout(1000);
  s = await state();
  if (s.fallen) fail(`the robot fell after loading ${trained}`);
  console.log(`e2e: loaded ${trained} into the playground: ${s.server_message}`);

  const panic = await page.evaluate(() => window.ftcpg.panicMessage());
  if (panic) fail(`the app panicked: ${panic}`);
  console.log("e2e: ok");
} finally {
  await browser.close();
}
