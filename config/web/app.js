// tiltwin live view: the fleet (one tile per vehicle, worst first), a
// vehicle's page (tilt over the last minute, measured against predicted, and
// its alerts) and the alert log with filters. Live data come from the
// monitor's event stream /api/events ("fleet" about 10 times a second,
// "alert" per alert event); history from /api/alerts and /api/vehicles/ID.
// No library: the page must work on a control-room machine with no network.
'use strict';

const STALE_MS = 1000;      // no fleet update for this long: the data are stale
const DATA_STALE_S = 0.5;   // a vehicle whose newest state is older than this is marked stale
const RECENT = 20;          // alert events listed on the fleet page
// Worst first: the order an operator must look at them in.
const RANK = { TIP_IMMINENT: 5, TIP_WARNING: 4, DIVERGENCE: 3, STALE_TWIN: 2, STALE_PLANT: 2 };

const state = { fleet: null, lastFleet: 0, events: [], seen: new Set(), lost: true, vehicle: null };

const $ = (id) => document.getElementById(id);
const KINDS = ['TIP_WARNING', 'TIP_IMMINENT', 'DIVERGENCE', 'STALE_PLANT', 'STALE_TWIN']; // bit k of "alerts"
const COLUMNS = ['tilt_rad', 'tilt_rate_rad_s', 'pred_tilt_rad', 'static_margin_m', 'dem_j', 'fa_nm',
  'time_to_tip_s', 'state_age_s', 'estimate_age_s', 'twin_lag_s'];

// The stream's fleet event comes by columns (a third of the bytes); rows as /api/vehicles has them.
function rows(f) {
  return f.id.map((id, i) => {
    const v = { id, alerts: {} };
    for (const c of COLUMNS) v[c] = f[c][i];
    KINDS.forEach((k, b) => { if (f.alerts[i] & (1 << b)) v.alerts[k] = true; });
    return v;
  });
}

function el(tag, text, cls) {
  const e = document.createElement(tag);
  if (text !== undefined) e.textContent = text;
  if (cls) e.className = cls;
  return e;
}

const deg = (rad) => (rad === null ? '--' : (rad * 180 / Math.PI).toFixed(2) + ' deg');
const num = (x, unit, digits) => (x === null ? '--' : x.toFixed(digits) + ' ' + unit);
const secs = (ns) => (ns ? (ns / 1e9).toFixed(2) + ' s' : '');

function worst(v) {
  let best = null;
  for (const k of Object.keys(v.alerts)) if (best === null || RANK[k] > RANK[best]) best = k;
  return best;
}

// Worst alert first; then the soonest tip, then the smallest static margin.
function compare(a, b) {
  const ra = RANK[worst(a)] || 0, rb = RANK[worst(b)] || 0;
  if (ra !== rb) return rb - ra;
  const ta = a.time_to_tip_s === null ? Infinity : a.time_to_tip_s;
  const tb = b.time_to_tip_s === null ? Infinity : b.time_to_tip_s;
  if (ta !== tb) return ta - tb;
  const ma = a.static_margin_m === null ? Infinity : a.static_margin_m;
  const mb = b.static_margin_m === null ? Infinity : b.static_margin_m;
  return ma !== mb ? ma - mb : a.id - b.id;
}

function tile(v) {
  const w = worst(v);
  const t = el('a', undefined, 'tile' + (w ? ' ' + w : ''));
  t.href = '#/vehicle/' + v.id;
  t.dataset.vehicle = v.id;
  t.appendChild(el('h3', 'vehicle ' + v.id));
  t.appendChild(el('div', Object.keys(v.alerts).sort((a, b) => RANK[b] - RANK[a]).join(' ') || 'ok', 'alerts-line'));
  const dl = el('dl');
  const facts = [['tilt', deg(v.tilt_rad)], ['static margin', num(v.static_margin_m, 'm', 3)],
    ['energy margin', num(v.dem_j === null ? null : v.dem_j / 1000, 'kJ', 1)],
    ['time to tip', v.time_to_tip_s === null ? 'none' : v.time_to_tip_s.toFixed(2) + ' s']];
  for (const [k, x] of facts) {
    dl.appendChild(el('dt', k));
    dl.appendChild(el('dd', x));
  }
  t.appendChild(dl);
  // its age at the monitor, plus the time since that news came (the monitor may have stalled)
  const age = v.state_age_s === null ? null : v.state_age_s + (Date.now() - state.lastFleet) / 1000;
  if (age === null || age > DATA_STALE_S)
    t.appendChild(el('div', 'stale data: ' + (age === null ? 'no state yet' : age.toFixed(1) + ' s old'), 'stale-data'));
  return t;
}

function renderFleet() {
  const f = state.fleet;
  if (!f) return;
  const vs = f.vehicles.slice().sort(compare);
  const alerting = vs.filter((v) => worst(v) !== null).length;
  $('fleet-summary').textContent = vs.length + ' vehicles, ' + alerting + ' with active alerts (monitor ' + f.monitor_id + ')';
  $('tiles').replaceChildren(...vs.map(tile));
}

function alertRow(a, withVehicle) {
  const tr = el('tr', undefined, a.state);
  const cells = [a.alert_id];
  if (withVehicle) cells.push(a.vehicle_id);
  cells.push(a.kind, a.state, secs(a.raise_t_ns));
  if (withVehicle !== 'recent') cells.push(secs(a.clear_t_ns));
  cells.push(a.value.toPrecision(4), a.reason);
  for (const c of cells) tr.appendChild(el('td', String(c)));
  return tr;
}

function renderRecent() {
  const rows = state.events.slice(-RECENT).reverse().map((a) => alertRow(a, 'recent'));
  $('recent').replaceChildren(...rows);
}

// One alert event, from the stream or the history (each is shown once).
function addEvent(a) {
  const key = a.alert_id + ':' + a.state;
  if (state.seen.has(key)) return false;
  state.seen.add(key);
  state.events.push(a);
  state.events.sort((x, y) => x.alert_id - y.alert_id || (x.state === 'CLEARED') - (y.state === 'CLEARED'));
  return true;
}

function setStatus(s, text) {
  const e = $('status');
  e.className = 'status ' + s;
  e.dataset.state = s;
  e.textContent = text;
}

// Stale when no fleet update came for STALE_MS; lost when the stream is down.
function checkFresh() {
  if (state.lost) return;
  const age = Date.now() - state.lastFleet;
  if (age > STALE_MS) {
    setStatus('stale', 'stale: no update for ' + (age / 1000).toFixed(1) + ' s');
    if (!$('fleet-page').hidden) renderFleet(); // the tiles' ages keep counting
  } else {
    setStatus('live', 'live');
  }
}

async function getJSON(url) {
  const r = await fetch(url, { cache: 'no-store' });
  if (!r.ok) throw new Error(url + ': HTTP ' + r.status);
  return r.json();
}

async function loadHistory() {
  try {
    const j = await getJSON('/api/alerts');
    j.alerts.forEach(addEvent);
    renderRecent();
  } catch (e) {
    // the stream's status says the monitor is unreachable; nothing else to do
  }
}

function connect() {
  const es = new EventSource('/api/events');
  es.addEventListener('open', () => {
    state.lost = false;
    loadHistory();
  });
  es.addEventListener('fleet', (ev) => {
    const f = JSON.parse(ev.data);
    state.fleet = { monitor_id: f.monitor_id, vehicles: rows(f) };
    state.lastFleet = Date.now();
    checkFresh();
    if (!$('fleet-page').hidden) renderFleet();
  });
  es.addEventListener('alert', (ev) => {
    if (addEvent(JSON.parse(ev.data))) {
      renderRecent();
      if (!$('alerts-page').hidden) loadLog();
    }
  });
  es.addEventListener('error', () => {
    state.lost = true;
    setStatus('lost', 'connection lost: retrying');
  });
}

// ------------------------------------------------------------ vehicle page

function plot(canvas, h) {
  const g = canvas.getContext('2d');
  const W = canvas.width, H = canvas.height, pad = 40;
  g.clearRect(0, 0, W, H);
  if (!h || h.t_s.length < 2) {
    g.fillText('no tilt history yet', pad, H / 2);
    return;
  }
  const t1 = h.t_s[h.t_s.length - 1], t0 = t1 - 60;
  const ys = h.tilt_rad.concat(h.pred_tilt_rad).filter((y) => y !== null);
  let lo = Math.min(0, ...ys), hi = Math.max(0.01, ...ys);
  const X = (t) => pad + (W - 2 * pad) * (t - t0) / 60;
  const Y = (y) => H - pad - (H - 2 * pad) * (y - lo) / (hi - lo);
  g.strokeStyle = '#ccc';
  g.beginPath();
  g.moveTo(pad, Y(0));
  g.lineTo(W - pad, Y(0));
  g.stroke();
  g.fillStyle = '#555';
  g.fillText((hi * 180 / Math.PI).toFixed(1) + ' deg', 2, Y(hi) + 4);
  g.fillText((lo * 180 / Math.PI).toFixed(1) + ' deg', 2, Y(lo));
  g.fillText('-60 s', pad, H - 10);
  g.fillText(t1.toFixed(1) + ' s', W - pad - 30, H - 10);
  for (const [key, colour] of [['tilt_rad', '#2471a3'], ['pred_tilt_rad', '#e67e22']]) {
    g.strokeStyle = colour;
    g.beginPath();
    let pen = false;
    h[key].forEach((y, i) => {
      if (y === null || h.t_s[i] < t0) { pen = false; return; }
      if (pen) g.lineTo(X(h.t_s[i]), Y(y)); else g.moveTo(X(h.t_s[i]), Y(y));
      pen = true;
    });
    g.stroke();
  }
}

async function loadVehicle(id) {
  try {
    const j = await getJSON('/api/vehicles/' + id);
    const v = j.vehicle;
    $('vehicle-title').textContent = 'vehicle ' + v.id + ': ' +
      (j.in_fleet ? Object.keys(v.alerts).join(' ') || 'ok' : 'left the fleet (its last data)');
    const facts = [['tilt', deg(v.tilt_rad)], ['predicted tilt', deg(v.pred_tilt_rad)],
      ['static margin', num(v.static_margin_m, 'm', 3)], ['energy margin', num(v.dem_j, 'J', 0)],
      ['force-angle', num(v.fa_nm, 'N m', 0)], ['time to tip', v.time_to_tip_s === null ? 'none' : v.time_to_tip_s.toFixed(2) + ' s'],
      ['state age', num(v.state_age_s, 's', 2)], ['estimate age', num(v.estimate_age_s, 's', 2)],
      ['twin behind by', num(v.twin_lag_s, 's', 2)]];
    $('vehicle-facts').replaceChildren(...facts.map(([k, x]) => el('div', k + ': ' + x)));
    plot($('tilt-chart'), j.history);
    $('vehicle-alerts').replaceChildren(...j.alerts.slice().reverse().map((a) => alertRow(a, false)));
  } catch (e) {
    $('vehicle-title').textContent = 'vehicle ' + id + ': not in the fleet now';
  }
}

// ------------------------------------------------------------ alert log

async function loadLog() {
  const q = new URLSearchParams();
  for (const [k, v] of new FormData($('alert-filter'))) if (v !== '') q.set(k, v);
  try {
    const j = await getJSON('/api/alerts?' + q);
    $('log').replaceChildren(...j.alerts.slice().reverse().map((a) => alertRow(a, true)));
  } catch (e) {
    $('log').replaceChildren(alertRow({ alert_id: '', vehicle_id: '', kind: '', state: '', raise_t_ns: 0, clear_t_ns: 0,
      value: NaN, reason: String(e.message) }, true));
  }
}

// ------------------------------------------------------------ routes

function route() {
  const m = location.hash.match(/^#\/vehicle\/(\d+)$/);
  $('fleet-page').hidden = !!m || location.hash === '#/alerts';
  $('vehicle-page').hidden = !m;
  $('alerts-page').hidden = location.hash !== '#/alerts';
  state.vehicle = m ? m[1] : null;
  if (m) loadVehicle(m[1]);
  else if (location.hash === '#/alerts') loadLog();
  else renderFleet();
}

$('alert-filter').addEventListener('submit', (ev) => {
  ev.preventDefault();
  loadLog();
});
window.addEventListener('hashchange', route);
setInterval(checkFresh, 200);
setInterval(() => { if (state.vehicle) loadVehicle(state.vehicle); }, 1000);
connect();
route();
