(function () {
  var data = JSON.parse(document.getElementById('ag-data').textContent);
  var metrics = data.metrics, jobs = data.jobs, paged = !!data.paged;
  var sel = document.getElementById('metric'), thr = document.getElementById('threshold');
  var hide = document.getElementById('hidefail');
  var table = document.getElementById('jobs'), body = table.tBodies[0];
  // Every row of the jobs table; a paged gallery keeps them in a <template> and shows one page at a time.
  var rowTpl = document.getElementById('job-rows');
  var rows = Array.prototype.slice.call((rowTpl ? rowTpl.content : body).querySelectorAll('tr'));
  var rowPage = 0, mapPage = 0, pass = [];
  function def(k) { for (var i = 0; i < metrics.length; i++) { if (metrics[i].key === k) { return metrics[i]; } } return null; }
  function fmt(v) {
    if (typeof v !== 'number' || !isFinite(v)) { return '\u2013'; }
    var a = Math.abs(v);
    if (Number.isInteger(v)) { return String(v); }
    return v.toFixed(a >= 100 ? 0 : a >= 10 ? 1 : 3);
  }
  function pager(id, page, pages, label, go) {
    var el = document.getElementById(id);
    if (!el) { return; }
    el.textContent = '';
    if (pages <= 1) { return; }
    function button(text, to, off) {
      var b = document.createElement('button');
      b.type = 'button'; b.textContent = text; b.disabled = off;
      b.addEventListener('click', function () { go(to); });
      el.appendChild(b);
    }
    button('\u2039 previous', page - 1, page === 0);
    var span = document.createElement('span');
    span.textContent = label + ' (page ' + (page + 1) + ' of ' + pages + ')';
    el.appendChild(span);
    button('next \u203a', page + 1, page >= pages - 1);
  }
  function renderRows() {
    if (!paged) { rows.forEach(function (r) { r.style.display = pass[+r.getAttribute('data-job')] ? '' : 'none'; }); return; }
    var shown = rows.filter(function (r) { return pass[+r.getAttribute('data-job')]; });
    var per = data.rowsPerPage, pages = Math.max(1, Math.ceil(shown.length / per));
    rowPage = Math.min(rowPage, pages - 1);
    var part = shown.slice(rowPage * per, (rowPage + 1) * per);
    body.textContent = '';
    part.forEach(function (r) { body.appendChild(r); });
    pager('rows-pager', rowPage, pages, 'rows ' + (shown.length ? rowPage * per + 1 : 0) + '\u2013' +
          (rowPage * per + part.length) + ' of ' + shown.length, function (p) { rowPage = p; renderRows(); });
  }
  function renderGrids() {
    var host = document.getElementById('grids');
    var tpls = document.querySelectorAll('template.mapgrid'), per = data.mapsPerPage;
    var pages = Math.max(1, Math.ceil(tpls.length / per));
    mapPage = Math.max(0, Math.min(mapPage, pages - 1));
    host.textContent = '';
    for (var i = mapPage * per; i < Math.min(tpls.length, (mapPage + 1) * per); i++) {
      host.appendChild(document.importNode(tpls[i].content, true));
    }
    pager('maps-pager', mapPage, pages, 'maps ' + (mapPage * per + 1) + '\u2013' +
          Math.min(tpls.length, (mapPage + 1) * per) + ' of ' + tpls.length, function (p) { mapPage = p; renderGrids(); });
    update();
  }
  function update() {
    var k = sel.value, md = def(k), higher = !md || md.higher, t = parseFloat(thr.value);
    document.getElementById('thr-label').textContent = higher ? 'at least' : 'at most';
    var best = {}, shown = 0;
    jobs.forEach(function (j, i) {
      var v = k ? j.m[k] : undefined, ok = true;
      if (k && isFinite(t)) { ok = typeof v === 'number' && (higher ? v >= t : v <= t); }
      if (hide.checked && j.status !== 'ok') { ok = false; }
      pass[i] = ok;
      if (ok) { shown++; }
      if (j.status !== 'ok' || typeof v !== 'number') { return; }
      var b = best[j.map];
      if (b === undefined || (higher ? v > jobs[b].m[k] : v < jobs[b].m[k])) { best[j.map] = i; }
    });
    function mark(el) {
      var i = +el.getAttribute('data-job'), j = jobs[i], v = k ? j.m[k] : undefined;
      el.classList.toggle('best', best[j.map] === i);
      if (el.tagName !== 'TR') { el.classList.toggle('dim', !pass[i]); }
      var mv = el.querySelector('.mv');
      if (mv) { mv.textContent = k && j.status === 'ok' ? md.label + ': ' + fmt(v) : ''; }
    }
    document.querySelectorAll('td.cell[data-job]').forEach(mark);
    rows.forEach(mark);
    renderRows();
    document.getElementById('shown').textContent = shown + ' of ' + jobs.length + ' jobs shown';
    document.querySelectorAll('[data-best-map]').forEach(function (el) {
      var b = best[el.getAttribute('data-best-map')];
      el.textContent = (b === undefined || !md) ? (k ? 'no job has ' + md.label : 'pick a metric to mark the best cell')
        : 'best by ' + md.label + ': ' + jobs[b].label + ' (' + fmt(jobs[b].m[k]) + ')';
    });
  }
  [sel, thr, hide].forEach(function (el) {
    el.addEventListener('input', function () { rowPage = 0; update(); });
    el.addEventListener('change', function () { rowPage = 0; update(); });
  });
  table.querySelectorAll('thead th').forEach(function (th, col) {
    th.addEventListener('click', function () {
      var asc = !th.classList.contains('asc');
      table.querySelectorAll('thead th').forEach(function (h) { h.classList.remove('asc', 'desc'); });
      th.classList.add(asc ? 'asc' : 'desc');
      function key(r) {
        var c = r.cells[col], v = c.getAttribute('data-v');
        if (v !== null) { return v === '' ? null : (isNaN(+v) ? v : +v); }
        return c.textContent;
      }
      rows.sort(function (a, b) {
        var x = key(a), y = key(b);
        if (x === y) { return 0; }
        if (x === null) { return 1; }
        if (y === null) { return -1; }
        var r = (typeof x === 'number' && typeof y === 'number') ? x - y : String(x).localeCompare(String(y));
        return asc ? r : -r;
      });
      if (paged) { rowPage = 0; renderRows(); } else { rows.forEach(function (r) { body.appendChild(r); }); }
    });
  });
  var jump = document.getElementById('mapjump');
  if (jump) {
    jump.addEventListener('change', function () {
      var i = data.maps.indexOf(jump.value);
      if (i < 0) { return; }
      mapPage = Math.floor(i / data.mapsPerPage);
      renderGrids();
      var h = document.getElementById('map-' + jump.value);
      if (h) { h.scrollIntoView(); }
    });
  }
  // Mean over all maps, per parameter value (the labels of the first map's jobs, in job order).
  function renderMeans(k, md) {
    var tbl = document.getElementById('mean-row');
    if (!tbl) { return; }
    var order = [], sum = {}, cnt = {};
    jobs.forEach(function (j) {
      if (!(j.label in sum)) { order.push(j.label); sum[j.label] = 0; cnt[j.label] = 0; }
      var v = k ? j.m[k] : undefined;
      if (j.status === 'ok' && typeof v === 'number') { sum[j.label] += v; cnt[j.label]++; }
    });
    var best = -1, higher = !md || md.higher;
    order.forEach(function (l, i) {
      if (!cnt[l]) { return; }
      var m = sum[l] / cnt[l], b = best >= 0 ? sum[order[best]] / cnt[order[best]] : 0;
      if (best < 0 || (higher ? m > b : m < b)) { best = i; }
    });
    // Built as elements (text is never parsed as markup): a header row of labels, then the means.
    function cell(tag, text, cls) {
      var c = document.createElement(tag);
      c.textContent = text;
      if (cls) { c.className = cls; }
      return c;
    }
    var head = document.createElement('tr'), means = document.createElement('tr');
    head.appendChild(cell('th', md ? md.label : 'pick a metric'));
    means.appendChild(cell('th', 'mean over all maps'));
    order.forEach(function (l, i) {
      head.appendChild(cell('th', l));
      var td = cell('td', cnt[l] ? fmt(sum[l] / cnt[l]) + ' ' : '\u2013', 'n' + (i === best ? ' best' : ''));
      td.setAttribute('data-label', l);
      if (cnt[l]) { td.appendChild(cell('span', '(' + cnt[l] + ')', 'muted')); }
      means.appendChild(td);
    });
    tbl.replaceChildren(head, means);
  }
  var baseUpdate = update;
  update = function () { baseUpdate(); var k = sel.value; renderMeans(k, def(k)); };
  // Compare two cells: tick "compare" on two; side by side, or their difference (equal pixels turn black).
  var picked = [];
  function renderCompare() {
    var box = document.getElementById('compare'), bodyEl = document.getElementById('cmp-body');
    if (picked.length < 2) { box.hidden = true; return; }
    var a = jobs[picked[0]], b = jobs[picked[1]];
    var mode = document.querySelector('input[name=cmpmode]:checked').value;
    var name = function (j) { return j.map + ': ' + j.label; };
    document.getElementById('cmp-names').textContent = name(a) + '  vs  ' + name(b);
    bodyEl.textContent = '';
    function fig(cap, srcs) {
      var f = document.createElement('figure'), c = document.createElement('figcaption'),
          s = document.createElement('div');
      c.textContent = cap; s.className = 'stack';
      srcs.forEach(function (src) { var im = document.createElement('img'); im.src = src; s.appendChild(im); });
      f.appendChild(c); f.appendChild(s); bodyEl.appendChild(f);
    }
    if (mode === 'diff') {
      fig('difference of ' + name(a) + ' and ' + name(b), [a.cmp, b.cmp]);
    } else {
      fig(name(a), [a.cmp]);
      fig(name(b), [b.cmp]);
    }
    document.getElementById('cmp-note').textContent = a.map !== b.map
      ? 'Different maps: their colours are matched to different reference runs.'
      : (mode === 'diff' ? 'Black where both cells agree; coloured where an area differs.' : '');
    box.hidden = false;
  }
  document.addEventListener('change', function (e) {
    var t = e.target;
    if (t.classList && t.classList.contains('cmp-pick')) {
      var i = +t.value, at = picked.indexOf(i);
      if (t.checked && at < 0) { picked.push(i); }
      if (!t.checked && at >= 0) { picked.splice(at, 1); }
      while (picked.length > 2) {
        var old = picked.shift();
        document.querySelectorAll('.cmp-pick[value="' + old + '"]').forEach(function (c) { c.checked = false; });
      }
      renderCompare();
    } else if (t.name === 'cmpmode') { renderCompare(); }
  });
  document.getElementById('cmp-close').addEventListener('click', function () {
    picked = [];
    document.querySelectorAll('.cmp-pick').forEach(function (c) { c.checked = false; });
    renderCompare();
  });
  var zoom = document.getElementById('zoom');
  document.addEventListener('click', function (e) {
    var a = e.target.closest ? e.target.closest('a.zoom') : null;
    if (!a) { return; }
    e.preventDefault();
    var img = zoom.querySelector('img') || zoom.appendChild(document.createElement('img'));
    img.alt = 'zoomed cell';
    img.src = a.getAttribute('href');
    zoom.hidden = false;
  });
  zoom.addEventListener('click', function () { zoom.hidden = true; });
  if (paged) { renderGrids(); } else { update(); }
})();
