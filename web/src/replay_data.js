// The episode data that wingman writes into a page, and what it says at any time t.
// Pure functions (no DOM, no three.js): the node unit tests import this module directly.

export const FORMAT = 'wingman-replay';
export const VERSION = 1;

/// Checks the embedded document's shape once, so that everything after can trust it.
/// Throws an Error naming the first thing that is wrong.
export function validateReplay(doc) {
  const fail = (what) => {
    throw new Error(`replay data: ${what}`);
  };
  if (!doc || typeof doc !== 'object') fail('expected a JSON object');
  if (doc.format !== FORMAT) fail(`format is ${JSON.stringify(doc.format)}, expected "${FORMAT}"`);
  if (doc.version !== VERSION) fail(`version ${doc.version}, expected ${VERSION}`);
  if (!Array.isArray(doc.uavs) || doc.uavs.length === 0) fail('no UAVs');
  const t = doc.frames?.t;
  if (!Array.isArray(t) || t.length === 0) fail('no frames');
  for (let i = 1; i < t.length; ++i) if (!(t[i] >= t[i - 1])) fail(`frame times not in order at frame ${i}`);
  if (!Array.isArray(doc.frames.uav) || doc.frames.uav.length !== doc.uavs.length) fail('frames.uav does not match uavs');
  for (const [k, u] of doc.frames.uav.entries()) {
    for (const key of ['x', 'y', 'z', 'v', 'gamma', 'psi', 'phi', 'alive'])
      if (!Array.isArray(u[key]) || u[key].length !== t.length) fail(`frames.uav[${k}].${key} does not have ${t.length} values`);
  }
  const d = doc.decisions;
  if (!d || !Array.isArray(d.t) || !Array.isArray(d.target) || !Array.isArray(d.role) ||
      d.target.length !== d.t.length || d.role.length !== d.t.length)
    fail('decisions must have t, target and role of one length');
  const s = doc.series;
  if (!s || !Array.isArray(s.names) || !Array.isArray(s.t) || !Array.isArray(s.values) || s.values.length !== s.t.length)
    fail('series must have names, t and values of one length');
  if (!Array.isArray(doc.events)) fail('no events list');
  return doc;
}

/// Index of the last element of the sorted array `times` that is <= t (0 before the first).
export function indexAtOrBefore(times, t) {
  let lo = 0;
  let hi = times.length - 1;
  if (t >= times[hi]) return hi;
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if (times[mid] <= t) lo = mid;
    else hi = mid - 1;
  }
  return lo;
}

function lerpAngle(a, b, w) {
  let d = b - a;
  while (d > Math.PI) d -= 2 * Math.PI;
  while (d < -Math.PI) d += 2 * Math.PI;
  return a + w * d;
}

/// UAV k at time t: position and attitude linearly interpolated between the
/// recorded frames around t (exact at a frame's time), and whether it is still
/// in the air (a removed UAV is gone from the frame of its removal on).
export function uavAt(doc, k, t) {
  const times = doc.frames.t;
  const u = doc.frames.uav[k];
  const i = indexAtOrBefore(times, t);
  const j = Math.min(i + 1, times.length - 1);
  const span = times[j] - times[i];
  const w = span > 0 ? Math.min(Math.max((t - times[i]) / span, 0), 1) : 0;
  const mix = (key) => u[key][i] + w * (u[key][j] - u[key][i]);
  return {
    x: mix('x'),
    y: mix('y'),
    z: mix('z'),
    v: mix('v'),
    gamma: mix('gamma'),
    psi: lerpAngle(u.psi[i], u.psi[j], w),
    phi: u.phi[i],  // bank is a held control: it changes at decisions
    alive: u.alive[i] === 1,
  };
}

/// The role and target each UAV flew with at time t (the latest decision at or before t).
export function labelsAt(doc, t) {
  const d = doc.decisions;
  if (d.t.length === 0 || t < d.t[0]) return doc.uavs.map(() => ({ role: null, target: -1 }));
  const i = indexAtOrBefore(d.t, t);
  return doc.uavs.map((_, k) => ({ role: d.role[i][k] ?? null, target: d.target[i][k] ?? -1 }));
}

/// Every event with the names a reader wants, in time order.
export function describeEvents(doc) {
  const name = (id) => (id >= 0 && id < doc.uavs.length ? doc.uavs[id].name : '');
  return doc.events.map((e) => {
    let text;
    if (e.kind === 'interception') text = `${name(e.target)} intercepted by ${name(e.by)}`;
    else if (e.kind === 'collision') text = `${name(e.target)} collided with ${name(e.by)}`;
    else text = `${name(e.target)} left the airspace`;
    return { ...e, text };
  });
}

/// The panels' curves, sampled at the decision instants: altitude (m), speed
/// (m/s) and distance to the assigned target (m; the nearest live opponent for a
/// UAV whose policy assigns none) of every UAV, null once it is removed.
export function panelSeries(doc) {
  const times = doc.decisions.t.length > 0 ? doc.decisions.t : doc.frames.t;
  const n = doc.uavs.length;
  const altitude = [];
  const speed = [];
  const distance = [];
  for (let k = 0; k < n; ++k) {
    altitude.push([]);
    speed.push([]);
    distance.push([]);
  }
  times.forEach((t, i) => {
    const states = doc.uavs.map((_, k) => uavAt(doc, k, t));
    const labels = doc.decisions.t.length > 0 ? doc.decisions.target[i] : [];
    for (let k = 0; k < n; ++k) {
      const s = states[k];
      altitude[k].push(s.alive ? s.z : null);
      speed[k].push(s.alive ? s.v : null);
      let target = labels[k] ?? -1;
      if (target >= 0 && !states[target].alive) target = -1;
      if (target < 0) target = nearestOpponent(doc, states, k);
      distance[k].push(s.alive && target >= 0 ? dist(s, states[target]) : null);
    }
  });
  return { t: times, altitude, speed, distance };
}

function dist(a, b) {
  return Math.hypot(a.x - b.x, a.y - b.y, a.z - b.z);
}

function nearestOpponent(doc, states, k) {
  let best = -1;
  let bestD = Infinity;
  for (let j = 0; j < states.length; ++j) {
    if (j === k || !states[j].alive || doc.uavs[j].team === doc.uavs[k].team) continue;
    const d = dist(states[k], states[j]);
    if (d < bestD) {
      bestD = d;
      best = j;
    }
  }
  return best;
}

/// The box that holds every recorded position, in metres.
export function bounds(doc) {
  const b = { xmin: Infinity, xmax: -Infinity, ymin: Infinity, ymax: -Infinity, zmin: Infinity, zmax: -Infinity };
  for (const u of doc.frames.uav) {
    for (let i = 0; i < u.x.length; ++i) {
      b.xmin = Math.min(b.xmin, u.x[i]);
      b.xmax = Math.max(b.xmax, u.x[i]);
      b.ymin = Math.min(b.ymin, u.y[i]);
      b.ymax = Math.max(b.ymax, u.y[i]);
      b.zmin = Math.min(b.zmin, u.z[i]);
      b.zmax = Math.max(b.zmax, u.z[i]);
    }
  }
  return b;
}
