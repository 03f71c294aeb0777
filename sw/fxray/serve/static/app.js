// fxray browser client: one WebSocket to `fxray serve` (docs/protocol.md), the frame on a canvas, the scene panel.
// No build step. At most two requests are in flight (the server renders frame N+1 while frame N is on the wire);
// input that arrives meanwhile only marks the state dirty and goes out with the next frame. Frames are drawn into
// one ImageData per size, so a frame allocates nothing but the message itself.
"use strict";

const SIZES = [32, 64, 96, 128, 160, 192, 256, 320, 384, 480, 640, 800, 960, 1280, 1600, 1920];
const WINDOW = 2;
const MOVE = 2.0;     // units per second (WASD)
const TURN = 60.0;    // degrees per second (arrow keys)
const DRAG = 0.3;     // degrees per pixel dragged
const $ = (id) => document.getElementById(id);

const canvas = $("frame");
const ctx = canvas.getContext("2d");
const decoder = new TextDecoder();
const sentAt = new Map();
const fpsRing = new Float64Array(32);
let fpsN = 0;

const st = {
  ws: null, hello: null, params: null, lastParams: null, lastMeta: null, frames: 0, nextId: 1,
  inflight: 0, dirty: false, switching: false, held: new Set(), image: null, error: null,
  lastT: NaN, maxGap: 0,  // ms between frames: the longest since the last reset (a stall shows here)
  frameMs: 0,  // ms spent in the frame handler since the page loaded (decode, draw, stats)
};
window.fxray = {
  state: st,
  idle: () => st.inflight === 0 && !st.dirty && st.held.size === 0 && !drag.on,
  pixels: () => Array.from(ctx.getImageData(0, 0, canvas.width, canvas.height).data),
};

// ---------------------------------------------------------------- connection
function connect() {
  const ws = new WebSocket(`${location.protocol === "https:" ? "wss" : "ws"}://${location.host}/ws`);
  ws.binaryType = "arraybuffer";
  ws.onmessage = (ev) => (typeof ev.data === "string" ? onText(JSON.parse(ev.data)) : onFrame(ev.data));
  ws.onclose = () => { showError("disconnected from the server: reload the page to reconnect"); st.ws = null; };
  st.ws = ws;
}

function onText(msg) {
  if (msg.type === "hello") return onHello(msg);
  if (msg.type !== "error") return;
  if (msg.id !== null && msg.id !== undefined) { st.inflight -= 1; sentAt.delete(msg.id); }
  showError(`${msg.code}: ${msg.message}`, msg.field);
  if (st.lastParams) { st.params = structuredClone(st.lastParams); fillForm(true); }
  st.switching = false;
  if (st.dirty) send();
}

function onHello(h) {
  st.hello = h;
  st.params = structuredClone(h.params);
  $("s-backend").textContent = h.backend;
  const sel = $("scene");
  sel.replaceChildren(new Option("(edited)", ""), ...h.scenes.map((n) => new Option(n, n)));
  const size = $("size");
  size.replaceChildren(...SIZES.filter((w) => w >= h.limits.min_width && w <= h.limits.max_width)
    .map((w) => new Option(`${w}x${w * 3 / 4}`, String(w))));
  size.value = String(h.params.image.width);
  buildForm();
  send();
}

function send() {
  if (!st.ws || st.ws.readyState !== WebSocket.OPEN || !st.params) return;
  if (st.inflight >= WINDOW || st.switching) { st.dirty = true; return; }
  const p = st.params;
  const id = st.nextId++;
  st.ws.send(JSON.stringify({ type: "frame", id, image: p.image, camera: p.camera, light: p.light,
                              sphere: p.sphere, cone: p.cone, floor: p.floor }));
  sentAt.set(id, performance.now());
  st.inflight += 1;
  st.dirty = false;
}

function sendScene(name) {
  if (!st.ws || st.inflight >= WINDOW) { setTimeout(() => sendScene(name), 50); return; }
  const id = st.nextId++;
  st.ws.send(JSON.stringify({ type: "frame", id, scene: name,
                              image: { width: st.params.image.width, height: st.params.image.height } }));
  sentAt.set(id, performance.now());
  st.inflight += 1;
  st.switching = true;
  st.dirty = false;
}

// ---------------------------------------------------------------- frames
function onFrame(buf) {
  const view = new DataView(buf);
  const n = view.getUint32(0, true);
  const meta = JSON.parse(decoder.decode(new Uint8Array(buf, 4, n)));
  const payload = new Uint8Array(buf, 4 + n);
  const now = performance.now();
  st.inflight -= 1 + meta.coalesced;
  const t = sentAt.get(meta.id);
  for (const k of sentAt.keys()) if (k <= meta.id) sentAt.delete(k);
  if (meta.encoding === "rgb" || meta.encoding === "rgba") {
    draw(payload, meta);
  } else {
    createImageBitmap(new Blob([payload], { type: `image/${meta.encoding}` })).then((bmp) => {
      resize(meta.width, meta.height);
      ctx.drawImage(bmp, 0, 0);
      bmp.close();
    });
  }
  st.frames += 1;
  st.lastMeta = meta;
  st.lastParams = meta.params;
  if (st.switching) { st.params = structuredClone(meta.params); st.switching = false; fillForm(); }
  clearError();
  fpsRing[fpsN++ % fpsRing.length] = now;
  if (now - st.lastT > st.maxGap) st.maxGap = now - st.lastT;
  st.lastT = now;
  showStats(meta, t === undefined ? NaN : now - t, now);
  if (st.dirty) send();
  st.frameMs += performance.now() - now;
}

function resize(w, h) {
  if (canvas.width !== w || canvas.height !== h || !st.image) {
    canvas.width = w;
    canvas.height = h;
    st.image = ctx.createImageData(w, h);
    st.image.data.fill(255);
  }
}

function draw(px, meta) {
  resize(meta.width, meta.height);
  const d = st.image.data;
  if (meta.encoding === "rgba") {
    d.set(px);
  } else {
    for (let i = 0, j = 0, n = meta.width * meta.height * 3; i < n; i += 3, j += 4) {
      d[j] = px[i]; d[j + 1] = px[i + 1]; d[j + 2] = px[i + 2];
    }
  }
  ctx.putImageData(st.image, 0, 0);
}

function showStats(meta, latency, now) {
  const k = Math.min(fpsN, fpsRing.length);
  const oldest = fpsRing[(fpsN - k) % fpsRing.length];
  $("s-fps").textContent = k > 1 && now > oldest ? ((k - 1) * 1000 / (now - oldest)).toFixed(1) : "-";
  $("s-latency").textContent = Number.isFinite(latency) ? latency.toFixed(0) : "-";
  $("s-cycles").textContent = meta.cycles === null ? "n/a" : meta.cycles.toLocaleString("en");
  $("s-hwfps").textContent = meta.fps_50mhz === null ? "n/a" : meta.fps_50mhz.toFixed(1);
  $("s-render").textContent = meta.render_ms.toFixed(1);
  $("s-frame").textContent = String(st.frames);
}

// ---------------------------------------------------------------- errors and progress
function showError(text, field) {
  $("error").textContent = text;
  document.querySelectorAll(".bad").forEach((e) => e.classList.remove("bad"));
  if (field) document.querySelectorAll(`[data-path^="${field}"]`).forEach((e) => e.classList.add("bad"));
  st.error = text;
}

function clearError() {
  if (st.error === null) return;
  st.error = null;
  $("error").textContent = "";
  document.querySelectorAll(".bad").forEach((e) => e.classList.remove("bad"));
}

function progress() {
  let oldest = Infinity;
  for (const t of sentAt.values()) oldest = Math.min(oldest, t);
  const waited = performance.now() - oldest;
  const busy = st.inflight > 0 && waited > 150;
  $("busy").hidden = !busy;
  if (busy) $("busy-text").textContent = `rendering on ${st.hello ? st.hello.backend : "?"}: ${(waited / 1000).toFixed(1)} s`;
}

// ---------------------------------------------------------------- camera: keys and drag
const KEYS = new Set(["w", "a", "s", "d", "ArrowLeft", "ArrowRight", "ArrowUp", "ArrowDown"]);
const drag = { on: false, x: 0, y: 0 };
const typing = () => document.activeElement && ["INPUT", "SELECT"].includes(document.activeElement.tagName);

window.addEventListener("keydown", (e) => {
  const k = e.key.length === 1 ? e.key.toLowerCase() : e.key;
  if (!KEYS.has(k) || typing()) return;
  e.preventDefault();
  st.held.add(k);
});
window.addEventListener("keyup", (e) => st.held.delete(e.key.length === 1 ? e.key.toLowerCase() : e.key));
window.addEventListener("blur", () => st.held.clear());

canvas.addEventListener("pointerdown", (e) => {
  drag.on = true; drag.x = e.clientX; drag.y = e.clientY;
  canvas.setPointerCapture(e.pointerId);
  canvas.focus();
});
canvas.addEventListener("pointermove", (e) => {
  if (!drag.on || !st.params) return;
  turn((e.clientX - drag.x) * DRAG, -(e.clientY - drag.y) * DRAG);
  drag.x = e.clientX; drag.y = e.clientY;
});
canvas.addEventListener("pointerup", () => { drag.on = false; });

function turn(dyaw, dpitch) {
  const c = st.params.camera;
  const maxPitch = 80;
  c.yaw = ((c.yaw + dyaw + 540) % 360) - 180;
  c.pitch = Math.max(-maxPitch, Math.min(maxPitch, c.pitch + dpitch));
  changed();
}

let last = performance.now();
function tick(now) {
  const dt = Math.min(0.1, (now - last) / 1000);
  last = now;
  if (st.held.size && st.params) {
    const c = st.params.camera;
    const y = c.yaw * Math.PI / 180;
    const f = (st.held.has("w") ? 1 : 0) - (st.held.has("s") ? 1 : 0);
    const r = (st.held.has("d") ? 1 : 0) - (st.held.has("a") ? 1 : 0);
    c.x += MOVE * dt * (f * Math.sin(y) + r * Math.cos(y));
    c.z += MOVE * dt * (f * Math.cos(y) - r * Math.sin(y));
    const dyaw = TURN * dt * ((st.held.has("ArrowRight") ? 1 : 0) - (st.held.has("ArrowLeft") ? 1 : 0));
    const dpitch = TURN * dt * ((st.held.has("ArrowUp") ? 1 : 0) - (st.held.has("ArrowDown") ? 1 : 0));
    turn(dyaw, dpitch);
  }
  progress();
  requestAnimationFrame(tick);
}

function changed() {
  $("scene").value = "";
  fillCamera();
  send();
}

// ---------------------------------------------------------------- the scene panel
// One input per leaf of the scene document (the scene file's keys); data-path is the field name the server's
// errors use, e.g. "sphere[0].radius" or "light.position[1]".
function leaves(obj, prefix, out) {
  for (const [k, v] of Object.entries(obj)) {
    const path = Array.isArray(obj) ? `${prefix}[${k}]` : (prefix ? `${prefix}.${k}` : k);
    if (v !== null && typeof v === "object" && !(Array.isArray(v) && typeof v[0] === "number")) leaves(v, path, out);
    else if (Array.isArray(v)) v.forEach((x, i) => out.push([`${path}[${i}]`, x]));
    else out.push([path, v]);
  }
  return out;
}

function getPath(path) {
  return path.split(/\.|\[|\]\.?/).filter(Boolean).reduce((o, k) => o[k], st.params);
}

function setPath(path, value) {
  const keys = path.split(/\.|\[|\]\.?/).filter(Boolean);
  const obj = keys.slice(0, -1).reduce((o, k) => o[k], st.params);
  obj[keys[keys.length - 1]] = value;
}

const INTS = /(shift|max_depth)$/;

function buildForm() {
  const form = $("fields");
  form.replaceChildren();
  const groups = new Map();
  for (const [path, v] of leaves(st.params, "", [])) {
    if (path === "image.width" || path === "image.height") continue;
    const group = path.match(/^[a-z]+(\[\d\])?/)[0];
    if (!groups.has(group)) {
      const fs = document.createElement("fieldset");
      const lg = document.createElement("legend");
      lg.textContent = group;
      fs.append(lg);
      form.append(fs);
      groups.set(group, fs);
    }
    let input;
    if (path === "floor.pattern") {
      input = document.createElement("select");
      input.append(...st.hello.patterns.map((p) => new Option(p, p)));
    } else {
      input = document.createElement("input");
      if (typeof v === "string") input.type = "color";
      else { input.type = "number"; input.step = INTS.test(path) ? "1" : "any"; }
    }
    input.dataset.path = path;
    input.addEventListener("change", () => {
      const raw = input.value;
      setPath(path, input.type === "number" ? (INTS.test(path) ? parseInt(raw, 10) : parseFloat(raw)) : raw);
      $("scene").value = "";
      send();
    });
    const label = document.createElement("label");
    label.append(path.slice(group.length).replace(/^\./, "") || group, input);
    groups.get(group).append(label);
  }
  fillForm();
}

function fillForm(force = false) {
  for (const input of document.querySelectorAll("#fields [data-path]")) {
    if (input === document.activeElement && !force) continue;
    const v = getPath(input.dataset.path);
    const s = typeof v === "number" ? String(Math.round(v * 1e4) / 1e4) : String(v);
    if (input.value !== s) input.value = s;
  }
  $("size").value = String(st.params.image.width);
}

function fillCamera() {
  for (const input of document.querySelectorAll('#fields [data-path^="camera."]')) {
    const s = String(Math.round(getPath(input.dataset.path) * 1e4) / 1e4);
    if (input.value !== s) input.value = s;
  }
}

$("scene").addEventListener("change", (e) => { if (e.target.value) sendScene(e.target.value); });
$("size").addEventListener("change", (e) => {
  const w = parseInt(e.target.value, 10);
  st.params.image.width = w;
  st.params.image.height = w * 3 / 4;
  send();
});
$("save").addEventListener("click", () => {
  canvas.toBlob((blob) => {
    const a = document.createElement("a");
    a.href = URL.createObjectURL(blob);
    a.download = `fxray-${st.lastMeta ? st.lastMeta.frame : 0}.png`;
    a.click();
    setTimeout(() => URL.revokeObjectURL(a.href), 1000);
  }, "image/png");
});

connect();
requestAnimationFrame(tick);
