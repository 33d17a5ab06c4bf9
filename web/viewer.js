// mscale view: the equalizer of seed 002 §5 in WebGL2. The band sums S_b are vertex attributes
// uploaded once per region; a slider move changes uniforms only, and the vertex shader computes
//   P = P^L + baked + w(P^L) * sum_b (g_b - 1) S_b,
// w the local edit's weight (multiscale::editWeight of the distance to the region), baked the sum
// of the committed edits' changes (each computed on P^L, as the server's save sums them).
'use strict';

const MAX_BANDS = 8;  // k_max = 7 pertinent scales give at most 8 bands
const token = new URLSearchParams(location.search).get('token') || '';
const api = (p) => p + (p.includes('?') ? '&' : '?') + 'token=' + encodeURIComponent(token);
const $ = (id) => document.getElementById(id);

async function fetchOk(p, init) {
  const r = await fetch(api(p), init);
  if (!r.ok) throw new Error(p + ': ' + r.status + ' ' + (await r.text()));
  return r;
}
const getJSON = async (p, init) => (await fetchOk(p, init)).json();
const getFloats = async (p) => new Float32Array(await (await fetchOk(p)).arrayBuffer());

// What the page exposes to tests and measurements (tests/browser).
const view = (window.mscaleView = { ready: false, error: null, loadSeconds: 0, frames: 0, lastFrameMs: 0 });

const state = {
  meta: null, n: 0, pos: null, baked: null, colours: null,
  region: null,     // {id, roi, kind (0 whole, 1 sphere, 2 box), c0, c1, r, bands, B}
  gains: [], edits: [],  // committed: {region, gains, falloff, delta (Float32Array)}
  cam: { yaw: 0.6, pitch: 0.5, dist: 3, target: [0, 0, 0] },
};

// ---------- WebGL ----------
const canvas = $('gl');
const gl = canvas.getContext('webgl2', { preserveDrawingBuffer: true, antialias: false });
if (!gl) throw new Error('WebGL2 is not available');

const VS = `#version 300 es
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_baked;
layout(location = 2) in vec3 a_col;
layout(location = 3) in vec3 a_s0; layout(location = 4) in vec3 a_s1;
layout(location = 5) in vec3 a_s2; layout(location = 6) in vec3 a_s3;
layout(location = 7) in vec3 a_s4; layout(location = 8) in vec3 a_s5;
layout(location = 9) in vec3 a_s6; layout(location = 10) in vec3 a_s7;
uniform mat4 u_mvp;
uniform float u_g[8];
uniform int u_kind;
uniform vec3 u_c0, u_c1;
uniform float u_r, u_falloff, u_size;
out vec3 v_col;
// multiscale::editWeight: 1 inside, 1 - 3u^2 + 2u^3 over the falloff, 0 beyond.
float weight(vec3 p) {
  if (u_kind == 0) return 1.0;
  float d;
  if (u_kind == 1) d = max(length(p - u_c0) - u_r, 0.0);
  else d = length(max(max(u_c0 - p, p - u_c1), vec3(0.0)));
  if (d <= 0.0) return 1.0;
  if (u_falloff <= 0.0 || d >= u_falloff) return 0.0;
  float u = d / u_falloff;
  return 1.0 - u * u * (3.0 - 2.0 * u);
}
void main() {
  float w = weight(a_pos);
  vec3 s = (u_g[0] - 1.0) * a_s0 + (u_g[1] - 1.0) * a_s1 + (u_g[2] - 1.0) * a_s2 + (u_g[3] - 1.0) * a_s3 +
           (u_g[4] - 1.0) * a_s4 + (u_g[5] - 1.0) * a_s5 + (u_g[6] - 1.0) * a_s6 + (u_g[7] - 1.0) * a_s7;
  gl_Position = u_mvp * vec4(a_pos + a_baked + w * s, 1.0);
  gl_PointSize = u_size;
  v_col = a_col;
  if (u_kind != 0 && w > 0.0) v_col = mix(a_col, vec3(1.0, 0.55, 0.1), 0.45 * w);  // where the edit acts
}`;
const FS = `#version 300 es
precision mediump float;
in vec3 v_col;
out vec4 o;
void main() { o = vec4(v_col, 1.0); }`;

function compile(type, src) {
  const s = gl.createShader(type);
  gl.shaderSource(s, src);
  gl.compileShader(s);
  if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) throw new Error(gl.getShaderInfoLog(s));
  return s;
}
const prog = gl.createProgram();
gl.attachShader(prog, compile(gl.VERTEX_SHADER, VS));
gl.attachShader(prog, compile(gl.FRAGMENT_SHADER, FS));
gl.linkProgram(prog);
if (!gl.getProgramParameter(prog, gl.LINK_STATUS)) throw new Error(gl.getProgramInfoLog(prog));
const U = {};
for (const u of ['u_mvp', 'u_g', 'u_kind', 'u_c0', 'u_c1', 'u_r', 'u_falloff', 'u_size']) U[u] = gl.getUniformLocation(prog, u);

const vao = gl.createVertexArray();
const buf = { pos: gl.createBuffer(), baked: gl.createBuffer(), col: gl.createBuffer(), bands: gl.createBuffer() };

function upload(buffer, data) {
  gl.bindBuffer(gl.ARRAY_BUFFER, buffer);
  gl.bufferData(gl.ARRAY_BUFFER, data, gl.STATIC_DRAW);
}
function attribute(loc, buffer, size, type, normalized, stride, offset) {
  gl.bindVertexArray(vao);
  gl.bindBuffer(gl.ARRAY_BUFFER, buffer);
  gl.enableVertexAttribArray(loc);
  gl.vertexAttribPointer(loc, size, type, normalized, stride, offset);
}
function uploadBands(S, B) {
  upload(buf.bands, S);
  gl.bindVertexArray(vao);
  for (let b = 0; b < MAX_BANDS; ++b) {
    if (b < B) attribute(3 + b, buf.bands, 3, gl.FLOAT, false, 12 * B, 12 * b);
    else {
      gl.disableVertexAttribArray(3 + b);
      gl.vertexAttrib3f(3 + b, 0, 0, 0);
    }
  }
}

// ---------- camera ----------
function perspective(fovy, aspect, near, far) {
  const f = 1 / Math.tan(fovy / 2), nf = 1 / (near - far);
  return [f / aspect, 0, 0, 0, 0, f, 0, 0, 0, 0, (far + near) * nf, -1, 0, 0, 2 * far * near * nf, 0];
}
function mul(a, b) {  // column-major 4x4
  const o = new Array(16).fill(0);
  for (let c = 0; c < 4; ++c) for (let r = 0; r < 4; ++r) for (let k = 0; k < 4; ++k) o[4 * c + r] += a[4 * k + r] * b[4 * c + k];
  return o;
}
function viewMatrix() {
  const { yaw, pitch, dist, target } = state.cam;
  const eye = [target[0] + dist * Math.cos(pitch) * Math.cos(yaw), target[1] + dist * Math.cos(pitch) * Math.sin(yaw),
               target[2] + dist * Math.sin(pitch)];
  const f = norm(sub(target, eye)), s = norm(cross(f, [0, 0, 1])), u = cross(s, f);
  return [s[0], u[0], -f[0], 0, s[1], u[1], -f[1], 0, s[2], u[2], -f[2], 0, -dot(s, eye), -dot(u, eye), dot(f, eye), 1];
}
const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const norm = (a) => { const l = Math.hypot(a[0], a[1], a[2]) || 1; return [a[0] / l, a[1] / l, a[2] / l]; };
function mvp() {
  const R = state.meta.radius || 1;
  return mul(perspective(0.8, canvas.width / canvas.height, state.cam.dist * 0.01, state.cam.dist + 4 * R), viewMatrix());
}

// ---------- drawing: on demand, one frame per change ----------
let pending = false, changedAt = 0;
function redraw() {
  if (!changedAt) changedAt = performance.now();
  if (pending) return;
  pending = true;
  requestAnimationFrame(draw);
}
function draw() {
  pending = false;
  const dpr = window.devicePixelRatio || 1;
  const w = Math.round(canvas.clientWidth * dpr), h = Math.round(canvas.clientHeight * dpr);
  if (canvas.width !== w || canvas.height !== h) { canvas.width = w; canvas.height = h; }
  gl.viewport(0, 0, w, h);
  gl.clearColor(0.106, 0.114, 0.133, 1);
  gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
  gl.enable(gl.DEPTH_TEST);
  gl.useProgram(prog);
  gl.bindVertexArray(vao);
  gl.uniformMatrix4fv(U.u_mvp, false, new Float32Array(mvp()));
  const g = new Float32Array(MAX_BANDS).fill(1);
  state.gains.forEach((v, b) => (g[b] = v));
  gl.uniform1fv(U.u_g, g);
  const r = state.region;
  gl.uniform1i(U.u_kind, r.kind);
  gl.uniform3fv(U.u_c0, r.c0);
  gl.uniform3fv(U.u_c1, r.c1);
  gl.uniform1f(U.u_r, r.r);
  gl.uniform1f(U.u_falloff, falloff());
  gl.uniform1f(U.u_size, Number($('psize').value) || 2);
  gl.drawArrays(gl.POINTS, 0, state.n);
  // The frame is done when the GPU (here software GL) has drawn it: one pixel read waits for it.
  gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, new Uint8Array(4));
  view.lastFrameMs = performance.now() - changedAt;
  changedAt = 0;
  view.frames++;
}

// ---------- colours ----------
const RAMP = [[0.267, 0.005, 0.329], [0.229, 0.322, 0.546], [0.128, 0.567, 0.551], [0.369, 0.789, 0.383], [0.993, 0.906, 0.144]];
function ramp(t) {
  t = Math.min(1, Math.max(0, t)) * (RAMP.length - 1);
  const i = Math.min(RAMP.length - 2, Math.floor(t)), f = t - i;
  return RAMP[i].map((c, k) => c + f * (RAMP[i + 1][k] - c));
}
const STATUS = [[0.3, 0.75, 0.35], [0.95, 0.6, 0.15], [0.85, 0.2, 0.2], [0.5, 0.5, 0.9]];
// The values of the chosen field, from the server (null for height, which the page has).
function fieldValues() {
  const name = $('field').value;
  if (name === 'height') return Promise.resolve(null);
  return getFloats('/api/field?name=' + name + (name === 'rgb' ? '' : '&level=' + $('level').value));
}
async function colour(values = fieldValues()) {
  const name = $('field').value, n = state.n, out = new Uint8Array(3 * n);
  if (name === 'rgb') {
    const c = await values;
    for (let i = 0; i < 3 * n; ++i) out[i] = Math.round(255 * c[i]);
  } else {
    let v = await values;
    if (name === 'height') { v = new Float32Array(n); for (let i = 0; i < n; ++i) v[i] = state.pos[3 * i + 2]; }
    if (name === 'status') {
      for (let i = 0; i < n; ++i) { const c = STATUS[Math.min(3, v[i])]; for (let k = 0; k < 3; ++k) out[3 * i + k] = 255 * c[k]; }
    } else {
      // 2% and 98% quantiles of a fixed sample: a few outliers do not flatten the ramp.
      const sample = [];
      for (let i = 0; i < n; i += Math.max(1, Math.floor(n / 20000))) if (isFinite(v[i])) sample.push(v[i]);
      sample.sort((a, b) => a - b);
      const lo = sample[Math.floor(0.02 * (sample.length - 1))] || 0, hi = sample[Math.floor(0.98 * (sample.length - 1))] || 1;
      for (let i = 0; i < n; ++i) {
        const c = isFinite(v[i]) ? ramp((v[i] - lo) / (hi - lo || 1)) : [0.4, 0.4, 0.4];
        for (let k = 0; k < 3; ++k) out[3 * i + k] = 255 * c[k];
      }
    }
  }
  upload(buf.col, out);
  attribute(2, buf.col, 3, gl.UNSIGNED_BYTE, true, 0, 0);
  redraw();
}

// ---------- regions and the equalizer ----------
function falloff() {
  const f = Number($('falloff').value);
  return isFinite(f) && f >= 0 ? f : state.meta.falloff;
}
const fmt = (v) => Number(v).toPrecision(4);
function bandText(band) {
  if (!band) return 'empty band';
  const t = state.meta.t, s = state.meta.spacing;
  const lv = band[0] === band[1] ? 'level ' + band[0] : 'levels ' + band[0] + '–' + band[1];
  return lv + ', t ' + fmt(t[band[0]]) + (band[0] === band[1] ? '' : ' .. ' + fmt(t[band[1]])) +
         (s > 0 ? ' (' + fmt(t[band[0]] / s) + (band[0] === band[1] ? '' : '–' + fmt(t[band[1]] / s)) + '× spacing)' : '');
}
function buildSliders() {
  const box = $('sliders');
  box.innerHTML = '';
  state.region.bands.forEach((band, b) => {
    const row = document.createElement('div');
    row.className = 'band';
    row.innerHTML = `<span>b${b}</span><input type="range" min="0" max="3" step="0.01" value="1" data-band="${b}">` +
                    `<input type="number" min="0" max="3" step="0.01" value="1.00" data-band="${b}"><div class="range">${bandText(band)}</div>`;
    const [slider, text] = row.querySelectorAll('input');
    const set = (v) => {
      v = Math.min(3, Math.max(0, Number(v) || 0));
      state.gains[b] = v;
      slider.value = v;
      text.value = v.toFixed(2);
      redraw();
    };
    slider.addEventListener('input', () => set(slider.value));
    text.addEventListener('change', () => set(text.value));
    if (!band) slider.disabled = text.disabled = true;
    box.appendChild(row);
  });
}
// A region's scales and band sums; the whole cloud is region 0, computed when the server started.
async function fetchRegion(spec) {
  const j = spec === '' ? await getJSON('/api/region?id=0') : await getJSON('/api/region', { method: 'POST', body: spec });
  return { j, S: await getFloats('/api/bands?region=' + j.id) };
}
async function pickRegion(spec, shape, fetched = null) {
  setStatus('computing the region\'s pertinent scales…');
  const t0 = performance.now();
  const { j, S } = await (fetched || fetchRegion(spec));
  const B = j.scales.bands.length;
  if (B > MAX_BANDS) throw new Error(B + ' bands: the page draws at most ' + MAX_BANDS);
  state.region = Object.assign({ id: j.id, roi: j.roi, bands: j.scales.bands, B, scales: j.scales }, shape);
  state.gains = new Array(B).fill(1);
  uploadBands(S, B);
  buildSliders();
  $('roi').textContent = (j.roi || 'the whole cloud') + ': ' + j.scales.region_points + ' points, k = ' + j.scales.k;
  $('figure').src = api('/api/figure?region=' + j.id);
  view.lastRegion = j;
  setStatus('region ' + j.id + ' in ' + (performance.now() - t0).toFixed(0) + ' ms');
  redraw();
  return j;
}
const WHOLE = { kind: 0, c0: [0, 0, 0], c1: [0, 0, 0], r: 0 };
const globalOf = (p) => p.map((v, k) => v + state.meta.centre[k]);
const num = (v) => String(v);  // shortest round-trip text of a double
function pickSphere(local, r) {
  const g = globalOf(local);
  return pickRegion('sphere:' + [...g, r].map(num).join(','), { kind: 1, c0: local, c1: [0, 0, 0], r });
}
function pickBox(lo, hi) {
  const glo = globalOf(lo), ghi = globalOf(hi);
  return pickRegion('box:' + [...glo, ...ghi].map(num).join(','), { kind: 2, c0: lo, c1: hi, r: 0 });
}

// The change the current gains make, computed on the CPU like the shader (for committing).
function currentDelta() {
  const { n, pos } = state, r = state.region, f = falloff(), B = r.B, S = state.bandsCpu;
  const d = new Float32Array(3 * n);
  for (let i = 0; i < n; ++i) {
    const p = [pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]];
    let dist = 0;
    if (r.kind === 1) dist = Math.max(Math.hypot(p[0] - r.c0[0], p[1] - r.c0[1], p[2] - r.c0[2]) - r.r, 0);
    else if (r.kind === 2) dist = Math.hypot(...[0, 1, 2].map((k) => Math.max(r.c0[k] - p[k], p[k] - r.c1[k], 0)));
    let w = 1;
    if (dist > 0) { if (!(f > 0) || dist >= f) w = 0; else { const u = dist / f; w = 1 - u * u * (3 - 2 * u); } }
    if (w === 0) continue;
    for (let b = 0; b < B; ++b) {
      const g = state.gains[b] - 1;
      if (g === 0) continue;
      for (let k = 0; k < 3; ++k) d[3 * i + k] += w * g * S[(i * B + b) * 3 + k];
    }
  }
  return d;
}
function rebake() {
  const baked = new Float32Array(3 * state.n);
  for (const e of state.edits) for (let i = 0; i < baked.length; ++i) baked[i] += e.delta[i];
  state.baked = baked;
  upload(buf.baked, baked);
  attribute(1, buf.baked, 3, gl.FLOAT, false, 0, 0);
  $('edits').textContent = state.edits.length ? state.edits.length + ' edit(s) applied: ' +
    state.edits.map((e) => (e.roi || 'whole') + ' [' + e.gains.map((g) => g.toFixed(2)).join(', ') + ']').join('; ') : '';
  redraw();
}
const editing = () => state.gains.some((g) => g !== 1);
async function commit() {
  if (!editing()) return;
  state.bandsCpu = await getFloats('/api/bands?region=' + state.region.id);
  state.edits.push({ region: state.region.id, roi: state.region.roi, gains: state.gains.slice(), falloff: falloff(), delta: currentDelta() });
  state.gains.fill(1);
  buildSliders();
  rebake();
}
async function save() {
  const edits = state.edits.map((e) => ({ region: e.region, gains: e.gains, falloff: e.falloff }));
  if (editing()) edits.push({ region: state.region.id, gains: state.gains.slice(), falloff: falloff() });
  if (!edits.length) { setStatus('nothing to save: every gain is 1'); return null; }
  setStatus('saving…');
  view.lastSaveRequest = { edits, h5: $('h5').checked };
  const r = await getJSON('/api/save', { method: 'POST', body: JSON.stringify(view.lastSaveRequest) });
  $('saved').textContent = 'saved ' + r.points + ' points to ' + r.ply + (r.h5 ? ' and ' + r.h5 : '') + ' in ' + r.seconds.toFixed(2) + ' s';
  setStatus('');
  view.lastSave = r;
  return r;
}
function setStatus(t) { $('status').textContent = t; }

// ---------- mouse: orbit, zoom, pan, pick ----------
function screenPoints() {  // the shown points in CSS pixels of the canvas, with their depth
  const M = mvp(), n = state.n, p = state.pos, b = state.baked, W = canvas.clientWidth, H = canvas.clientHeight;
  const out = new Float32Array(3 * n);
  for (let i = 0; i < n; ++i) {
    const x = p[3 * i] + b[3 * i], y = p[3 * i + 1] + b[3 * i + 1], z = p[3 * i + 2] + b[3 * i + 2];
    const cw = M[3] * x + M[7] * y + M[11] * z + M[15];
    out[3 * i] = ((M[0] * x + M[4] * y + M[8] * z + M[12]) / cw * 0.5 + 0.5) * W;
    out[3 * i + 1] = (0.5 - (M[1] * x + M[5] * y + M[9] * z + M[13]) / cw * 0.5) * H;
    out[3 * i + 2] = cw > 0 ? cw : Infinity;
  }
  return out;
}
function nearestTo(x, y) {
  const s = screenPoints();
  let best = -1, bestDepth = Infinity;
  const tol = 6;  // pixels
  for (let i = 0; i < state.n; ++i) {
    if (Math.abs(s[3 * i] - x) > tol || Math.abs(s[3 * i + 1] - y) > tol) continue;
    if (s[3 * i + 2] < bestDepth) { bestDepth = s[3 * i + 2]; best = i; }
  }
  return best;
}
view.pickAt = async (x, y) => {
  const i = nearestTo(x, y);
  if (i < 0) return null;
  return pickSphere([state.pos[3 * i], state.pos[3 * i + 1], state.pos[3 * i + 2]], Number($('radius').value));
};
async function pickRect(x0, y0, x1, y1) {
  const s = screenPoints(), lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < state.n; ++i) {
    const x = s[3 * i], y = s[3 * i + 1];
    if (x < x0 || x > x1 || y < y0 || y > y1 || !isFinite(s[3 * i + 2])) continue;
    for (let k = 0; k < 3; ++k) { lo[k] = Math.min(lo[k], state.pos[3 * i + k]); hi[k] = Math.max(hi[k], state.pos[3 * i + k]); }
  }
  if (!(lo[0] <= hi[0])) return null;
  // A margin of 1e-6 of the object's size: the points on the box's faces stay inside.
  const m = 1e-6 * state.meta.radius;
  return pickBox(lo.map((v) => v - m), hi.map((v) => v + m));
}
let drag = null;
canvas.addEventListener('contextmenu', (e) => e.preventDefault());
canvas.addEventListener('pointerdown', (e) => {
  drag = { x: e.offsetX, y: e.offsetY, x0: e.offsetX, y0: e.offsetY, button: e.button, box: e.shiftKey, moved: false };
  canvas.setPointerCapture(e.pointerId);
});
canvas.addEventListener('pointermove', (e) => {
  if (!drag) return;
  const dx = e.offsetX - drag.x, dy = e.offsetY - drag.y;
  if (Math.abs(e.offsetX - drag.x0) + Math.abs(e.offsetY - drag.y0) > 3) drag.moved = true;
  drag.x = e.offsetX; drag.y = e.offsetY;
  if (drag.box) {
    const rb = $('rubber');
    rb.style.display = 'block';
    rb.style.left = Math.min(drag.x0, drag.x) + 'px'; rb.style.top = Math.min(drag.y0, drag.y) + 'px';
    rb.style.width = Math.abs(drag.x - drag.x0) + 'px'; rb.style.height = Math.abs(drag.y - drag.y0) + 'px';
    return;
  }
  const c = state.cam;
  if (drag.button === 2) {  // pan in the view plane
    const V = viewMatrix(), k = c.dist * 0.0015;
    for (let j = 0; j < 3; ++j) c.target[j] += -dx * k * V[4 * j] + dy * k * V[4 * j + 1];
  } else {
    c.yaw -= dx * 0.01;
    c.pitch = Math.max(-1.55, Math.min(1.55, c.pitch + dy * 0.01));
  }
  redraw();
});
canvas.addEventListener('pointerup', (e) => {
  const d = drag;
  drag = null;
  if (!d) return;
  $('rubber').style.display = 'none';
  const run = (p) => p && p.catch((err) => setStatus(String(err)));
  if (d.box && d.moved) run(pickRect(Math.min(d.x0, d.x), Math.min(d.y0, d.y), Math.max(d.x0, d.x), Math.max(d.y0, d.y)));
  else if (!d.moved && d.button === 0) run(view.pickAt(e.offsetX, e.offsetY));
});
canvas.addEventListener('wheel', (e) => {
  e.preventDefault();
  state.cam.dist *= Math.exp(e.deltaY * 0.001);
  redraw();
}, { passive: false });
window.addEventListener('resize', redraw);

// ---------- start ----------
async function start() {
  const t0 = performance.now();
  const mark = (what) => (view.timings[what] = Math.round(performance.now() - t0));
  view.timings = { navigation_to_script: Math.round(t0) };  // performance.now() counts from the navigation
  const meta = (state.meta = await getJSON('/api/meta'));
  const fields = $('field');
  for (const f of [...(meta.rgb ? ['rgb'] : []), ...meta.fields, 'height']) fields.add(new Option(f === 'nu' ? 'nu (variation)' : f, f));
  fields.value = meta.rgb ? 'rgb' : meta.fields.includes('kappa') ? 'kappa' : 'height';
  meta.t.forEach((t, l) => $('level').add(new Option(l + ' (t ' + fmt(t) + ')', l)));
  $('level').value = Math.floor(meta.levels / 2);
  // Every buffer is asked for at once: the server prepares one while another is on its way.
  const positions = getFloats('/api/positions'), values = fieldValues(), region = fetchRegion('');
  state.pos = await positions;
  state.n = state.pos.length / 3;
  mark('positions');
  gl.bindVertexArray(vao);
  upload(buf.pos, state.pos);
  attribute(0, buf.pos, 3, gl.FLOAT, false, 0, 0);
  state.baked = new Float32Array(3 * state.n);
  rebake();
  state.cam.dist = 2.6 * (meta.radius || 1);
  $('file').textContent = meta.file + ': ' + meta.points + ' points' +
    (meta.shown < meta.points ? ' (' + meta.shown + ' shown, every ' + meta.stride + 'th)' : '') + ', ' + meta.levels +
    ' levels; saves go to ' + meta.output;
  $('radius').value = (meta.t[0]).toPrecision(3);
  $('falloff').value = meta.falloff.toPrecision(3);
  mark('setup');
  await colour(values);
  mark('colour');
  await pickRegion('', WHOLE, region);
  mark('region');
  fields.addEventListener('change', () => colour().catch((e) => setStatus(String(e))));
  $('level').addEventListener('change', () => colour().catch((e) => setStatus(String(e))));
  $('psize').addEventListener('change', redraw);
  $('falloff').addEventListener('change', redraw);
  $('whole').addEventListener('click', () => pickRegion('', WHOLE).catch((e) => setStatus(String(e))));
  $('commit').addEventListener('click', () => commit().catch((e) => setStatus(String(e))));
  $('undo').addEventListener('click', () => { state.edits.pop(); rebake(); });
  $('reset').addEventListener('click', () => {
    state.edits = [];
    rebake();
    pickRegion('', WHOLE).catch((e) => setStatus(String(e)));
  });
  $('save').addEventListener('click', () => save().catch((e) => setStatus(String(e))));
  // The frame redraw() asked for, not a second one: drawing 1M points in software GL is dear.
  await new Promise((r) => requestAnimationFrame(() => { if (pending) draw(); r(); }));
  mark('drawn');
  view.loadSeconds = (performance.now() - t0) / 1000;
  view.ready = true;
  setStatus('loaded in ' + view.loadSeconds.toFixed(2) + ' s');
}
view.save = save;
view.commit = commit;
view.pickSphere = (x, y, z, r) => pickSphere([x - state.meta.centre[0], y - state.meta.centre[1], z - state.meta.centre[2]], r);
start().catch((e) => { view.error = String(e); setStatus('error: ' + e); console.error(e); });
