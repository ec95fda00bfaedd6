// npgc view: replays a body run (npgdsl) with three.js. The data block holds, per frame,
// the trunk's pose in the world and each leg's joint and toe positions in the trunk's
// frame (computed by npgdsl.body.kinematics.stick_points); this file only draws them.
// World frame as in the simulation: x forward, y left, z up, the ground at z = 0.
import * as THREE from "three";
import { OrbitControls } from "three/addons/controls/OrbitControls.js";

const D = JSON.parse(document.getElementById("npgc-data").textContent);
const N = D.t.length;
const T0 = D.t[0], T1 = D.t[N - 1];
const CONTACT = 0xe4572e, AIR = 0x555555;
const $ = (id) => document.getElementById(id);

// ---------------------------------------------------------------- scene
const host = $("view");
let renderer;
try {
  renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
} catch (e) {
  host.textContent = `This page needs WebGL, which this browser did not provide (${e.message}).`;
  throw e;
}
renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
renderer.shadowMap.enabled = true;
host.prepend(renderer.domElement);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0xdfe7ee);
scene.fog = new THREE.Fog(0xdfe7ee, 2.5, 9);  // fades the far ground
const camera = new THREE.PerspectiveCamera(40, 1, 0.01, 50);
camera.up.set(0, 0, 1);
camera.position.set(0.18, -0.8, 0.34);
const controls = new OrbitControls(camera, renderer.domElement);
controls.target.set(0, 0, 0.12);
controls.update();

scene.add(new THREE.HemisphereLight(0xffffff, 0x8a8a80, 1.6));
const sun = new THREE.DirectionalLight(0xffffff, 1.8);
sun.castShadow = true;
sun.shadow.mapSize.set(1024, 1024);
sun.shadow.bias = -0.0005;
Object.assign(sun.shadow.camera, { left: -0.6, right: 0.6, top: 0.6, bottom: -0.6, near: 0.1, far: 4 });
scene.add(sun, sun.target);

// the ground: its top at z = 0, 10 cm checkers so that forward motion shows; slightly
// see-through, since only the feet collide and a fallen trunk may sink below it
const [gx, gy] = D.ground.size;
const tile = document.createElement("canvas");
tile.width = tile.height = 64;
const g2 = tile.getContext("2d");
g2.fillStyle = "#cfcab9"; g2.fillRect(0, 0, 64, 64);
g2.fillStyle = "#bdb7a4"; g2.fillRect(0, 0, 32, 32); g2.fillRect(32, 32, 32, 32);
const checker = new THREE.CanvasTexture(tile);
checker.wrapS = checker.wrapT = THREE.RepeatWrapping;
checker.repeat.set(gx / 0.2, gy / 0.2);
checker.anisotropy = renderer.capabilities.getMaxAnisotropy();
checker.colorSpace = THREE.SRGBColorSpace;
const ground = new THREE.Mesh(new THREE.PlaneGeometry(gx, gy),
  new THREE.MeshStandardMaterial({ map: checker, roughness: 1, transparent: true, opacity: 0.85 }));
ground.receiveShadow = true;
scene.add(ground);

// the trunk: a box as in the body file, centred on the trunk's frame
const trunk = new THREE.Group();
scene.add(trunk);
const [sx, sy, sz] = D.trunk.size;
const fur = new THREE.MeshStandardMaterial({ color: 0xb98a52, roughness: 0.8 });
const box = new THREE.Mesh(new THREE.BoxGeometry(sx, sy, sz), fur);
box.castShadow = true;
trunk.add(box);
const front = new THREE.Mesh(new THREE.BoxGeometry(0.004, sy * 0.96, sz * 0.96),
  new THREE.MeshStandardMaterial({ color: 0x7a5530 }));  // the front face, so that "forward" reads
front.position.x = sx / 2;
trunk.add(front);

// the legs: a capsule per segment between consecutive points, a paw at the toe
const Y = new THREE.Vector3(0, 1, 0);
const legs = D.legs.map((L, li) => {
  const segMat = new THREE.MeshStandardMaterial({ color: li % 2 ? 0xa07443 : 0xc79a62, roughness: 0.7 });
  const segs = L.length.map((len, k) => {
    const m = new THREE.Mesh(new THREE.CapsuleGeometry(L.radius[k], len, 4, 10), segMat);
    m.castShadow = true;
    trunk.add(m);
    return m;
  });
  const pr = L.radius[L.radius.length - 1] * 1.7;
  const paw = new THREE.Mesh(new THREE.SphereGeometry(pr, 16, 12),
    new THREE.MeshStandardMaterial({ color: AIR, roughness: 0.5 }));
  paw.castShadow = true;
  trunk.add(paw);
  const mark = new THREE.Mesh(new THREE.RingGeometry(pr * 1.3, pr * 2.4, 24),
    new THREE.MeshBasicMaterial({ color: CONTACT, side: THREE.DoubleSide, transparent: true, opacity: 0.85 }));
  mark.position.z = 0.001;
  scene.add(mark);
  return { L, segs, paw, mark };
});

// the support of a half body: a post up to the slider, the pivot on the trunk's axis
let post = null, slider = null;
if (D.support) {
  const h = D.support.height;
  const metal = new THREE.MeshStandardMaterial({ color: 0x6d7b88, metalness: 0.3, roughness: 0.5 });
  post = new THREE.Mesh(new THREE.CylinderGeometry(0.006, 0.006, h, 12), metal);
  post.rotation.x = Math.PI / 2;
  post.position.z = h / 2;
  slider = new THREE.Mesh(new THREE.BoxGeometry(0.03, sy * 1.4, 0.012), metal);
  slider.position.z = h + 0.006 + sz / 2;
  post.castShadow = slider.castShadow = true;
  scene.add(post, slider);
}

// ---------------------------------------------------------------- posing
const a = new THREE.Vector3(), b = new THREE.Vector3(), w = new THREE.Vector3();
const P = D.trunk.pose;
let cur = -1;

function pose(i) {
  trunk.position.set(P.x[i], P.y[i], P.z[i]);
  trunk.quaternion.set(P.qx[i], P.qy[i], P.qz[i], P.qw[i]).normalize();
  trunk.updateMatrixWorld(true);
  for (const { L, segs, paw, mark } of legs) {
    // a point's y: fixed for a sagittal leg, frame by frame for a 3D one (abduction joints)
    const y = (k) => (Array.isArray(L.y[k]) ? L.y[k][i] : L.y[k]);
    segs.forEach((m, k) => {
      a.set(L.x[k][i], y(k), L.z[k][i]);
      b.set(L.x[k + 1][i], y(k + 1), L.z[k + 1][i]);
      m.position.addVectors(a, b).multiplyScalar(0.5);
      m.quaternion.setFromUnitVectors(Y, b.sub(a).normalize());
    });
    const e = L.points.length - 1;
    paw.position.set(L.x[e][i], y(e), L.z[e][i]);
    const on = L.contact ? L.contact[i] === 1 : false;
    paw.material.color.setHex(on ? CONTACT : AIR);
    w.copy(paw.position);
    trunk.localToWorld(w);
    mark.visible = on;
    mark.position.x = w.x;
    mark.position.y = w.y;
  }
  if (post) {
    const x = D.support.x ? D.support.x[i] : P.x[i];
    post.position.x = slider.position.x = x;
  }
}

function follow(i) {
  if (!$("follow").checked) return;
  const dx = P.x[i] - controls.target.x, dy = P.y[i] - controls.target.y;
  controls.target.x += dx; controls.target.y += dy;
  camera.position.x += dx; camera.position.y += dy;
  controls.update();
}

function render() {
  sun.position.set(controls.target.x + 0.6, controls.target.y - 0.4, 1.5);
  sun.target.position.copy(controls.target);
  renderer.render(scene, camera);
}

// ---------------------------------------------------------------- trace panel (SVG)
const NS = "http://www.w3.org/2000/svg";
const svg = $("traces");
const ROW = 26, LABEL = 170, VALW = 64;
const COLORS = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf", "#8c564b", "#e377c2"];
let cursor = null, valueTexts = [], plotX0 = LABEL, plotW = 100;

function el(tag, attrs, parent) {
  const e = document.createElementNS(NS, tag);
  for (const k in attrs) e.setAttribute(k, attrs[k]);
  if (parent) parent.appendChild(e);
  return e;
}

function xOf(t) { return plotX0 + (T1 > T0 ? (t - T0) / (T1 - T0) : 0) * plotW; }

function layoutPanel() {
  const W = Math.max(svg.parentElement.clientWidth, LABEL + VALW + 50);
  plotX0 = LABEL; plotW = W - LABEL - VALW;
  const H = Math.max(1, D.signals.length) * ROW + 18;
  svg.setAttribute("width", W); svg.setAttribute("height", H);
  svg.setAttribute("viewBox", `0 0 ${W} ${H}`);
  svg.replaceChildren();
  valueTexts = [];
  D.signals.forEach((s, r) => {
    const y0 = r * ROW;
    el("rect", { class: "row" + (r % 2 ? " odd" : ""), x: 0, y: y0, width: W, height: ROW }, svg);
    el("text", { x: 6, y: y0 + ROW / 2 + 4 }, svg).textContent = s.name;
    const span = s.max - s.min || 1;
    const pts = [];
    for (let i = 0; i < N; i++) {
      const v = s.v[i];
      if (v === null) continue;
      pts.push(`${xOf(D.t[i]).toFixed(1)},${(y0 + ROW - 3 - (v - s.min) / span * (ROW - 6)).toFixed(1)}`);
    }
    el("polyline", { points: pts.join(" "), stroke: COLORS[r % COLORS.length] }, svg);
    valueTexts.push(el("text", { class: "val", x: W - VALW + 4, y: y0 + ROW / 2 + 4 }, svg));
  });
  const yb = D.signals.length * ROW;
  for (let k = 0; k <= 4; k++) {  // a time axis
    const t = T0 + (T1 - T0) * k / 4;
    el("text", { x: xOf(t) - (k === 4 ? 30 : k === 0 ? 0 : 15), y: yb + 13 }, svg).textContent = t.toFixed(2) + " s";
  }
  cursor = el("line", { id: "cursor", x1: 0, x2: 0, y1: 0, y2: yb, stroke: "#000", "stroke-width": 1.5 }, svg);
  if (cur >= 0) moveCursor(cur);
}

function moveCursor(i) {
  const x = xOf(D.t[i]).toFixed(2);
  cursor.setAttribute("x1", x); cursor.setAttribute("x2", x);
  D.signals.forEach((s, r) => {
    const v = s.v[i];
    valueTexts[r].textContent = v === null ? "—" : Math.abs(v) >= 100 ? v.toFixed(0) : v.toPrecision(3);
  });
}

svg.addEventListener("pointerdown", (ev) => {  // click or drag on the panel to seek
  const seek = (e) => {
    const r = svg.getBoundingClientRect();
    const t = T0 + (e.clientX - r.left - plotX0) / plotW * (T1 - T0);
    setFrame(frameAt(t));
  };
  seek(ev);
  const up = () => { svg.removeEventListener("pointermove", seek); window.removeEventListener("pointerup", up); };
  svg.addEventListener("pointermove", seek);
  window.addEventListener("pointerup", up);
});

// ---------------------------------------------------------------- time and controls
const range = $("slider");
range.max = String(N - 1);
// the clock: while playing, simulated time = anchor + wall time since the anchor x speed, so a
// slow renderer drops frames but keeps time; every change (play, seek, speed) re-anchors it
let playing = false, simT = T0, anchorWall = 0, anchorSim = T0, lastRun = null;
const speed = () => Number($("speed").value);

function clock(now) {
  if (!playing) return simT;
  let t = anchorSim + (now - anchorWall) / 1000 * speed();
  if (t > T1 && T1 > T0) {  // loop
    t = T0 + ((t - T0) % (T1 - T0));
    anchorSim = t; anchorWall = now;
  }
  return t;
}

function anchor(now) { anchorWall = now; anchorSim = simT; }

function frameAt(t) {
  if (t <= T0) return 0;
  if (t >= T1) return N - 1;
  let lo = 0, hi = N - 1;
  while (hi - lo > 1) { const m = (lo + hi) >> 1; if (D.t[m] <= t) lo = m; else hi = m; }
  return lo;
}

function setFrame(i, fromPlay) {
  i = Math.max(0, Math.min(N - 1, i | 0));
  cur = i;
  if (!fromPlay) { simT = D.t[i]; anchor(performance.now()); }
  range.value = String(i);
  $("time").textContent = `t = ${D.t[i].toFixed(3)} s`;
  pose(i);
  follow(i);
  moveCursor(i);
  render();
}

function setPlaying(p) {
  const now = performance.now();
  if (p === playing) return;
  if (p) {
    if (cur >= N - 1) setFrame(0);
    playing = true;
    anchor(now);
    lastRun = { startWall: now, startSim: simT, speed: speed() };
  } else {
    simT = clock(now);
    playing = false;
    lastRun = { ...lastRun, wall: (now - lastRun.startWall) / 1000, sim: simT - lastRun.startSim };
    setFrame(frameAt(simT), true);  // show where the clock stopped
  }
  $("play").innerHTML = p ? "&#10074;&#10074; pause" : "&#9654; play";
}

range.addEventListener("input", () => setFrame(Number(range.value)));
$("play").addEventListener("click", () => setPlaying(!playing));
$("speed").addEventListener("change", () => {
  const now = performance.now();
  simT = clock(now);
  anchor(now);
  if (lastRun && playing) lastRun = { startWall: now, startSim: simT, speed: speed() };
});
$("follow").addEventListener("change", () => setFrame(cur));
window.addEventListener("keydown", (e) => {
  if (e.code === "Space" && e.target.tagName !== "SELECT") { e.preventDefault(); setPlaying(!playing); }
});
controls.addEventListener("change", () => { if (cur >= 0) render(); });

function tick(now) {
  if (playing) {
    simT = clock(now);
    const i = frameAt(simT);
    if (i !== cur) setFrame(i, true);
  }
  requestAnimationFrame(tick);
}

function resize() {
  const r = host.getBoundingClientRect();
  renderer.setSize(Math.max(1, r.width), Math.max(1, r.height), false);
  camera.aspect = Math.max(1, r.width) / Math.max(1, r.height);
  camera.updateProjectionMatrix();
  layoutPanel();
  if (cur >= 0) render();
}

$("title").textContent = `${D.title}  (${T0.toFixed(2)}–${T1.toFixed(2)} s${D.status !== "ok" ? ", " + D.status : ""})`;
new ResizeObserver(resize).observe(host);
resize();
const m = /(?:^#|&)t=([0-9.eE+-]+)/.exec(location.hash);
setFrame(m ? frameAt(Number(m[1])) : 0);
if (/(?:^#|&)play\b/.test(location.hash)) setPlaying(true);
requestAnimationFrame(tick);

// for tests and scripts: the page's state
window.npgcView = {
  frames: N, times: D.t, signals: D.signals.map((s) => s.name),
  setFrame, frame: () => cur, play: setPlaying, playing: () => playing,
  lastRun: () => lastRun,  // the last play: wall s, simulated s, speed
};
document.body.dataset.ready = "1";
