// The index page of `reuleaux batch DIR --html index.html`: one row per file from #reuleaux-rows,
// sortable by clicking a column's header (again to reverse), filterable by class, grippable,
// margin, |pitch| and a search in the path; each file links to its own page, written beside the
// index.
(function () {
  'use strict';
  window.addEventListener('error', function (e) { document.body.dataset.errors = (document.body.dataset.errors || '') + e.message; });
  var rows = JSON.parse(document.getElementById('reuleaux-rows').textContent);
  var body = document.querySelector('#results tbody');
  var classes = {};
  rows.forEach(function (r) { if (r['class']) classes[r['class']] = true; });
  var select = document.getElementById('class');
  Object.keys(classes).sort().forEach(function (c) {
    var o = document.createElement('option');
    o.textContent = c;
    select.appendChild(o);
  });
  var key = 'file', up = true;
  function text(x, digits) {
    if (x === null || x === undefined) return '';
    return typeof x === 'number' && !Number.isInteger(x) ? x.toPrecision(digits || 4) : String(x);
  }
  function grippable(r) { return r.grippable === true ? 'yes' : r.grippable === false ? 'no' : ''; }
  function value(r, k) { return k === 'grippable' ? grippable(r) : r[k]; }
  function compare(a, b) {
    var x = value(a, key), y = value(b, key);
    if (x === y) return 0;
    if (x === null || x === undefined || x === '') return 1;  // blanks last either way
    if (y === null || y === undefined || y === '') return -1;
    var r = typeof x === 'number' && typeof y === 'number' ? x - y : String(x).localeCompare(String(y));
    return up ? r : -r;
  }
  function draw() {
    var c = select.value, g = document.getElementById('grippable').value, name = document.getElementById('name').value.toLowerCase();
    function bound(id) { var v = document.getElementById(id).value; return v === '' ? null : Number(v); }
    var margin = bound('margin'), low = bound('pitch-min'), high = bound('pitch-max');
    var kept = rows.filter(function (r) {
      var pitch = typeof r.pitch === 'number' ? Math.abs(r.pitch) : null;
      return (!c || r['class'] === c) && (!g || grippable(r) === g) && (!name || r.file.toLowerCase().indexOf(name) >= 0) &&
        (margin === null || (typeof r.margin === 'number' && r.margin < margin)) &&
        (low === null || (pitch !== null && pitch >= low)) && (high === null || (pitch !== null && pitch <= high));
    }).sort(compare);
    body.textContent = '';
    kept.forEach(function (r) {
      var tr = document.createElement('tr');
      if (!r.ok) tr.className = 'error';
      var td = document.createElement('td');
      if (r.thumbnail) {  // written beside the part's page, from its geometry
        var img = document.createElement('img');
        img.src = encodeURI(r.thumbnail);
        img.className = 'thumb';
        img.width = img.height = 48;
        img.alt = '';
        td.appendChild(img);
      }
      if (r.page) {
        var a = document.createElement('a');
        a.href = encodeURI(r.page);
        a.textContent = r.file;
        td.appendChild(a);
      } else td.textContent = r.file;
      tr.appendChild(td);
      [['class'], ['dof'], ['grippable'], ['margin', 'num'], ['pitch', 'num'], ['error']].forEach(function (col) {
        var cell = document.createElement('td');
        if (col[1]) cell.className = col[1];
        cell.textContent = col[0] === 'grippable' ? grippable(r) : text(r[col[0]]);
        tr.appendChild(cell);
      });
      body.appendChild(tr);
    });
    document.getElementById('shown').textContent = kept.length + ' shown';
    document.querySelectorAll('th').forEach(function (th) {
      th.classList.toggle('sorted', th.dataset.key === key);
      th.classList.toggle('up', th.dataset.key === key && up);
    });
  }
  document.querySelectorAll('th').forEach(function (th) {
    th.addEventListener('click', function () {
      up = key === th.dataset.key ? !up : true;
      key = th.dataset.key;
      draw();
    });
  });
  ['class', 'grippable', 'name', 'margin', 'pitch-min', 'pitch-max'].forEach(function (id) { document.getElementById(id).addEventListener('input', draw); });
  // The state can be given in the address, for links and tests: #class=helical&margin=0.05&sort=-margin
  // (sort by a column's key, '-' for descending; the other keys are the filters' ids).
  window.location.hash.replace(/^#/, '').split('&').forEach(function (kv) {
    var parts = kv.split('='), k = decodeURIComponent(parts[0] || ''), v = decodeURIComponent(parts[1] || '');
    if (k === 'sort') up = v.charAt(0) !== '-', key = v.replace(/^-/, '');
    else if (document.getElementById(k) && k !== 'results') document.getElementById(k).value = v;
  });
  draw();
  document.body.dataset.ready = '1';
})();
