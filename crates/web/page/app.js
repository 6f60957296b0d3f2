// ferromol's browser page: connects the wasm client (the render engine on the canvas) to the
// server's WebSocket, builds the parameter panel from the Params message, and wires the
// camera, trajectory and screenshot controls. `window.ferromol` exposes the state to tests.
import init, { create_client } from "/pkg/ferromol_webclient.js";

const $ = (id) => document.getElementById(id);
const state = { backend: null, frames: 0, messages: 0, error: null, params: null, client: null, timing: {} };
// Milliseconds since navigation start at each step of the first load (bench/web reads them).
const mark = (name) => { if (state.timing[name] === undefined) state.timing[name] = performance.now(); };
window.ferromol = state;

function status(text) {
  $("status").textContent = text;
  $("status").title = text;
}

function fail(e) {
  state.error = String(e && e.message ? e.message : e);
  status("error: " + state.error);
  console.error(e);
}

const query = new URLSearchParams(location.search);
const token = query.get("token");
// `?backend=webgl2` forces the fallback (tests cover both paths).
const allowWebGpu = query.get("backend") !== "webgl2";

function sizeCanvas(canvas) {
  const dpr = window.devicePixelRatio || 1;
  const r = canvas.getBoundingClientRect();
  return [Math.max(1, Math.round(r.width * dpr)), Math.max(1, Math.round(r.height * dpr))];
}

async function main() {
  // Connect first: the scene travels while the wasm compiles and the GPU device and its
  // pipelines are made (seconds on software rasterisers); messages wait in a queue.
  const wsUrl = `${location.protocol === "https:" ? "wss" : "ws"}://${location.host}/ws` +
    (token ? `?token=${encodeURIComponent(token)}` : "");
  const ws = new WebSocket(wsUrl);
  ws.binaryType = "arraybuffer";
  const send = (bytes) => { if (ws.readyState === WebSocket.OPEN) ws.send(bytes); };
  const early = [];
  let client = null;
  const onFrame = (data) => {
    try {
      const big = data.byteLength > 1 << 20;
      const what = client.handle(new Uint8Array(data));
      if (big) mark("scene_applied");
      state.messages += 1;
      if (what === "params") buildPanel(JSON.parse(client.params()), send, client);
      if (what === "notice") status(client.notice());
      if (what === "picked") showPick(client.picked_info());
      if (what === "marks") {
        state.marks = (state.marks || 0) + 1;
        $("selection").textContent = `${client.selected_count()} atoms selected`;
      }
      if (what === "scene") {
        syncFrame(client.frame());
        status(`${state.backend}: ${client.sphere_count()} spheres in ${client.object_count()} objects`);
      }
    } catch (e) { fail(e); }
  };
  ws.onopen = () => mark("ws_open");
  ws.onclose = () => status(`${state.backend}: disconnected`);
  ws.onerror = () => fail("WebSocket error");
  ws.onmessage = (ev) => {
    if (ev.data.byteLength > 1 << 20) mark("scene_received");
    if (client) onFrame(ev.data);
    else early.push(ev.data);
  };

  await init();
  mark("wasm_ready");
  const canvas = $("canvas");
  [canvas.width, canvas.height] = sizeCanvas(canvas);
  client = await create_client(canvas, allowWebGpu);
  state.client = client;
  state.backend = client.backend();
  mark("client_ready");
  status(`${client.backend()} on ${client.adapter()}`);
  for (const data of early.splice(0)) onFrame(data);

  // Camera: rotate with the left button, pan with the others (or shift), zoom with the wheel.
  // A click (a press that barely moved) picks: the GPU says what is under the pointer, the
  // server says which atom that is and selects its residue for every client (shift adds,
  // ctrl toggles, a click on the background clears).
  let pressed = null;
  canvas.addEventListener("pointerdown", (e) => {
    canvas.setPointerCapture(e.pointerId);
    pressed = e.button === 0 ? [e.offsetX, e.offsetY] : null;
    client.pointer_down(e.offsetX, e.offsetY, e.button, e.shiftKey);
  });
  canvas.addEventListener("pointermove", (e) => client.pointer_move(e.offsetX, e.offsetY));
  canvas.addEventListener("pointerup", (e) => {
    client.pointer_up();
    if (pressed && Math.hypot(e.offsetX - pressed[0], e.offsetY - pressed[1]) < 4) {
      const k = canvas.width / Math.max(1, canvas.clientWidth);
      try { client.pick(e.offsetX * k, e.offsetY * k, e.shiftKey, e.ctrlKey || e.metaKey); } catch (err) { fail(err); }
    }
    pressed = null;
  });
  canvas.addEventListener("contextmenu", (e) => e.preventDefault());
  canvas.addEventListener("wheel", (e) => { e.preventDefault(); client.wheel(e.deltaY); }, { passive: false });
  new ResizeObserver(() => { const [w, h] = sizeCanvas(canvas); canvas.width = w; canvas.height = h; client.resize(w, h); })
    .observe(canvas);

  // Trajectory: the slider sets ::view::frame; play steps it.
  const slider = $("frame");
  const setFrame = (f) => {
    $("frame-label").textContent = `frame ${f}`;
    send(client.set_param_message("::view::frame", String(f)));
  };
  $("frames").addEventListener("change", () => { slider.max = String(Math.max(0, $("frames").value - 1)); });
  slider.addEventListener("input", () => setFrame(Number(slider.value)));
  let playing = null;
  $("play").addEventListener("click", () => {
    if (playing) { clearInterval(playing); playing = null; $("play").textContent = "▶"; return; }
    $("play").textContent = "⏸";
    playing = setInterval(() => {
      const max = Number(slider.max);
      slider.value = String(Number(slider.value) >= max ? 0 : Number(slider.value) + 1);
      setFrame(Number(slider.value));
    }, 100);
  });

  // Screenshot: draw and read the canvas in the same task, while its image is current.
  $("screenshot").addEventListener("click", () => {
    client.render(true);
    canvas.toBlob((blob) => {
      const a = document.createElement("a");
      a.href = URL.createObjectURL(blob);
      a.download = "ferromol.png";
      a.click();
      setTimeout(() => URL.revokeObjectURL(a.href), 1000);
    }, "image/png");
  });

  const frame = () => {
    try {
      if (client.render(false)) {
        state.frames = client.frames_drawn();
        if (client.sphere_count() > 0) mark("first_frame");
      }
      const pick = client.poll_pick();
      if (pick !== undefined) {
        if (pick.length) send(pick);
        else showPick(null);
      }
      const select = client.take_select_message();
      if (select) send(select);
      const cam = client.take_camera_message();
      if (cam) send(cam);
    } catch (e) { fail(e); }
    requestAnimationFrame(frame);
  };
  requestAnimationFrame(frame);
}

function showPick(info) {
  state.picked = info;
  state.picks = (state.picks || 0) + 1;
  $("pick").textContent = info && info.label ? info.label : info ? `object ${info.object}, group ${info.group}` : "nothing picked";
}

function syncFrame(f) {
  const slider = $("frame");
  if (Number(slider.max) < f) { slider.max = String(f); $("frames").value = String(f + 1); }
  slider.value = String(f);
  $("frame-label").textContent = `frame ${f}`;
}

// One input per parameter, by kind (see crates/core/src/param: `{"type": …, bounds/options}`).
function paramInput(p, send, client) {
  const k = p.kind || { type: "string" };
  let el;
  const commit = (value) => send(client.set_param_message(p.path, value));
  switch (k.type) {
    case "bool":
      el = document.createElement("input");
      el.type = "checkbox";
      el.checked = p.value === "true";
      el.addEventListener("change", () => commit(String(el.checked)));
      return el;
    case "int":
    case "float":
      el = document.createElement("input");
      el.type = "number";
      if (Number.isFinite(k.min) && Math.abs(k.min) < 1e15) el.min = String(k.min);
      if (Number.isFinite(k.max) && Math.abs(k.max) < 1e15) el.max = String(k.max);
      el.step = k.type === "int" ? "1" : "any";
      el.value = p.value;
      break;
    case "enum":
      el = document.createElement("select");
      for (const o of k.options) {
        const opt = document.createElement("option");
        opt.value = opt.textContent = o;
        opt.selected = o === p.value;
        el.appendChild(opt);
      }
      break;
    case "color": {
      el = document.createElement("input");
      el.type = "color";
      el.value = p.value.slice(0, 7);
      const alpha = p.value.length === 9 ? p.value.slice(7) : "ff";
      el.addEventListener("change", () => commit(el.value + alpha));
      return el;
    }
    case "button":
      el = document.createElement("button");
      el.textContent = p.name;
      el.addEventListener("click", () => commit("true"));
      return el;
    default:
      el = document.createElement("input");
      el.value = p.value;
      if (k.type === "flex_enum" && k.suggestions) {
        const list = document.createElement("datalist");
        list.id = "dl-" + p.path;
        for (const s of k.suggestions) { const o = document.createElement("option"); o.value = s; list.appendChild(o); }
        document.body.appendChild(list);
        el.setAttribute("list", list.id);
      }
  }
  el.addEventListener("change", () => commit(el.value));
  return el;
}

function buildPanel(json, send, client) {
  state.params = json;
  const panel = $("panel");
  // Keep the panel while the user is editing in it; values refresh on the next rebuild.
  if (panel.contains(document.activeElement) && document.activeElement !== panel) return;
  const open = new Set([...panel.querySelectorAll("details[open]")].map((d) => d.dataset.module));
  panel.replaceChildren();
  for (const m of json.modules) {
    if (!m.params.length) continue;
    const d = document.createElement("details");
    d.dataset.module = m.name;
    d.open = open.size ? open.has(m.name) : true;
    const s = document.createElement("summary");
    s.textContent = `${m.name} (${m.type})`;
    d.appendChild(s);
    for (const p of m.params) {
      const label = document.createElement("label");
      const name = document.createElement("span");
      name.textContent = p.name;
      name.title = p.description;
      if (p.is_default) name.className = "default";
      const input = paramInput(p, send, client);
      input.dataset.path = p.path;
      label.append(name, input);
      d.appendChild(label);
    }
    panel.appendChild(d);
  }
}

main().catch(fail);
