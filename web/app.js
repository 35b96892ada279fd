// The vfit fitting page: sliders → POST /api/fit → the body and the garment in each size, with the
// fit map as vertex colours, the per-region table and the recommended size.
import * as THREE from "three";
import { OrbitControls } from "three/addons/controls/OrbitControls.js";

const $ = (id) => document.getElementById(id);
const state = { garment: null, topology: {}, meshes: {}, last: null, inFlight: false, pending: false, responses: 0 };
window.vfitState = state;  // for the browser test

// A vfit binary packet: u32 header length, JSON header, then typed arrays listed in header.buffers.
function unpack(buf) {
  const n = new DataView(buf).getUint32(0, true);
  const head = JSON.parse(new TextDecoder().decode(new Uint8Array(buf, 4, n)).trim());
  const arrays = {};
  for (const b of head.buffers) arrays[b.name] = b.type === "f32" ? new Float32Array(buf, b.offset, b.count) : new Uint32Array(buf, b.offset, b.count);
  return { head, arrays };
}

// The colour map of vfit's renders: blue → cyan → yellow → red over [0, vmax].
function colours(values, vmax) {
  const c = new Float32Array(values.length * 3);
  for (let i = 0; i < values.length; ++i) {
    const t = Math.min(Math.max(vmax > 0 ? values[i] / vmax : 0, 0), 1);
    c[3 * i] = Math.min(Math.max(2 * t - 0.5, 0), 1);
    c[3 * i + 1] = Math.min(Math.max(1.5 - Math.abs(2 * t - 1) * 1.5, 0), 1);
    c[3 * i + 2] = Math.min(Math.max(1.5 - 2 * t, 0), 1);
  }
  return c;
}

const renderer = new THREE.WebGLRenderer({ canvas: $("canvas"), antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0xffffff);
const camera = new THREE.PerspectiveCamera(30, 1, 0.05, 20);
camera.position.set(0.6, 1.2, 3.2);
const controls = new OrbitControls(camera, renderer.domElement);
controls.target.set(0, 1.0, 0);
controls.update();
scene.add(new THREE.HemisphereLight(0xffffff, 0x888888, 1.6));
const sun = new THREE.DirectionalLight(0xffffff, 1.4);
sun.position.set(1, 2, 3);
scene.add(sun);
const bodyMesh = new THREE.Mesh(new THREE.BufferGeometry(), new THREE.MeshStandardMaterial({ color: 0xdebeaa, roughness: 0.8 }));
const garmentMesh = new THREE.Mesh(new THREE.BufferGeometry(),
  new THREE.MeshStandardMaterial({ vertexColors: true, roughness: 0.9, side: THREE.DoubleSide }));
scene.add(bodyMesh, garmentMesh);

function resize() {
  const v = $("view");
  renderer.setSize(v.clientWidth, v.clientHeight, false);
  camera.aspect = v.clientWidth / v.clientHeight;
  camera.updateProjectionMatrix();
}
// Drawn on demand (a change of view or of a mesh), not in a loop: no frames while nothing moves.
function draw() { renderer.render(scene, camera); }
controls.addEventListener("change", draw);
window.addEventListener("resize", () => { resize(); draw(); });

function setGeometry(mesh, positions, faces, cols) {
  const g = new THREE.BufferGeometry();
  g.setAttribute("position", new THREE.BufferAttribute(positions, 3));
  g.setIndex(new THREE.BufferAttribute(faces, 1));
  if (cols) g.setAttribute("color", new THREE.BufferAttribute(cols, 3));
  g.computeVertexNormals();
  mesh.geometry.dispose();
  mesh.geometry = g;
}

function showSize() {
  const r = state.lastFull || state.last;
  if (!r) return;
  const size = $("size").value;
  const topo = state.topology[state.garment];
  const m = r.head.maps[size];
  setGeometry(garmentMesh, r.arrays[size + ".positions"], topo.arrays[size + ".faces"], colours(r.arrays[size + ".values"], m.vmax));
  $("bartop").textContent = m.vmax.toFixed(1);
  $("barunit").textContent = r.head.map + " " + m.unit;
}

function showReport(report) {
  $("recommended").innerHTML = "Recommended size: <b id='recommended-size'>" + report.recommended_size + "</b>";
  $("reason").textContent = report.reason + (report.size_chart_size ? " (size chart: " + report.size_chart_size + ")" : "");
  const regions = ["bust", "waist", "hips", "shoulders", "upper_arms", "hem"];
  let html = "<tr><th>region</th>" + report.sizes.map((s) => "<th>" + s.size + "</th>").join("") + "</tr>";
  for (const reg of regions) {
    if (!report.sizes.some((s) => s.regions[reg])) continue;
    html += "<tr><td>" + reg.replace("_", " ") + "</td>";
    for (const s of report.sizes) {
      const x = s.regions[reg];
      html += x ? "<td class='" + x.label.replace(" ", "-") + "' title='" + x.why + "'>" + x.label + "<br>" + x.ease_mean_mm.toFixed(0) +
                  " mm, " + x.girth_stretch_pct.toFixed(1) + " %</td>" : "<td>—</td>";
    }
    html += "</tr>";
  }
  $("table").innerHTML = html;
}

async function loadTopology(garment) {
  if (state.topology[garment]) return;
  const res = await fetch("/api/topology?garment=" + garment);
  state.topology[garment] = unpack(await res.arrayBuffer());
}

// While a slider moves, only the size on screen is asked for (one rule: the new drape at once);
// 200 ms after the last move, every size (the table and the recommended size).
let fullTimer = null;
function onSlider() {
  update(false);
  clearTimeout(fullTimer);
  fullTimer = setTimeout(() => update(true), 200);
}

async function update(full = true) {
  if (state.inFlight) { state.pending = state.pending || full || "one"; return; }
  state.inFlight = true;
  const t0 = performance.now();
  const req = { garment: $("garment").value, map: $("map").value };
  const shown = $("size").value;
  if (!full && shown && state.garment === req.garment) req.sizes = [shown];
  for (const k of ["height", "bust", "waist", "hips"]) { req[k] = parseFloat($(k).value); $(k + "-v").textContent = req[k].toFixed(1); }
  try {
    await loadTopology(req.garment);
    const res = await fetch("/api/fit", { method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(req) });
    if (!res.ok) throw new Error((await res.json()).error);
    const r = unpack(await res.arrayBuffer());
    state.garment = req.garment;
    state.last = r;
    if (!req.sizes) state.lastFull = r;
    const bodyTopo = state.topology[req.garment].arrays["body.faces"];
    setGeometry(bodyMesh, r.arrays["body.positions"], bodyTopo, null);
    const sizes = r.head.report.sizes.map((s) => s.size);
    if (!req.sizes && [...$("size").options].map((o) => o.value).join() !== sizes.join()) {
      $("size").innerHTML = sizes.map((s) => "<option>" + s + "</option>").join("");
      $("size").value = r.head.report.recommended_size;
    }
    if (req.sizes) {
      state.partial = r;  // the shown size only: keep the last full report for the table
      showPartial(r, req.sizes[0]);
    } else {
      showSize();
      showReport(r.head.report);
      state.fullResponses = (state.fullResponses || 0) + 1;
    }
    draw();
    await new Promise((ok) => requestAnimationFrame(ok));  // composited
    const total = performance.now() - t0;
    state.responses += 1;
    state.lastRoundTripMs = total;
    $("status").textContent = "server " + r.head.server_ms.total.toFixed(1) + " ms, on screen " + total.toFixed(0) +
      " ms after the change; the body meets the measurements within " + r.head.body.error_p95_cm.toFixed(1) + " cm (p95)";
    $("error").textContent = "";
  } catch (e) {
    $("error").textContent = String(e.message || e);
  }
  state.inFlight = false;
  if (state.pending) { const full = state.pending === true; state.pending = false; update(full); }
}

function showPartial(r, size) {
  const topo = state.topology[state.garment];
  const m = r.head.maps[size];
  setGeometry(garmentMesh, r.arrays[size + ".positions"], topo.arrays[size + ".faces"], colours(r.arrays[size + ".values"], m.vmax));
}

async function main() {
  resize();
  const g = await (await fetch("/api/garments")).json();
  $("garment").innerHTML = Object.keys(g.garments).map((n) => "<option>" + n + "</option>").join("");
  for (const k of ["height", "bust", "waist", "hips"]) $(k).addEventListener("input", onSlider);
  $("garment").addEventListener("change", () => { $("size").innerHTML = ""; update(true); });
  $("map").addEventListener("change", () => update(true));
  $("size").addEventListener("change", () => { showSize(); draw(); });
  await update(true);
}
main();
