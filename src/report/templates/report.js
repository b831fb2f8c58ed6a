(function () {
  var bar = document.getElementById('layer-controls');
  if (!bar) { return; }
  var boxes = bar.querySelectorAll('input[type=checkbox]');
  var legendBox = bar.querySelector('input[value=legend]');
  function apply() {
    var legendOn = !legendBox || legendBox.checked;
    boxes.forEach(function (cb) {
      var img = document.getElementById('L-' + cb.value);
      if (img) { img.style.visibility = cb.checked ? 'visible' : 'hidden'; }
      var key = document.getElementById('G-' + cb.value);
      if (key) { key.style.display = cb.checked && legendOn ? '' : 'none'; }
    });
  }
  boxes.forEach(function (cb) { cb.addEventListener('change', apply); });
  function setAll(on) { boxes.forEach(function (cb) { cb.checked = on; }); apply(); }
  document.getElementById('layers-all').addEventListener('click', function () { setAll(true); });
  document.getElementById('layers-none').addEventListener('click', function () { setAll(false); });
  apply();
})();
(function () {
  // Zoom (wheel, buttons) and pan (drag) of the layer stack; the state is on window.agZoom for tests.
  var vp = document.getElementById('viewport');
  var stack = document.getElementById('layer-stack');
  if (!vp || !stack) { return; }
  var z = {scale: 1, x: 0, y: 0};
  window.agZoom = z;
  function clampPan() {
    var w = vp.clientWidth, h = vp.clientHeight;
    var sw = stack.offsetWidth * z.scale, sh = stack.offsetHeight * z.scale;
    z.x = Math.min(0, Math.max(w - sw, z.x));
    z.y = Math.min(0, Math.max(h - sh, z.y));
  }
  function show() {
    clampPan();
    stack.style.transform = 'translate(' + z.x + 'px,' + z.y + 'px) scale(' + z.scale + ')';
  }
  function zoomAt(factor, cx, cy) {
    var s = Math.min(32, Math.max(1, z.scale * factor));
    z.x = cx - (cx - z.x) * s / z.scale;
    z.y = cy - (cy - z.y) * s / z.scale;
    z.scale = s;
    show();
  }
  vp.addEventListener('wheel', function (e) {
    e.preventDefault();
    var r = vp.getBoundingClientRect();
    zoomAt(e.deltaY < 0 ? 1.25 : 0.8, e.clientX - r.left, e.clientY - r.top);
  }, {passive: false});
  var drag = null;
  vp.addEventListener('mousedown', function (e) {
    drag = {x: e.clientX, y: e.clientY, ox: z.x, oy: z.y};
    vp.classList.add('dragging');
    e.preventDefault();
  });
  window.addEventListener('mousemove', function (e) {
    if (!drag) { return; }
    z.x = drag.ox + e.clientX - drag.x;
    z.y = drag.oy + e.clientY - drag.y;
    show();
  });
  window.addEventListener('mouseup', function () { drag = null; vp.classList.remove('dragging'); });
  document.getElementById('zoom-in').addEventListener('click', function () {
    zoomAt(1.5, vp.clientWidth / 2, vp.clientHeight / 2);
  });
  document.getElementById('zoom-out').addEventListener('click', function () {
    zoomAt(1 / 1.5, vp.clientWidth / 2, vp.clientHeight / 2);
  });
  document.getElementById('zoom-fit').addEventListener('click', function () {
    z.scale = 1; z.x = 0; z.y = 0; show();
  });
})();
(function () {
  // Sortable tables: click a header to sort by it, again to reverse.
  document.querySelectorAll('table.sortable').forEach(function (table) {
    var heads = table.querySelectorAll('thead th');
    heads.forEach(function (th, col) {
      th.addEventListener('click', function () {
        var asc = !th.classList.contains('asc');
        heads.forEach(function (h) { h.classList.remove('asc', 'desc'); });
        th.classList.add(asc ? 'asc' : 'desc');
        var numeric = th.getAttribute('data-type') === 'n';
        var body = table.tBodies[0];
        var rows = Array.prototype.slice.call(body.rows);
        rows.sort(function (a, b) {
          var x = a.cells[col].textContent, y = b.cells[col].textContent;
          var c;
          if (numeric) {
            var fx = x === '' ? -Infinity : parseFloat(x), fy = y === '' ? -Infinity : parseFloat(y);
            c = fx - fy;
          } else {
            c = x.localeCompare(y);
          }
          return asc ? c : -c;
        });
        rows.forEach(function (r) { body.appendChild(r); });
      });
    });
  });
})();
