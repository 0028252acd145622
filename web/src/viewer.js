// One replay's viewer: the scene, the panels, the controls, and the clock that drives them.
import { ReplayScene } from './scene.js';
import { Panels } from './panels.js';
import { describeEvents, labelsAt } from './replay_data.js';

export const SPEEDS = [0.25, 0.5, 1, 2, 4, 8, 16];

function element(tag, className, parent, text) {
  const e = document.createElement(tag);
  if (className) e.className = className;
  if (text !== undefined) e.textContent = text;
  if (parent) parent.appendChild(e);
  return e;
}

function formatTime(t) {
  return `${t.toFixed(1)} s`;
}

export class Viewer {
  constructor(root, doc) {
    this.doc = doc;
    this.root = root;
    this.time = 0;
    this.duration = doc.duration_s;
    this.speed = 1;
    this.playing = false;
    this.events = describeEvents(doc);
    this.build();
    this.scene = new ReplayScene(this.sceneBox, doc);
    this.panels = new Panels(this.side, doc, (t) => this.seek(t));
    this.seek(0);
  }

  build() {
    const doc = this.doc;
    const head = element('div', 'wm-head', this.root);
    element('span', 'wm-title', head, doc.title);
    element('span', `wm-outcome wm-${doc.outcome}`, head, `${doc.outcome} after ${formatTime(doc.duration_s)}`);

    const main = element('div', 'wm-main', this.root);
    this.sceneBox = element('div', 'wm-scene', main);
    this.side = element('div', 'wm-side', main);

    const bar = element('div', 'wm-controls', this.root);
    this.playButton = element('button', 'wm-play', bar, 'play');
    this.playButton.type = 'button';
    this.playButton.addEventListener('click', () => (this.playing ? this.pause() : this.play()));
    element('label', '', bar, 'speed');
    this.speedSelect = element('select', 'wm-speed', bar);
    for (const s of SPEEDS) {
      const o = element('option', '', this.speedSelect, `${s}×`);
      o.value = String(s);
    }
    this.speedSelect.value = '1';
    this.speedSelect.addEventListener('change', () => this.setSpeed(Number(this.speedSelect.value)));

    const timeline = element('div', 'wm-timeline', bar);
    this.slider = element('input', 'wm-slider', timeline);
    this.slider.type = 'range';
    this.slider.min = '0';
    this.slider.max = String(this.duration);
    this.slider.step = '0.1';
    this.slider.addEventListener('input', () => this.seek(Number(this.slider.value)));
    const ticks = element('div', 'wm-ticks', timeline);
    for (const e of this.events) {
      const tick = element('span', `wm-tick wm-${e.kind}`, ticks);
      tick.style.left = `${(100 * e.t_s) / Math.max(this.duration, 1e-9)}%`;
      tick.title = `${formatTime(e.t_s)}: ${e.text}`;
    }
    this.clock = element('span', 'wm-clock', bar, formatTime(0));

    element('label', '', bar, 'follow');
    this.followSelect = element('select', 'wm-follow', bar);
    element('option', '', this.followSelect, 'free camera').value = '-1';
    doc.uavs.forEach((u, k) => (element('option', '', this.followSelect, u.name).value = String(k)));
    this.followSelect.addEventListener('change', () => {
      this.scene.setFollow(Number(this.followSelect.value));
      this.scene.update(this.time, labelsAt(this.doc, this.time));
    });
    element('label', '', bar, 'cone');
    this.coneSelect = element('select', 'wm-cone', bar);
    element('option', '', this.coneSelect, 'none').value = '-1';
    doc.uavs.forEach((u, k) => (element('option', '', this.coneSelect, u.name).value = String(k)));
    this.coneSelect.addEventListener('change', () => this.showCone(Number(this.coneSelect.value)));

    const list = element('ol', 'wm-events', this.root);
    if (this.events.length === 0) element('li', 'wm-none', list, 'no removals');
    this.events.forEach((e, i) => {
      const item = element('li', '', list);
      const b = element('button', `wm-event wm-${e.kind}`, item, `${formatTime(e.t_s)} ${e.text}`);
      b.type = 'button';
      b.dataset.index = String(i);
      b.addEventListener('click', () => {
        this.pause();
        this.seek(e.t_s);
      });
    });
  }

  showCone(k) {
    this.coneSelect.value = String(k);
    this.scene.coneUav = k;
    this.scene.update(this.time, labelsAt(this.doc, this.time));
  }

  seek(t) {
    const clamped = Math.min(Math.max(Number(t) || 0, 0), this.duration);
    this.time = clamped;
    this.slider.value = String(clamped);
    this.clock.textContent = `${formatTime(clamped)} / ${formatTime(this.duration)}`;
    this.scene.update(clamped, labelsAt(this.doc, clamped));
    this.panels.setTime(clamped);
  }

  play() {
    if (this.playing) return;
    if (this.time >= this.duration) this.seek(0);
    this.playing = true;
    this.playButton.textContent = 'pause';
    let last = null;  // the first frame's timestamp: rAF times, never mixed with performance.now()
    const tick = (now) => {
      if (!this.playing) return;
      if (last !== null) this.seek(this.time + ((now - last) / 1000) * this.speed);
      last = now;
      if (this.time >= this.duration) this.pause();
      else this.frame = requestAnimationFrame(tick);
    };
    this.frame = requestAnimationFrame(tick);
  }

  pause() {
    this.playing = false;
    if (this.frame !== undefined) cancelAnimationFrame(this.frame);
    this.frame = undefined;
    this.playButton.textContent = 'play';
  }

  setSpeed(s) {
    if (!SPEEDS.includes(s)) throw new Error(`speed ${s}: expected one of ${SPEEDS.join(', ')}`);
    this.speed = s;
    this.speedSelect.value = String(s);
  }

  /// Keyboard: space plays and pauses, left/right step 1 s (10 s with shift), up/down change the speed.
  key(ev) {
    if (ev.target && ev.target.tagName === 'SELECT') return;
    const step = ev.shiftKey ? 10 : 1;
    const i = SPEEDS.indexOf(this.speed);
    if (ev.key === ' ') this.playing ? this.pause() : this.play();
    else if (ev.key === 'ArrowRight') this.seek(this.time + step);
    else if (ev.key === 'ArrowLeft') this.seek(this.time - step);
    else if (ev.key === 'ArrowUp') this.setSpeed(SPEEDS[Math.min(i + 1, SPEEDS.length - 1)]);
    else if (ev.key === 'ArrowDown') this.setSpeed(SPEEDS[Math.max(i - 1, 0)]);
    else return;
    ev.preventDefault();
  }

  state() {
    const labels = labelsAt(this.doc, this.time);
    return {
      time: this.time,
      duration: this.duration,
      playing: this.playing,
      speed: this.speed,
      cone: this.scene.coneUav,
      coneVisible: this.scene.cone.visible,
      follow: this.scene.follow,
      uavs: this.scene.drawn().map((u, k) => ({ ...u, role: labels[k].role, target: labels[k].target })),
    };
  }

  resize() {
    this.panels.resize();
  }
}
