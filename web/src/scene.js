// The 3-D view: airspace, UAV models, trails, interceptions and the interception cone.
// Scene units are kilometres with y up: the simulator's (x east, y north, z up) in
// metres is (x, z, -y) / 1000 here.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { bounds, indexAtOrBefore, uavAt } from './replay_data.js';

const TEAM_COLOUR = { red: 0xe5484d, blue: 0x3e7bfa };
const TRAIL_S = 60;  // seconds of track behind each UAV
const MODEL_KM = 1;   // the model's length before scaling
const MODEL_SCREEN = 0.04;  // drawn length as a fraction of the camera's distance: seen at any zoom

export function toScene(x, y, z) {
  return new THREE.Vector3(x / 1000, z / 1000, -y / 1000);
}

export function fromScene(p) {
  return { x: p.x * 1000, y: -p.z * 1000, z: p.y * 1000 };
}

/// A small aircraft whose nose points along -Z (north at zero heading), wings along X.
function makeAircraft(colour) {
  const group = new THREE.Group();
  const material = new THREE.MeshLambertMaterial({ color: colour });
  const fuselage = new THREE.Mesh(new THREE.ConeGeometry(MODEL_KM * 0.09, MODEL_KM, 12), material);
  fuselage.rotation.x = -Math.PI / 2;  // the cone's tip (+Y) to -Z
  group.add(fuselage);
  const wing = new THREE.Mesh(new THREE.BoxGeometry(MODEL_KM * 0.9, MODEL_KM * 0.02, MODEL_KM * 0.22), material);
  wing.position.z = MODEL_KM * 0.08;
  group.add(wing);
  const fin = new THREE.Mesh(new THREE.BoxGeometry(MODEL_KM * 0.02, MODEL_KM * 0.18, MODEL_KM * 0.12), material);
  fin.position.set(0, MODEL_KM * 0.09, MODEL_KM * 0.4);
  group.add(fin);
  const tail = new THREE.Mesh(new THREE.BoxGeometry(MODEL_KM * 0.35, MODEL_KM * 0.02, MODEL_KM * 0.1), material);
  tail.position.z = MODEL_KM * 0.42;
  group.add(tail);
  group.rotation.order = 'YXZ';  // heading, then pitch, then bank
  return group;
}

/// Heading psi (clockwise from north), pitch gamma, bank phi (right wing down positive).
export function setAttitude(object, psi, gamma, phi) {
  object.rotation.set(gamma, -psi, -phi, 'YXZ');
}

function labelElement() {
  const div = document.createElement('div');
  div.className = 'wm-label';
  return div;
}

export class ReplayScene {
  constructor(container, doc) {
    this.doc = doc;
    this.container = container;
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    this.renderer.setClearColor(0xf4f6f8);
    container.appendChild(this.renderer.domElement);
    this.labelLayer = document.createElement('div');
    this.labelLayer.className = 'wm-labels';
    container.appendChild(this.labelLayer);

    this.scene = new THREE.Scene();
    this.scene.add(new THREE.AmbientLight(0xffffff, 1.4));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(5, 10, 3);
    this.scene.add(sun);

    this.camera = new THREE.PerspectiveCamera(45, 1, 0.05, 500);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.enableDamping = false;
    this.controls.addEventListener('change', () => this.render());

    this.addAirspace();
    this.addUavs();
    this.addEvents();
    this.cone = this.makeCone();
    this.coneUav = -1;
    this.follow = -1;
    this.frameCamera();
    this.resize();
    new ResizeObserver(() => this.resize()).observe(container);
  }

  addAirspace() {
    const b = bounds(this.doc);
    const pad = 2000;
    const km = (v, f) => f(v / 1000) * 1000;
    this.box = {
      xmin: km(b.xmin - pad, Math.floor), xmax: km(b.xmax + pad, Math.ceil),
      ymin: km(b.ymin - pad, Math.floor), ymax: km(b.ymax + pad, Math.ceil),
    };
    const floor = this.doc.airspace.floor_m;
    const ceiling = this.doc.airspace.ceiling_m;
    const w = (this.box.xmax - this.box.xmin) / 1000;
    const d = (this.box.ymax - this.box.ymin) / 1000;
    const centre = toScene((this.box.xmin + this.box.xmax) / 2, (this.box.ymin + this.box.ymax) / 2, floor);
    // the ground grid, one line per km, at the airspace floor
    const grid = new THREE.Group();
    const lines = [];
    for (let x = 0; x <= w; ++x) lines.push(x - w / 2, 0, -d / 2, x - w / 2, 0, d / 2);
    for (let z = 0; z <= d; ++z) lines.push(-w / 2, 0, z - d / 2, w / 2, 0, z - d / 2);
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.Float32BufferAttribute(lines, 3));
    grid.add(new THREE.LineSegments(geometry, new THREE.LineBasicMaterial({ color: 0xc3c9d0 })));
    const ground = new THREE.Mesh(new THREE.PlaneGeometry(w, d),
      new THREE.MeshBasicMaterial({ color: 0xe3e7eb, side: THREE.DoubleSide }));
    ground.rotation.x = -Math.PI / 2;
    ground.position.y = -0.001;
    grid.add(ground);
    grid.position.copy(centre);
    this.scene.add(grid);
    // the ceiling as an outline, and the box's vertical edges
    const h = (ceiling - floor) / 1000;
    const edges = new THREE.LineSegments(new THREE.EdgesGeometry(new THREE.BoxGeometry(w, h, d)),
      new THREE.LineBasicMaterial({ color: 0x9aa4ae }));
    edges.position.set(centre.x, centre.y + h / 2, centre.z);
    this.scene.add(edges);
  }

  addUavs() {
    this.uavs = this.doc.uavs.map((u) => {
      const colour = TEAM_COLOUR[u.team] ?? 0x777777;
      const model = makeAircraft(colour);
      this.scene.add(model);
      const trailGeometry = new THREE.BufferGeometry();
      const maxPoints = this.doc.frames.t.length + 2;
      trailGeometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(maxPoints * 3), 3));
      trailGeometry.setAttribute('color', new THREE.BufferAttribute(new Float32Array(maxPoints * 3), 3));
      const trail = new THREE.Line(trailGeometry, new THREE.LineBasicMaterial({ vertexColors: true }));
      trail.frustumCulled = false;
      this.scene.add(trail);
      const label = labelElement();
      this.labelLayer.appendChild(label);
      return { model, trail, label, colour: new THREE.Color(colour) };
    });
  }

  addEvents() {
    this.eventMarks = [];
    for (const e of this.doc.events) {
      const victim = uavAt(this.doc, e.target, e.t_s);
      const at = toScene(victim.x, victim.y, victim.z);
      const group = new THREE.Group();
      const colour = e.kind === 'interception' ? 0x222222 : 0xff8c00;
      const mark = new THREE.Mesh(new THREE.SphereGeometry(0.12, 12, 8), new THREE.MeshBasicMaterial({ color: colour }));
      mark.position.copy(at);
      group.add(mark);
      if (e.kind === 'interception' && e.by >= 0) {
        const hunter = uavAt(this.doc, e.by, e.t_s);
        const geometry = new THREE.BufferGeometry().setFromPoints([toScene(hunter.x, hunter.y, hunter.z), at]);
        group.add(new THREE.Line(geometry, new THREE.LineBasicMaterial({ color: 0x111111 })));
      }
      group.visible = false;
      this.scene.add(group);
      this.eventMarks.push({ t: e.t_s, group });
    }
  }

  /// The interception zone of one UAV: range_m long, antenna_train_max_deg half-angle.
  makeCone() {
    const range = this.doc.interception.range_m / 1000;
    const radius = range * Math.tan((this.doc.interception.antenna_train_max_deg * Math.PI) / 180);
    const geometry = new THREE.ConeGeometry(radius, range, 24, 1, true);
    geometry.translate(0, -range / 2, 0);  // apex at the origin, opening along -Y
    geometry.rotateX(Math.PI / 2);        // ... now opening along -Z, the nose direction
    const cone = new THREE.Mesh(geometry, new THREE.MeshBasicMaterial({
      color: 0xffb000, transparent: true, opacity: 0.35, side: THREE.DoubleSide, depthWrite: false,
    }));
    cone.rotation.order = 'YXZ';
    cone.visible = false;
    this.scene.add(cone);
    return cone;
  }

  frameCamera() {
    const cx = (this.box.xmin + this.box.xmax) / 2;
    const cy = (this.box.ymin + this.box.ymax) / 2;
    const span = Math.max(this.box.xmax - this.box.xmin, this.box.ymax - this.box.ymin) / 1000;
    const target = toScene(cx, cy, (this.doc.airspace.floor_m + 8000) / 2 + 2000);
    this.controls.target.copy(target);
    this.camera.position.set(target.x + span * 0.3, target.y + span * 0.35, target.z + span * 0.55);
    this.controls.update();
  }

  /// Follows UAV k (-1: the free camera), looking at it from 4 km away along the current view.
  setFollow(k) {
    this.follow = k;
    if (k < 0) return;
    const at = this.uavs[k].model.position;
    const offset = this.camera.position.clone().sub(this.controls.target).setLength(4);
    this.controls.target.copy(at);
    this.camera.position.copy(at).add(offset);
    this.controls.update();
  }

  resize() {
    const w = Math.max(this.container.clientWidth, 50);
    const h = Math.max(this.container.clientHeight, 50);
    this.renderer.setSize(w, h, false);
    this.renderer.domElement.style.width = '100%';
    this.renderer.domElement.style.height = '100%';
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.render();
  }

  /// Puts everything where it is at time t; `labels` are the roles and targets then.
  update(t, labels) {
    const doc = this.doc;
    const times = doc.frames.t;
    let followDelta = null;
    this.uavs.forEach((u, k) => {
      const s = uavAt(doc, k, t);
      u.model.visible = s.alive;
      const p = toScene(s.x, s.y, s.z);
      if (k === this.follow && s.alive) followDelta = p.clone().sub(u.model.position);
      u.model.position.copy(p);
      setAttitude(u.model, s.psi, s.gamma, s.phi);
      // trail: the recorded frames of the last TRAIL_S seconds, fading into the background
      const pos = u.trail.geometry.attributes.position;
      const col = u.trail.geometry.attributes.color;
      let n = 0;
      const start = t - TRAIL_S;
      const pushPoint = (q, age) => {
        pos.setXYZ(n, q.x, q.y, q.z);
        const w = Math.max(0, 1 - age / TRAIL_S);
        const k = Math.sqrt(w);  // fades late: most of the trail keeps its colour
        col.setXYZ(n, 0.957 + (u.colour.r - 0.957) * k, 0.965 + (u.colour.g - 0.965) * k, 0.973 + (u.colour.b - 0.973) * k);
        ++n;
      };
      const f = doc.frames.uav[k];
      let first = indexAtOrBefore(times, start);  // the first frame at or after the trail's start
      if (times[first] < start) ++first;
      for (let i = first; i < times.length && times[i] <= t; ++i) {
        pushPoint(toScene(f.x[i], f.y[i], f.z[i]), t - times[i]);
        if (f.alive[i] !== 1) break;
      }
      if (s.alive) pushPoint(p, 0);
      pos.needsUpdate = true;
      col.needsUpdate = true;
      u.trail.geometry.setDrawRange(0, n);
      const l = labels[k];
      const target = l.target >= 0 ? doc.uavs[l.target].name : '';
      u.label.textContent = doc.uavs[k].name + (l.role ? ` · ${l.role}${target ? ' → ' + target : ''}` : '');
      u.label.dataset.visible = s.alive ? '1' : '0';
      if (k === this.coneUav) {
        this.cone.visible = s.alive;
        this.cone.position.copy(p);
        this.cone.rotation.set(s.gamma, -s.psi, 0, 'YXZ');
      }
    });
    if (this.coneUav < 0) this.cone.visible = false;
    for (const m of this.eventMarks) m.group.visible = t >= m.t;
    if (followDelta) {
      this.camera.position.add(followDelta);
      this.controls.target.add(followDelta);
      this.controls.update();
    }
    this.render();
  }

  render() {
    for (const u of this.uavs) {
      const scale = Math.max(0.05, this.camera.position.distanceTo(u.model.position) * MODEL_SCREEN);
      u.model.scale.setScalar(scale);
    }
    this.renderer.render(this.scene, this.camera);
    this.placeLabels();
  }

  placeLabels() {
    if (!this.uavs) return;
    const w = this.container.clientWidth;
    const h = this.container.clientHeight;
    for (const u of this.uavs) {
      const p = u.model.position.clone().project(this.camera);
      const show = u.label.dataset.visible === '1' && p.z < 1;
      u.label.style.display = show ? 'block' : 'none';
      if (show) u.label.style.transform = `translate(${((p.x + 1) / 2) * w + 8}px, ${((1 - p.y) / 2) * h - 18}px)`;
    }
  }

  /// Where each UAV is drawn, in the simulator's metres (read back from the scene).
  drawn() {
    return this.uavs.map((u, k) => ({
      name: this.doc.uavs[k].name,
      team: this.doc.uavs[k].team,
      visible: u.model.visible,
      ...fromScene(u.model.position),
    }));
  }
}
