// The page of e2esim serve (docs/web.md): one level of a diagram drawn by
// ELK's layered layout, the inspector of the selected block, the messages
// of `check`, and the probes of a run plotted as they arrive.
import ELK from 'elkjs/lib/elk.bundled.js';
import uPlot from 'uplot';
import 'uplot/dist/uPlot.min.css';
import './style.css';

const query = new URLSearchParams(location.search);
const token = query.get('token') || '';
const state = {
  file: query.get('file') || '',
  at: '',
  view: null,
  catalogue: {},
  selected: null,
  run: { rows: [], columns: [], state: 'none', plots: [] },
  rendering: Promise.resolve(),
};
window.e2esim = state; // for the browser tests and the curious

const $ = (id) => document.getElementById(id);
const elk = new ELK();
const SVG = 'http://www.w3.org/2000/svg';

async function api(path, body) {
  const res = await fetch(path, {
    method: body === undefined ? 'GET' : 'POST',
    headers: { 'X-E2esim-Token': token, 'Content-Type': 'application/json' },
    body: body === undefined ? undefined : JSON.stringify(body),
  });
  const data = await res.json();
  if (!res.ok) throw new Error(data.error || res.statusText);
  return data;
}

function el(tag, attrs = {}, parent = null, ns = null) {
  const e = ns ? document.createElementNS(ns, tag) : document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === 'text') e.textContent = v;
    else if (k === 'class') e.setAttribute('class', v);
    else e.setAttribute(k, v);
  }
  if (parent) parent.appendChild(e);
  return e;
}
const svg = (tag, attrs, parent) => el(tag, attrs, parent, SVG);

function message(text, kind = 'error') {
  const box = $('messages');
  box.replaceChildren();
  el('div', { class: kind, text }, box);
}

// ---- where the errors are -------------------------------------------------

// The blocks of this level each message is written at, or whose box holds
// it: name -> { direct, text, message }.
function placeMessages(view, messages) {
  const at = new Map();
  const level = view.level;
  if (!level) return at;
  const boxesHolding = (file, line) => {
    // The box written around (file, line), and every box whose blocks are of
    // a box that holds it.
    let best = null;
    for (const [name, b] of Object.entries(view.boxes || {}))
      if (b.where.file === file && b.where.line <= line && (!best || b.where.line > best.line))
        best = { name, line: b.where.line };
    const holding = new Set();
    if (!best) return holding;
    holding.add(best.name);
    for (let grown = true; grown; ) {
      grown = false;
      for (const [name, b] of Object.entries(view.boxes))
        if (!holding.has(name) && b.types.some((t) => holding.has(t))) {
          holding.add(name);
          grown = true;
        }
    }
    return holding;
  };
  for (const e of messages) {
    let placed = false;
    for (const b of level.blocks) {
      const lines = [b.where.line, ...b.params.map((p) => p.line)];
      if (b.where.file === e.file && lines.includes(e.line)) {
        at.set(b.name, { direct: true, text: e.text, message: e.message });
        placed = true;
      }
    }
    if (placed) continue;
    const holding = boxesHolding(e.file, e.line);
    for (const b of level.blocks)
      if (b.kind === 'box' && holding.has(b.resolved) && !at.has(b.name))
        at.set(b.name, { direct: false, text: e.text, message: e.message });
  }
  return at;
}
const errorPlaces = (view) => placeMessages(view, view.errors);
const warningPlaces = (view) => placeMessages(view, view.warnings);

// ---- the diagram ----------------------------------------------------------

function endpoint(text, level, output) {
  const dot = text.indexOf('.');
  if (dot < 0) {
    // The level's own ports: an optical one carries light both ways.
    if ((level.light || []).includes(text)) return `lt:${text}`;
    return output ? `in:${text}` : `out:${text}`;
  }
  const block = text.slice(0, dot);
  const port = text.slice(dot + 1);
  // An optical port carries light both ways: one port on the block's foot.
  const b = level.blocks.find((x) => x.name === block);
  if (b && (b.light || []).includes(port)) return `b:${block}:l:${port}`;
  return `b:${block}:${output ? 'o' : 'i'}:${port}`;
}

// The layout's nodes: each block with its ports at fixed places below its
// name and type, and the level's own ports as terminals; `known` gets every
// port's id.
function layoutNodes(level, known) {
  const children = [];
  const charW = 7;
  for (const b of level.blocks) {
    // Ports at fixed places below the block's name and type.
    const longestIn = Math.max(0, ...b.inputs.map((p) => p.name.length));
    const longestOut = Math.max(0, ...b.outputs.map((p) => p.name.length));
    const width = Math.max(110, (Math.max(b.name.length, b.resolved.length) + 4) * charW,
      (longestIn + longestOut + 4) * 6);
    const height = Math.max(44, 40 + 15 * Math.max(b.inputs.length, b.outputs.length));
    const ports = [];
    b.inputs.forEach((p, i) => {
      const id = `b:${b.name}:i:${p.name}`;
      known.add(id);
      ports.push({ id, width: 6, height: 6, x: -3, y: 37 + 15 * i, layoutOptions: { 'elk.port.side': 'WEST' } });
    });
    b.outputs.forEach((p, i) => {
      const id = `b:${b.name}:o:${p.name}`;
      known.add(id);
      ports.push({ id, width: 6, height: 6, x: width - 3, y: 37 + 15 * i, layoutOptions: { 'elk.port.side': 'EAST' } });
    });
    (b.light || []).forEach((name, i) => {
      const id = `b:${b.name}:l:${name}`;
      known.add(id);
      ports.push({ id, width: 6, height: 6, x: 12 + 24 * i, y: height - 3, layoutOptions: { 'elk.port.side': 'SOUTH' } });
    });
    children.push({ id: `b:${b.name}`, width, height, ports, block: b,
      layoutOptions: { 'elk.portConstraints': 'FIXED_POS' } });
  }
  for (const name of level.inputs) {
    known.add(`in:${name}`);
    children.push({ id: `t:in:${name}`, width: 90, height: 22, terminal: { name, input: true },
      ports: [{ id: `in:${name}`, width: 1, height: 1, layoutOptions: { 'elk.port.side': 'EAST' } }],
      layoutOptions: { 'elk.layered.layering.layerConstraint': 'FIRST' } });
  }
  for (const name of level.outputs) {
    known.add(`out:${name}`);
    children.push({ id: `t:out:${name}`, width: 90, height: 22, terminal: { name, input: false },
      ports: [{ id: `out:${name}`, width: 1, height: 1, layoutOptions: { 'elk.port.side': 'WEST' } }],
      layoutOptions: { 'elk.layered.layering.layerConstraint': 'LAST' } });
  }
  for (const name of level.light || []) {
    known.add(`lt:${name}`);
    children.push({ id: `t:light:${name}`, width: 90, height: 22, terminal: { name, light: true },
      ports: [{ id: `lt:${name}`, width: 1, height: 1, layoutOptions: { 'elk.port.side': 'NORTH' } }] });
  }
  return children;
}

// The level's connections between known ports, as the layout's edges.
function layoutEdges(level, known) {
  const edges = [];
  level.connects.forEach((c, i) => {
    const source = endpoint(c.from, level, true);
    const target = endpoint(c.to, level, false);
    if (known.has(source) && known.has(target)) edges.push({ id: `e${i}`, sources: [source], targets: [target] });
  });
  return edges;
}

function drawEdges(graph, level, root) {
  for (const e of graph.edges || [])
    for (const s of e.sections || []) {
      const pts = [s.startPoint, ...(s.bendPoints || []), s.endPoint];
      const c = level.connects[Number(e.id.slice(1))];
      const points = pts.map((p) => `${p.x},${p.y}`).join(' ');
      const line = svg('polyline', { class: `edge${state.selectedEdge === c.to ? ' selected' : ''}`, points,
        'data-from': c.from, 'data-to': c.to }, root);
      // A wider invisible line to click.
      const hit = svg('polyline', { class: 'edge-hit', points, 'data-to': c.to }, root);
      hit.addEventListener('click', (ev) => {
        ev.stopPropagation();
        state.selected = null;
        state.selectedEdge = c.to;
        for (const l of root.querySelectorAll('.edge')) l.classList.toggle('selected', l === line);
        connectionRows(c);
      });
    }
}

function drawTerminal(n, g) {
  g.setAttribute('class', 'terminal');
  g.setAttribute('data-port', n.terminal.name);
  svg('rect', { width: n.width, height: n.height, rx: 10 }, g);
  const label = n.terminal.light ? `◈ ${n.terminal.name}`
    : `${n.terminal.input ? '▶ ' : ''}${n.terminal.name}${n.terminal.input ? '' : ' ▶'}`;
  svg('text', { x: 10, y: 15, text: label }, g);
  // A level's input is a source of its blocks' inputs; its output, a target.
  g.addEventListener('click', (ev) => { ev.stopPropagation(); portClicked(n.terminal.name, n.terminal.input); });
}

function drawBlock(n, g, marks) {
  const { errors, warnings, probed } = marks;
  const b = n.block;
  const err = errors.get(b.name);
  const warn = err ? null : warnings.get(b.name);
  let cls = `block ${b.kind}`;
  if (state.selected === b.name) cls += ' selected';
  if (err) cls += err.direct ? ' error' : ' inner-error';
  if (warn) cls += warn.direct ? ' warning' : ' inner-warning';
  g.setAttribute('class', cls);
  g.setAttribute('data-block', b.name);
  svg('rect', { width: n.width, height: n.height }, g);
  svg('text', { class: 'name', x: n.width / 2, y: 15, 'text-anchor': 'middle', text: b.name }, g);
  svg('text', { class: 'type', x: n.width / 2, y: 28, 'text-anchor': 'middle',
    text: b.kind === 'box' ? `▣ ${b.resolved}` : b.resolved }, g);
  if (err)
    svg('text', { class: 'error-label', x: 0, y: n.height + 12, text: err.direct ? err.message : 'error inside' }, g);
  else if (warn)
    svg('text', { class: 'warning-label', x: 0, y: n.height + 12, text: warn.direct ? warn.message : 'warning inside' }, g);
  for (const p of n.ports) {
    const [, , io, name] = p.id.split(':');
    const pg = svg('g', { class: 'port', transform: `translate(${p.x},${p.y})` }, g);
    const signal = `${b.name}.${name}`;
    if (io === 'o' && probed.has(signal)) {
      pg.setAttribute('class', 'port probed');
      svg('text', { class: 'probe-label', x: 10, y: -3, text: `◉ ${probed.get(signal)}` }, pg);
    }
    const handle = svg('rect', { width: p.width, height: p.height, 'data-port': signal, 'data-io': io }, pg);
    if (state.pending === signal) pg.classList.add('pending');
    const label = io === 'i' ? { x: 9, y: 6, text: name }
      : io === 'l' ? { x: 3, y: -4, 'text-anchor': 'middle', class: 'light', text: name }
        : { x: -3, y: 6, 'text-anchor': 'end', text: name };
    svg('text', label, pg);
    // A light port is either end of a connection: the first clicked, or the second.
    handle.addEventListener('click', (ev) => {
      ev.stopPropagation();
      portClicked(signal, io === 'o' || (io === 'l' && !state.pending));
    });
  }
  g.addEventListener('click', (ev) => { ev.stopPropagation(); select(b.name); });
  if (b.kind === 'box') g.addEventListener('dblclick', (ev) => { ev.stopPropagation(); enter(b.name); });
}

async function draw() {
  const view = state.view;
  const level = view.level;
  const root = $('diagram');
  root.replaceChildren();
  if (!level) return;
  const probed = new Map();
  for (const p of level.probes) probed.set(p.signal, p.name);
  const marks = { errors: errorPlaces(view), warnings: warningPlaces(view), probed };
  const known = new Set();
  const children = layoutNodes(level, known);
  const edges = layoutEdges(level, known);
  const graph = await elk.layout({
    id: 'root',
    layoutOptions: {
      'elk.algorithm': 'layered',
      'elk.direction': 'RIGHT',
      'elk.edgeRouting': 'ORTHOGONAL',
      'elk.layered.spacing.nodeNodeBetweenLayers': '60',
      'elk.spacing.nodeNode': '28',
      'elk.padding': '[top=20,left=20,bottom=20,right=20]',
    },
    children,
    edges,
  });
  root.setAttribute('width', graph.width + 40);
  root.setAttribute('height', graph.height + 40);
  drawEdges(graph, level, root);
  for (const n of graph.children) {
    const g = svg('g', { transform: `translate(${n.x},${n.y})` }, root);
    if (n.terminal) drawTerminal(n, g);
    else drawBlock(n, g, marks);
  }
}

// ---- the inspector --------------------------------------------------------

function paramRows(table, rows, edit) {
  for (const r of rows) {
    const tr = el('tr', { 'data-param': r.name }, table);
    el('td', { class: 'name', text: r.name }, tr);
    const td = el('td', {}, tr);
    const input = el('input', { value: r.value ?? '', placeholder: r.default ?? '', 'aria-label': r.name,
      class: r.value !== undefined ? 'given' : '' }, td);
    input.addEventListener('change', () => edit(r.name, input.value));
    if (r.line) el('div', { class: 'where', text: `line ${r.line}` }, td);
    el('td', { class: 'unit', text: r.unit ? `[${r.unit}]` : '' }, tr);
    el('td', { class: 'doc', text: r.doc || (r.default !== undefined && r.default !== '' ? `default ${r.default}` : '') }, tr);
  }
}

function inspect() {
  const box = $('inspector');
  box.replaceChildren();
  const view = state.view;
  const level = view && view.level;
  if (!level) return;
  const errors = errorPlaces(view);
  const b = level.blocks.find((x) => x.name === state.selected);
  const editParam = (target) => (param, value) => setParam({ ...target, param }, value);
  if (!b) {
    const title = level.box ? `box ${level.box}` : `diagram ${view.breadcrumb[0].name}`;
    el('h2', { text: title }, box);
    el('div', { class: 'where', text: `${level.where.file}:${level.where.line}` }, box);
    if (!level.box) el('div', { class: 'summary', text: `rate ${view.rate} Hz, duration ${view.duration || '—'} s` }, box);
    const table = el('table', {}, box);
    paramRows(table, level.params.map((p) => ({ name: p.name, value: p.value, line: p.line, doc: p.doc })),
      editParam({ file: level.where.file, box: level.box, block: '' }));
    // A new block: a primitive of the catalogue or a box of the diagram's.
    const add = el('div', { class: 'add-block' }, box);
    el('h3', { text: 'Add a block' }, add);
    const type = el('select', { id: 'new-type' }, add);
    for (const t of [...Object.keys(state.catalogue), ...Object.keys(view.boxes || {})].sort())
      el('option', { value: t, text: t }, type);
    const name = el('input', { id: 'new-name', placeholder: 'name', size: 12 }, add);
    const button = el('button', { id: 'add-block', text: 'Add' }, add);
    button.addEventListener('click', () => {
      state.selected = name.value;
      edit('/api/block', { file: level.where.file, box: level.box, action: 'add', name: name.value, type: type.value });
    });
    return;
  }
  el('h2', { text: b.name }, box);
  el('div', { class: 'where', text: `${b.where.file}:${b.where.line}` }, box);
  const remove = el('button', { id: 'delete-block', text: 'Delete the block',
    title: 'the block, its connections and its probes' }, box);
  remove.addEventListener('click', () => {
    state.selected = null;
    edit('/api/block', { file: b.where.file, box: level.box, action: 'remove', name: b.name });
  });
  const err = errors.get(b.name);
  if (err) el('div', { class: 'error', text: err.text }, box);
  const warn = warningPlaces(view).get(b.name);
  if (warn) el('div', { class: 'warning', text: warn.text }, box);
  const given = new Map(b.params.map((p) => [p.name, p]));
  const target = { file: b.where.file, box: level.box, block: b.name };
  const table = el('table', {}, box);
  if (b.kind === 'primitive') {
    const info = state.catalogue[b.resolved] || { summary: '', params: [] };
    el('div', { class: 'summary', text: `${b.resolved}: ${info.summary}` }, box).after(table);
    const rows = info.params.map((s) => ({ name: s.name, value: given.get(s.name)?.value, line: given.get(s.name)?.line,
      default: s.required ? 'required' : s.default, unit: s.unit,
      doc: s.allowed ? `${s.doc ? `${s.doc}; ` : ''}${s.allowed}` : s.doc }));
    for (const p of b.params) if (!info.params.some((s) => s.name === p.name))
      rows.push({ name: p.name, value: p.value, line: p.line, doc: 'not a parameter of this type' });
    paramRows(table, rows, editParam(target));
  } else if (b.kind === 'box') {
    const open = el('button', { text: `Open ${b.resolved}` }, null);
    open.addEventListener('click', () => enter(b.name));
    el('div', { class: 'summary', text: `box ${b.resolved} (${b.box_where.file}:${b.box_where.line})` }, box).after(open);
    open.after(table);
    const rows = b.box_params.map((s) => ({ name: s.name, value: given.get(s.name)?.value, line: given.get(s.name)?.line,
      default: s.value, doc: `${s.doc ? `${s.doc}; ` : ''}the box's default: ${s.value}` }));
    paramRows(table, rows, editParam(target));
  } else {
    el('div', { class: 'error', text: `unknown type ${b.type}` }, box).after(table);
  }
  el('div', { class: 'where', text: `inputs: ${b.inputs.map((p) => p.name).join(', ') || '—'}` }, box);
  // The outputs, each with its probe (a check box adds or removes it).
  const outs = el('div', { class: 'outputs' }, box);
  el('div', { class: 'where', text: 'outputs (probe):' }, outs);
  for (const p of b.outputs) {
    const signal = `${b.name}.${p.name}`;
    const probe = level.probes.find((q) => q.signal === signal);
    const label = el('label', { class: 'probe-toggle', 'data-signal': signal }, outs);
    const check = el('input', { type: 'checkbox' }, label);
    check.checked = Boolean(probe);
    label.append(` ${p.name}${p.unit ? ` [${p.unit}]` : ''}${probe ? ` ◉ ${probe.name}` : ''}`);
    check.addEventListener('change', () => toggleProbe(signal, probe));
  }
}

function probeName(level, signal) {
  const taken = new Set(level.probes.map((p) => p.name));
  const base = signal.replace(/[^A-Za-z0-9_]/g, '_');
  let name = base;
  for (let i = 2; taken.has(name); ++i) name = `${base}_${i}`;
  return name;
}

async function edit(path, body) {
  try {
    await show(await api(path, { diagram: state.file, at: state.at, ...body }));
  } catch (e) {
    message(e.message);
  }
}

function toggleProbe(signal, probe) {
  const level = state.view.level;
  const where = { file: level.where.file, box: level.box };
  if (probe) return edit('/api/probe', { ...where, action: 'remove', name: probe.name });
  return edit('/api/probe', { ...where, action: 'add', name: probeName(level, signal), signal });
}

function connectionRows(c) {
  const box = $('inspector');
  box.replaceChildren();
  el('h2', { text: 'connection' }, box);
  el('div', { class: 'summary', text: `${c.from} → ${c.to}` }, box);
  el('div', { class: 'where', text: `${state.view.level.where.file}:${c.line}` }, box);
  const remove = el('button', { id: 'remove-connection', text: 'Remove the connection' }, box);
  remove.addEventListener('click', () => {
    const level = state.view.level;
    state.selectedEdge = null;
    edit('/api/connect', { file: level.where.file, box: level.box, action: 'remove', to: c.to });
  });
}

function showMessages() {
  const box = $('messages');
  box.replaceChildren();
  for (const e of state.view.errors) el('div', { class: 'error', text: e.text }, box);
  for (const w of state.view.warnings) el('div', { class: 'warning', text: w.text }, box);
  const unsaved = state.view.unsaved || [];
  $('unsaved').textContent = unsaved.length ? `unsaved: ${unsaved.join(', ')}` : '';
  $('save').disabled = unsaved.length === 0;
  $('revert').disabled = unsaved.length === 0;
  $('run').disabled = unsaved.length !== 0;
  $('run').title = unsaved.length ? 'save first: a run reads the saved files' : '';
}

function crumbs() {
  const nav = $('crumbs');
  nav.replaceChildren();
  state.view.breadcrumb.forEach((c, i, all) => {
    if (i) el('span', { class: 'sep', text: '›' }, nav);
    const a = el('a', { text: i ? `${c.name} (${c.type})` : c.name, class: i === all.length - 1 ? 'current' : '' }, nav);
    if (i !== all.length - 1) a.addEventListener('click', () => go(c.at));
  });
}

async function show(view) {
  state.view = view;
  if (state.selected && !view.level?.blocks.some((b) => b.name === state.selected)) state.selected = null;
  crumbs();
  showMessages();
  if (state.selectedEdge && view.level) {
    const c = view.level.connects.find((x) => x.to === state.selectedEdge);
    if (c) connectionRows(c); else { state.selectedEdge = null; inspect(); }
  } else inspect();
  // The signals of this level, named from the top as tf names them.
  const list = $('signals');
  list.replaceChildren();
  const prefix = view.at ? `${view.at}.` : '';
  for (const b of view.level?.blocks || [])
    for (const p of [...b.inputs, ...b.outputs]) el('option', { value: `${prefix}${b.name}.${p.name}` }, list);
  state.rendering = draw();
  await state.rendering;
  state.draws = (state.draws || 0) + 1;
  document.body.dataset.ready = `${view.at}|${state.draws}`;
}

async function load() {
  try {
    await show(await api(`/api/level?file=${encodeURIComponent(state.file)}&at=${encodeURIComponent(state.at)}`));
    if (!$('duration').value) $('duration').value = state.view.duration || '10';
  } catch (e) {
    message(e.message);
  }
}

// Connecting: an output (or the level's input) first, then an input (or
// the level's output).
function portClicked(signal, source) {
  if (source) {
    state.pending = state.pending === signal ? null : signal;
    for (const g of document.querySelectorAll('.port'))
      g.classList.toggle('pending', g.querySelector('rect')?.dataset.port === state.pending);
    $('connecting').textContent = state.pending ? `connect ${state.pending} → (click an input)` : '';
    return;
  }
  if (!state.pending) return;
  const level = state.view.level;
  const from = state.pending;
  state.pending = null;
  $('connecting').textContent = '';
  edit('/api/connect', { file: level.where.file, box: level.box, action: 'add', from, to: signal });
}

function select(name) {
  state.selectedEdge = null;
  state.selected = name;
  inspect();
  for (const g of document.querySelectorAll('.block'))
    g.classList.toggle('selected', g.dataset.block === name);
}
function enter(name) { go(state.at ? `${state.at}.${name}` : name); }
function go(at) { state.at = at; state.selected = null; load(); }

async function setParam(target, value) {
  try {
    await show(await api('/api/param', { diagram: state.file, at: state.at, target, value }));
  } catch (e) {
    message(e.message);
  }
}

// ---- runs -----------------------------------------------------------------

// A tick or a value: short, exponent notation for the small and the large.
function number(v) {
  if (v == null || !Number.isFinite(v)) return '';
  if (v === 0) return '0';
  const a = Math.abs(v);
  return a < 1e-3 || a >= 1e5 ? v.toExponential(2).replace(/\.?0+e/, 'e') : String(Number(v.toPrecision(4)));
}

function plotRun() {
  const run = state.run;
  const box = $('plots');
  if (run.columns.length < 2) return;
  if (run.plots.length === 0) {
    box.replaceChildren();
    for (let c = 1; c < run.columns.length; ++c) {
      const div = el('div', { class: 'plot', 'data-probe': run.columns[c] }, box);
      run.plots.push(new uPlot({ title: run.columns[c], width: 420, height: 200,
        scales: { x: { time: false } },
        axes: [{}, { size: 64, values: (u, ticks) => ticks.map(number) }],
        series: [{ label: 't [s]' }, { label: run.columns[c], stroke: '#1f5fbf', value: (u, v) => (v == null ? '--' : number(v)) }] },
        [[], []], div));
    }
  }
  const t = run.rows.map((r) => r[0]);
  run.plots.forEach((p, i) => {
    p.setData([t, run.rows.map((r) => r[i + 1])]);
    p.root.parentElement.dataset.points = String(run.rows.length);
  });
}

async function poll() {
  const run = state.run;
  try {
    const s = await api(`/api/run?since=${run.rows.length}`);
    run.state = s.state;
    if (s.columns) run.columns = s.columns;
    if (s.data) run.rows.push(...s.data);
    $('progress').value = s.progress || 0;
    plotRun();
    if (s.state === 'running') { setTimeout(poll, 250); return; }
    $('stop').disabled = true;
    $('run').disabled = false;
    $('asd').disabled = s.state !== 'done';
    if (s.state === 'failed') message(s.stderr || `the run failed (status ${s.status})`);
    else if (s.stderr) message(s.stderr, 'warning');
    document.body.dataset.run = s.state;
  } catch (e) {
    message(e.message);
  }
}

async function startRun() {
  const duration = Number($('duration').value);
  try {
    await api('/api/run', { diagram: state.file, duration });
  } catch (e) {
    message(e.message);
    return;
  }
  state.run = { rows: [], columns: [], state: 'running', plots: [] };
  $('plots').replaceChildren();
  document.body.dataset.run = 'running';
  $('stop').disabled = false;
  $('run').disabled = true;
  poll();
}

// ---- analyses --------------------------------------------------------------

function logPlot(parent, title, x, ys, labels, logY = true) {
  const div = el('div', { class: 'plot', 'data-plot': title }, parent);
  const series = [{ label: 'f [Hz]', value: (u, v) => (v == null ? '--' : number(v)) }];
  labels.forEach((l, i) => series.push({ label: l, stroke: ['#1f5fbf', '#b3261e', '#2e7d32', '#e07b00', '#6a1b9a'][i % 5],
    value: (u, v) => (v == null ? '--' : number(v)) }));
  const plot = new uPlot({ title, width: 420, height: 220,
    scales: { x: { time: false, distr: 3 }, y: { distr: logY ? 3 : 1 } },
    axes: [{ values: (u, t) => t.map(number) }, { size: 64, values: (u, t) => t.map(number) }],
    series }, [x, ...ys], div);
  div.dataset.points = String(x.length);
  return plot;
}

async function analysis(kind) {
  const box = $('analysis-out');
  box.replaceChildren();
  document.body.dataset.analysis = 'busy';
  try {
    const body = { kind, diagram: state.file };
    if (kind === 'tf') {
      body.in = $('tf-in').value;
      body.out = $('tf-out').value;
      if ($('tf-fmin').value) body.fmin = Number($('tf-fmin').value);
      if ($('tf-fmax').value) body.fmax = Number($('tf-fmax').value);
    }
    const r = await api('/api/analysis', body);
    state.analysis = { kind, result: r };
    if (kind === 'tf') {
      const col = (name) => r.data.map((row) => row[r.columns.indexOf(name)]);
      const f = col('f');
      logPlot(box, `|${body.out} / ${body.in}|`, f, [col('mag')], ['magnitude']);
      logPlot(box, 'phase [deg]', f, [col('phase_deg')], ['phase'], false);
    } else if (kind === 'asd') {
      const f = r.data.map((row) => row[0]);
      for (let c = 1; c < r.columns.length; ++c)
        logPlot(box, `ASD ${r.columns[c]}`, f, [r.data.map((row) => (row[c] > 0 ? row[c] : null))], [r.columns[c]]);
    } else {
      const table = el('table', { class: 'modes' }, box);
      const head = el('tr', {}, table);
      for (const h of ['#', 'f [Hz]', 'Q', 'γ [1/s]', 'stability']) el('th', { text: h }, head);
      r.modes.forEach((m, i) => {
        const tr = el('tr', {}, table);
        for (const v of [i + 1, number(m.f_hz), m.q === 'inf' ? '∞' : m.q == null ? '—' : number(m.q), number(m.gamma), m.stability])
          el('td', { text: String(v) }, tr);
      });
    }
    document.body.dataset.analysis = kind;
  } catch (e) {
    el('div', { class: 'error', text: e.message }, box);
    document.body.dataset.analysis = 'error';
  }
}

async function openResult() {
  const name = $('results').value;
  if (!name) return;
  try {
    const r = await api(`/api/result?file=${encodeURIComponent(name)}`);
    state.run = { rows: r.data, columns: r.columns, state: 'done', plots: [], file: name };
    $('plots').replaceChildren();
    plotRun();
    document.body.dataset.result = name;
  } catch (e) {
    message(e.message);
  }
}

// ---- start ----------------------------------------------------------------

async function main() {
  $('save').addEventListener('click', async () => {
    try { await api('/api/save', {}); } catch (e) { message(e.message); }
    load();
  });
  $('revert').addEventListener('click', async () => { await api('/api/revert', {}); load(); });
  $('run').addEventListener('click', startRun);
  $('stop').addEventListener('click', () => api('/api/stop', {}));
  $('canvas').addEventListener('click', () => { select(null); state.pending = null; $('connecting').textContent = ''; });
  $('bode').addEventListener('click', () => analysis('tf'));
  $('modes').addEventListener('click', () => analysis('modes'));
  $('asd').addEventListener('click', () => analysis('asd'));
  $('open-result').addEventListener('click', openResult);
  $('files').addEventListener('change', () => { state.file = $('files').value; state.at = ''; state.selected = null; $('duration').value = ''; load(); });
  try {
    state.catalogue = await api('/api/catalogue');
    const files = await api('/api/files');
    if (!state.file) state.file = (await api('/api/start')).diagram || files[0] || '';
    for (const f of files) el('option', { value: f, text: f }, $('files'));
    for (const f of await api('/api/results')) el('option', { value: f, text: f }, $('results'));
    $('files').value = state.file;
  } catch (e) {
    message(e.message);
    return;
  }
  await load();
}
main();
