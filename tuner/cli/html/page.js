// The page of `ringtune html`: reads the report's points from #ringtune-data, draws a scatter
// matrix (objectives) with plotly.js and parallel coordinates (gains and objectives, SVG) with
// d3, links their brushes, and shows a card for a clicked point. When the scatter matrix has
// drawn, the root element gets data-ringtune-points="N" (N front points drawn); when the
// parallel coordinates have drawn after it and the browser has painted them,
// data-ringtune-parcoords="N". Each also makes a performance mark (ringtune-points,
// ringtune-parcoords). On any script error the root element gets data-ringtune-error="message"
// instead.
(function () {
  'use strict';
  var root = document.documentElement;
  var started = performance.now();

  // An error's message and where it was raised (the first frame of its stack).
  function describeError(e) {
    if (!e || !e.message) return String(e);
    var frame = String(e.stack || '').split('\n')[1];
    return e.message + (frame ? ' (' + frame.trim() + ')' : '');
  }
  function fail(message) {
    root.removeAttribute('data-ringtune-points');
    root.setAttribute('data-ringtune-error', String(message));
    var el = document.getElementById('error');
    if (el) {
      el.textContent = 'The page failed: ' + message;
      el.hidden = false;
    }
  }
  window.onerror = function (message, source, line, column, error) {
    fail(error ? describeError(error) : message + (line ? ' (line ' + line + ')' : ''));
    return false;
  };
  window.addEventListener('unhandledrejection', function (e) {
    fail(describeError(e.reason));
  });

  var FAMILY_COLOURS = ['#1f77b4', '#2ca02c', '#9467bd', '#8c564b', '#17becf', '#bcbd22'];
  var KNEE = '#d62728', BASELINE = '#000000', PENALISED = '#ff7f0e', FILTERED = '#d9d9d9';

  var D, P, families, objectives, gainDims;
  var state = { ranges: {}, splomSel: null, hidePenalised: false, log: false };
  var pc, sp;

  function $(id) { return document.getElementById(id); }
  function el(tag, attrs, text) {
    var e = document.createElement(tag);
    for (var k in attrs || {}) e.setAttribute(k, attrs[k]);
    if (text !== undefined) e.textContent = text;
    return e;
  }
  function fmt(v) { return typeof v === 'number' ? Number(v.toPrecision(6)).toString() : String(v); }
  function withUnit(v, unit) { return fmt(v) + (unit ? ' ' + unit : ''); }
  function shellWord(s) {
    return /^[A-Za-z0-9_\/.+=:,@%-]+$/.test(s) ? s : "'" + s.replace(/'/g, "'\\''") + "'";
  }
  function familyColour(f) {
    return families.length === 1 ? FAMILY_COLOURS[0] : FAMILY_COLOURS[f % FAMILY_COLOURS.length];
  }
  function familyName(f) { return families[f].name; }
  // The --gains text of a point, from the report's number text.
  function gainsText(p) {
    return D.gain_names.map(function (n) { return n + '=' + p.gains[n]; }).join(',');
  }
  function tick10(k) { return k >= -3 && k <= 3 ? String(Math.pow(10, k)) : '1e' + k; }

  // The searched gains of any family, with bounds; a gain fixed in every family is left out.
  function gainDimensions() {
    var byName = {};
    families.forEach(function (fam) {
      fam.gains.forEach(function (g) {
        if (g.fixed) return;
        var d = byName[g.name];
        if (!d) byName[g.name] = { name: g.name, min: g.min, max: g.max, log: g.log };
        else { d.min = Math.min(d.min, g.min); d.max = Math.max(d.max, g.max); d.log = d.log && g.log; }
      });
    });
    return D.gain_names.filter(function (n) { return byName[n]; }).map(function (n) { return byName[n]; });
  }
  // A null gain (vref_max: no cap) is drawn at the top of its axis.
  function gainValue(p, d) {
    if (p.gains[d.name] === 'null') return d.max;
    return parseFloat(p.gains[d.name]);
  }

  // The parallel coordinates' axes: key, name, the label's second line, the value of a point,
  // and for a gain its bounds (a log scale where they are log); an objective's axis spans the
  // values drawn.
  function axes() {
    var list = gainDims.map(function (d) {
      var note = d.log ? 'log' : 'linear';
      if (d.name === 'vref_max') note += ', null at the top';
      return { key: 'gain:' + d.name, name: d.name, note: note, log: d.log, bounds: [d.min, d.max],
               value: function (p) { return gainValue(p, d); } };
    });
    objectives.forEach(function (o, k) {
      list.push({ key: 'objective:' + o.name, name: o.name, note: o.unit ? '(' + o.unit + ')' : '',
                  log: false, value: function (p) { return p.objectives[k]; } });
    });
    return list;
  }

  function inRanges(v, cr) {
    if (!cr || cr.length === 0) return true;
    if (typeof cr[0] === 'number') cr = [cr];
    for (var i = 0; i < cr.length; ++i) if (v >= cr[i][0] && v <= cr[i][1]) return true;
    return false;
  }
  var AX;
  function passesParcoords(p) {
    for (var a = 0; a < AX.length; ++a) {
      if (!inRanges(AX[a].value(p), state.ranges[AX[a].key])) return false;
    }
    return true;
  }
  function visible(p) { return !(state.hidePenalised && p.penalised); }
  function passes(p) {
    return visible(p) && passesParcoords(p) && (state.splomSel === null || state.splomSel[p.i]);
  }

  // The rows of the parallel coordinates: the visible front points, then the baselines.
  var rows;
  function parcoordsRows() {
    rows = P.filter(visible).concat(families.map(function (fam) { return fam.baseline; }));
  }
  // How a row's line is drawn: its layer (higher layers are drawn on top: the knee and the
  // baseline last), colour, width and opacity; penalised points are dashed.
  var BRUSHED_OUT = '#e3e3e3';
  function lineStyle(p) {
    if (p.index < 0) return { layer: 4, colour: BASELINE, width: 2.5, opacity: 1 };
    if (!passesParcoords(p)) return { layer: 0, colour: BRUSHED_OUT, width: 1, opacity: 0.7 };
    if (state.splomSel !== null && !state.splomSel[p.i]) return { layer: 1, colour: FILTERED, width: 1, opacity: 0.9 };
    if (p.knee) return { layer: 5, colour: KNEE, width: 3, opacity: 1 };
    return { layer: 2, colour: p.penalised && families.length === 1 ? PENALISED : familyColour(p.family),
             width: 1.2, opacity: 0.75 };
  }
  function lineTitle(p) {
    var what = p.index < 0 ? 'baseline' : (p.knee ? 'knee, id ' : 'id ') + p.id;
    if (families.length > 1) what += ' (' + familyName(p.family) + ')';
    return what + (p.penalised ? ', penalised' : '') + ': click for its card';
  }

  // The scatter matrix: SVG scatter traces on a grid of subplots, one panel per pair of
  // objectives (x: objective j on axis x<j+1>, y: objective i > j on axis y<i+1>), the lower
  // triangle. Each panel has one trace per family, then the knees, then the baselines; the
  // first panel's traces come first. splomTraces[t] lists the points of trace t.
  var splomTraces, PANEL_PAIRS;
  function panelPairs() {
    var pairs = [];
    for (var i = 1; i < objectives.length; ++i) for (var j = 0; j < i; ++j) pairs.push([j, i]);
    if (objectives.length === 1) pairs.push([0, 0]);
    return pairs;
  }
  function axisName(k) { return k === 0 ? '' : String(k + 1); }
  function splomTrace(list, pair, first, base) {
    var t = {
      type: 'scatter', mode: 'markers', cliponaxis: false,
      xaxis: 'x' + axisName(pair[0]), yaxis: 'y' + axisName(pair[1]),
      x: list.map(function (p) { return p.objectives[pair[0]]; }),
      y: list.map(function (p) { return p.objectives[pair[1]]; }),
      showlegend: first, unselected: { marker: { color: FILTERED, opacity: 1 } }
    };
    for (var k in base) t[k] = base[k];
    t.legendgroup = base.name;
    return t;
  }
  function splomData() {
    var groups = [];
    families.forEach(function (fam, f) {
      var list = P.filter(function (p) { return p.family === f && visible(p); });
      groups.push({ list: list, base: {
        name: families.length === 1 ? 'front points' : fam.name,
        customdata: list.map(function (p) { return p.i; }),
        text: list.map(function (p) { return 'id ' + p.id + (p.penalised ? ' (penalised)' : ''); }),
        hovertemplate: '%{text}<br>%{xaxis.title.text}: %{x}<br>%{yaxis.title.text}: %{y}<extra>' +
          (families.length === 1 ? '' : fam.name) + '</extra>',
        marker: {
          size: 6, line: { width: 0 },
          color: list.map(function (p) { return p.penalised && families.length === 1 ? PENALISED : familyColour(f); }),
          symbol: list.map(function (p) { return p.penalised ? 'x' : 'circle'; })
        } } });
    });
    var knees = P.filter(function (p) { return p.knee && visible(p); });
    groups.push({ list: knees, base: {
      name: 'knee', customdata: knees.map(function (p) { return p.i; }),
      text: knees.map(function (p) { return 'knee, id ' + p.id + (families.length > 1 ? ' (' + familyName(p.family) + ')' : ''); }),
      hovertemplate: '%{text}<extra></extra>',
      marker: { size: 14, symbol: 'star', color: KNEE, line: { width: 1, color: '#fff' } } } });
    var bases = families.map(function (fam) { return fam.baseline; });
    groups.push({ list: bases, base: {
      name: 'baseline', customdata: bases.map(function (b) { return 'baseline:' + b.family; }),
      text: bases.map(function (b) { return 'baseline' + (families.length > 1 ? ' (' + familyName(b.family) + ')' : ''); }),
      hovertemplate: '%{text}<extra></extra>',
      marker: { size: 12, symbol: 'diamond', color: BASELINE } } });
    var data = [];
    splomTraces = [];
    PANEL_PAIRS.forEach(function (pair, k) {
      groups.forEach(function (g) {
        splomTraces.push(g.list);
        data.push(splomTrace(g.list, pair, k === 0, g.base));
      });
    });
    return data;
  }
  function splomSelected() {
    return splomTraces.map(function (list) {
      var s = [];
      list.forEach(function (p, j) {
        if (p.index < 0 || (passesParcoords(p) && (state.splomSel === null || state.splomSel[p.i]))) s.push(j);
      });
      return s;
    });
  }
  function splomLayout() {
    var n = Math.max(1, objectives.length - 1), gap = 0.04;
    var size = (1 - gap * (n - 1)) / n;
    var layout = { dragmode: 'select', clickmode: 'event', hovermode: 'closest',
                   margin: { l: 80, r: 10, t: 10, b: 60 }, showlegend: true, plot_bgcolor: '#eef1f5',
                   legend: { orientation: 'v', x: 0.99, xanchor: 'right', y: 0.99, yanchor: 'top',
                             bgcolor: 'rgba(255,255,255,0.8)', bordercolor: '#ccc', borderwidth: 1 } };
    var single = objectives.length === 1;
    objectives.forEach(function (o, k) {
      var title = o.name + (o.unit ? ' (' + o.unit + ')' : '');
      // Column k (x: objective k) and row k (y: objective k, counted from the top from 1).
      var col = single ? 0 : k, row = single ? 0 : k - 1;
      var ax = { type: state.log ? 'log' : 'linear', automargin: true, title: { text: title, standoff: 4 },
                 zeroline: false, gridcolor: '#fff' };
      if (single || k < objectives.length - 1) {
        var x = JSON.parse(JSON.stringify(ax));
        x.domain = [col * (size + gap), col * (size + gap) + size];
        x.anchor = 'y' + axisName(objectives.length - 1);
        layout['xaxis' + axisName(k)] = x;
      }
      if (single || k > 0) {
        var y = JSON.parse(JSON.stringify(ax));
        var top = 1 - row * (size + gap);
        y.domain = [top - size, top];
        y.anchor = 'x';
        layout['yaxis' + axisName(k)] = y;
      }
    });
    return layout;
  }

  function updateCounter() {
    var n = 0;
    P.forEach(function (p) { if (passes(p)) ++n; });
    var c = $('counter');
    c.textContent = n + ' of ' + P.length + ' points';
    c.setAttribute('data-shown', String(n));
    var hidden = P.filter(function (p) { return !visible(p); }).length;
    if (hidden > 0) c.textContent += ' (' + hidden + ' penalised hidden)';
  }
  // After a brush: grey the other view's points, recount.
  function linkViews() {
    updateCounter();
    if (pcDrawn) styleLines();
    return Plotly.restyle(sp, { selectedpoints: splomSelected() });
  }

  // The parallel coordinates: an SVG drawn by d3 in #parcoords, one vertical axis per searched
  // gain and per objective (d3.axisLeft on a linear or log scale), one path per row, and a
  // d3.brushY on each axis. A brush keeps the points whose value on its axis lies in its
  // range (state.ranges[key] = [[lo, hi]], in the axis's units); brushes on several axes keep
  // the points in all of them.
  var PC_MARGIN = { top: 44, right: 56, bottom: 30, left: 56 }, PC_LABEL_STEP = 26;
  var pcDrawn = false, pcAxes = [], pcPaths = null;
  function axisDomain(a) {
    if (a.bounds) return a.bounds.slice();
    var lo = Infinity, hi = -Infinity;
    rows.forEach(function (p) {
      var v = a.value(p);
      if (isFinite(v)) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
    });
    if (!(lo <= hi)) return [0, 1];
    if (lo === hi) { var pad = lo === 0 ? 1 : Math.abs(lo) * 0.1; return [lo - pad, hi + pad]; }
    return [lo, hi];
  }
  // An axis is log if its gain's bounds are log, or, with the log-axes box checked, if it is an
  // objective's whose values drawn are all above zero.
  function axisIsLog(a) {
    if (a.bounds || !state.log) return a.log;
    var d = axisDomain(a);
    return d[0] > 0;
  }
  function axisNote(v) {
    return v.a.note + (v.log && !v.a.bounds ? (v.a.note ? ', ' : '') + 'log' : '');
  }
  function axisScale(v, height) {
    var s = (v.log ? d3.scaleLog() : d3.scaleLinear()).domain(axisDomain(v.a)).range([height, 0]);
    if (!v.log && !v.a.bounds) s.nice(6);
    return s.clamp(true);
  }
  // A tick's text: up to six significant digits, in exponent form below 1e-3 and from 1e5.
  function tickText(t) {
    var a = Math.abs(t);
    if (a === 0 || (a >= 1e-3 && a < 1e5)) return Number(t.toPrecision(6)).toString();
    return t.toExponential().replace('e+', 'e');
  }
  // A log axis is ticked at the powers of ten within it (at d3's own ticks, labelled where d3
  // labels them, if it spans less than one); a linear one at about six round values.
  function axisOf(v, height) {
    var axis = d3.axisLeft(v.scale);
    if (v.log) {
      var dom = v.scale.domain(), ticks = [];
      var first = Math.ceil(Math.log10(dom[0]) - 1e-9), last = Math.floor(Math.log10(dom[1]) + 1e-9);
      for (var k = first; k <= last; ++k) ticks.push(Math.pow(10, k));
      if (ticks.length >= 2) {
        axis.tickValues(ticks).tickFormat(function (t) { return tick10(Math.round(Math.log10(t))); });
      } else {
        var shown = v.scale.tickFormat(4);
        axis.ticks(4).tickFormat(function (t) { return shown(t) === '' ? '' : tickText(t); });
      }
    } else {
      axis.ticks(Math.max(3, Math.round(height / 55))).tickFormat(tickText);
    }
    return axis;
  }
  function linePath(p) {
    return 'M' + pcAxes.map(function (v) { return v.x.toFixed(1) + ',' + v.scale(v.a.value(p)).toFixed(1); }).join('L');
  }
  // Colours and orders the lines: the brushed-out ones at the back, the knee and the baseline
  // on top.
  function styleLines() {
    pcPaths.each(function (p) {
      var st = lineStyle(p);
      p.layer = st.layer;
      this.setAttribute('stroke', st.colour);
      this.setAttribute('stroke-width', st.width);
      this.setAttribute('stroke-opacity', st.opacity);
      if (p.penalised && st.layer >= 2) this.setAttribute('stroke-dasharray', '5 3');
      else this.removeAttribute('stroke-dasharray');
    });
    pcPaths.sort(function (a, b) { return a.layer - b.layer || a.row - b.row; });
  }
  // Shows the range of state.ranges on an axis's brush (or no brush), without an event that
  // would read the range back from pixels.
  function showBrush(v) {
    var r = state.ranges[v.a.key];
    v.brushG.call(v.brush.move, r ? [v.scale(r[0][1]), v.scale(r[0][0])] : null);
    showRange(v);
  }
  // Under a brushed axis: the brush's range, to three significant digits.
  function showRange(v) {
    var r = state.ranges[v.a.key];
    var three = function (x) { return tickText(Number(x.toPrecision(3))); };
    v.rangeText.text(r ? three(r[0][0]) + ' to ' + three(r[0][1]) : '');
  }
  function onBrush(v, ev) {
    if (!ev.sourceEvent) return;  // moved by showBrush: state.ranges already holds the range
    if (ev.selection) {
      state.ranges[v.a.key] = [[v.scale.invert(ev.selection[1]), v.scale.invert(ev.selection[0])]];
    } else {
      delete state.ranges[v.a.key];
    }
    showRange(v);
    if (ev.type === 'end') linkViews();
    else { updateCounter(); styleLines(); }
  }
  // The axes' labels: a gain's or objective's name, and under it the axis's scale or unit.
  function addLabels(axisG, stagger) {
    var label = axisG.append('text').attr('class', 'pc-label').attr('text-anchor', 'middle')
      .attr('y', function (v, k) { return -26 - (stagger && k % 2 === 1 ? PC_LABEL_STEP : 0); });
    label.append('tspan').attr('x', 0).text(function (v) { return v.a.name; });
    label.append('tspan').attr('class', 'pc-note').attr('x', 0).attr('dy', '1.2em').text(axisNote);
    return label;
  }
  // The widths of the axes' labels in pixels, measured in a hidden SVG.
  function measureLabels() {
    var svg = d3.select(pc).append('svg').attr('class', 'pc').style('visibility', 'hidden');
    var widths = [];
    addLabels(svg.selectAll('g').data(AX.map(function (a) { return { a: a, log: axisIsLog(a) }; })).join('g'), false)
      .each(function () { widths.push(this.getBBox().width); });
    svg.remove();
    return widths;
  }
  // Draws the view in margins wide enough for the first and last axis labels, with the labels
  // on two staggered rows when neighbouring ones would overlap.
  function drawParcoords() {
    parcoordsRows();
    rows.forEach(function (p, k) { p.row = k; });
    var w = measureLabels(), n = w.length;
    var width = Math.max(480, pc.clientWidth), height = pc.clientHeight || 420;
    var left = Math.max(PC_MARGIN.left, Math.ceil(w[0] / 2) + 4);
    var right = Math.max(PC_MARGIN.right, Math.ceil(w[n - 1] / 2) + 4);
    var gap = n > 1 ? (width - left - right) / (n - 1) : Infinity, stagger = false;
    for (var k = 1; k < n; ++k) if ((w[k - 1] + w[k]) / 2 + 8 > gap) stagger = true;
    var top = PC_MARGIN.top + (stagger ? PC_LABEL_STEP : 0);
    var innerW = width - left - right, innerH = height - top - PC_MARGIN.bottom;
    var x = d3.scalePoint().domain(AX.map(function (a) { return a.key; })).range([0, innerW]);
    pcAxes = AX.map(function (a) {
      var v = { a: a, x: x(a.key), log: axisIsLog(a) };
      v.scale = axisScale(v, innerH);
      return v;
    });
    d3.select(pc).selectAll('*').remove();
    var svg = d3.select(pc).append('svg').attr('class', 'pc').attr('width', width).attr('height', height);
    var g = svg.append('g').attr('transform', 'translate(' + left + ',' + top + ')');
    pcPaths = g.append('g').attr('class', 'pc-lines').selectAll('path').data(rows).join('path')
      .attr('d', linePath).attr('fill', 'none')
      .on('click', function (ev, p) { showCard(p); });
    pcPaths.append('title').text(lineTitle);
    styleLines();
    var axisG = g.selectAll('g.pc-axis').data(pcAxes).join('g').attr('class', 'pc-axis')
      .attr('data-key', function (v) { return v.a.key; })
      .attr('transform', function (v) { return 'translate(' + v.x.toFixed(1) + ',0)'; });
    axisG.each(function (v) { d3.select(this).call(axisOf(v, innerH)); });
    addLabels(axisG, stagger);
    axisG.append('text').attr('class', 'pc-range').attr('text-anchor', 'middle').attr('y', innerH + 22)
      .each(function (v) { v.rangeText = d3.select(this); });
    axisG.append('g').attr('class', 'pc-brush').each(function (v) {
      v.brush = d3.brushY().extent([[-11, 0], [11, innerH]])
        .on('start brush end', function (ev) { onBrush(v, ev); });
      v.brushG = d3.select(this).call(v.brush);
      showBrush(v);
    });
    return Promise.resolve();
  }
  // Brushes an axis (a gain's or objective's name) to [lo, hi] in its units, exactly, or
  // clears its brush (lo null); for a test or the console.
  function brushAxis(name, lo, hi) {
    var v = pcAxes.filter(function (w) { return w.a.name === name; })[0];
    if (!v) throw new Error('no axis ' + JSON.stringify(name) + ' in the parallel coordinates');
    if (lo === null || lo === undefined) delete state.ranges[v.a.key];
    else state.ranges[v.a.key] = [[lo, hi]];
    showBrush(v);
    return linkViews();
  }

  function drawSplom() {
    var data = splomData();
    var sel = splomSelected();
    data.forEach(function (t, k) { t.selectedpoints = sel[k]; });
    return Plotly.react(sp, data, splomLayout(), { responsive: true });
  }
  function draw() {
    updateCounter();
    return Promise.all(pcDrawn ? [drawParcoords(), drawSplom()] : [drawSplom()]);
  }

  function table(head, body) {
    var t = el('table');
    if (head) {
      var tr = el('tr');
      head.forEach(function (h) { tr.appendChild(el('th', {}, h)); });
      t.appendChild(tr);
    }
    body.forEach(function (r) {
      var tr = el('tr', r.cls ? { 'class': r.cls } : {});
      r.cells.forEach(function (c, k) { tr.appendChild(el('td', k > 0 ? { 'class': 'num' } : {}, c)); });
      t.appendChild(tr);
    });
    return t;
  }
  function copyButton(target) {
    var b = el('button', { type: 'button' }, 'copy');
    b.addEventListener('click', function () {
      var text = target.textContent;
      var done = function () { b.textContent = 'copied'; setTimeout(function () { b.textContent = 'copy'; }, 1500); };
      if (navigator.clipboard && navigator.clipboard.writeText) {
        navigator.clipboard.writeText(text).then(done, function () { legacyCopy(target); done(); });
      } else { legacyCopy(target); done(); }
    });
    return b;
  }
  function legacyCopy(target) {
    var r = document.createRange();
    r.selectNodeContents(target);
    var s = window.getSelection();
    s.removeAllRanges();
    s.addRange(r);
    document.execCommand('copy');
  }

  function traceOf(p) {
    var key = p.index < 0 ? 'baseline' : p.index;
    for (var i = 0; i < D.traces.length; ++i) {
      var t = D.traces[i];
      if (t.point === key && (t.family === undefined ? 0 : t.family) === p.family) return t;
    }
    return null;
  }

  function showCard(p) {
    var card = $('card');
    card.innerHTML = '';
    card.hidden = false;
    card.setAttribute('data-point', p.index < 0 ? 'baseline' : String(p.id));
    var close = el('button', { type: 'button', 'class': 'close' }, 'close');
    close.addEventListener('click', function () { card.hidden = true; });
    card.appendChild(close);
    var title = p.index < 0 ? 'The baseline' : 'Point id ' + p.id + ' (pareto[' + p.index + '])';
    if (p.knee) title += ', the knee';
    if (families.length > 1) title += ' of ' + familyName(p.family);
    card.appendChild(el('h3', {}, title));
    if (p.penalised) {
      card.appendChild(el('p', { 'class': 'penalised' },
        'Penalised: ' + p.reasons.join('; ') + '. Its objectives include the penalty values.'));
    }

    card.appendChild(el('h4', {}, 'Gains (full precision, as in the report) '));
    var gains = el('pre', { id: 'card-gains' }, gainsText(p));
    card.lastChild.appendChild(copyButton(gains));
    card.appendChild(gains);
    card.appendChild(table(null, D.gain_names.map(function (n) { return { cells: [n, p.gains[n]] }; })));

    card.appendChild(el('h4', {}, 'Objectives'));
    var rowsO = objectives.map(function (o, k) { return { cells: [o.name, withUnit(p.objectives[k], o.unit)] }; });
    var total = families[p.family].scenarios;
    rowsO.push({ cells: ['settled', p.settled + ' of ' + total + ' scenarios'], cls: p.settled < total ? 'unsettled' : '' });
    rowsO.push({ cells: ['feasible', p.feasible ? 'yes' : 'no (violation ' + fmt(p.violation) + ')'] });
    if (p.index >= 0) rowsO.push({ cells: ['dominates the baseline', p.dominates_baseline ? 'yes' : 'no'] });
    if (p.flags.length) rowsO.push({ cells: ['flags', p.flags.join(', ')] });
    card.appendChild(table(null, rowsO));

    card.appendChild(el('h4', {}, 'Command '));
    var command;
    if (D.kind === 'pareto') {
      command = 'ringtune pick ' + shellWord(D.report) + ' --point ' + (p.index < 0 ? 'baseline' : p.id);
    } else {
      command = "ringtune evaluate CONFIG --gains '" + gainsText(p) + "'";
    }
    var cmd = el('pre', { id: 'card-command' }, command);
    card.lastChild.appendChild(copyButton(cmd));
    card.appendChild(cmd);
    if (D.kind !== 'pareto') {
      card.appendChild(el('p', {}, 'CONFIG: the config of family ' + familyName(p.family) +
        ' (pick reads the reports of tune and sanity; a compare report holds each family\'s front).'));
    }

    var trace = traceOf(p);
    if (trace) {
      card.appendChild(el('h4', {}, 'Base scenario ' + trace.scenario + ' (' + trace.termination +
        '; every ' + trace.stride + ' of the samples at dt = ' + trace.dt + ' s)'));
      var div = el('div', { id: 'card-trace', style: 'height: 340px' });
      card.appendChild(div);
      Plotly.newPlot(div, [
        { x: trace.t, y: trace.ring_error, name: 'ring error (m)', line: { color: '#1f77b4', width: 1.2 } },
        { x: trace.t, y: trace.saturation, name: 'max |u_d,i| / ubar_i', yaxis: 'y2',
          line: { color: '#d62728', width: 1 } }
      ], {
        margin: { l: 50, r: 10, t: 10, b: 40 }, showlegend: true, legend: { orientation: 'h', y: 1.12 },
        grid: { rows: 2, columns: 1, subplots: [['xy'], ['xy2']] },
        xaxis: { title: { text: 't (s)' } },
        yaxis: { title: { text: 'ring error (m)' } },
        yaxis2: { title: { text: 'saturation' } },
        shapes: [{ type: 'line', xref: 'paper', x0: 0, x1: 1, yref: 'y2', y0: 1, y1: 1,
                   line: { dash: 'dot', color: '#888', width: 1 } }]
      }, { displayModeBar: false });
      card.appendChild(el('p', {}, 'Saturation: above the dotted line at 1 the designed control exceeds its limit on some axis.'));
    } else if (D.kind === 'pareto') {
      card.appendChild(el('p', {}, 'No trace embedded for this point: write the page with --traces ' +
        (p.index < 0 ? 'baseline' : p.id) + ' to draw its base scenario.'));
    } else {
      card.appendChild(el('p', {}, 'No trace embedded for this point: the page of a compare report ' +
        'holds the base-scenario traces of each family\'s knee and baseline.'));
    }

    if (p.per_scenario) {
      card.appendChild(el('h4', {}, 'Per-scenario metrics (this build, on the ' +
        (D.kind === 'pareto' ? 'report\'s config)' : 'config of family ' + familyName(p.family) + ')')));
      var head = ['scenario'].concat(D.metrics.map(function (m) { return m.name + (m.unit ? ' (' + m.unit + ')' : ''); }));
      var body = p.per_scenario.map(function (r, s) {
        var cells = [D.scenarios[s]];
        for (var k = 0; k < D.metrics.length; ++k) cells.push(fmt(r[k]));
        var settled = r[D.metrics.length], diverged = r[D.metrics.length + 1];
        if (diverged) cells[0] += ' (diverged)';
        else if (!settled) cells[0] += ' (not settled)';
        return { cells: cells, cls: settled && !diverged ? '' : 'unsettled' };
      });
      var wrap = el('div', { 'class': 'scroll', id: 'card-scenarios' });
      wrap.appendChild(table(head, body));
      card.appendChild(wrap);
    }
  }

  function describe() {
    $('kind').textContent = D.kind === 'pareto' ? 'Pareto front' : 'compare of ' + families.map(function (f) { return f.name; }).join(' and ');
    $('report').textContent = D.report;
    var pen = P.filter(function (p) { return p.penalised; }).length;
    $('summary').textContent = P.length + ' front points, ' + objectives.length + ' objectives (' +
      objectives.map(function (o) { return o.name; }).join(', ') + '), all minimised; ' + pen +
      ' penalised (a scenario that did not settle or diverged, or infeasible), drawn as x.';
    var hv = [];
    families.forEach(function (fam) {
      var h = fam.hypervolume;
      if (!h || h.value === undefined) return;
      hv.push((families.length > 1 ? fam.name + ': ' : '') + fmt(h.value));
    });
    var norm = D.normalization || (families[0].hypervolume || {}).normalization;
    var text = 'Hypervolume ' + (hv.length ? hv.join(', ') : 'not in the report');
    if (D.hypervolume_verdict && D.hypervolume_verdict.winner) text += ' (larger: ' + D.hypervolume_verdict.winner + ')';
    if (norm) {
      text += ', of the normalised objectives: ' + norm.rule + (/\.\s*$/.test(norm.rule) ? '' : '.');
      if (norm.scales) {
        text += ' Scales: ' + objectives.map(function (o) { return o.name + ' ' + withUnit(norm.scales[o.name], o.unit); }).join(', ') + '.';
      }
    }
    var ref = (families[0].hypervolume || {}).reference_point_units;
    if (ref) text += ' Reference point: ' + objectives.map(function (o) { return o.name + ' ' + withUnit(ref[o.name], o.unit); }).join(', ') + '.';
    $('hypervolume').textContent = text;
    if (D.warning) { $('warning').textContent = D.warning; $('warning').hidden = false; }
    var legend = $('legend');
    var items = families.length === 1 ? [['front point', FAMILY_COLOURS[0]], ['penalised', PENALISED]]
      : families.map(function (fam, f) { return [fam.name, familyColour(f)]; });
    items = items.concat([['knee', KNEE], ['baseline', BASELINE], ['filtered by the other view', FILTERED]]);
    items.forEach(function (it) {
      var s = el('span');
      s.appendChild(el('i', { style: 'background:' + it[1] }));
      s.appendChild(document.createTextNode(it[0]));
      legend.appendChild(s);
    });
  }

  function prepare() {
    D = JSON.parse($('ringtune-data').textContent);
    families = D.families;
    objectives = D.objectives;
    families.forEach(function (fam, f) {
      fam.scenarios = D.kind === 'pareto' ? D.scenarios_total : fam.scenarios;
      fam.baseline.family = f;
    });
    P = D.points;
    P.forEach(function (p, i) {
      p.i = i;
      p.knee = families[p.family].knee === p.index;
    });
    P.concat(families.map(function (fam) { return fam.baseline; })).forEach(function (p) {
      var total = families[p.family].scenarios;
      p.reasons = [];
      if (p.settled < total) p.reasons.push(total - p.settled + ' of ' + total + ' scenarios did not settle');
      p.flags.forEach(function (f) { if (/^diverged/.test(f)) p.reasons.push(f.replace(':', ': ') + ' scenarios diverged'); });
      if (!p.feasible) p.reasons.push('infeasible (violation ' + fmt(p.violation) + ')');
      p.penalised = p.reasons.length > 0;
    });
    gainDims = gainDimensions();
    AX = axes();
    PANEL_PAIRS = panelPairs();
  }

  function pointOf(customdata) {
    if (typeof customdata === 'string' && customdata.indexOf('baseline:') === 0) {
      return families[Number(customdata.slice(9))].baseline;
    }
    return P[customdata];
  }

  // The next task after the browser's next frame (its style, layout and paint).
  function afterPaint() {
    return new Promise(function (resolve) {
      requestAnimationFrame(function () { setTimeout(resolve, 0); });
    });
  }
  // Draws the parallel coordinates once the browser has painted the scatter matrix; once it has
  // painted them too, sets data-ringtune-parcoords="N" (N front points drawn there) on the root
  // element.
  function drawParcoordsLater() {
    return afterPaint().then(function () {
      return drawParcoords();
    }).then(afterPaint).then(function () {
      pcDrawn = true;
      $('parcoords-wait').hidden = true;
      // Redrawn at the width of its box when that changes (the window, or the card opening).
      var resizing = null, drawnWidth = pc.clientWidth;
      new ResizeObserver(function () {
        if (pc.clientWidth === drawnWidth) return;
        clearTimeout(resizing);
        resizing = setTimeout(function () { drawnWidth = pc.clientWidth; drawParcoords(); }, 100);
      }).observe(pc);
      if (!root.hasAttribute('data-ringtune-error')) {
        root.setAttribute('data-ringtune-parcoords-ms', String(Math.round(performance.now() - started)));
        root.setAttribute('data-ringtune-parcoords', String(rows.length - families.length));
        performance.mark('ringtune-parcoords');
      }
    });
  }

  // The clicked point's customdata, or a knee's or baseline's whose marker is under the mouse
  // in the same panel (plotly's hover may pick a nearby dot over the larger star or diamond).
  function markedUnder(ev) {
    var pt = ev.points[0], e = ev.event;
    if (!e || !pt.data || !pt.xaxis || !pt.yaxis) return pt.customdata;
    var r = sp.getBoundingClientRect();
    var mx = e.clientX - r.left - pt.xaxis._offset, my = e.clientY - r.top - pt.yaxis._offset;
    var best = pt.customdata, bestDistance = Infinity;
    sp.data.forEach(function (t) {
      if ((t.name !== 'knee' && t.name !== 'baseline') || t.xaxis !== pt.data.xaxis || t.yaxis !== pt.data.yaxis) return;
      t.x.forEach(function (x, j) {
        var d = Math.hypot(pt.xaxis.d2p(x) - mx, pt.yaxis.d2p(t.y[j]) - my);
        if (d <= t.marker.size / 2 + 1 && d < bestDistance) { best = t.customdata[j]; bestDistance = d; }
      });
    });
    return best;
  }

  function main() {
    prepare();
    describe();
    pc = $('parcoords');
    sp = $('splom');
    return draw().then(function () {
      sp.on('plotly_selected', function (ev) {
        if (!ev || !ev.points) return;
        state.splomSel = {};
        ev.points.forEach(function (pt) {
          if (typeof pt.customdata === 'number') state.splomSel[pt.customdata] = true;
        });
        linkViews();
      });
      sp.on('plotly_deselect', function () {
        state.splomSel = null;
        linkViews();
      });
      sp.on('plotly_click', function (ev) {
        if (ev && ev.points && ev.points.length) showCard(pointOf(markedUnder(ev)));
      });
      $('hide-penalised').addEventListener('change', function (e) {
        state.hidePenalised = e.target.checked;
        draw();
      });
      $('log-axes').addEventListener('change', function (e) {
        state.log = e.target.checked;
        var update = {};
        Object.keys(sp._fullLayout).forEach(function (k) {
          if (/^[xy]axis\d*$/.test(k)) update[k + '.type'] = state.log ? 'log' : 'linear';
        });
        Plotly.relayout(sp, update);
        if (pcDrawn) drawParcoords();
      });
      $('reset').addEventListener('click', function () {
        state.ranges = {};
        state.splomSel = null;
        draw();
      });
      $('goto').addEventListener('change', function (e) {
        var v = e.target.value.trim();
        if (v === 'baseline') return showCard(families[0].baseline);
        for (var i = 0; i < P.length; ++i) if (String(P[i].id) === v) return showCard(P[i]);
        e.target.value = v + ' (no such id)';
      });
      if (!root.hasAttribute('data-ringtune-error')) {
        root.setAttribute('data-ringtune-render-ms', String(Math.round(performance.now() - started)));
        root.setAttribute('data-ringtune-points', String(P.length));
        performance.mark('ringtune-points');
      }
      return drawParcoordsLater();
    });
  }

  window.ringtunePage = { showCard: function (i) { showCard(P[i]); }, brush: brushAxis, state: state };
  try {
    main().catch(function (e) { fail(describeError(e)); });
  } catch (e) {
    fail(describeError(e));
  }
})();
