// The page's entry: reads the replay data that wingman embedded, builds one viewer
// per replay (a tab each when a report holds several) and exposes window.replay.
import uPlotCss from 'uplot/dist/uPlot.min.css';
import pageCss from './style.css';
import { validateReplay } from './replay_data.js';
import { Viewer } from './viewer.js';

function addStyle(text) {
  const style = document.createElement('style');
  style.textContent = text;
  document.head.appendChild(style);
}

function showError(message) {
  const box = document.createElement('pre');
  box.className = 'wm-error';
  box.textContent = message;
  document.body.appendChild(box);
}

function start() {
  addStyle(uPlotCss);
  addStyle(pageCss);
  const blocks = [...document.querySelectorAll('script.wingman-replay')];
  const docs = blocks.map((b) => validateReplay(JSON.parse(b.textContent)));
  if (docs.length === 0) throw new Error('replay data: the page holds no replay');

  const app = document.createElement('div');
  app.id = 'wingman-viewer';
  document.body.appendChild(app);
  const tabs = document.createElement('div');
  tabs.className = 'wm-tabs';
  if (docs.length > 1) app.appendChild(tabs);
  const viewers = new Map();
  const roots = new Map();
  let active = null;

  const names = new Set(docs.map((d) => d.name));
  if (names.size !== docs.length) throw new Error('replay data: two replays share a name');
  const select = (name) => {
    const k = docs.findIndex((d) => d.name === name);
    if (k < 0) throw new Error(`replay ${name}: expected one of ${docs.map((d) => d.name).join(', ')}`);
    if (active) active.pause();
    for (const [n, r] of roots) r.hidden = n !== name;
    for (const b of tabs.children) b.classList.toggle('wm-active', b.dataset.name === name);
    if (!viewers.has(name)) viewers.set(name, new Viewer(roots.get(name), docs[k]));
    active = viewers.get(name);
    active.resize();
    return active;
  };

  for (const d of docs) {
    const root = document.createElement('div');
    root.className = 'wm-viewer';
    root.hidden = true;
    app.appendChild(root);
    roots.set(d.name, root);
    const b = document.createElement('button');
    b.type = 'button';
    b.textContent = d.title;
    b.dataset.name = d.name;
    b.addEventListener('click', () => select(d.name));
    tabs.appendChild(b);
  }
  select(docs[0].name);
  document.addEventListener('keydown', (ev) => active && active.key(ev));
  window.addEventListener('resize', () => active && active.resize());

  // the hook for tests and users: everything acts on the replay shown
  window.replay = {
    names: docs.map((d) => d.name),
    select: (name) => {
      select(name);
      return window.replay.state();
    },
    seek: (t) => {
      active.seek(t);
      return active.state();
    },
    play: () => active.play(),
    pause: () => active.pause(),
    setSpeed: (s) => active.setSpeed(s),
    showCone: (k) => active.showCone(k),
    follow: (k) => {
      active.followSelect.value = String(k);
      active.followSelect.dispatchEvent(new Event('change'));
    },
    state: () => ({ name: active.doc.name, ...active.state() }),
    data: () => active.doc,
    firstFrameMs: null,  // from navigation to the first frame the browser presented
  };
  // the scene has been drawn; the next animation frame comes after it was presented
  requestAnimationFrame(() => {
    window.replay.firstFrameMs = performance.now();
    document.documentElement.dataset.replayReady = '1';
  });
}

// the page's script sits at the end of <body>: start once the document is parsed,
// and show whatever goes wrong (bad data, no WebGL) on the page instead of a blank one
function startShowingErrors() {
  try {
    start();
  } catch (e) {
    showError(String(e && e.message ? e.message : e));
    throw e;
  }
}
if (document.readyState === 'loading') document.addEventListener('DOMContentLoaded', startShowingErrors);
else startShowingErrors();
