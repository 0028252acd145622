// The panels beside the scene (paper Fig. 12): altitude, speed, distance to the
// assigned target and each red UAV's real-time pursuit reward, with a cursor at
// the current time.
import uPlot from 'uplot';
import { panelSeries } from './replay_data.js';

const PLOT_HEIGHT = 105;
const RED_SHADES = ['#e5484d', '#b4232a', '#f28b82', '#7f1d1d', '#ff6f61', '#c2410c'];
const BLUE_SHADES = ['#3e7bfa', '#1e3a8a', '#7fb2ff', '#0e7490', '#60a5fa', '#4338ca'];

function colours(doc) {
  let r = 0;
  let b = 0;
  return doc.uavs.map((u) => (u.team === 'red' ? RED_SHADES[r++ % RED_SHADES.length] : BLUE_SHADES[b++ % BLUE_SHADES.length]));
}

export class Panels {
  constructor(container, doc, onSeek) {
    this.container = container;
    this.time = 0;
    this.plots = [];
    const s = panelSeries(doc);
    const colour = colours(doc);
    const perUav = (title, unit, values) => ({
      title,
      unit,
      names: doc.uavs.map((u) => u.name),
      colours: colour,
      data: [s.t, ...values],
    });
    const panels = [
      perUav('altitude', 'm', s.altitude),
      perUav('speed', 'm/s', s.speed),
      perUav('distance to assigned target', 'm', s.distance),
    ];
    if (doc.series.names.length > 0 && doc.series.t.length > 0) {
      const byName = doc.series.names.map((_, j) => doc.series.values.map((row) => row[j]));
      // simulate records each red's pursuit shaping; the Python environments each agent's role reward
      const pursuit = doc.series.names.every((n) => n.endsWith(' pursuit reward'));
      panels.push({
        title: pursuit ? 'real-time pursuit reward' : 'reward',
        unit: '',
        names: doc.series.names.map((n) => n.replace(/ (pursuit )?reward$/, '')),
        colours: doc.series.names.map((n) => colour[doc.uavs.findIndex((u) => n.startsWith(u.name + ' '))] ?? '#555'),
        data: [doc.series.t, ...byName],
      });
    }
    panels.forEach((p, i) => this.plots.push(this.makePlot(p, onSeek, i === 0)));
  }

  makePlot(p, onSeek, legend) {
    const box = document.createElement('div');
    box.className = 'wm-panel';
    const title = document.createElement('div');
    title.className = 'wm-panel-title';
    title.textContent = p.unit ? `${p.title} (${p.unit})` : p.title;
    box.appendChild(title);
    this.container.appendChild(box);
    const panels = this;
    const options = {
      width: Math.max(this.container.clientWidth - 8, 200),
      height: PLOT_HEIGHT,
      legend: { show: legend, live: false },
      cursor: { drag: { x: false, y: false }, points: { show: false } },
      scales: { x: { time: false } },
      axes: [{ size: 28, font: '10px sans-serif' }, { size: 48, font: '10px sans-serif' }],
      series: [{ label: 't (s)' }, ...p.names.map((n, i) => ({ label: n, stroke: p.colours[i], width: 1.5, spanGaps: false }))],
      hooks: {
        draw: [
          (u) => {
            const x = u.valToPos(panels.time, 'x', true);
            const ctx = u.ctx;
            ctx.save();
            ctx.strokeStyle = '#111';
            ctx.lineWidth = 1;
            ctx.beginPath();
            ctx.moveTo(x, u.bbox.top);
            ctx.lineTo(x, u.bbox.top + u.bbox.height);
            ctx.stroke();
            ctx.restore();
          },
        ],
      },
    };
    const plot = new uPlot(options, p.data, box);
    plot.over.addEventListener('click', (ev) => {
      const rect = plot.over.getBoundingClientRect();
      onSeek(plot.posToVal(ev.clientX - rect.left, 'x'));
    });
    return plot;
  }

  setTime(t) {
    this.time = t;
    for (const p of this.plots) p.redraw(false, false);
  }

  resize() {
    const w = Math.max(this.container.clientWidth - 8, 200);
    for (const p of this.plots) p.setSize({ width: w, height: PLOT_HEIGHT });
  }
}
