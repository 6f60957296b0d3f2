// Drives the ferromol page in headless Debian chromium (playwright-core) and prints one JSON
// line with what it saw. Run by crates/webclient/tests/browser.rs, which starts the server.
// Environment: FERROMOL_URL (page), FERROMOL_BACKEND (webgpu | webgl2), FERROMOL_OUT (folder
// for screenshots), FERROMOL_PARAM / FERROMOL_PARAM_VALUE (the parameter the test edits),
// CHROMIUM (browser binary, default /usr/bin/chromium).
import { chromium } from "playwright-core";
import fs from "node:fs";
import path from "node:path";

const url = process.env.FERROMOL_URL;
const backend = process.env.FERROMOL_BACKEND || "webgl2";
const out = process.env.FERROMOL_OUT || ".";
const param = process.env.FERROMOL_PARAM;
const paramValue = process.env.FERROMOL_PARAM_VALUE;
const executablePath = process.env.CHROMIUM || "/usr/bin/chromium";
fs.mkdirSync(out, { recursive: true });

const args = ["--no-sandbox"];
// Headless chromium's WebGPU adapter is Dawn on SwiftShader's Vulkan. With only
// --enable-unsafe-webgpu the compositor stays on GL and cannot import the canvas's swap-chain
// image ("Could not find SharedImageBackingFactory … WebgpuSwapChainTexture"), the device is
// destroyed at the first present and the canvas stays blank; compositing through ANGLE on
// SwiftShader with Vulkan enabled gives the swap chain a backing both sides share.
if (backend === "webgpu") {
  args.push("--enable-unsafe-webgpu", "--use-angle=swiftshader", "--enable-features=Vulkan", "--use-vulkan=swiftshader");
}
// Extra flags for experiments with other browser setups.
if (process.env.FERROMOL_CHROMIUM_ARGS) args.push(...process.env.FERROMOL_CHROMIUM_ARGS.split(" "));
const browser = await chromium.launch({ executablePath, headless: true, args });
const result = { backend_requested: backend, console: [] };
let page = null;
try {
  page = await browser.newPage({ viewport: { width: 800, height: 600 }, acceptDownloads: true });
  page.on("console", (m) => result.console.push(`${m.type()}: ${m.text()}`.slice(0, 400)));
  page.on("pageerror", (e) => result.console.push(`pageerror: ${e.message}`.slice(0, 400)));
  const t0 = Date.now();
  await page.goto(url + (backend === "webgl2" ? "?backend=webgl2" : ""));
  // First frame of the scene: spheres arrived and the frame after them was presented.
  await page.waitForFunction(() => {
    const s = window.ferromol;
    if (s && s.error) return true;
    return s && s.client && s.client.sphere_count() > 0 && s.frames > 0 && !s.client.needs_redraw();
  }, null, { timeout: 120000, polling: 100 });
  result.first_frame_ms = Date.now() - t0;
  const info = await page.evaluate(() => {
    const s = window.ferromol;
    return s.error ? { error: s.error } : {
      backend: s.client.backend(), adapter: s.client.adapter(), post: s.client.post_effects(),
      spheres: s.client.sphere_count(),
    };
  });
  Object.assign(result, info);
  if (info.error) throw new Error(info.error);

  // Pixels the browser composited (what a user sees): the canvas's middle third must show
  // the molecule, i.e. differ from the background colour of its corner.
  const coverage = async (name) => {
    const png = await page.locator("#canvas").screenshot({ path: path.join(out, name) });
    return page.evaluate(async (b64) => {
      const img = new Image();
      img.src = "data:image/png;base64," + b64;
      await img.decode();
      const c = document.createElement("canvas");
      c.width = img.width; c.height = img.height;
      const g = c.getContext("2d");
      g.drawImage(img, 0, 0);
      const d = g.getImageData(0, 0, c.width, c.height).data;
      const bg = [d[0], d[1], d[2]];
      let all = 0;
      for (let i = 0; i < d.length; i += 4) {
        if (Math.abs(d[i] - bg[0]) + Math.abs(d[i + 1] - bg[1]) + Math.abs(d[i + 2] - bg[2]) > 30) all++;
      }
      // Mean brightness of the molecule's pixels (ambient occlusion darkens contacts).
      let lum = 0;
      for (let i = 0; i < d.length; i += 4) {
        if (Math.abs(d[i] - bg[0]) + Math.abs(d[i + 1] - bg[1]) + Math.abs(d[i + 2] - bg[2]) > 30) lum += d[i] + d[i + 1] + d[i + 2];
      }
      lum = all > 0 ? lum / (3 * all) : 0;
      let hit = 0, n = 0;
      for (let y = Math.floor(c.height / 3); y < Math.floor(2 * c.height / 3); y++) {
        for (let x = Math.floor(c.width / 3); x < Math.floor(2 * c.width / 3); x++) {
          const i = (y * c.width + x) * 4;
          n++;
          if (Math.abs(d[i] - bg[0]) + Math.abs(d[i + 1] - bg[1]) + Math.abs(d[i + 2] - bg[2]) > 30) hit++;
        }
      }
      // The molecule pixel nearest the middle (where the pick test clicks).
      let near = null, best = Infinity;
      for (let y = 0; y < c.height; y++) {
        for (let x = 0; x < c.width; x++) {
          const i = (y * c.width + x) * 4;
          if (Math.abs(d[i] - bg[0]) + Math.abs(d[i + 1] - bg[1]) + Math.abs(d[i + 2] - bg[2]) <= 30) continue;
          const r = (x - c.width / 2) ** 2 + (y - c.height / 2) ** 2;
          if (r < best) { best = r; near = [x, y]; }
        }
      }
      // Pixels in the selection's green (Mol*'s select colour: tint and outline).
      let green = 0;
      for (let i = 0; i < d.length; i += 4) {
        if (d[i + 1] > 120 && d[i + 1] - Math.max(d[i], d[i + 2]) > 70) green++;
      }
      return { fraction: hit / n, whole: all / (c.width * c.height), luminance: lum, green, background: bg, width: c.width, height: c.height, molecule_pixel: near };
    }, png.toString("base64"));
  };
  result.before = await coverage(`page-${backend}.png`);

  // The same frame without ambient occlusion, then with it again.
  const redraw = async (on) => {
    const n = await page.evaluate((on) => { window.ferromol.client.set_ssao(on); return window.ferromol.frames; }, on);
    await page.waitForFunction((n) => window.ferromol.frames > n && !window.ferromol.client.needs_redraw(), n, { timeout: 60000, polling: 100 });
  };
  await redraw(false);
  result.no_ssao = await coverage(`page-${backend}-no-ssao.png`);
  await redraw(true);

  // Click the molecule: the client picks on the GPU, the server names the atom.
  if (result.before.molecule_pixel) {
    const box = await page.locator("#canvas").boundingBox();
    const [px, py] = result.before.molecule_pixel;
    const picksBefore = await page.evaluate(() => window.ferromol.picks || 0);
    await page.mouse.click(box.x + px + 0.5, box.y + py + 0.5);
    await page.waitForFunction((n) => (window.ferromol.picks || 0) > n, picksBefore, { timeout: 60000, polling: 100 });
    result.pick = await page.evaluate(() => ({
      hit: Array.from(window.ferromol.client.last_pick()),
      info: window.ferromol.picked,
      shown: document.getElementById("pick").textContent,
    }));
    // The click also selected the atom's residue for the whole session: the server wrote
    // it into the view's marking::selection and sent Marks, which the page draws.
    // (The page draws on demand: the marks' redraw may already be done when this looks.)
    await page.waitForFunction(() => (window.ferromol.marks || 0) > 0 && !window.ferromol.client.needs_redraw(),
      null, { timeout: 60000, polling: 100 });
    await page.waitForTimeout(300);
    result.selection = await page.evaluate(async () => {
      const r = await fetch("/api/params" + location.search.replace(/backend=[^&]*&?/, ""));
      const j = await r.json();
      let param = null;
      for (const m of j.modules) for (const q of m.params) if (q.path.endsWith("::marking::selection")) param = q.value;
      return { count: window.ferromol.client.selected_count(), shown: document.getElementById("selection").textContent, param };
    });
    result.selected = await coverage(`page-${backend}-selected.png`);
  }

  // Edit a parameter in the page's panel; the server's graph must take it.
  if (param) {
    const before = await page.evaluate(() => window.ferromol.messages);
    const input = page.locator(`#panel [data-path="${param}"]`);
    await input.fill(paramValue);
    await input.dispatchEvent("change");
    await page.waitForFunction(async ([p, v]) => {
      const r = await fetch("/api/params" + location.search.replace(/backend=[^&]*&?/, ""));
      const j = await r.json();
      for (const m of j.modules) for (const q of m.params) if (q.path === p) return Number(q.value) === Number(v);
      return false;
    }, [param, paramValue], { timeout: 60000, polling: 200 });
    result.param_applied = true;
    // The new scene reaches the page and is drawn.
    await page.waitForFunction((n) => window.ferromol.messages > n && !window.ferromol.client.needs_redraw(),
      before, { timeout: 60000, polling: 100 });
    await page.waitForTimeout(300);
    result.after = await coverage(`page-${backend}-after.png`);
  }

  // The page's own screenshot button downloads a PNG of the canvas.
  const [download] = await Promise.all([page.waitForEvent("download", { timeout: 30000 }), page.click("#screenshot")]);
  const file = path.join(out, `screenshot-${backend}.png`);
  await download.saveAs(file);
  result.screenshot_bytes = fs.statSync(file).size;
  result.ok = true;
} catch (e) {
  result.ok = false;
  result.failure = String(e && e.message ? e.message : e).slice(0, 2000);
  // Where the page stood when it failed.
  if (page) result.page_state = await page.evaluate(() => ({
    marks: window.ferromol.marks || 0,
    frames: window.ferromol.frames,
    messages: window.ferromol.messages,
    error: window.ferromol.error || null,
    needs_redraw: window.ferromol.client ? window.ferromol.client.needs_redraw() : null,
  })).catch((err) => String(err));
} finally {
  await browser.close();
}
console.log("FERROMOL_RESULT " + JSON.stringify(result));
