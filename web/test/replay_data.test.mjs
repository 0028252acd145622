// web/src/replay_data.js in Node: what the viewer reads off the embedded data at any time.
import { describe, it } from 'node:test';
import assert from 'node:assert/strict';
import { describeEvents, indexAtOrBefore, labelsAt, panelSeries, uavAt, validateReplay } from '../src/replay_data.js';

/// Two UAVs over three frames; blue0 is intercepted by red0 at t = 2.
function sample() {
  const uav = (x, psi, alive) => ({
    x, y: [0, 0, 0], z: [5000, 5000, 5000], v: [200, 200, 200], gamma: [0, 0.1, 0.2], psi, phi: [0, 0.5, 0.5], alive,
  });
  return {
    format: 'wingman-replay', version: 1, name: '1v1', title: 't', duration_s: 2,
    airspace: { floor_m: 1000, ceiling_m: 13000 }, interception: { range_m: 800, antenna_train_max_deg: 5 },
    uavs: [{ name: 'red0', team: 'red' }, { name: 'blue0', team: 'blue' }],
    frames: {
      t: [0, 1, 2],
      uav: [uav([0, 100, 200], [3.1, -3.1, -3.0], [1, 1, 1]), uav([1000, 900, 800], [0, 0, 0], [1, 1, 0])],
    },
    decisions: { t: [0, 1], target: [[1, -1], [1, -1]], role: [['pursuit', null], ['bait', null]] },
    series: { names: ['red0 pursuit reward'], t: [0, 1], values: [[0.1], [0.2]] },
    events: [{ t_s: 2, kind: 'interception', by: 0, target: 1 }],
  };
}

describe('replay_data', () => {
  it('finds the frame at or before a time', () => {
    assert.equal(indexAtOrBefore([0, 1, 2], -1), 0);
    assert.equal(indexAtOrBefore([0, 1, 2], 0), 0);
    assert.equal(indexAtOrBefore([0, 1, 2], 0.99), 0);
    assert.equal(indexAtOrBefore([0, 1, 2], 1), 1);
    assert.equal(indexAtOrBefore([0, 1, 2], 7), 2);
    assert.equal(indexAtOrBefore([0, 0.1, 0.1, 0.2], 0.1), 2);
  });

  it('is exact at frames and interpolates between them, heading the short way round', () => {
    const d = sample();
    assert.equal(uavAt(d, 0, 1).x, 100);
    assert.equal(uavAt(d, 0, 1.5).x, 150);
    assert.ok(Math.abs(uavAt(d, 0, 0.5).gamma - 0.05) < 1e-12);
    const psi = uavAt(d, 0, 0.5).psi;  // 3.1 to -3.1 passes through pi, not 0
    assert.ok(Math.abs(Math.abs(psi) - Math.PI) < 0.05, `psi ${psi}`);
    assert.equal(uavAt(d, 0, 0.5).phi, 0);  // bank holds until the next decision
  });

  it('removes a UAV from the frame of its removal on', () => {
    const d = sample();
    assert.equal(uavAt(d, 1, 1.99).alive, true);
    assert.equal(uavAt(d, 1, 2).alive, false);
    assert.equal(uavAt(d, 1, 5).alive, false);
  });

  it('labels each UAV with the latest decision', () => {
    const d = sample();
    assert.deepEqual(labelsAt(d, 0.5), [{ role: 'pursuit', target: 1 }, { role: null, target: -1 }]);
    assert.deepEqual(labelsAt(d, 1.2)[0], { role: 'bait', target: 1 });
  });

  it('describes events and samples the panels at decisions', () => {
    const d = sample();
    assert.equal(describeEvents(d)[0].text, 'blue0 intercepted by red0');
    const p = panelSeries(d);
    assert.deepEqual(p.t, [0, 1]);
    assert.deepEqual(p.distance[0], [1000, 800]);  // red0's assigned target
    assert.deepEqual(p.distance[1], [1000, 800]);  // blue0 has none: its nearest opponent
    assert.deepEqual(p.altitude[1], [5000, 5000]);
  });

  it('refuses data it cannot show, naming what is wrong', () => {
    assert.throws(() => validateReplay({ ...sample(), format: 'x' }), /format is "x", expected "wingman-replay"/);
    assert.throws(() => validateReplay({ ...sample(), version: 2 }), /version 2, expected 1/);
    const short = sample();
    short.frames.uav[1].z = [1, 2];
    assert.throws(() => validateReplay(short), /frames.uav\[1\].z does not have 3 values/);
    const unordered = sample();
    unordered.frames.t = [0, 2, 1];
    assert.throws(() => validateReplay(unordered), /not in order at frame 2/);
    assert.equal(validateReplay(sample()).name, '1v1');
  });
});
