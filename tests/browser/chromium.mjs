// Debian's headless Chromium driven by playwright-core from the tools folder, rendering WebGL2
// with SwiftShader (no GPU here, and no browser download).
import { createRequire } from "node:module";
import path from "node:path";

// ES modules ignore NODE_PATH, so resolve playwright-core from the tools folder explicitly.
const require = createRequire(path.resolve(process.env.FTCPG_TOOLS || ".", "package.json"));
const { chromium } = require("playwright-core");

export function launchChromium() {
  return chromium.launch({
    executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
    headless: true,
    args: [
      "--no-sandbox", "--disable-quic", "--no-first-run", "--disable-background-networking",
      "--disable-component-update", "--disable-sync", "--use-angle=swiftshader",
      "--enable-unsafe-swiftshader", "--ignore-gpu-blocklist",
    ],
  });
}
