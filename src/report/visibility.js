// The visibility page of `reuleaux visibility PART --view … --html OUT`: the cameras as frusta,
// the surface coloured by the views that see it, and the motions each view, and all of them
// together, cannot see, played in place. Everything comes from the JSON in #reuleaux-data:
// `visibility` (reuleaux/visibility-1), `geometry` (base64 positions and faces) and `seen` (one
// Uint32 per face or point: bit i set when camera i sees it; the cameras are the views, then the
// plan's).
(function () {
  'use strict';
  var R = Reuleaux, el = R.el, fmt = R.fmt, vec = R.vec, P = R.page();
  if (!P) return;
  var status = P.status, fail = P.fail, view = P.view, renderer = P.renderer, scene = P.scene, camera = P.camera, palette = R.palette;
  var V = P.data.visibility, G = P.data.geometry, seen = R.decode(P.data.seen, Uint32Array), cameras = P.data.cameras;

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
  part.add(R.surface(positions, faces, colours, size / Math.sqrt(Math.max(n, 1)) * 0.9));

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

  // ---- the view and its loop (common.js), framed to hold the part and every eye: a sphere of
  // radius r fills the 35° view from 3.3 r ----
  var view3d = R.orbit({ view: view, renderer: renderer, scene: scene, camera: camera, target: far.getCenter(new THREE.Vector3()),
    direction: new THREE.Vector3(0.9, 0.6, 1.2), distance: Math.max(2.2 * size, 1.7 * far.getSize(new THREE.Vector3()).length()), size: size,
    unit: (V.input && V.input.unit) || 'file units', step: function (now) {
      if (playing) part.matrix.copy(R.motion(playing.twist, R.played(playing.twist, true, (now - start) / 4000, box, size)));
      return !!playing;
    } });
  function render() { view3d.render(); }

  R.finish(status, renderer, list.querySelectorAll('button'), fail);  // #play=K: the K-th motion's button
})();
