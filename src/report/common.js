// What every Reuleaux page shares (the part page, viewer.js, and the joints page, joints.js):
// decoding the embedded arrays, small DOM and number helpers, the motion of a twist, and the
// overlays of a 3D view (axes triad, scale bar). Conventions as everywhere in Reuleaux:
// twist = (ω, v), a point p moves with ω × p + v; pitch is the translation per full turn.
var Reuleaux = (function () {
  'use strict';
  function decode(text, Type) {
    var bin = atob(text || '');
    var bytes = new Uint8Array(bin.length);
    for (var i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
    return new Type(bytes.buffer);
  }
  function el(tag, attrs, text) {
    var e = document.createElement(tag);
    for (var k in attrs || {}) e.setAttribute(k, attrs[k]);
    if (text !== undefined) e.textContent = text;
    return e;
  }
  function fmt(x, digits) {
    if (x === null || x === undefined || typeof x !== 'number') return '–';
    return Number(x).toPrecision(digits || 4);
  }
  function vec(a) { return new THREE.Vector3(a[0], a[1], a[2]); }
  function velocity(t, p) {  // ω × p + v of the twist t = [ω, v]
    return new THREE.Vector3(t[1] * p.z - t[2] * p.y + t[3], t[2] * p.x - t[0] * p.z + t[4], t[0] * p.y - t[1] * p.x + t[5]);
  }
  // exp of t·(ω, v) as a matrix: R = Rodrigues(ω̂, |ω| t), p = (I − R)(ω̂ × v/|ω|) + ω̂ ω̂ᵀ v t
  // (Murray, Li & Sastry 1994, eq. 2.36, for the unit twist (ω̂, v/|ω|) and angle |ω| t).
  function motion(twist, t) {
    var w = new THREE.Vector3(twist[0], twist[1], twist[2]), v = new THREE.Vector3(twist[3], twist[4], twist[5]);
    var m = new THREE.Matrix4();
    var speed = w.length();
    if (speed < 1e-12) return m.makeTranslation(v.x * t, v.y * t, v.z * t);
    var axis = w.clone().divideScalar(speed), vu = v.clone().divideScalar(speed);
    m.makeRotationAxis(axis, speed * t);
    var R = new THREE.Matrix3().setFromMatrix4(m);
    var c = new THREE.Vector3().crossVectors(axis, vu);
    var p = c.clone().sub(c.clone().applyMatrix3(R)).add(axis.clone().multiplyScalar(axis.dot(vu) * speed * t));
    m.setPosition(p);
    return m;
  }
  // The amplitude of a played twist: the fastest corner of `box` moves 0.15 of `size`.
  function amplitude(twist, box, size) {
    var top = 0;
    for (var cx = 0; cx < 2; ++cx)
      for (var cy = 0; cy < 2; ++cy)
        for (var cz = 0; cz < 2; ++cz)
          top = Math.max(top, velocity(twist, new THREE.Vector3(cx ? box.max.x : box.min.x, cy ? box.max.y : box.min.y, cz ? box.max.z : box.min.z)).length());
    return top > 0 ? 0.15 * size / top : 0;
  }
  // The parameter of a played twist at `phase` (cycles): an invisible pure rotation turns whole
  // turns (the surface seems to stand still); anything else swings by its amplitude.
  function played(twist, invisible, phase, box, size) {
    var w = new THREE.Vector3(twist[0], twist[1], twist[2]).length();
    var pure = w > 1e-12 && Math.abs(new THREE.Vector3(twist[3], twist[4], twist[5]).dot(new THREE.Vector3(twist[0], twist[1], twist[2]))) < 1e-9 * w * size;
    return invisible && pure ? 2 * Math.PI * (phase % 1) / w : amplitude(twist, box, size) * Math.sin(2 * Math.PI * phase);
  }
  // Pixels of the segment a–b inside the view (Liang–Barsky against the NDC square).
  function on_screen(camera, view, a, b) {
    var p = a.clone().project(camera), q = b.clone().project(camera), t0 = 0, t1 = 1, d = [q.x - p.x, q.y - p.y];
    var tests = [[-d[0], p.x + 1], [d[0], 1 - p.x], [-d[1], p.y + 1], [d[1], 1 - p.y]];
    for (var i = 0; i < 4; ++i) {
      var den = tests[i][0], num = tests[i][1];
      if (den === 0) { if (num < 0) return 0; continue; }
      var r = num / den;
      if (den < 0) t0 = Math.max(t0, r); else t1 = Math.min(t1, r);
    }
    if (t1 <= t0) return 0;
    var w = view.clientWidth || 800, h = view.clientHeight || 600;
    return (t1 - t0) * Math.hypot(0.5 * d[0] * w, 0.5 * d[1] * h);
  }
  // The axes triad (top left, #triad) and the scale bar (top right, #scale, in `unit`) of a view;
  // returns the function that redraws them for the camera and orbit target.
  function overlays(view, camera, controls, unit) {
    var triad = document.createElementNS('http://www.w3.org/2000/svg', 'svg');
    triad.setAttribute('id', 'triad'), triad.setAttribute('width', '70'), triad.setAttribute('height', '70');
    triad.style.cssText = 'position:absolute;left:8px;top:8px;pointer-events:none';
    view.appendChild(triad);
    var scaleBar = el('div', { id: 'scale' });
    scaleBar.style.cssText = 'position:absolute;right:12px;top:30px;font-size:12px;text-align:center;pointer-events:none';
    view.appendChild(scaleBar);
    return function () {
      var q = camera.quaternion.clone().inverse(), parts = [];
      [['x', 0xc0392b, [1, 0, 0]], ['y', 0x27ae60, [0, 1, 0]], ['z', 0x2c6fbb, [0, 0, 1]]].forEach(function (a) {
        var p = vec(a[2]).applyQuaternion(q), colour = '#' + new THREE.Color(a[1]).getHexString();
        var x = 35 + 24 * p.x, y = 35 - 24 * p.y;
        parts.push('<line x1="35" y1="35" x2="' + x.toFixed(1) + '" y2="' + y.toFixed(1) + '" stroke="' + colour + '" stroke-width="2"/>' +
                   '<text x="' + (35 + 31 * p.x).toFixed(1) + '" y="' + (39 - 31 * p.y).toFixed(1) + '" font-size="11" text-anchor="middle" fill="' +
                   colour + '">' + a[0] + '</text>');
      });
      triad.innerHTML = parts.join('');
      // World length per pixel at the orbit target's distance; the bar is the round length
      // (1, 2 or 5 × 10ᵏ) nearest 120 px.
      var h = view.clientHeight || 600;
      var perPixel = 2 * camera.position.distanceTo(controls.target) * Math.tan(camera.fov * Math.PI / 360) / h;
      var want = 120 * perPixel, k = Math.pow(10, Math.floor(Math.log10(want))), nice = [1, 2, 5, 10].map(function (m) { return m * k; });
      var length = nice.reduce(function (best, x) { return Math.abs(Math.log(x / want)) < Math.abs(Math.log(best / want)) ? x : best; }, nice[0]);
      var px = length / perPixel;
      scaleBar.innerHTML = '<div style="width:' + px.toFixed(1) + 'px;height:6px;border:2px solid #222;border-top:none;margin:0 auto"></div>' +
        '<span id="scale-label">' + Number(length.toPrecision(3)) + ' ' + unit + '</span>';
      scaleBar.dataset.length = String(length), scaleBar.dataset.pixels = String(px);
    };
  }
  // Script and console errors (three.js reports shader and context failures through
  // console.error) published on `status` (data-errors) for the tests; returns the function that
  // adds one.
  function watch_errors(status) {
    var errors = [];
    function fail(message) {
      errors.push(String(message));
      status.dataset.errors = errors.join(' | ');
      status.textContent = 'error: ' + errors.join(' | ');
    }
    window.addEventListener('error', function (e) { fail(e.message); });
    var consoleError = console.error;
    console.error = function () {
      fail(Array.prototype.join.call(arguments, ' '));
      consoleError.apply(console, arguments);
    };
    fail.count = function () { return errors.length; };
    return fail;
  }
  // A WebGL renderer in `view`, a scene and a camera carrying its light; null (and `fail` told)
  // where the browser has no WebGL.
  function stage(view, fail) {
    var renderer;
    try {
      renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    } catch (e) {
      fail('WebGL is not available in this browser: ' + e.message);
      return null;
    }
    renderer.setPixelRatio(window.devicePixelRatio || 1);
    renderer.setClearColor(0xf4f5f7);
    view.appendChild(renderer.domElement);
    var scene = new THREE.Scene();
    var camera = new THREE.PerspectiveCamera(35, 1, 1e-3, 1e7);
    scene.add(new THREE.AmbientLight(0xffffff, 0.45));
    var light = new THREE.DirectionalLight(0xffffff, 0.75);
    camera.add(light);
    light.position.set(1, 1, 2);
    scene.add(camera);
    return { renderer: renderer, scene: scene, camera: camera };
  }
  // The surface drawn from a page's arrays: a mesh unindexed (each face its own colour and flat
  // normal) or points `spacing` across, coloured per face or point (RGB floats).
  function surface(positions, faces, colours, spacing) {
    var geometry = new THREE.BufferGeometry();
    if (!faces) {
      geometry.setAttribute('position', new THREE.BufferAttribute(positions, 3));
      geometry.setAttribute('color', new THREE.BufferAttribute(colours, 3));
      return new THREE.Points(geometry, new THREE.PointsMaterial({ size: spacing, vertexColors: THREE.VertexColors }));
    }
    var count = faces.length / 3, flat = new Float32Array(9 * count), flatColours = new Float32Array(9 * count);
    for (var f = 0; f < count; ++f)
      for (var k = 0; k < 3; ++k) {
        var v = faces[3 * f + k];
        flat.set([positions[3 * v], positions[3 * v + 1], positions[3 * v + 2]], 9 * f + 3 * k);
        flatColours.set([colours[3 * f], colours[3 * f + 1], colours[3 * f + 2]], 9 * f + 3 * k);
      }
    geometry.setAttribute('position', new THREE.BufferAttribute(flat, 3));
    geometry.setAttribute('color', new THREE.BufferAttribute(flatColours, 3));
    geometry.computeVertexNormals();
    return new THREE.Mesh(geometry, new THREE.MeshLambertMaterial({ vertexColors: THREE.VertexColors, side: THREE.DoubleSide }));
  }
  // The camera looking at `o.target` from `o.direction` at `o.distance`, orbit controls, the
  // overlays in `o.unit`, and the loop: each frame `o.step(now)` says whether to redraw; `o.after`
  // runs after each render. Returns { controls, render }.
  function orbit(o) {
    var camera = o.camera;
    camera.position.copy(o.target.clone().add(o.direction.clone().normalize().multiplyScalar(o.distance)));
    camera.near = o.size / 1000, camera.far = Math.max(100 * o.size, 10 * o.distance);
    camera.updateProjectionMatrix();
    var controls = new THREE.OrbitControls(camera, o.renderer.domElement);
    controls.target.copy(o.target);
    controls.update();
    var redraw_overlays = overlays(o.view, camera, controls, o.unit);
    function resize() {
      var w = o.view.clientWidth || 800, h = o.view.clientHeight || 600;
      o.renderer.setSize(w, h);
      camera.aspect = w / h;
      camera.updateProjectionMatrix();
    }
    function render() {
      o.renderer.render(o.scene, camera);
      redraw_overlays();
      if (o.after) o.after();
    }
    controls.addEventListener('change', render);
    window.addEventListener('resize', function () { resize(); render(); });
    resize();
    render();
    requestAnimationFrame(function frame(now) {
      if (o.step(now)) render();
      requestAnimationFrame(frame);
    });
    return { controls: controls, render: render };
  }
  // The page set up: #play=K clicks the K-th of `buttons` (for links and tests), and `status`
  // says whether the view rendered (data-ready) and, without errors, nothing else.
  function finish(status, renderer, buttons, fail) {
    var play = /play=(\d+)/.exec(window.location.hash);
    if (play && buttons[+play[1]]) buttons[+play[1]].click();
    var gl = renderer.getContext();
    status.dataset.ready = gl && !gl.isContextLost() ? '1' : '0';
    if (!fail.count()) status.textContent = '';
  }
  // A page's start: its #status watched for errors, its data (#reuleaux-data) and its stage in
  // #view; null where the browser has no WebGL (the status says so).
  function page() {
    var status = document.getElementById('status'), fail = watch_errors(status), view = document.getElementById('view');
    var staged = stage(view, fail);
    if (!staged) return null;
    return { status: status, fail: fail, data: JSON.parse(document.getElementById('reuleaux-data').textContent), view: view,
             renderer: staged.renderer, scene: staged.scene, camera: staged.camera };
  }
  // The colours of parts and views, in order.
  var palette = [0x4e79a7, 0xf28e2b, 0x59a14f, 0xe15759, 0x76b7b2, 0xedc948, 0xb07aa1, 0xff9da7, 0x9c755f, 0xbab0ac];
  return { page: page, palette: palette, decode: decode, el: el, fmt: fmt, vec: vec, velocity: velocity, motion: motion, amplitude: amplitude, played: played,
           on_screen: on_screen, overlays: overlays, watch_errors: watch_errors, stage: stage, surface: surface, orbit: orbit, finish: finish };
})();
