// Page load → first frame of a big scene in headless chromium (playwright-core from
// crates/webclient/e2e), for serve-bench --browser. Prints one JSON line:
// FERROMOL_BENCH {"load_ms", "timing": {…page marks…}, "frame_ms": […], "backend", …}.
// Environment: FERROMOL_URL, FERROMOL_BACKEND (webgl2 | webgpu), FERROMOL_SPHERES, CHROMIUM.
import { createRequire } from "node:module";
import path from "node:path";
import { fileURLToPath } from "node:url";

const here = path.dirname(fileURLToPath(import.meta.url));
const require = createRequire(path.join(here, "../../crates/webclient/e2e/package.json"));
const { chromium } = require("playwright-core");

const url = process.env.FERROMOL_URL;
const backend = process.env.FERROMOL_BACKEND || "webgl2";
const spheres = Number(process.env.FERROMOL_SPHERES || 1);
const args = ["--no-sandbox"];
// The same flags as the e2e test (see crates/webclient/e2e/browser.mjs).
if (backend === "webgpu") {
  args.push("--enable-unsafe-webgpu", "--use-angle=swiftshader", "--enable-features=Vulkan", "--use-vulkan=swiftshader");
}
const browser = await chromium.launch({ executablePath: process.env.CHROMIUM || "/usr/bin/chromium", headless: true, args });
const result = { backend_requested: backend };
try {
  const page = await browser.newPage({ viewport: { width: 1100, height: 700 } });
  const errors = [];
  page.on("pageerror", (e) => errors.push(e.message));
  await page.goto(url + (backend === "webgl2" ? "?backend=webgl2" : ""));
  // Polled every animation frame: the time is when the drawn frame was up.
  const shown = await page.waitForFunction((n) => {
    const s = window.ferromol;
    if (s && s.error) return { error: s.error };
    const ok = s && s.client && s.client.sphere_count() === n && s.frames > 0 && !s.client.needs_redraw();
    return ok ? { at: performance.now() } : false;
  }, spheres, { timeout: 300000, polling: "raf" });
  const v = await shown.jsonValue();
  if (v.error) throw new Error(v.error);
  result.load_ms = v.at;
  Object.assign(result, await page.evaluate(() => ({
    timing: window.ferromol.timing, backend: window.ferromol.client.backend(),
    adapter: window.ferromol.client.adapter(), spheres: window.ferromol.client.sphere_count(),
  })));
  // Interactivity: a zoom step and its redraw, until the next animation frame after it.
  result.frame_ms = await page.evaluate(async () => {
    const s = window.ferromol;
    const raf = () => new Promise((r) => requestAnimationFrame(r));
    const out = [];
    for (let i = 0; i < 3; i++) {
      await raf();
      const t = performance.now();
      s.client.wheel(i % 2 ? 20 : -20);
      s.client.render(false);
      await raf();
      out.push(performance.now() - t);
    }
    return out;
  });
  result.errors = errors;
  result.ok = true;
} catch (e) {
  result.ok = false;
  result.failure = String(e && e.message ? e.message : e).slice(0, 2000);
} finally {
  await browser.close();
}
console.log("FERROMOL_BENCH " + JSON.stringify(result));
