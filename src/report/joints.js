// The joints page of `reuleaux joints PARTS --html OUT`: the parts in their colours, each joint's
// axis, plane or centre drawn where the contact is, a play button per 1-dof factor moving the
// joint's child part over its range, and the table of joints (class, contact area, clearance,
// ranges). Everything comes from the JSON in #reuleaux-data: `joints` (reuleaux/joints-1) and
// `geometry` (per part, base64 Float32 positions and Uint32 faces).
(function () {
  'use strict';
  var R = Reuleaux, el = R.el, fmt = R.fmt, vec = R.vec;
  var status = document.getElementById('status');
  var fail = R.watch_errors(status);
  var data = JSON.parse(document.getElementById('reuleaux-data').textContent);
  var J = data.joints, parts = data.geometry;
  var view = document.getElementById('view');
  var staged = R.stage(view, fail);
  if (!staged) return;
  var renderer = staged.renderer, scene = staged.scene, camera = staged.camera;
  var palette = [0x4e79a7, 0xf28e2b, 0x59a14f, 0xe15759, 0x76b7b2, 0xedc948, 0xb07aa1, 0xff9da7, 0x9c755f, 0xbab0ac];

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

  // ---- camera, controls, loop ----
  camera.position.copy(centre.clone().add(new THREE.Vector3(0.9, 0.6, 1.2).normalize().multiplyScalar(2.2 * size)));
  camera.near = size / 1000, camera.far = size * 100;
  camera.updateProjectionMatrix();
  var controls = new THREE.OrbitControls(camera, renderer.domElement);
  controls.target.copy(centre);
  controls.update();
  var overlays = R.overlays(view, camera, controls, J.unit || 'file units');
  function resize() {
    var w = view.clientWidth || 800, h = view.clientHeight || 600;
    renderer.setSize(w, h);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
  }
  function render() {
    renderer.render(scene, camera);
    overlays();
  }
  function frame(now) {
    if (playing) {
      groups[playing.child].matrix.copy(R.motion(playing.factor.screw, value(playing.factor, (now - start) / 4000)));
      render();
    }
    requestAnimationFrame(frame);
  }
  controls.addEventListener('change', render);
  window.addEventListener('resize', function () { resize(); render(); });
  resize();
  render();
  // #play=K starts the K-th factor's button, for links and tests.
  var play = /play=(\d+)/.exec(window.location.hash), buttons = table.querySelectorAll('button');
  if (play && buttons[+play[1]]) buttons[+play[1]].click();
  var gl = renderer.getContext();
  status.dataset.ready = gl && !gl.isContextLost() ? '1' : '0';
  status.dataset.parts = String(parts.length);
  if (!fail.count()) status.textContent = '';
  requestAnimationFrame(frame);
})();
