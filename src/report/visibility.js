// The visibility page of `reuleaux visibility PART --view … --html OUT`: the cameras as frusta,
// the surface coloured by the views that see it, and the motions each view, and all of them
// together, cannot see, played in place. Everything comes from the JSON in #reuleaux-data:
// `visibility` (reuleaux/visibility-1), `geometry` (base64 positions and faces) and `seen` (one
// Uint32 per face or point: bit i set when camera i sees it; the cameras are the views, then the
// plan's).
(function () {
  'use strict';
  var R = Reuleaux, el = R.el, fmt = R.fmt, vec = R.vec;
  var status = document.getElementById('status');
  var fail = R.watch_errors(status);
  var data = JSON.parse(document.getElementById('reuleaux-data').textContent);
  var V = data.visibility, G = data.geometry, seen = R.decode(data.seen, Uint32Array), cameras = data.cameras;
  var view = document.getElementById('view');
  var staged = R.stage(view, fail);
  if (!staged) return;
  var renderer = staged.renderer, scene = staged.scene, camera = staged.camera;
  var palette = [0x4e79a7, 0xf28e2b, 0x59a14f, 0xe15759, 0x76b7b2, 0xedc948, 0xb07aa1, 0xff9da7, 0x9c755f, 0xbab0ac];

  // ---- the surface, each face (or point) in the colour of the first camera that sees it, darker
  // where several do, grey where none does ----
  var positions = R.decode(G.positions, Float32Array), n = G.count;
  var faces = G.kind === 'mesh' ? R.decode(G.faces, Uint32Array) : null, count = faces ? G.face_count : n;
  var box = new THREE.Box3();
  for (var i = 0; i < n; ++i) box.expandByPoint(new THREE.Vector3(positions[3 * i], positions[3 * i + 1], positions[3 * i + 2]));
  var centre = box.getCenter(new THREE.Vector3()), size = Math.max(box.getSize(new THREE.Vector3()).length(), 1e-9);
  var colours = new Float32Array(3 * count), unseen = 0;
  for (var e = 0; e < count; ++e) {
    var bits = seen[e], first = -1, views = 0;
    for (var b = 0; b < 32; ++b)
      if (bits & (1 << b)) views++, first = first < 0 ? b : first;
    var c = new THREE.Color(first < 0 ? 0xcccccc : palette[first % palette.length]);
    if (views > 1) c.multiplyScalar(Math.pow(0.8, views - 1));
    if (first < 0) unseen++;
    colours.set([c.r, c.g, c.b], 3 * e);
  }
  status.dataset.unseen = String(unseen), status.dataset.elements = String(count);
  var part = new THREE.Group();
  part.matrixAutoUpdate = false;
  scene.add(part);
  if (faces) {
    var flat = new Float32Array(9 * count), flatColours = new Float32Array(9 * count);
    for (var f = 0; f < count; ++f)
      for (var k = 0; k < 3; ++k) {
        var v = faces[3 * f + k];
        flat.set([positions[3 * v], positions[3 * v + 1], positions[3 * v + 2]], 9 * f + 3 * k);
        flatColours.set([colours[3 * f], colours[3 * f + 1], colours[3 * f + 2]], 9 * f + 3 * k);
      }
    var geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.BufferAttribute(flat, 3));
    geometry.setAttribute('color', new THREE.BufferAttribute(flatColours, 3));
    geometry.computeVertexNormals();
    part.add(new THREE.Mesh(geometry, new THREE.MeshLambertMaterial({ vertexColors: THREE.VertexColors, side: THREE.DoubleSide })));
  } else {
    var cloud = new THREE.BufferGeometry();
    cloud.setAttribute('position', new THREE.BufferAttribute(positions, 3));
    cloud.setAttribute('color', new THREE.BufferAttribute(colours, 3));
    part.add(new THREE.Points(cloud, new THREE.PointsMaterial({ size: size / Math.sqrt(Math.max(n, 1)) * 0.9, vertexColors: THREE.VertexColors })));
  }

  // ---- the cameras as frusta: four edges from the eye to a square across the optical axis ----
  var far = new THREE.Box3().copy(box);
  cameras.forEach(function (cam, k) {
    var eye = vec(cam.eye), target = cam.target ? vec(cam.target) : centre.clone();
    var axis = target.clone().sub(eye), reach = axis.length();
    if (!(reach > 0)) return;
    axis.normalize();
    var half = Math.min(30, 0.5 * (cam.fov_deg || 60)) * Math.PI / 180, depth = Math.min(reach, 0.6 * size);
    var ref = Math.abs(axis.y) < 0.9 ? new THREE.Vector3(0, 1, 0) : new THREE.Vector3(1, 0, 0);
    var right = new THREE.Vector3().crossVectors(axis, ref).normalize(), up = new THREE.Vector3().crossVectors(right, axis);
    var w = depth * Math.tan(half), mid = eye.clone().add(axis.clone().multiplyScalar(depth)), corners = [];
    [[1, 1], [-1, 1], [-1, -1], [1, -1]].forEach(function (s) {
      corners.push(mid.clone().add(right.clone().multiplyScalar(s[0] * w)).add(up.clone().multiplyScalar(s[1] * w)));
    });
    var pts = [];
    corners.forEach(function (c, j) { pts.push(eye, c, c, corners[(j + 1) % 4]); });
    var lines = new THREE.LineSegments(new THREE.BufferGeometry().setFromPoints(pts), new THREE.LineBasicMaterial({ color: palette[k % palette.length] }));
    scene.add(lines);
    far.expandByPoint(eye);
  });
  status.dataset.frusta = String(cameras.length);

  // ---- legend and the motions each view cannot see ----
  var legend = document.getElementById('legend');
  legend.innerHTML = cameras.map(function (cam, k) {
    return '<span class="swatch" style="background:#' + new THREE.Color(palette[k % palette.length]).getHexString() + '"></span> ' +
      (k < V.views.length ? 'view ' + (k + 1) : 'planned ' + (k - V.views.length + 1)) + ' ';
  }).join('') + '<span class="swatch" style="background:#cccccc"></span> seen by none (darker: by several)';
  var list = document.getElementById('motions'), playing = null, start = 0;
  function section(title, analysis, tag) {
    list.appendChild(el('h3', {}, title + ': ' + fmt(100 * analysis.visible_area_fraction, 3) + ' % of the surface seen, ' +
      ((analysis.symmetry || {})['class'] || 'none') + ((analysis.registration || {}).degenerate ? ', registration degenerate' : '')));
    (analysis.invisible_motions || []).forEach(function (m, i) {
      var b = el('button', { 'data-kind': 'invisible', 'data-view': tag }, '▶ invisible ' + (i + 1) + ': ' + m.kind);
      b.addEventListener('click', function () {
        var again = playing && playing.button === b;
        if (playing) playing.button.classList.remove('on');
        part.matrix.identity();
        playing = again ? null : { button: b, twist: m.twist };
        if (playing) b.classList.add('on'), start = performance.now();
        status.dataset.playing = playing ? tag : '';
        render();
      });
      list.appendChild(b);
      list.appendChild(el('div', { 'class': 'description' }, m.description));
    });
    if (!(analysis.invisible_motions || []).length) list.appendChild(el('div', {}, 'every motion shows'));
  }
  V.views.forEach(function (v, k) {
    section(v.eye ? 'View ' + (k + 1) + ' from (' + v.eye.map(function (x) { return fmt(x, 3); }).join(', ') + ')' : 'The scan', v, String(k));
  });
  if (V.combined) section('All views together', V.combined, 'all');

  // ---- camera, controls, loop ----
  // Framed to hold the part and every eye: a sphere of radius r fills the 35° view from 3.3 r.
  var look = new THREE.Vector3(0.9, 0.6, 1.2).normalize(), middle = far.getCenter(new THREE.Vector3());
  camera.position.copy(middle.clone().add(look.multiplyScalar(Math.max(2.2 * size, 1.7 * far.getSize(new THREE.Vector3()).length()))));
  camera.near = size / 1000, camera.far = size * 1000;
  camera.updateProjectionMatrix();
  var controls = new THREE.OrbitControls(camera, renderer.domElement);
  controls.target.copy(middle);
  controls.update();
  var overlays = R.overlays(view, camera, controls, (V.input && V.input.unit) || 'file units');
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
      part.matrix.copy(R.motion(playing.twist, R.played(playing.twist, true, (now - start) / 4000, box, size)));
      render();
    }
    requestAnimationFrame(frame);
  }
  controls.addEventListener('change', render);
  window.addEventListener('resize', function () { resize(); render(); });
  resize();
  render();
  var play = /play=(\d+)/.exec(window.location.hash), buttons = list.querySelectorAll('button');
  if (play && buttons[+play[1]]) buttons[+play[1]].click();
  var gl = renderer.getContext();
  status.dataset.ready = gl && !gl.isContextLost() ? '1' : '0';
  if (!fail.count()) status.textContent = '';
  requestAnimationFrame(frame);
})();
