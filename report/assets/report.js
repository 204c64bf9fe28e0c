// cavopt report: builds the page from the JSON data element that
// `cavopt report` embeds (report/report_data.cpp decides what is there).
// Plots with plotly.js, inlined beside this script; nothing is fetched.
(function () {
  'use strict';
  const data = JSON.parse(document.getElementById('cavopt-data').textContent);
  const PLOT_CONFIG = { displaylogo: false, responsive: true, scrollZoom: false };
  // The page's state for tests and for the curious: plots made, plots pending.
  const state = { plotsDrawn: 0, plotsPending: 0, errors: [] };
  window.cavoptReport = state;

  // ---- small helpers ------------------------------------------------------
  function el(tag, attrs, children) {
    const e = document.createElement(tag);
    for (const [k, v] of Object.entries(attrs || {})) {
      if (v === undefined || v === null) continue;
      if (k === 'text') e.textContent = v;
      else if (k === 'className') e.className = v;
      else if (k.startsWith('on')) e.addEventListener(k.slice(2), v);
      else e.setAttribute(k, v);
    }
    for (const c of [].concat(children || [])) {
      if (c === null || c === undefined) continue;
      e.appendChild(typeof c === 'string' ? document.createTextNode(c) : c);
    }
    return e;
  }
  function rowsOf(table) {  // {columns, rows} -> [{col: value}]
    return table.rows.map(r => Object.fromEntries(table.columns.map((c, i) => [c, r[i]])));
  }
  const YES_NO = new Set(['converged', 'impacted', 'kept']);
  function cell(col, v) {
    if (YES_NO.has(col) && (v === 0 || v === 1)) return v ? 'yes' : 'no';
    return fmt(v);
  }
  function fmt(v) {
    if (v === null || v === undefined) return '';
    if (typeof v !== 'number') return String(v);
    if (Number.isInteger(v)) return String(v);
    const a = Math.abs(v);
    if (a !== 0 && (a < 1e-3 || a >= 1e6)) return v.toExponential(3);
    return String(Number(v.toPrecision(5)));
  }
  function median(xs) {
    const s = xs.filter(x => typeof x === 'number').sort((a, b) => a - b);
    if (!s.length) return null;
    const m = Math.floor(s.length / 2);
    return s.length % 2 ? s[m] : (s[m - 1] + s[m]) / 2;
  }
  function quantile(xs, q) {  // linear between order statistics
    const s = xs.slice().sort((a, b) => a - b);
    if (!s.length) return null;
    const p = (s.length - 1) * q, i = Math.floor(p);
    return i + 1 < s.length ? s[i] + (p - i) * (s[i + 1] - s[i]) : s[i];
  }
  function duration(seconds) {
    if (typeof seconds !== 'number') return '';
    if (seconds < 120) return seconds.toFixed(1) + ' s';
    if (seconds < 7200) return (seconds / 60).toFixed(1) + ' min';
    return (seconds / 3600).toFixed(2) + ' h';
  }

  // Labels with units: the case parameters' and the case table's come with
  // the data (from the C++ tables); the other tables' names carry their unit
  // (spec: SI at interfaces, the unit in the name), shown in brackets.
  const UNITS = [['_mj_m2', 'MJ/m²'], ['_w_m2', 'W/m²'], ['_kg_m3', 'kg/m³'], ['_deg_s', 'deg/s'],
    ['_kpa', 'kPa'], ['_km', 'km'], ['_mps', 'm/s'], ['_deg', 'deg'], ['_kg', 'kg'], ['_m2', 'm²'],
    ['_gj', 'GJ'], ['_seconds', 's'], ['_s', 's'], ['_m', 'm'], ['_g', 'g']];
  const NAMES = { position: '#', job_id: 'job', job_status: 'status' };
  function label(name) {
    if (data.labels[name]) return data.labels[name];
    if (NAMES[name]) return NAMES[name];
    if (name.startsWith('dJ/d ')) {  // per unit of the parameter's key
      const p = label(name.slice(5)), at = p.indexOf(' [');
      return at < 0 ? 'dJ/d ' + p : `dJ/d ${p.slice(0, at)} [1/${p.slice(at + 2, -1)}]`;
    }
    for (const [suffix, unit] of UNITS) {
      if (name.endsWith(suffix) && name.length > suffix.length) {
        return name.slice(0, -suffix.length).replace(/_/g, ' ') + ' [' + unit + ']';
      }
    }
    return name.replace(/_/g, ' ');
  }

  // ---- plots --------------------------------------------------------------
  // A plot is made when its study is opened (a large database has dozens).
  function plotBox(title) {
    return el('div', { className: 'plot', 'data-title': title });
  }
  function draw(div, traces, layout) {
    state.plotsPending += 1;
    const base = {
      title: { text: div.getAttribute('data-title'), font: { size: 13 } },
      margin: { l: 64, r: 16, t: 36, b: 48 }, hovermode: 'closest',
      legend: { font: { size: 10 }, orientation: 'h', x: 0, y: -0.27, yanchor: 'top' }, font: { size: 11 },
    };
    const first = !div.classList.contains('drawn');
    return Plotly.react(div, traces, Object.assign(base, layout), PLOT_CONFIG).then(() => {
      if (first) { div.classList.add('drawn'); state.plotsDrawn += 1; }
      state.plotsPending -= 1;
    }, e => { state.plotsPending -= 1; state.errors.push(String(e)); throw e; });
  }
  function axis(title, extra) {
    const a = Object.assign({ title: { text: title }, zeroline: false }, extra || {});
    if (a.type === 'log') a.exponentformat = 'power';  // 1e-5 as 10^-5, not "10µ"
    return a;
  }

  // ---- the run ------------------------------------------------------------
  function runSection() {
    const runs = rowsOf(data.runs);
    const counts = rowsOf(data.status_counts);
    const total = counts.reduce((s, c) => s + c.cases, 0);
    const sec = el('section', { id: 'run' }, [el('h2', { text: 'The run' })]);
    if (!runs.length) {
      sec.appendChild(el('p', { className: 'note', text: 'No run is recorded (cases solved one by one with cavopt solve --db).' }));
    } else {
      const first = runs[0].started_at, last = runs[runs.length - 1].finished_at;
      const busy = runs.reduce((s, r) => s + (r.duration_s || 0), 0);
      sec.appendChild(el('p', {}, [
        `${runs.length} run${runs.length > 1 ? 's' : ''} from ${first} to ${last || '(still running)'}; `,
        `${duration(busy)} of running in all, on ${[...new Set(runs.map(r => r.workers))].join('/')} worker(s).`]));
      sec.appendChild(simpleTable(runs, ['run_id', 'study', 'started_at', 'finished_at', 'duration_s',
        'workers', 'outcome', 'jobs_done', 'jobs_failed', 'shard', 'shard_count'], 'runs'));
    }
    sec.appendChild(el('p', {}, [`${total} case${total === 1 ? '' : 's'}: ` + counts.map(c =>
      `${c.cases} ${c.status}` + (c.status === 'done' ? ` (${c.converged || 0} converged)` : '')).join(', ') + '.']));
    return sec;
  }
  function simpleTable(rows, cols, cls) {
    cols = cols.filter(c => rows.some(r => r[c] !== null && r[c] !== undefined));
    return el('table', { className: 'plain ' + (cls || '') }, [
      el('thead', {}, el('tr', {}, cols.map(c => el('th', { text: label(c) })))),
      el('tbody', {}, rows.map(r => el('tr', {}, cols.map(c =>
        el('td', { className: typeof r[c] === 'number' ? '' : 'text', text: cell(c, r[c]) }))))),
    ]);
  }

  // ---- one study ----------------------------------------------------------
  function studySection(study, index) {
    const cases = rowsOf(study.cases);
    shortLabels(cases);
    const params = study.parameters.map(p => p.key);
    const byStatus = {};
    for (const c of cases) byStatus[c.job_status] = (byStatus[c.job_status] || 0) + 1;
    const details = el('details', { className: 'study', id: 'study-' + study.name, 'data-study': study.name });
    if (index === 0) details.open = true;
    details.appendChild(el('summary', {}, [study.name, el('span', { className: 'counts',
      text: `${study.description} · ${cases.length} cases: ` +
        Object.entries(byStatus).map(([s, n]) => `${n} ${s}`).join(', ') })]));
    const body = el('div', { className: 'body' });
    details.appendChild(body);
    body.appendChild(el('p', { className: 'note', text: `Study file ${study.file_path || '(none)'}; registered ${study.created_at}` +
      (study.last_run_at ? `, last run ${study.last_run_at}` : '') +
      (params.length ? `. Swept: ${params.map(label).join(', ')}.` : '.') }));

    const selection = new Set(cases.filter(c => data.trajectories[c.job_id]).slice(0, 3).map(c => c.job_id));
    const trajectoryPlots = [];
    const redrawTrajectories = () => drawTrajectories(trajectoryPlots, cases, selection);
    body.appendChild(el('h3', { text: 'Cases' }));
    body.appendChild(el('p', { className: 'note', text: 'Click a heading to sort; tick "plot" to overlay a case\'s trajectory below. Margins are positive inside the limit.' }));
    body.appendChild(caseTable(cases, params, selection, redrawTrajectories));

    const pending = [];  // plots made when the study opens
    const optimized = cases.filter(c => !data.flights[c.job_id]);  // a flight's J is its plan's
    const tradePlots = tradeCurves(study, optimized);
    if (tradePlots.length) {
      body.appendChild(el('h3', { text: 'Trade curves' }));
      body.appendChild(el('p', { className: 'note', text: 'J and its unweighted terms against each swept parameter, along each line of cases that differ in that parameter alone.' }));
      body.appendChild(el('div', { className: 'plots' }, tradePlots.map(p => p.div)));
      pending.push(...tradePlots.map(p => p.draw));
    }
    if (cases.some(c => data.trajectories[c.job_id])) {
      body.appendChild(el('h3', { text: 'Trajectories' }));
      const clear = el('button', { text: 'clear', onclick: () => {
        selection.clear(); syncBoxes(details, selection); redrawTrajectories(); } });
      const all = el('button', { text: 'all', onclick: () => {
        cases.forEach(c => { if (data.trajectories[c.job_id]) selection.add(c.job_id); });
        syncBoxes(details, selection); redrawTrajectories(); } });
      body.appendChild(el('div', { className: 'controls' }, ['Solutions at their LGL nodes; the cases ticked in the table.', clear, all]));
      for (const spec of TRAJECTORY_PLOTS) trajectoryPlots.push({ spec, div: plotBox(spec.title) });
      body.appendChild(el('div', { className: 'plots' }, trajectoryPlots.map(p => p.div)));
      pending.push(redrawTrajectories);
    }
    const refined = cases.filter(c => data.mesh_passes[c.job_id]);
    if (refined.length) {
      body.appendChild(el('h3', { text: 'Mesh refinement' }));
      body.appendChild(el('p', { className: 'note', text: `${refined.length} case(s) on adaptive meshes: each pass's largest relative error estimate and mesh size (pass 0 is the starting mesh).` }));
      const m = meshPlots(refined);
      body.appendChild(el('div', { className: 'plots' }, m.map(p => p.div)));
      pending.push(...m.map(p => p.draw));
    }
    const flights = cases.filter(c => data.flights[c.job_id]);
    if (flights.length) {
      body.appendChild(el('h3', { text: 'Guided flights' }));
      const g = guidancePlots(flights);
      body.appendChild(g.summary);
      body.appendChild(el('div', { className: 'plots' }, g.plots.map(p => p.div)));
      pending.push(...g.plots.map(p => p.draw));
    }
    const fp = study.footprints && study.footprints.rows ? rowsOf(study.footprints) : [];
    if (fp.length) {
      body.appendChild(el('h3', { text: 'Footprints' }));
      body.appendChild(el('p', { className: 'note', text: 'Each footprint on the ground: downrange and crossrange from the entry point (left of the heading positive), each ray\'s reachable end joined as the boundary, the entry and the thesis\'s target (2799.7 km downrange).' }));
      const plots = footprintPlots(fp);
      body.appendChild(el('div', { className: 'plots' }, plots.map(p => p.div)));
      pending.push(...plots.map(p => p.draw));
    }
    if ((study.searches || []).length) {
      body.appendChild(el('h3', { text: 'Design searches' }));
      body.appendChild(el('p', { className: 'note', text: 'Each search\'s path (the objective and the first constraint\'s output at each evaluation, feasible ones filled), each frontier\'s brackets (the feasible end, with a bar to the other end), and each adaptive sweep\'s trade curve with its breakpoints shaded (orange: a watched bound starts or stops holding; blue: J jumps between optima; grey: the curve ends).' }));
      const s = searchPlots(study.searches);
      body.appendChild(s.table);
      body.appendChild(el('div', { className: 'plots' }, s.plots.map(p => p.div)));
      pending.push(...s.plots.map(p => p.draw));
    }
    const solved = cases.filter(c => c.total_iterations !== null && c.total_iterations !== undefined);
    if (solved.length) {
      body.appendChild(el('h3', { text: 'Solver statistics' }));
      const s = solverStatistics(study, solved);
      body.appendChild(s.table);
      body.appendChild(el('div', { className: 'plots' }, s.plots.map(p => p.div)));
      pending.push(...s.plots.map(p => p.draw));
    }
    body.appendChild(failureSection(study));

    let drawn = false;
    const drawAll = () => {
      if (drawn || !details.open) return;
      drawn = true;
      pending.forEach(f => f());
    };
    details.addEventListener('toggle', drawAll);
    details.drawAll = drawAll;
    return details;
  }

  // A legend names a case by what sets it apart in its study: the label's
  // words that every case shares are left out.
  function shortLabels(cases) {
    const words = cases.map(c => (c.label || '').split(' ').filter(w => w));
    const common = words.length ? words[0].filter(w => words.every(ws => ws.includes(w))) : [];
    cases.forEach((c, i) => {
      const own = words[i].filter(w => !common.includes(w)).join(' ');
      c.short = own || (words[i].length ? 'base case' : `job ${c.job_id}`);
    });
  }

  function syncBoxes(details, selection) {
    details.querySelectorAll('input.pick').forEach(b => { b.checked = selection.has(Number(b.value)); });
  }

  // ---- the case table -----------------------------------------------------
  function caseTable(cases, params, selection, onPick) {
    const has = c => cases.some(r => r[c] !== null && r[c] !== undefined);
    const cols = ['position', 'job_id', 'label', 'job_status', ...params,
      ...data.figure_columns.filter(has), ...params.map(p => 'dJ/d ' + p).filter(has)];
    const numeric = c => cases.some(r => typeof r[c] === 'number');
    const thead = el('thead', {}, el('tr', {}, [el('th', { className: 'text', text: 'plot' }),
      ...cols.map(c => el('th', { className: numeric(c) ? '' : 'text', text: label(c), 'data-col': c }))]));
    const tbody = el('tbody');
    const rowOf = new Map();
    for (const r of cases) {
      const box = data.trajectories[r.job_id]
        ? el('input', { type: 'checkbox', className: 'pick', value: String(r.job_id),
          onchange: e => { if (e.target.checked) selection.add(r.job_id); else selection.delete(r.job_id); onPick(); } })
        : null;
      if (box) box.checked = selection.has(r.job_id);
      const tr = el('tr', { 'data-job': String(r.job_id) }, [el('td', { className: 'text' }, box),
        ...cols.map(c => {
          const td = el('td', { className: typeof r[c] === 'number' ? '' : 'text', text: cell(c, r[c]) });
          if (c === 'job_status') {
            td.classList.add('status-' + r[c]);
            if (r.failure_reason) td.title = r.failure_reason;
          }
          if (c === 'certificate' && r[c]) {
            td.classList.add('cert-' + r[c]);
            if (r.certificate_detail) td.title = r.certificate_detail;
          }
          if (c === 'start' && r.seed) td.title = r.seed;
          return td;
        })]);
      rowOf.set(r, tr);
      tbody.appendChild(tr);
    }
    const table = el('table', { className: 'cases' }, [thead, tbody]);
    thead.querySelectorAll('th[data-col]').forEach(th => th.addEventListener('click', () => {
      const c = th.getAttribute('data-col');
      const dir = th.getAttribute('aria-sort') === 'ascending' ? -1 : 1;
      thead.querySelectorAll('th').forEach(h => h.removeAttribute('aria-sort'));
      th.setAttribute('aria-sort', dir > 0 ? 'ascending' : 'descending');
      const key = r => r[c];
      const sorted = cases.slice().sort((a, b) => {
        const x = key(a), y = key(b);
        if (x === y) return 0;
        if (x === null || x === undefined) return 1;   // empty cells last either way
        if (y === null || y === undefined) return -1;
        return (typeof x === 'number' && typeof y === 'number' ? x - y : String(x).localeCompare(String(y))) * dir;
      });
      sorted.forEach(r => tbody.appendChild(rowOf.get(r)));
    }));
    return el('div', { className: 'scroll' }, table);
  }

  // ---- trade curves -------------------------------------------------------
  const TERMS = [['cost_J', 'J', 'solid'], ['term1', 'Term1', 'dot'], ['term2', 'Term2', 'dash'], ['term3', 'Term3', 'dashdot']];
  // A parameter's axis title: its unit, or what it is when it has none.
  function parameterAxis(p, kind) {
    const l = label(p);
    if (l.includes('[')) return l;
    return l + (kind === 'integer' ? ' [count]' : ' [dimensionless]');
  }
  function tradeCurves(study, cases) {
    const numeric = study.parameters.filter(p => p.kind === 'number' || p.kind === 'integer');
    const all = study.parameters.map(p => p.key);
    const usable = cases.filter(c => typeof c.cost_J === 'number' && c.converged === 1);
    const plots = [];
    for (const { key: p, kind } of numeric) {
      // Lines: the cases that agree in every other swept parameter. A case
      // with the parameter unset (Q_max none) is drawn across its line.
      const groups = new Map(), unset = new Map();
      for (const c of usable) {
        const key = JSON.stringify(all.filter(q => q !== p).map(q => c[q]));
        if (c[p] === null || c[p] === undefined) { unset.set(key, c); continue; }
        if (!groups.has(key)) groups.set(key, []);
        groups.get(key).push(c);
      }
      const lines = [...groups.entries()].filter(([, g]) => new Set(g.map(c => c[p])).size > 1);
      if (!lines.length) continue;
      const traces = [];
      const others = all.filter(q => q !== p && new Set(usable.map(c => c[q])).size > 1);
      lines.forEach(([key, line], li) => {
        line.sort((a, b) => a[p] - b[p]);
        const suffix = lines.length > 1 ? ' (' + others.map(q => `${q}=${fmt(line[0][q])}`).join(', ') + ')' : '';
        const group = lines.length > 1 ? String(li) : undefined;
        for (const [col, name, dash] of TERMS) {
          traces.push({ x: line.map(c => c[p]), y: line.map(c => c[col]), name: name + suffix,
            mode: 'lines+markers', line: { dash }, legendgroup: group, text: line.map(c => c.label),
            hovertemplate: `%{text}<br>${label(p)} = %{x}<br>${name} = %{y:.5g}<extra></extra>` });
        }
        const free = unset.get(key);
        if (free) {
          const x = [line[0][p], line[line.length - 1][p]];
          traces.push({ x, y: [free.cost_J, free.cost_J], name: `J with ${p} none${suffix}`, mode: 'lines',
            line: { dash: 'dot', color: '#555', width: 1 }, legendgroup: group,
            hovertemplate: `${free.label}<br>J = ${fmt(free.cost_J)}<extra></extra>` });
        }
      });
      // Weights swept over decades read better on a log axis.
      const xs = lines.flatMap(([, l]) => l.map(c => c[p]));
      const logX = Math.min(...xs) > 0 && Math.max(...xs) / Math.min(...xs) >= 50;
      const div = plotBox(`J against ${label(p)}`);
      plots.push({ div, draw: () => draw(div, traces, {
        xaxis: axis(parameterAxis(p, kind) + (logX ? ' (log)' : ''), logX ? { type: 'log' } : {}),
        yaxis: axis('J, terms [dimensionless] (log)', { type: 'log' }) }) });
    }
    return plots;
  }

  // ---- trajectories -------------------------------------------------------
  const TRAJECTORY_PLOTS = [
    { title: 'Altitude against time', x: 't_s', y: 'altitude_km', xl: 'time [s]', yl: 'altitude [km]' },
    { title: 'Dynamic pressure against time', x: 't_s', y: 'q_kpa', xl: 'time [s]', yl: 'q [kPa]' },
    { title: 'Altitude against energy', x: 'energy_gj', y: 'altitude_km', xl: 'energy [GJ]', yl: 'altitude [km]' },
    { title: 'Ground track', x: 'downtrack_km', y: 'crosstrack_signed_km', xl: 'downtrack [km]', yl: 'crosstrack [km]' },
    { title: 'Angle of attack', x: 't_s', y: 'alpha_deg', xl: 'time [s]', yl: 'α [deg]' },
    { title: 'Bank angle', x: 't_s', y: 'sigma_deg', xl: 'time [s]', yl: 'σ [deg]' },
    { title: 'Heating rate', x: 't_s', y: 'qdot_w_m2', xl: 'time [s]', yl: 'heat rate [MW/m²]', scale: 1e-6 },
    { title: 'Heat load', x: 't_s', y: 'heat_load_mj_m2', xl: 'time [s]', yl: 'heat load [MJ/m²]' },
  ];
  function drawTrajectories(plots, cases, selection) {
    const chosen = cases.filter(c => selection.has(c.job_id) && data.trajectories[c.job_id]);
    for (const { spec, div } of plots) {
      const traces = chosen.map(c => {
        const t = data.trajectories[c.job_id];
        const s = spec.scale || 1;
        return { x: t[spec.x], y: t[spec.y].map(v => v === null ? null : v * s), name: c.short + (c.converged === 0 ? ' (not converged)' : ''),
          mode: 'lines+markers', marker: { size: 3 }, line: { width: 1.5 },
          hovertemplate: `${c.label}<br>${spec.xl} = %{x:.4g}<br>${spec.yl} = %{y:.4g}<extra></extra>` };
      });
      draw(div, traces, { xaxis: axis(spec.xl), yaxis: axis(spec.yl), showlegend: true });
    }
  }

  // ---- mesh refinement ----------------------------------------------------
  function meshPlots(refined) {
    const legend = refined.length <= 12;
    const series = (y, hover) => refined.map(c => {
      const m = data.mesh_passes[c.job_id];
      return { x: m.pass, y: m[y], name: c.short, mode: 'lines+markers', marker: { size: 4 },
        text: m.nodes.map((n, i) => `${m.segments[i]} segments, ${n} nodes, ${m.iterations[i]} it`),
        hovertemplate: `${c.label}<br>pass %{x}<br>${hover} %{y:.3g}<br>%{text}<extra></extra>` };
    });
    const ediv = plotBox('Mesh error against pass');
    const etraces = series('max_error', 'max error');
    const tol = refined.map(c => c.mesh_tolerance_used).find(v => typeof v === 'number');
    const last = Math.max(...refined.map(c => data.mesh_passes[c.job_id].pass.slice(-1)[0]));
    if (typeof tol === 'number') {
      etraces.push({ x: [0, last], y: [tol, tol], name: `tolerance ${fmt(tol)}`, mode: 'lines',
        line: { dash: 'dash', color: '#b3261e' }, hoverinfo: 'name' });
    }
    const ndiv = plotBox('Mesh size against pass');
    return [
      { div: ediv, draw: () => draw(ediv, etraces, { xaxis: axis('refinement pass [count]'),
        yaxis: axis('largest relative error [dimensionless] (log)', { type: 'log' }), showlegend: legend }) },
      { div: ndiv, draw: () => draw(ndiv, series('nodes', 'nodes'), { xaxis: axis('refinement pass [count]'),
        yaxis: axis('mesh nodes [count]'), showlegend: legend }) },
    ];
  }

  // ---- design searches ----------------------------------------------------
  function footprintPlots(rows) {
    const names = [...new Set(rows.map(r => r.footprint))];
    return names.map(name => {
      const mine = rows.filter(r => r.footprint === name && r.downrange_km !== null);
      const xs = mine.map(r => r.downrange_km), ys = mine.map(r => r.crossrange_km);
      if (xs.length) { xs.push(xs[0]); ys.push(ys[0]); }
      const div = plotBox(`footprint ${name}`);
      const traces = [
        { x: xs, y: ys, name: 'reachable boundary', mode: 'lines+markers',
          text: mine.map(r => `${r.side} ray ${r.azimuth_deg} deg: ${r.state}, job ${r.feasible_job_id}`) },
        { x: [0], y: [0], name: 'entry point', mode: 'markers', marker: { symbol: 'triangle-up', size: 10 } },
        { x: [2799.689], y: [0], name: 'thesis target', mode: 'markers', marker: { symbol: 'star', size: 12 } }];
      return { div, draw: () => draw(div, traces, { xaxis: axis('downrange [km]'),
        yaxis: axis('crossrange [km]', { scaleanchor: 'x' }) }) };
    });
  }

  function searchPlots(searches) {
    const head = ['search', 'kind', 'question', 'state', 'result', 'evaluations', 'solves', 'answer', 'objective'];
    const rows = searches.map(x => rowsOf(x.search)[0]);
    const table = el('table', {}, [el('tr', {}, head.map(h => el('th', { text: h }))),
      ...rows.map(r => el('tr', {}, [r.name, r.kind, r.definition, r.state, r.result || r.reason || '',
        r.evaluations, r.solves, r.best_variables || '', fmt(r.best_objective)].map(v => el('td', { text: String(v === null ? '' : v) }))))]);
    const plots = [];
    searches.forEach((x, i) => {
      const r = rows[i];
      const steps = rowsOf(x.steps).filter(p => p.evaluation > 0);
      if (r.kind === 'adaptive') {
        // The trade curve (each case's solution, polished after the sweep;
        // the first solves the sweep read, dotted), its breakpoints marked:
        // each bracket a shaded band.
        const pts = steps.filter(p => p.solution_J !== null);
        const sampled = steps.filter(p => p.objective !== null);
        if (!pts.length) return;
        const bps = x.breakpoints && x.breakpoints.rows ? rowsOf(x.breakpoints) : [];
        const div = plotBox(`${r.name}: trade curve`);
        const name = JSON.parse(r.variables || '[""]')[0];
        const shapes = bps.map(b => ({ type: 'rect', xref: 'x', yref: 'paper', x0: b.lo, x1: b.hi, y0: 0, y1: 1,
          fillcolor: b.kind === 'active_set' ? '#f4a582' : b.kind === 'jump' ? '#92c5de' : '#bababa',
          opacity: 0.5, line: { width: 0 } }));
        const marks = bps.map(b => 0.5 * (b.lo + b.hi));
        const why = bps.map(b => b.kind === 'active_set'
          ? `${JSON.parse(b.bounds_added || '[]').map(a => a + ' starts to hold').concat(
              JSON.parse(b.bounds_removed || '[]').map(a => a + ' stops holding')).join(', ')}`
          : b.kind === 'jump' ? 'J jumps between optima' : `the curve ends (${b.other_result} on the ${b.solved_end === 'lo' ? 'upper' : 'lower'} side)`);
        const traces = [{ x: pts.map(p => p.x0), y: pts.map(p => p.solution_J), name: 'J', mode: 'lines+markers',
          text: pts.map(p => `job ${p.job_id}`) },
          { x: sampled.map(p => p.x0), y: sampled.map(p => p.objective), name: 'J as sampled (first solve)',
            mode: 'lines', line: { dash: 'dot', width: 1 } },
          { x: marks, y: marks.map(() => Math.min(...pts.map(p => p.solution_J))), name: 'breakpoints', mode: 'markers',
            marker: { symbol: 'x', size: 10 }, text: bps.map((b, k) => `(${fmt(b.lo)}, ${fmt(b.hi)}]: ${why[k]}`) }];
        plots.push({ div, draw: () => draw(div, traces, { xaxis: axis(label(name)), yaxis: axis('J [dimensionless] (log)', { type: 'log' }),
          shapes }) });
      } else if (r.kind === 'optimize') {
        const div = plotBox(`${r.name}: path`);
        const cons = JSON.parse(r.constraints || '[]');
        const traces = [{ x: steps.map(p => p.evaluation), y: steps.map(p => p.objective), name: 'objective',
          mode: 'lines+markers', marker: { symbol: steps.map(p => p.feasible ? 'circle' : 'circle-open'), size: 8 } }];
        if (cons.length) traces.push({ x: steps.map(p => p.evaluation), y: steps.map(p => p.c0), name: cons[0],
          mode: 'lines+markers', yaxis: 'y2', line: { dash: 'dot' } });
        plots.push({ div, draw: () => draw(div, traces, { xaxis: axis('evaluation [count]'), yaxis: axis('objective'),
          yaxis2: axis(cons[0] || '', { overlaying: 'y', side: 'right', type: 'log' }) }) });
      } else {
        const pts = rowsOf(x.frontier);
        const swept = pts.length && pts[0].swept_parameter;
        const div = plotBox(`${r.name}: frontier`);
        const xs = pts.map((p, k) => swept ? p.swept_value : k);
        plots.push({ div, draw: () => draw(div, [{ x: xs, y: pts.map(p => p.feasible_value), name: 'feasible end',
          mode: 'lines+markers', text: pts.map(p => p.state),
          error_y: { type: 'data', symmetric: false, array: pts.map(() => 0),
            arrayminus: pts.map(p => (p.feasible_value !== null && p.other_value !== null) ? p.feasible_value - p.other_value : 0) } }],
          { xaxis: axis(swept ? label(swept) : 'point'), yaxis: axis(label(pts.length ? pts[0].searched_parameter : '')) }) });
      }
    });
    return { table, plots };
  }

  // ---- guided flights -----------------------------------------------------
  function guidancePlots(flights) {
    const misses = flights.filter(c => typeof c.downtrack_miss_km === 'number');
    const radial = misses.map(c => Math.hypot(c.downtrack_miss_km, c.crosstrack_miss_km));
    const cep = radial.length ? median(radial) : null, p90 = radial.length ? quantile(radial, 0.9) : null;
    const summary = el('p', {}, [`${flights.length} flights; ${misses.length} with a miss recorded` +
      (cep !== null ? `: CEP (median miss) ${fmt(cep)} km, 90th percentile ${fmt(p90)} km, largest ${fmt(Math.max(...radial))} km.` : '.')]);
    const plots = [];
    const fdiv = plotBox('Flown trajectories');
    plots.push({ div: fdiv, draw: () => draw(fdiv, flights.map(c => {
      const f = data.flights[c.job_id];
      return { x: f.downtrack_km, y: f.altitude_km, name: c.short, mode: 'lines', line: { width: 1 },
        hovertemplate: `${c.label}<br>downtrack %{x:.1f} km<br>altitude %{y:.2f} km<extra></extra>` };
    }), { xaxis: axis('downtrack [km]'), yaxis: axis('altitude [km]'), showlegend: flights.length <= 20 }) });

    const mdiv = plotBox('Miss at impact');
    const circle = (r, name, dash) => {
      const a = [...Array(73).keys()].map(i => i * 5 * Math.PI / 180);
      return { x: a.map(t => r * Math.cos(t)), y: a.map(t => r * Math.sin(t)), name, mode: 'lines',
        line: { dash, width: 1, color: '#777' }, hoverinfo: 'name' };
    };
    const mtraces = [{ x: misses.map(c => c.downtrack_miss_km), y: misses.map(c => c.crosstrack_miss_km),
      text: misses.map(c => c.short), name: 'flights', mode: 'markers', marker: { size: 6 },
      hovertemplate: '%{text}<br>downtrack %{x:.3g} km<br>crosstrack %{y:.3g} km<extra></extra>' }];
    if (cep !== null) {
      mtraces.push(circle(cep, `CEP ${fmt(cep)} km`, 'solid'));
      mtraces.push(circle(p90, `90 % ${fmt(p90)} km`, 'dash'));
    }
    plots.push({ div: mdiv, draw: () => draw(mdiv, mtraces, { xaxis: axis('downtrack miss [km]'),
      yaxis: axis('crosstrack miss [km]', { scaleanchor: 'x' }) }) });

    const cdiv = plotBox('Re-solve time against the cycle');
    const ctraces = flights.map(c => {
      const y = data.cycles[c.job_id] || { t_s: [], solve_seconds: [], status: [] };
      return { x: y.t_s, y: y.solve_seconds, text: y.status, name: c.short, mode: 'markers',
        marker: { size: 4 }, hovertemplate: `${c.label}<br>t = %{x:.0f} s<br>solve %{y:.3f} s<br>%{text}<extra></extra>` };
    });
    const cycle = flights.map(c => c.cycle_length_s).find(v => typeof v === 'number');
    const tmax = Math.max(0, ...flights.map(c => (data.cycles[c.job_id] || { t_s: [] }).t_s.slice(-1)[0] || 0));
    if (typeof cycle === 'number') {
      ctraces.push({ x: [0, tmax], y: [cycle, cycle], name: `cycle ${fmt(cycle)} s`, mode: 'lines',
        line: { dash: 'dash', color: '#b3261e' }, hoverinfo: 'name' });
    }
    plots.push({ div: cdiv, draw: () => draw(cdiv, ctraces, { xaxis: axis('flight time [s]'),
      yaxis: axis('re-solve wall time [s] (log)', { type: 'log' }), showlegend: flights.length <= 20 }) });
    return { summary, plots };
  }

  // ---- solver statistics --------------------------------------------------
  function solverStatistics(study, solved) {
    const attempts = rowsOf(study.attempts);
    const kinds = ['cold', 'warm'];
    const rows = kinds.map(k => {
      const a = attempts.filter(x => x.seeding === k);
      return { seeding: k, attempts: a.length, converged: a.filter(x => x.outcome === 'converged').length,
        median_iterations: median(a.map(x => x.iterations)), median_wall_s: median(a.map(x => x.wall_seconds)),
        total_wall_s: a.reduce((s, x) => s + (x.wall_seconds || 0), 0) };
    }).filter(r => r.attempts > 0);
    const table = el('div', {}, [el('p', { className: 'note', text: 'Every attempt of the study\'s cases (a case may be solved from several starts); cold = from the program\'s own guess, warm = from a neighbour\'s solution.' }),
      simpleTable(rows, ['seeding', 'attempts', 'converged', 'median_iterations', 'median_wall_s', 'total_wall_s'])]);
    const bars = (col, title, yl) => {
      const div = plotBox(title);
      const traces = kinds.map(k => {
        const c = solved.filter(x => x.start === k);
        return { x: c.map(x => x.short), y: c.map(x => x[col]), name: k, type: 'bar',
          hovertemplate: `%{x}<br>${yl} %{y:.4g}<extra>${k}</extra>` };
      }).filter(t => t.x.length);
      return { div, draw: () => draw(div, traces, { xaxis: axis('case', { type: 'category', tickangle: -45, automargin: true }),
        yaxis: axis(yl), barmode: 'group' }) };
    };
    return { table, plots: [bars('total_iterations', 'Iterations per case', 'Ipopt iterations, all rungs [count]'),
      bars('total_seconds', 'Time per case', 'solve time [s]')] };
  }

  // ---- failures -----------------------------------------------------------
  function failureSection(study) {
    const sec = el('div', { className: 'failures' }, [el('h3', { text: `Failed cases (${study.failures.length})` })]);
    if (!study.failures.length) {
      sec.appendChild(el('p', { className: 'note', text: 'None: every case has a converged solution.' }));
      return sec;
    }
    for (const f of study.failures) {
      const box = el('div', { className: 'failure', 'data-job': String(f.job_id) }, [
        el('p', {}, [el('b', { text: `job ${f.job_id} ${f.label}` }),
          ` — ${f.status}${f.solve_status ? ', ' + f.solve_status : ''}${f.ipopt_status ? ' (' + f.ipopt_status + ')' : ''}`]),
        f.failure_reason ? el('p', { text: 'Reason: ' + f.failure_reason }) : null,
        simpleTable(rowsOf(f.attempts), ['attempt', 'start', 'outcome', 'reason', 'iterations', 'wall_seconds', 'cost_J'])]);
      if (f.log) {
        box.appendChild(el('p', { className: 'note', text: f.log.found
          ? `The last ${f.log.lines} lines of attempt ${f.log.attempt}'s Ipopt log (${f.log.file}):`
          : `Attempt ${f.log.attempt}'s Ipopt log ${f.log.file} is not beside the database.` }));
        if (f.log.found) box.appendChild(el('pre', { className: 'log', text: f.log.tail }));
      }
      sec.appendChild(box);
    }
    return sec;
  }

  // ---- the page -----------------------------------------------------------
  function build() {
    app.textContent = '';
    app.appendChild(el('header', { className: 'page' }, [el('h1', { text: data.title }),
      el('div', { className: 'meta', text: `${data.database} (schema v${data.schema_version}) · written ${data.generated_at} by ${data.program}` +
        (data.study_filter ? ` · study ${data.study_filter}` : '') })]));
    app.appendChild(el('nav', { className: 'toc' }, [el('a', { href: '#run', text: 'The run' }),
      ...data.studies.map(s => el('a', { href: '#study-' + s.name, text: s.name, onclick: () => {
        const d = document.getElementById('study-' + s.name); d.open = true; } }))]));
    const main = el('main');
    app.appendChild(main);
    main.appendChild(runSection());
    main.appendChild(el('h2', { text: 'Studies' }));
    const sections = data.studies.map(studySection);
    sections.forEach(s => main.appendChild(s));
    sections.forEach(s => s.drawAll());
  }
  const app = document.getElementById('app');
  try {
    build();
  } catch (e) {
    state.errors.push(String(e));
    app.appendChild(el('pre', { text: 'The report could not be built: ' + e }));
    throw e;
  }
})();
