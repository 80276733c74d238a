// The part page of `reuleaux analyze|grasp FILE --html OUT`: draws the part (three.js, embedded
// beside this script) with its symmetry in place, plays its motions, and lists the numbers of the
// report. Everything comes from the JSON in #reuleaux-data: `analysis` (reuleaux/analysis-1, input
// coordinates), `geometry` (base64 Float32/Uint32/Int32 arrays) and `grasp` (or null).
// Conventions as everywhere in Reuleaux: twist = (ω, v), a point p moves with ω × p + v; pitch is
// the translation per full turn.
(function () {
  'use strict';
  var status = document.getElementById('status');
  var fail = Reuleaux.watch_errors(status);

  var decode = Reuleaux.decode, el = Reuleaux.el, fmt = Reuleaux.fmt, vec = Reuleaux.vec, velocity = Reuleaux.velocity, motion = Reuleaux.motion;

  var data = JSON.parse(document.getElementById('reuleaux-data').textContent);
  var A = data.analysis || {};
  var S = A.symmetry || {};
  var G = data.geometry;

  // ---- summary table (ids so that tests can compare the page with the JSON) ----
  var summary = document.getElementById('summary');
  function row(label, value, id) {
    var tr = el('tr');
    tr.appendChild(el('td', {}, label));
    var td = el('td', id ? { id: id } : {}, value);
    tr.appendChild(td);
    summary.appendChild(tr);
  }
  row('class', S['class'] || (A.ok === false ? 'error' : '–'), 'class');
  row('degrees of freedom', S.dof !== undefined ? String(S.dof) : '–', 'dof');
  row('grippable', A.grippable === true ? 'yes' : A.grippable === false ? 'no' : '–', 'grippable');
  row('margin (rad)', fmt(S.margin), 'margin');
  if (S.pitch !== undefined) row('pitch (per turn)', fmt(S.pitch), 'pitch');
  if (S.axis) row('axis', 'through (' + S.axis.point.map(function (x) { return fmt(x); }).join(', ') + ') along (' +
                   S.axis.direction.map(function (x) { return fmt(x); }).join(', ') + ')', 'axis');
  if (S.normal) row('plane normal', '(' + S.normal.map(function (x) { return fmt(x); }).join(', ') + ')', 'normal');
  if (S.center) row('centre', '(' + S.center.map(function (x) { return fmt(x); }).join(', ') + ')', 'center');
  if (S.direction) row('direction', '(' + S.direction.map(function (x) { return fmt(x); }).join(', ') + ')', 'direction');
  row('tolerance (rad)', fmt(A.tolerance_effective !== undefined ? A.tolerance_effective : A.tolerance), 'tolerance');
  var shown = G.kind === 'mesh' ? G.face_count + ' faces' : G.count + ' points';
  row('drawn', shown + (G.elements > (G.kind === 'mesh' ? G.face_count : G.count) ? ' (of ' + G.elements + ', decimated for display)' : ''), 'drawn');

  // ---- spectrum chart: sqrt(λ) per eigen-motion, with the tolerance line ----
  (function () {
    var svg = document.getElementById('spectrum');
    var ns = 'http://www.w3.org/2000/svg';
    var values = A.spectrum_corrected || A.spectrum || [];
    var tol = A.tolerance_effective !== undefined ? A.tolerance_effective : A.tolerance;
    var top = Math.max(0.05, tol || 0, Math.max.apply(null, values.concat([0]))) * 1.1;
    var W = 400, H = 150, left = 52, bottom = 20, bar = (W - left) / Math.max(values.length, 1);
    function add(tag, attrs, text) {
      var e = document.createElementNS(ns, tag);
      for (var k in attrs) e.setAttribute(k, attrs[k]);
      if (text !== undefined) e.textContent = text;
      svg.appendChild(e);
      return e;
    }
    values.forEach(function (v, i) {
      var h = (H - bottom - 10) * v / top;
      add('rect', { x: left + i * bar + 4, y: H - bottom - h, width: bar - 8, height: Math.max(h, 1),
                    fill: v < tol ? '#d2552d' : '#5a7fa8', 'class': 'bar', 'data-value': String(v) });
      add('text', { x: left + i * bar + bar / 2, y: H - 5, 'font-size': 10, 'text-anchor': 'middle' }, fmt(v, 3));
    });
    if (tol) {
      var y = H - bottom - (H - bottom - 10) * tol / top;
      add('line', { x1: left, x2: W, y1: y, y2: y, stroke: '#222', 'stroke-dasharray': '4 3', id: 'tolerance-line' });
      // In the margin left of the bars, right-aligned against it: clear of the first bar.
      var label = add('text', { x: left - 4, y: y + 3, 'font-size': 10, 'text-anchor': 'end', id: 'tolerance-label' }, 'τ ' + fmt(tol, 2));
      var first = svg.querySelector('rect.bar');
      if (first && label.getBBox) {
        var a = label.getBBox(), b = first.getBBox();
        svg.dataset.tauClear = a.x + a.width <= b.x || b.x + b.width <= a.x || a.y + a.height <= b.y || b.y + b.height <= a.y ? '1' : '0';
      }
    }
  })();

  // ---- the scene ----
  var view = document.getElementById('view');
  var staged = Reuleaux.stage(view, fail);
  if (!staged) return;
  var renderer = staged.renderer, scene = staged.scene, camera = staged.camera;

  var positions = decode(G.positions, Float32Array);
  var n = G.count;
  var box = new THREE.Box3();
  for (var i = 0; i < n; ++i) box.expandByPoint(new THREE.Vector3(positions[3 * i], positions[3 * i + 1], positions[3 * i + 2]));
  var centre = box.getCenter(new THREE.Vector3());
  var size = Math.max(box.getSize(new THREE.Vector3()).length(), 1e-9);

  // Elements (faces or points): centre and unit normal of each, for the colouring.
  var faces = G.kind === 'mesh' ? decode(G.faces, Uint32Array) : null;
  var count = faces ? G.face_count : n;
  var elementCentre = new Float32Array(3 * count), elementNormal = new Float32Array(3 * count);
  if (faces) {
    for (var f = 0; f < count; ++f) {
      var a = faces[3 * f], b = faces[3 * f + 1], c = faces[3 * f + 2];
      var pa = vec([positions[3 * a], positions[3 * a + 1], positions[3 * a + 2]]);
      var pb = vec([positions[3 * b], positions[3 * b + 1], positions[3 * b + 2]]);
      var pc = vec([positions[3 * c], positions[3 * c + 1], positions[3 * c + 2]]);
      var nrm = new THREE.Vector3().crossVectors(pb.clone().sub(pa), pc.clone().sub(pa)).normalize();
      var m = pa.add(pb).add(pc).multiplyScalar(1 / 3);
      elementCentre.set([m.x, m.y, m.z], 3 * f);
      elementNormal.set([nrm.x, nrm.y, nrm.z], 3 * f);
    }
  } else {
    elementCentre = positions;
    elementNormal = decode(G.normals, Float32Array);
  }

  // Colour: by patch when the segmentation ran, else by how strongly each element resists the
  // weakest constrained motion, |n · (ω × p + v)| / max |ω × p + v| (where a finger should go).
  var labels = G.labels ? decode(G.labels, Int32Array) : null;
  var weakest = (A.weak_motions && A.weak_motions.length) ? A.weak_motions[0] : null;
  var colours = new Float32Array(3 * count);
  var legend = document.getElementById('legend');
  var palette = [0x4e79a7, 0xf28e2b, 0xe15759, 0x76b7b2, 0x59a14f, 0xedc948, 0xb07aa1, 0xff9da7, 0x9c755f, 0xbab0ac];
  if (labels) {
    var used = {};
    for (var e = 0; e < count; ++e) {
      var l = labels[e];
      var col = new THREE.Color(l < 0 ? 0xcccccc : palette[l % palette.length]);
      colours.set([col.r, col.g, col.b], 3 * e);
      used[l] = true;
    }
    legend.textContent = 'colour: patch (' + Object.keys(used).filter(function (k) { return k >= 0; }).length + ' patches; ids as in the report)';
  } else if (weakest) {
    var resist = new Float32Array(count), top = 0;
    for (var e2 = 0; e2 < count; ++e2) {
      var p = vec([elementCentre[3 * e2], elementCentre[3 * e2 + 1], elementCentre[3 * e2 + 2]]);
      var u = velocity(weakest.twist, p);
      resist[e2] = Math.abs(u.x * elementNormal[3 * e2] + u.y * elementNormal[3 * e2 + 1] + u.z * elementNormal[3 * e2 + 2]);
      top = Math.max(top, u.length());
    }
    var low = new THREE.Color(0xc9d3de), high = new THREE.Color(0xd2552d);
    for (var e3 = 0; e3 < count; ++e3) {
      var t = top > 0 ? Math.min(1, resist[e3] / top) : 0;
      var c3 = low.clone().lerp(high, t);
      colours.set([c3.r, c3.g, c3.b], 3 * e3);
    }
    // Where fingers go only means something when some grasp holds the part: a symmetry (or a
    // grasp search that found none) leaves a motion no finger resists.
    var slips = (S.dof || 0) > 0 || (data.grasp && !data.grasp.found);
    legend.innerHTML = 'colour: resistance to the weakest constrained motion |n·v| / max|v| ' +
      '<span class="swatch" style="background: linear-gradient(90deg, #c9d3de, #d2552d)"></span> 0 → 1 ' +
      (slips ? '<span id="no-grasp-legend">(no fingers hold this part: it slips along its ' + (S['class'] || 'weakest') + ' motion)</span>'
             : '(fingers go on the orange)');
  } else {
    for (var e4 = 0; e4 < count; ++e4) colours.set([0.6, 0.66, 0.74], 3 * e4);
  }

  var part = new THREE.Group();  // moved by the motions; the glyphs stay in place
  scene.add(part);
  part.add(Reuleaux.surface(positions, faces, colours, size / Math.sqrt(Math.max(n, 1)) * 0.9));

  // ---- the symmetry, drawn in place ----
  var glyphs = new THREE.Group();
  scene.add(glyphs);
  var axisGlyph = null;  // the axis arrow's two ends, for the on-screen check
  var ink = 0x1b2a41;
  function arrow(origin, direction, length, colour, headFraction) {
    var head = headFraction ? headFraction * length : Math.min(0.06 * length, 0.05 * size);
    glyphs.add(new THREE.ArrowHelper(direction.clone().normalize(), origin, length, colour || ink, head, 0.45 * head));
  }
  function line(points, colour) {
    var g = new THREE.BufferGeometry().setFromPoints(points);
    glyphs.add(new THREE.Line(g, new THREE.LineBasicMaterial({ color: colour || ink })));
  }
  // The part's extent along a direction: [min, max] of p · d over the drawn points.
  function extent(d) {
    var lo = Infinity, hi = -Infinity;
    for (var i = 0; i < n; ++i) {
      var x = positions[3 * i] * d.x + positions[3 * i + 1] * d.y + positions[3 * i + 2] * d.z;
      lo = Math.min(lo, x), hi = Math.max(hi, x);
    }
    return [lo, hi];
  }
  if (S.axis) {
    var d = vec(S.axis.direction).normalize(), q = vec(S.axis.point);
    var span = extent(d), length = span[1] - span[0];
    var mid = q.clone().add(d.clone().multiplyScalar(0.5 * (span[0] + span[1]) - q.dot(d)));
    var shaft = Math.max(length, 0.3 * size) + 0.4 * size;
    // A solid rod with a cone at its head, in ink, drawn over everything: the axis runs inside a
    // shaft or a bore, and a one-pixel line would vanish against the colouring.
    var rod = new THREE.Group(), inkMaterial = new THREE.MeshBasicMaterial({ color: ink, depthTest: false });
    var shaftMesh = new THREE.Mesh(new THREE.CylinderGeometry(0.004 * size, 0.004 * size, shaft, 8), inkMaterial);
    var headMesh = new THREE.Mesh(new THREE.ConeGeometry(0.015 * size, 0.05 * size, 12), inkMaterial);
    headMesh.position.y = 0.5 * shaft;
    rod.add(shaftMesh, headMesh);
    rod.position.copy(mid);
    rod.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), d);
    rod.traverse(function (o) { o.renderOrder = 12; });
    glyphs.add(rod);
    if (S['class'] === 'helical' && S.pitch) {
      // A helix glyph of the found pitch around the axis, over the part's length.
      var ref = Math.abs(d.x) < 0.9 ? new THREE.Vector3(1, 0, 0) : new THREE.Vector3(0, 1, 0);
      var e1 = ref.sub(d.clone().multiplyScalar(ref.dot(d))).normalize(), e2 = new THREE.Vector3().crossVectors(d, e1);
      var turns = Math.min(24, Math.max(1, length / Math.abs(S.pitch))), radius = 0.15 * size, pts = [];
      for (var s = 0; s <= 64 * turns; ++s) {
        var phi = 2 * Math.PI * s / 64, h = (phi / (2 * Math.PI)) * S.pitch - 0.5 * turns * S.pitch;
        pts.push(mid.clone().add(e1.clone().multiplyScalar(radius * Math.cos(phi))).add(e2.clone().multiplyScalar(radius * Math.sin(phi)))
          .add(d.clone().multiplyScalar(h)));
      }
      // A tube in ink, drawn over the surface (whose colouring runs to orange): it reads at any angle.
      var helix = new THREE.Mesh(new THREE.TubeGeometry(new THREE.CatmullRomCurve3(pts), pts.length, 0.006 * size, 6, false),
        new THREE.MeshBasicMaterial({ color: ink, depthTest: false, transparent: true, opacity: 0.85 }));
      helix.renderOrder = 10;
      glyphs.add(helix);
    }
    axisGlyph = [mid.clone().sub(d.clone().multiplyScalar(0.5 * shaft)), mid.clone().add(d.clone().multiplyScalar(0.5 * shaft))];
  }
  if (S.normal) {
    var nn = vec(S.normal).normalize(), o = S.point ? vec(S.point) : centre.clone();
    o = o.clone().add(nn.clone().multiplyScalar(centre.clone().sub(o).dot(nn)));
    o = centre.clone().sub(nn.clone().multiplyScalar(centre.clone().sub(o).dot(nn)));
    arrow(o, nn, 0.5 * size);
    var plane = new THREE.Mesh(new THREE.PlaneGeometry(0.8 * size, 0.8 * size),
      new THREE.MeshBasicMaterial({ color: 0x5a7fa8, transparent: true, opacity: 0.15, side: THREE.DoubleSide }));
    plane.position.copy(o);
    plane.lookAt(o.clone().add(nn));
    glyphs.add(plane);
  }
  if (S.center) {
    var ball = new THREE.Mesh(new THREE.SphereGeometry(0.02 * size, 16, 12), new THREE.MeshBasicMaterial({ color: 0xd2552d }));
    ball.position.copy(vec(S.center));
    glyphs.add(ball);
    [[1, 0, 0], [0, 1, 0], [0, 0, 1]].forEach(function (a) { arrow(vec(S.center), vec(a), 0.3 * size, 0x777777); });
  }
  if (S.direction && !S.axis) arrow(centre.clone().sub(vec(S.direction).normalize().multiplyScalar(0.6 * size)), vec(S.direction), 1.2 * size);

  // ---- the grasp: fingers and the directions they push ----
  var graspBox = document.getElementById('grasp');
  if (data.grasp) {
    var gr = data.grasp;
    graspBox.textContent = '';
    graspBox.appendChild(el('div', { id: 'grasp-verdict' }, gr.found ? 'form closure with ' + gr.contacts.length + ' fingers' : 'no grasp: ' + (gr.reason || '')));
    if (gr.found) {
      graspBox.appendChild(el('div', {}, 'ε = '));
      graspBox.lastChild.appendChild(el('span', { id: 'epsilon' }, fmt(gr.epsilon)));
    } else {
      // No ε to show: the verdict says why, and the motion that escapes is played below.
      graspBox.appendChild(el('div', { id: 'no-grasp' }, 'No grasp: no set of ' + (gr.fingers || 7) + ' frictionless fingers holds this part' +
        (gr.defeating_twist ? '; it escapes along the motion in the list below.' : '.')));
    }
    // Fingers behind the part are drawn through it (x-ray): without depth test, over everything.
    var fingers = new THREE.Group();
    (gr.contacts || []).forEach(function (c) {
      var p = vec(c.point), dir = vec(c.normal).normalize();
      var head = 0.25 * 0.18 * size;
      fingers.add(new THREE.ArrowHelper(dir, p.clone().sub(dir.clone().multiplyScalar(0.18 * size)), 0.18 * size, 0x2b8a3e, head, 0.45 * head));
      var tip = new THREE.Mesh(new THREE.SphereGeometry(0.012 * size, 12, 8), new THREE.MeshBasicMaterial({ color: 0x2b8a3e }));
      tip.position.copy(p);
      fingers.add(tip);
    });
    fingers.traverse(function (o) {
      if (o.material) o.material.depthTest = false, o.material.transparent = true, o.material.opacity = 0.9;
      o.renderOrder = 20;
    });
    glyphs.add(fingers);
    status.dataset.fingers = String((gr.contacts || []).length);
  }

  // ---- the symmetry group: every generator's axis (orange, teal for half-turns), played below ----
  var Y = A.group || null;
  if (Y) {
    row('group', Y.name + (Y.continuous === null ? ' (' + Y.order + ')' : ''), 'group');
    (Y.generators || []).forEach(function (g) {
      var d = vec(g.axis.direction).normalize(), q = vec(g.axis.point), span = extent(d);
      var mid = q.clone().add(d.clone().multiplyScalar(0.5 * (span[0] + span[1]) - q.dot(d)));
      var half = 0.5 * Math.max(span[1] - span[0], 0.3 * size) + 0.15 * size;
      line([mid.clone().addScaledVector(d, -half), mid.clone().addScaledVector(d, half)], g.order === 2 ? 0x2a9d8f : 0xe76f51);
    });
    // Mirror planes, faint violet squares through the point each gives (at most nine).
    var mirrors = (Y.improper || []).filter(function (e) { return e.kind === 'mirror' && e.normal && e.point; }).slice(0, 9);
    mirrors.forEach(function (e) {
      var plane = new THREE.Mesh(new THREE.PlaneGeometry(1.1 * size, 1.1 * size),
        new THREE.MeshBasicMaterial({ color: 0x7b52ab, transparent: true, opacity: 0.12, side: THREE.DoubleSide, depthWrite: false }));
      plane.position.copy(vec(e.point));
      plane.lookAt(vec(e.point).add(vec(e.normal)));
      glyphs.add(plane);
    });
    status.dataset.mirrors = String(mirrors.length);
  }
  // What breaks an element: its breaking regions (where the surface moved by it lands farthest from
  // itself), red balls of their radius, shown while the element plays.
  function breaking_regions(e) {
    var g = new THREE.Group();
    (e.breaking || []).forEach(function (r) {
      var ball = new THREE.Mesh(new THREE.SphereGeometry(Math.max(r.radius, 0.02 * size), 20, 14),
        new THREE.MeshBasicMaterial({ color: 0xc0392b, transparent: true, opacity: 0.35, depthTest: false }));
      ball.position.copy(vec(r.center));
      ball.renderOrder = 15;
      g.add(ball);
    });
    g.visible = false;
    glyphs.add(g);
    return g;
  }

  // ---- motions: play each invisible one (the surface seems to stand still) and the weakest ----
  var playing = null, start = 0;
  var list = document.getElementById('motions');
  function button(label, twist, kind) {
    var b = el('button', { 'data-kind': kind }, label);
    b.addEventListener('click', function () {
      var again = playing && playing.button === b;
      if (playing) playing.button.classList.remove('on');
      part.matrix.identity();
      playing = again ? null : { button: b, twist: twist, kind: kind };
      if (playing) b.classList.add('on'), start = performance.now();
      render();
    });
    list.appendChild(b);
  }
  (A.invisible_motions || []).forEach(function (m, i) {
    button('▶ invisible ' + (i + 1) + ': ' + m.kind, m.twist, 'invisible');
    list.appendChild(el('div', { 'class': 'description' }, m.description));
  });
  if (weakest) {
    button('▶ weakest constrained (sqrt λ ' + fmt(weakest.rms_angle, 3) + ')', weakest.twist, 'weak');
    list.appendChild(el('div', { 'class': 'description' }, weakest.description));
  }
  // Each element of the group: a rotation turns the part onto itself about its axis and back; an
  // improper element (a mirror) flips between the part and its image.
  function element_button(e, label) {
    var b = el('button', { 'data-kind': 'element', 'data-breaking': String((e.breaking || []).length) }, label);
    var regions = breaking_regions(e);
    b.addEventListener('click', function () {
      var again = playing && playing.button === b;
      if (playing) playing.button.classList.remove('on');
      if (playing && playing.regions) playing.regions.visible = false;
      part.matrix.identity();
      playing = again ? null : { button: b, element: e, kind: 'element', regions: regions };
      if (playing) b.classList.add('on'), start = performance.now(), regions.visible = true;
      status.dataset.breakingShown = playing ? String(regions.children.length) : '0';
      render();
    });
    list.appendChild(b);
  }
  if (Y) {
    (Y.elements || []).concat(Y.improper || []).slice(0, 60).forEach(function (e) {
      var what = e.kind === 'rotation' || e.kind === 'rotoreflection' ? e.kind + ' ' + fmt(e.angle_deg, 4) + '°' : e.kind;
      element_button(e, '▶ ' + what + ' (p99 ' + fmt(100 * e.deviation.p99, 2) + ' % of the diameter)');
    });
  }
  if (!list.children.length) list.textContent = 'no motions in this report';
  // The amplitude: the fastest point of the box moves 0.15 of the size (a full turn for pure
  // rotations, which an invisible rotation makes look still).
  function amplitude(twist) { return Reuleaux.amplitude(twist, box, size); }
  part.matrixAutoUpdate = false;

  // ---- camera, controls, loop ----
  // The first view's direction (towards the eye), chosen by the page's writer (report::default_view:
  // from above one corner, never within 50° of the symmetry's axis), as the thumbnail's.
  var look = vec(data.view || [0.9, 0.6, 1.2]);
  // The element's map at s ∈ [0, 1]: a rotation by s × its angle about its axis; an improper one
  // shown at s > ½.
  function element_at(e, s) {
    var m = new THREE.Matrix4();
    if (e.kind === 'rotation') {
      var d = vec(e.axis.direction).normalize(), q = vec(e.axis.point);
      m.makeRotationAxis(d, s * e.angle_deg * Math.PI / 180);
      var R = new THREE.Matrix3().setFromMatrix4(m);
      m.setPosition(q.clone().sub(q.clone().applyMatrix3(R)));
      return m;
    }
    if (s <= 0.5) return m;
    var t = e.transform;
    return m.set(t[0], t[1], t[2], t[3], t[4], t[5], t[6], t[7], t[8], t[9], t[10], t[11], t[12], t[13], t[14], t[15]);
  }
  function step(now) {
    if (playing && playing.element) {
      var u = ((now - start) / 3000) % 1;
      part.matrix.copy(element_at(playing.element, u < 0.5 ? 2 * u : 2 - 2 * u));
    } else if (playing) {
      part.matrix.copy(motion(playing.twist, Reuleaux.played(playing.twist, playing.kind === 'invisible', (now - start) / 4000, box, size)));
    }
    return !!playing;
  }
  // The view (common.js: camera, controls, the axes triad and the scale bar), and after each render
  // the axis glyph's length on screen, for the tests.
  var view3d = Reuleaux.orbit({ view: view, renderer: renderer, scene: scene, camera: camera, target: centre, direction: look,
    distance: 2.2 * size, size: size, unit: (A.input && A.input.unit) || 'file units', step: step,
    after: function () { if (axisGlyph) status.dataset.axisPixels = String(Reuleaux.on_screen(camera, view, axisGlyph[0], axisGlyph[1])); } });
  function render() { view3d.render(); }
  // Self-check of motion(): the closed-form exponential against integrating ṗ = ω × p + v by
  // RK4 (200 steps) from a vertex, for every motion the page can play; the largest gap, relative
  // to the size, is published for the tests (data-motion-error).
  var worst = 0;
  Array.prototype.filter.call(list.querySelectorAll('button'), function (b) { return b.dataset.kind !== 'element'; }).forEach(function (b, k) {
    var twist = k < (A.invisible_motions || []).length ? A.invisible_motions[k].twist : weakest.twist;
    var t = amplitude(twist) || 1, p0 = vec([positions[0], positions[1], positions[2]]);
    var p = p0.clone(), h = t / 200;
    for (var step = 0; step < 200; ++step) {
      var k1 = velocity(twist, p), k2 = velocity(twist, p.clone().addScaledVector(k1, h / 2));
      var k3 = velocity(twist, p.clone().addScaledVector(k2, h / 2)), k4 = velocity(twist, p.clone().addScaledVector(k3, h));
      p.addScaledVector(k1.add(k2.multiplyScalar(2)).add(k3.multiplyScalar(2)).add(k4), h / 6);
    }
    worst = Math.max(worst, p.distanceTo(p0.clone().applyMatrix4(motion(twist, t))) / size);
  });
  status.dataset.motionError = String(worst);
  status.dataset.elements = String(count);
  status.dataset.viewWidth = String(view.clientWidth || 800);
  // #play=K starts playing the K-th motion (0: the first invisible one).
  Reuleaux.finish(status, renderer, list.querySelectorAll('button'), fail);
  status.dataset.playing = playing ? playing.kind : '';
})();
