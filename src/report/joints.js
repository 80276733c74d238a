// The joints page of `reuleaux joints PARTS --html OUT`: the parts in their colours, each joint's
// axis, plane or centre drawn where the contact is, a play button per 1-dof factor moving the
// joint's child part over its range, and the table of joints (class, contact area, clearance,
// ranges). Everything comes from the JSON in #reuleaux-data: `joints` (reuleaux/joints-1) and
// `geometry` (per part, base64 Float32 positions and Uint32 faces).
(function () {
  'use strict';
  var R = Reuleaux, el = R.el, fmt = R.fmt, vec = R.vec, P = R.page();
  if (!P) return;
  var status = P.status, fail = P.fail, view = P.view, renderer = P.renderer, scene = P.scene, camera = P.camera, palette = R.palette;
  var J = P.data.joints, parts = P.data.geometry;

  // ---- the parts, each a group of its own (a joint's child moves with its group) ----
  var box = new THREE.Box3(), groups = [];
  parts.forEach(function (g, k) {
    var positions = R.decode(g.positions, Float32Array), faces = R.decode(g.faces, Uint32Array);
    var geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.BufferAttribute(positions, 3));
    geometry.setIndex(new THREE.BufferAttribute(faces, 1));
    geometry.computeVertexNormals();
    var group = new THREE.Group();
    group.matrixAutoUpdate = false;
    group.add(new THREE.Mesh(geometry, new THREE.MeshLambertMaterial({ color: palette[k % palette.length], side: THREE.DoubleSide })));
    scene.add(group);
    groups.push(group);
    geometry.computeBoundingBox();
    box.union(geometry.boundingBox);
  });
  var centre = box.getCenter(new THREE.Vector3()), size = Math.max(box.getSize(new THREE.Vector3()).length(), 1e-9);

  // ---- each joint where it is: an axis, a plane, a centre ----
  var ink = 0x1b2a41, glyphs = 0;
  function add(object) { object.renderOrder = 10; scene.add(object); ++glyphs; }
  J.joints.forEach(function (j) {
    var at = j.point ? vec(j.point) : j.axis ? vec(j.axis.point) : j.center ? vec(j.center) : centre.clone();
    if (j.axis) {
      var d = vec(j.axis.direction).normalize(), length = 0.6 * size;
      add(new THREE.ArrowHelper(d, at.clone().sub(d.clone().multiplyScalar(0.5 * length)), length, ink, 0.05 * size, 0.025 * size));
    } else if (j.direction) {
      var t = vec(j.direction).normalize();
      add(new THREE.ArrowHelper(t, at.clone().sub(t.clone().multiplyScalar(0.3 * size)), 0.6 * size, ink, 0.05 * size, 0.025 * size));
    }
    if (j.normal) {
      var n = vec(j.normal).normalize();
      var plane = new THREE.Mesh(new THREE.PlaneGeometry(0.5 * size, 0.5 * size),
        new THREE.MeshBasicMaterial({ color: 0x5a7fa8, transparent: true, opacity: 0.25, side: THREE.DoubleSide, depthTest: false }));
      plane.position.copy(at);
      plane.lookAt(at.clone().add(n));
      add(plane);
      add(new THREE.ArrowHelper(n, at, 0.25 * size, ink, 0.04 * size, 0.02 * size));
    }
    if (j.center) {
      var ball = new THREE.Mesh(new THREE.SphereGeometry(0.02 * size, 16, 12), new THREE.MeshBasicMaterial({ color: 0xd2552d, depthTest: false }));
      ball.position.copy(at);
      add(ball);
    }
  });
  status.dataset.glyphs = String(glyphs);

  // ---- the table, and a play button per factor ----
  var table = document.getElementById('joints');
  var header = el('tr');
  ['parts', 'class', 'dof', 'contact area', 'clearance min / mean / max', 'factors (range)'].forEach(function (h) { header.appendChild(el('th', {}, h)); });
  table.appendChild(header);
  var playing = null, start = 0;
  J.joints.forEach(function (j, index) {
    var tr = el('tr', { 'class': 'joint', 'data-index': String(index) });
    tr.appendChild(el('td', {}, j.parts.join('–')));
    tr.appendChild(el('td', { 'class': 'class' }, j['class']));
    tr.appendChild(el('td', {}, String(j.dof)));
    tr.appendChild(el('td', { 'class': 'area', 'data-value': String(j.contact_area) }, fmt(j.contact_area)));
    tr.appendChild(el('td', { 'class': 'clearance', 'data-value': String(j.clearance.mean) },
      fmt(j.clearance.min, 3) + ' / ' + fmt(j.clearance.mean, 3) + ' / ' + fmt(j.clearance.max, 3)));
    var cell = el('td');
    (j.factors || []).forEach(function (f) {
      var lo = f.range.min, hi = f.range.max;
      var b = el('button', { 'data-kind': 'factor' }, '▶ ' + f.name + ' (' + (lo === null ? '−∞' : fmt(lo, 3)) + ' … ' + (hi === null ? '+∞' : fmt(hi, 3)) + ')');
      b.addEventListener('click', function () {
        var again = playing && playing.button === b;
        if (playing) playing.button.classList.remove('on'), groups[playing.child].matrix.identity();
        playing = again ? null : { button: b, factor: f, child: j.parts[1] };
        if (playing) b.classList.add('on'), start = performance.now();
        status.dataset.playing = playing ? f.name : '';
        render();
      });
      cell.appendChild(b);
    });
    tr.appendChild(cell);
    table.appendChild(tr);
  });
  if (!J.joints.length) table.appendChild(el('tr', {}, 'no parts touch'));
  // The factor's value over a cycle: across its range where it has one; a quarter turn or 15 % of
  // the size either way where it does not.
  function value(f, phase) {
    var free = f.type === 'prismatic' ? 0.15 * size : Math.PI / 2;
    var lo = f.range.min === null ? -free : f.range.min, hi = f.range.max === null ? free : f.range.max;
    return lo + (hi - lo) * (0.5 - 0.5 * Math.cos(2 * Math.PI * phase));
  }

  // ---- the view and its loop (common.js) ----
  var view3d = R.orbit({ view: view, renderer: renderer, scene: scene, camera: camera, target: centre, direction: new THREE.Vector3(0.9, 0.6, 1.2),
    distance: 2.2 * size, size: size, unit: J.unit || 'file units', step: function (now) {
      if (playing) groups[playing.child].matrix.copy(R.motion(playing.factor.screw, value(playing.factor, (now - start) / 4000)));
      return !!playing;
    } });
  function render() { view3d.render(); }
  status.dataset.parts = String(parts.length);
  R.finish(status, renderer, table.querySelectorAll('button'), fail);  // #play=K: the K-th factor's button
})();
