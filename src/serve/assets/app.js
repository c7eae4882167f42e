// The rvinav viewer: a hash-routed page over the JSON of /api/ (src/serve/viewer_data.h). Plain DOM and
// SVG, no build step. Each page, once drawn, sets <main data-rendered="<page>"> so that a headless
// browser can tell a finished page from one whose script failed (errors go to #js-errors).
'use strict';

const SVG = 'http://www.w3.org/2000/svg';
const ACTIONS = ['STOP', 'FORWARD', 'LEFT', 'RIGHT'];
const app = document.getElementById('app');

function el(tag, attrs, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs || {})) e.setAttribute(k, v);
  for (const c of children) e.append(c);
  return e;
}
function svg(tag, attrs) {
  const e = document.createElementNS(SVG, tag);
  for (const [k, v] of Object.entries(attrs || {})) e.setAttribute(k, v);
  return e;
}
function query(obj) { return new URLSearchParams(obj).toString(); }
async function api(path, params) {
  const r = await fetch('api/' + path + '?' + query(params || {}));
  const text = await r.text();
  if (!r.ok) throw new Error(path + ': HTTP ' + r.status + ': ' + text.trim());
  return path === 'report' ? text : JSON.parse(text);
}
function pct(v) { return v === undefined ? 'n/a' : (100 * v).toFixed(1); }
function num(v) { return v === undefined ? 'n/a' : Number(v).toFixed(2); }
function done(page) { app.dataset.rendered = page; }

// ------------------------------------------------------------------ index
async function pageIndex() {
  const idx = await api('index');
  app.replaceChildren();
  app.append(el('h2', {}, 'Evaluations'));
  const ev = el('table', { id: 'evaluations' }, el('tr', {}, el('th', {}, 'results'), el('th', {}, 'split'),
    el('th', {}, 'episodes'), el('th', {}, 'SR'), el('th', {}, 'SPL'), el('th', {}, 'steps recorded')));
  for (const e of idx.evaluations) {
    const href = '#/evaluation?' + query({ dir: e.dir, split: e.split, tag: e.tag });
    ev.append(el('tr', {}, el('td', {}, el('a', { href }, e.dir)), el('td', {}, e.split),
      el('td', {}, String(e.num_episodes ?? '')), el('td', {}, pct(e.success)), el('td', {}, pct(e.spl)),
      el('td', {}, e.steps ? 'yes' : 'no')));
  }
  app.append(ev);
  app.append(el('h2', {}, 'Training runs'));
  const tr = el('ul', { id: 'training' });
  for (const t of idx.training) tr.append(el('li', {}, el('a', { href: '#/curves?' + query({ dir: t.dir }) }, t.dir)));
  app.append(tr);
  app.append(el('h2', {}, 'Reports'));
  const rp = el('ul', { id: 'reports' });
  for (const r of idx.reports) rp.append(el('li', {}, el('a', { href: '#/report?' + query({ path: r.path }) }, r.path)));
  if (!idx.reports.length) rp.append(el('li', {}, 'none served (rvinav serve --reports DIR)'));
  app.append(rp);
  done('index');
}

// ------------------------------------------------------------------ training curves
function linePlot(title, series, w = 420, h = 220) {
  const pad = 36;
  const s = svg('svg', { width: w, height: h, class: 'plot' });
  const all = series.flatMap(x => x.points);
  if (!all.length) return s;
  let [x0, x1] = [Math.min(...all.map(p => p[0])), Math.max(...all.map(p => p[0]))];
  let [y0, y1] = [Math.min(...all.map(p => p[1])), Math.max(...all.map(p => p[1]))];
  if (x1 === x0) x1 = x0 + 1;
  if (y1 === y0) y1 = y0 + 1;
  const X = x => pad + (x - x0) / (x1 - x0) * (w - 2 * pad);
  const Y = y => h - pad + (y0 - y) / (y1 - y0) * (h - 2 * pad);
  s.append(svg('rect', { x: pad, y: pad, width: w - 2 * pad, height: h - 2 * pad, fill: '#fff', stroke: '#999' }));
  const t = svg('text', { x: pad, y: 20, 'font-size': 13 }); t.textContent = title; s.append(t);
  for (const [v, y] of [[y0, Y(y0)], [y1, Y(y1)]]) {
    const l = svg('text', { x: 2, y: y + 4, 'font-size': 10 }); l.textContent = v.toPrecision(3); s.append(l);
  }
  const xl = svg('text', { x: w - pad, y: h - 8, 'font-size': 10, 'text-anchor': 'end' }); xl.textContent = 'step ' + x1; s.append(xl);
  for (const ser of series)
    s.append(svg('polyline', { fill: 'none', stroke: ser.color, 'stroke-width': 1.5,
      points: ser.points.map(p => X(p[0]).toFixed(1) + ',' + Y(p[1]).toFixed(1)).join(' ') }));
  return s;
}

async function pageCurves(p) {
  const c = await api('curves', { dir: p.get('dir') });
  app.replaceChildren(el('h2', {}, 'Training: ' + c.dir),
    el('p', {}, `${c.train.length} train points (every ${c.stride}), ${c.val.length} validations, ${c.skips} skipped batches`));
  const terms = [...new Set(c.train.flatMap(s => Object.keys(s.loss)))];
  for (const term of terms) {
    const points = c.train.filter(s => term in s.loss).map(s => [s.step, s.loss[term]]);
    app.append(el('div', { class: 'panel curve' }, linePlot('loss: ' + term, [{ points, color: '#1f77b4' }])));
  }
  for (const m of ['success', 'spl']) {
    const points = c.val.filter(v => m in v.metrics).map(v => [v.step, v.metrics[m]]);
    if (points.length) app.append(el('div', { class: 'panel curve' }, linePlot('validation ' + m, [{ points, color: '#d62728' }])));
  }
  done('curves');
}

// ------------------------------------------------------------------ one evaluation's episodes
const COLUMNS = [['id', 'episode'], ['success', 'SR'], ['spl', 'SPL'], ['distance_to_goal', 'NE (m)'],
  ['ndtw', 'nDTW'], ['path_length', 'TL (m)'], ['steps_taken', 'steps']];

async function pageEvaluation(p) {
  const e = await api('evaluation', { dir: p.get('dir'), split: p.get('split'), tag: p.get('tag') });
  let sortKey = 'id', descending = false;
  const table = el('table', { id: 'episodes' });
  function draw() {
    const rows = [...e.episodes].sort((a, b) => {
      const va = a[sortKey], vb = b[sortKey];
      const cmp = sortKey === 'id' ? String(va).localeCompare(String(vb), undefined, { numeric: true })
        : (va ?? -Infinity) - (vb ?? -Infinity);
      return descending ? -cmp : cmp;
    });
    const head = el('tr', {});
    for (const [k, label] of COLUMNS) {
      const th = el('th', { 'data-key': k }, label + (k === sortKey ? (descending ? ' ▼' : ' ▲') : ''));
      th.onclick = () => { descending = sortKey === k ? !descending : k !== 'id'; sortKey = k; draw(); };
      head.append(th);
    }
    table.replaceChildren(head);
    for (const r of rows) {
      const href = '#/episode?' + query({ dir: e.dir, split: e.split, tag: e.tag, id: r.id });
      table.append(el('tr', {}, ...COLUMNS.map(([k]) => el('td', {}, k === 'id' ? el('a', { href }, r.id)
        : (['success', 'spl', 'ndtw'].includes(k) ? pct(r[k]) : num(r[k]))))));
    }
  }
  draw();
  const agg = e.aggregate;
  app.replaceChildren(el('h2', {}, `${e.dir} · ${e.split}`),
    el('p', {}, `${e.episodes.length} episodes · SR ${pct(agg.success)} · SPL ${pct(agg.spl)} · ` +
      (e.steps ? 'per-step records' : 'no per-step records (eval --record-steps)') + ' · click a column to sort'), table);
  done('evaluation');
}

// ------------------------------------------------------------------ one episode
function drawMap(ep, others) {
  const [x0, y0, x1, y1] = ep.map.bounds;
  const m = 0.5;
  const w = (x1 - x0 + 2 * m), h = (y1 - y0 + 2 * m);
  const scale = Math.min(60, 600 / Math.max(w, h));  // pixels per metre: at most 600 px either way
  const s = svg('svg', { id: 'map', class: 'map', width: Math.round(w * scale), height: Math.round(h * scale),
    viewBox: `${x0 - m} ${-(y1 + m)} ${w} ${h}` });
  const P = q => `${q[0]},${-q[1]}`;  // planar (x, y), y up → SVG y down
  const g = svg('g', { id: 'floor' });
  for (const r of ep.map.rooms) {
    g.append(svg('polygon', { points: r.polygon.map(P).join(' '), fill: '#f4f1e8', stroke: '#555', 'stroke-width': 0.04 }));
    const cx = r.polygon.reduce((a, q) => a + q[0], 0) / r.polygon.length, cy = r.polygon.reduce((a, q) => a + q[1], 0) / r.polygon.length;
    const t = svg('text', { x: cx, y: -cy, 'font-size': 0.3, fill: '#777', 'text-anchor': 'middle' }); t.textContent = r.type; g.append(t);
  }
  for (const o of ep.map.objects) {
    const [a, b, c, d] = o.box;
    const r = svg('rect', { x: a, y: -d, width: c - a, height: d - b, fill: '#c9b8a0', stroke: '#8a7a66', 'stroke-width': 0.02 });
    const title = svg('title'); title.textContent = o.name; r.append(title); g.append(r);
  }
  s.append(g);
  // Reference, agent, start and goal in the colours of `rvinav show`'s pictures and of the videos, which the
  // episode JSON carries (task/path_colours.h), so a page and a video of one episode read alike.
  const col = ep.colours;
  if (ep.goals.length) {
    s.append(svg('circle', { cx: ep.goals[0][0], cy: -ep.goals[0][1], r: ep.success_radius, fill: col.goal, 'fill-opacity': 0.12, stroke: col.goal, 'stroke-width': 0.03 }));
    s.append(svg('circle', { id: 'goal', cx: ep.goals[0][0], cy: -ep.goals[0][1], r: 0.15, fill: col.goal }));
  }
  s.append(svg('polyline', { id: 'reference', points: ep.reference.map(P).join(' '), fill: 'none', stroke: col.reference, 'stroke-width': 0.06, 'stroke-dasharray': '0.15 0.1' }));
  for (const [i, o] of others.entries())
    s.append(svg('polyline', { class: 'other-path', points: o.path.map(q => P([q.x, q.y])).join(' '), fill: 'none', stroke: ['#9467bd', '#8c564b'][i % 2], 'stroke-width': 0.05 }));
  s.append(svg('circle', { cx: ep.start[0], cy: -ep.start[1], r: 0.12, fill: col.start }));
  s.append(svg('polyline', { id: 'agent-path', fill: 'none', stroke: col.agent, 'stroke-width': 0.06 }));
  s.append(svg('g', { id: 'candidates' }));
  s.append(svg('polygon', { id: 'agent', fill: col.agent }));
  return s;
}

// The egocentric maps of a step (DESIGN §6.5, agent at the centre facing up, row 0 ahead): one cell per
// size × size entry, -1 never observed (the true map only), else a class of ep.ego_map_classes. Each
// canvas keeps how many opaque colours its cells came out in (data-colours, read back from its pixels
// before the agent is drawn), so a headless browser can tell a drawn map from a blank one.
const UNOBSERVED = '#404040';
function drawEgoMap(canvas, map, cells, classes) {
  const n = map.size, px = canvas.width / n, ctx = canvas.getContext('2d');
  ctx.clearRect(0, 0, canvas.width, canvas.height);
  for (let r = 0; r < n; ++r)
    for (let c = 0; c < n; ++c) {
      const v = cells[r * n + c];
      ctx.fillStyle = v < 0 ? UNOBSERVED : (classes[v] ? classes[v].color : '#000');
      ctx.fillRect(c * px, r * px, px, px);
    }
  const rgba = ctx.getImageData(0, 0, canvas.width, canvas.height).data, seen = new Set();
  for (let i = 0; i < rgba.length; i += 4) if (rgba[i + 3] === 255) seen.add(rgba[i] << 16 | rgba[i + 1] << 8 | rgba[i + 2]);
  canvas.dataset.colours = String(seen.size);
  // The agent in black and white: every colour is some class's (the path's red is mpcat40's picture).
  const m = canvas.width / 2, a = Math.max(3, 0.6 * px);
  ctx.fillStyle = '#000';
  ctx.strokeStyle = '#fff';
  ctx.lineWidth = 1.5;
  ctx.beginPath(); ctx.moveTo(m, m - 1.2 * a); ctx.lineTo(m - 0.8 * a, m + 0.8 * a); ctx.lineTo(m + 0.8 * a, m + 0.8 * a);
  ctx.closePath(); ctx.fill(); ctx.stroke();
}

// The classes present in either map of the step, as swatches (the full palette has 41 entries).
function egoMapLegend(map, classes) {
  const present = new Set([...map.true, ...map.predicted]);
  const items = [...present].sort((a, b) => a - b).map(v => el('span', {},
    el('span', { class: 'sw', style: `background:${v < 0 ? UNOBSERVED : (classes[v] ? classes[v].color : '#000')}` }),
    v < 0 ? 'not observed' : (classes[v] ? classes[v].name : 'class ' + v)));
  return el('p', { class: 'legend', id: 'ego-map-legend' }, ...items);
}

function wordSpans(ep, weights) {
  const box = el('p', { class: 'instruction', id: 'instruction' });
  const words = ep.instruction.split(/\s+/).filter(Boolean);
  words.forEach((w, i) => {
    const span = el('span', {}, w + ' ');
    if (weights && i < weights.length) span.style.background = `rgba(255,140,0,${Math.min(1, Math.max(0, weights[i]))})`;
    box.append(span);
  });
  return box;
}

async function pageEpisode(p) {
  const params = { dir: p.get('dir'), split: p.get('split'), tag: p.get('tag'), id: p.get('id') };
  const ep = await api('episode', params);
  const others = [];
  for (const dir of p.getAll('other')) others.push(Object.assign(await api('episode', { ...params, dir }), { dir }));
  const T = ep.path.length - 1;  // actions
  // Which decision is in force at each step: the last one taken at or before it.
  const decisionAt = new Array(T + 1).fill(-1);
  // The word weights of the last step that reported them (a decision's W_t holds until the next decision).
  const weightsAt = new Array(T + 1).fill(undefined);
  // The ego maps in force at each step, as the decision: those the agent had when it acted from there
  // (record t was written when it acted at pose t; the last pose keeps the last record's).
  const mapsAt = new Array(T + 1).fill(undefined);
  if (ep.steps) {
    let d = -1, w, e;
    ep.steps.forEach((s, t) => {
      if (s.decision !== undefined) d = s.decision;
      if (s.word_weights !== undefined) w = s.word_weights;
      if (s.ego_map !== undefined) e = s.ego_map;
      decisionAt[t] = d;
      weightsAt[t] = w;
      mapsAt[t] = e;
    });
    decisionAt[T] = d;
    weightsAt[T] = w;
    mapsAt[T] = e;
  }
  // Only a policy with a map head reports maps (an ISR checkpoint); otherwise the page has no map panel.
  const hasMaps = mapsAt.some(x => x !== undefined) && ep.ego_map_classes;
  let egoPanel = null, egoTrue = null, egoPred = null;
  if (hasMaps) {
    const n = mapsAt.find(x => x !== undefined).size, side = Math.max(4, Math.floor(240 / n)) * n;
    egoTrue = el('canvas', { id: 'ego-map-true', class: 'ego-map', width: side, height: side });
    egoPred = el('canvas', { id: 'ego-map-predicted', class: 'ego-map', width: side, height: side });
    egoPanel = el('div', { id: 'ego-maps' },
      el('p', {}, 'egocentric maps at the step (agent at the centre facing up; ' + n + ' × ' + n + ' cells):'),
      el('div', { class: 'ego-map-pair' },
        el('figure', {}, egoTrue, el('figcaption', {}, 'true (observed so far)')),
        el('figure', {}, egoPred, el('figcaption', {}, 'predicted (map head)'))),
      el('p', { class: 'legend', id: 'ego-map-legend' }));
  }
  function showMaps(t) {
    if (!egoPanel) return;
    const e = mapsAt[t];
    egoPanel.style.visibility = e ? 'visible' : 'hidden';  // steps before the first report
    if (!e) return;
    drawEgoMap(egoTrue, e, e.true, ep.ego_map_classes);
    drawEgoMap(egoPred, e, e.predicted, ep.ego_map_classes);
    egoPanel.querySelector('#ego-map-legend').replaceWith(egoMapLegend(e, ep.ego_map_classes));
  }
  const map = drawMap(ep, others);
  const slider = el('input', { type: 'range', id: 'step-slider', min: 0, max: T, value: T });
  const info = el('div', { id: 'step-info' });
  // What the agent saw at the step: rendered again by the server at the recorded pose (the slider asks on
  // release, not on every pixel it passes).
  const pano = el('img', { id: 'panorama', alt: 'panorama at the step', class: 'view' });
  const depth = el('img', { id: 'depth', alt: 'depth at the step', class: 'view' });
  function showViews(t) {
    const q = query({ ...params, step: t });
    pano.src = 'api/view?' + q;
    depth.src = 'api/view?' + q + '&kind=depth';
  }
  const legend = el('p', { class: 'legend' },
    el('span', {}, el('span', { class: 'sw', style: `background:${ep.colours.start}` }), 'start'),
    el('span', {}, el('span', { class: 'sw', style: `background:${ep.colours.reference}` }), 'reference path'),
    el('span', {}, el('span', { class: 'sw', style: `background:${ep.colours.goal}` }), 'goal and success radius'),
    el('span', {}, el('span', { class: 'sw', style: `background:${ep.colours.agent}` }), ep.dir + ' (this run)'),
    ...others.map((o, i) => el('span', {}, el('span', { class: 'sw', style: `background:${['#9467bd', '#8c564b'][i % 2]}` }), o.dir)),
    ep.decisions ? el('span', {}, el('span', { class: 'sw', style: 'background:#888' }), 'candidates (chosen: black ring)') : '');
  function show(t) {
    const pts = ep.path.slice(0, t + 1).map(q => `${q.x},${-q.y}`).join(' ');
    map.querySelector('#agent-path').setAttribute('points', pts);
    const q = ep.path[t];
    const [c, s] = [Math.cos(q.heading), Math.sin(q.heading)];
    const tri = [[0.3, 0], [-0.15, 0.15], [-0.15, -0.15]].map(([a, b]) => `${q.x + a * c - b * s},${-(q.y + a * s + b * c)}`);
    map.querySelector('#agent').setAttribute('points', tri.join(' '));
    const cg = map.querySelector('#candidates');
    cg.replaceChildren();
    let lines = [`step ${t} of ${T}`, `position (${q.x.toFixed(2)}, ${q.y.toFixed(2)}) heading ${(q.heading * 180 / Math.PI).toFixed(0)}°`];
    if (ep.steps && t > 0) {
      const s = ep.steps[t - 1];
      lines.push(`action ${ACTIONS[s.action] ?? s.action}${s.collided ? ' (slid along a wall)' : ''}`);
    }
    const d = ep.decisions && decisionAt[t] >= 0 ? ep.decisions[decisionAt[t]] : null;
    if (d) {
      d.candidates.forEach((k, i) => {
        cg.append(svg('circle', { class: 'candidate', cx: k.x, cy: -k.y, r: 0.12, fill: '#888' }));
        if (i === d.choice) cg.append(svg('circle', { cx: k.x, cy: -k.y, r: 0.2, fill: 'none', stroke: '#000', 'stroke-width': 0.04 }));
      });
      lines.push(`decision ${decisionAt[t] + 1} of ${ep.decisions.length}: ${d.candidates.length} candidates, chose ` +
        (d.choice < 0 ? 'STOP' : `#${d.choice} (${d.candidates[d.choice].distance.toFixed(2)} m)`));
    }
    info.textContent = lines.join('\n');
    const weights = t > 0 ? weightsAt[t - 1] : undefined;
    app.querySelector('#instruction').replaceWith(wordSpans(ep, weights));
    showMaps(t);
  }
  slider.oninput = () => show(Number(slider.value));
  slider.onchange = () => showViews(Number(slider.value));
  const m = ep.metrics;
  const head = el('p', {}, `scene ${ep.scene} · SR ${pct(m.success)} · SPL ${pct(m.spl)} · NE ${num(m.distance_to_goal)} m · ` +
    `nDTW ${pct(m.ndtw)} · ${T} actions` + (ep.decisions ? ` · ${ep.decisions.length} decisions` : '') +
    (ep.steps ? '' : ' · no per-step records (eval --record-steps)'));
  const left = el('div', { class: 'panel episode-map' }, map, el('br'), slider, legend);
  const right = el('div', { class: 'panel episode-step' }, info);
  if (egoPanel) right.append(egoPanel);
  right.append(el('p', {}, 'panorama (straight ahead in the middle) and depth at the step:'), pano, el('br'), depth);
  if (ep.video) right.append(el('video', { id: 'video', controls: '', width: 480, src: 'files/' + ep.video }));
  app.replaceChildren(el('h2', {}, `episode ${ep.id} · ${ep.dir} · ${ep.split}`), head, wordSpans(ep),
    el('div', { class: 'episode-panels' }, left, right));
  show(T);
  showViews(T);
  done('episode');
}

// ------------------------------------------------------------------ reports (Markdown: headings, tables, lists, code)
function markdown(text) {
  const out = el('div', { class: 'report' });
  const lines = text.split('\n');
  for (let i = 0; i < lines.length; ++i) {
    const line = lines[i];
    if (line.startsWith('```')) {
      const code = [];
      while (++i < lines.length && !lines[i].startsWith('```')) code.push(lines[i]);
      out.append(el('pre', {}, code.join('\n')));
    } else if (/^#{1,6} /.test(line)) {
      const n = line.match(/^#+/)[0].length;
      out.append(el('h' + Math.min(6, n + 1), {}, line.slice(n + 1)));
    } else if (line.startsWith('|')) {
      const table = el('table', {});
      const cells = l => l.trim().replace(/^\||\|$/g, '').split('|').map(c => c.trim());
      for (; i < lines.length && lines[i].startsWith('|'); ++i) {
        if (/^\|[\s|:-]+\|$/.test(lines[i].trim())) continue;
        const tag = table.children.length ? 'td' : 'th';
        table.append(el('tr', {}, ...cells(lines[i]).map(c => el(tag, {}, c))));
      }
      --i;
      out.append(table);
    } else if (/^[-*] /.test(line)) {
      const ul = el('ul', {});
      for (; i < lines.length && /^[-*] /.test(lines[i]); ++i) ul.append(el('li', {}, lines[i].slice(2)));
      --i;
      out.append(ul);
    } else if (line.trim()) {
      out.append(el('p', {}, line));
    }
  }
  return out;
}

async function pageReport(p) {
  const text = await api('report', { path: p.get('path') });
  app.replaceChildren(el('h2', {}, p.get('path')), markdown(text));
  done('report');
}

// ------------------------------------------------------------------ router
const PAGES = { '': pageIndex, curves: pageCurves, evaluation: pageEvaluation, episode: pageEpisode, report: pageReport };

async function route() {
  const hash = location.hash.replace(/^#\/?/, '');
  const [name, qs] = hash.split('?');
  const page = PAGES[name];
  delete app.dataset.rendered;
  app.textContent = 'loading…';
  try {
    if (!page) throw new Error('no such page: ' + name);
    await page(new URLSearchParams(qs || ''));
  } catch (e) {
    app.replaceChildren(el('p', { class: 'error' }, String(e.message || e)));
    app.dataset.rendered = 'error';
  }
}
window.addEventListener('hashchange', route);
route();
