/* replay.js — cdpr's 3D replay of a run (docs/viewer.md).
 *
 * Reads the data block that `cdpr view` wrote (#cdpr-data: the robot, frames of the time series in
 * integer units, min/max envelopes for the plots) and summary.json (#cdpr-summary), builds a three.js
 * scene (world frame z up, SI units) and plays it back. The page fetches nothing. Parameters after
 * '#' (or '?'): t=SECONDS or t=PERCENT%, play=0|1, speed=, defl=, err=, color=tension|cable,
 * view=iso|top|front|side, inset=0|1. For tests, #cdpr-status carries data-state="ready" and the
 * camera, plot rectangles and counts; errors go to #cdpr-errors and the title.
 */
(function () {
  'use strict';

  /* ---- errors: shown in the page, the title and #cdpr-errors ---- */
  var errors = [];
  function report(msg) {
    errors.push(String(msg));
    var pre = document.getElementById('cdpr-errors');
    if (pre) pre.textContent = errors.join('\n');
    document.title = 'cdpr replay: ERROR';
    var st = document.getElementById('cdpr-status');
    if (st) st.setAttribute('data-errors', String(errors.length));
    var b = document.getElementById('banner');
    if (b) { b.hidden = false; b.textContent = 'error: ' + errors[0]; }
  }
  window.addEventListener('error', function (e) { report((e.message || 'error') + (e.lineno ? ' (line ' + e.lineno + ')' : '')); });
  window.addEventListener('unhandledrejection', function (e) { report('unhandled rejection: ' + e.reason); });
  var consoleError = console.error;
  console.error = function () {
    report(Array.prototype.join.call(arguments, ' '));
    consoleError.apply(console, arguments);
  };

  var TIMES = { script: performance.now() }; /* ms since the navigation started */
  var D = JSON.parse(document.getElementById('cdpr-data').textContent);
  TIMES.data = performance.now();
  var S = null;
  try { S = JSON.parse(document.getElementById('cdpr-summary').textContent); } catch (e) { S = null; }
  var F = D.frames, U = F.units, R = D.robot, NC = R.cables.length, NT = R.towers.length, NF = F.n;
  var SAG_POINTS = F.sag_points || 0; /* interior points of a sagging rope's shape (F.sag) */
  var TSTART = D.run.t0, TEND = D.run.t1;

  /* ---- small helpers ---- */
  function $(id) { return document.getElementById(id); }
  function clamp(x, a, b) { return x < a ? a : x > b ? b : x; }
  function fmt(x, d) { return (Math.abs(x) < 0.5 * Math.pow(10, -d) ? 0 : x).toFixed(d); }
  function niceCeil(x) {
    if (!(x > 0)) return 1;
    var p = Math.pow(10, Math.floor(Math.log10(x))), m = x / p;
    return (m <= 1 ? 1 : m <= 2 ? 2 : m <= 2.5 ? 2.5 : m <= 5 ? 5 : 10) * p;
  }
  function niceStep(range, n) {
    var raw = range / n, p = Math.pow(10, Math.floor(Math.log10(raw))), m = raw / p;
    return (m < 1.5 ? 1 : m < 3 ? 2 : m < 7 ? 5 : 10) * p;
  }
  var DEG = 180 / Math.PI;

  /* ---- parameters ---- */
  function decode(s) { try { return decodeURIComponent(s); } catch (e) { return s; } } /* '50%' stays '50%' */
  function readParams() {
    var p = {}, s = (location.hash || '').replace(/^#/, '') + '&' + (location.search || '').replace(/^\?/, '');
    s.split('&').forEach(function (kv) {
      if (!kv) return;
      var i = kv.indexOf('=');
      p[decode(i < 0 ? kv : kv.slice(0, i))] = i < 0 ? '' : decode(kv.slice(i + 1));
    });
    return p;
  }
  var P = readParams();
  function numParam(name, dflt, lo, hi) {
    var v = parseFloat(P[name]);
    return isFinite(v) ? clamp(v, lo, hi) : dflt;
  }

  /* automatic speed: the run plays in about a minute and a half at most */
  var duration = TEND - TSTART;
  var autoSpeed = [1, 2, 5, 10, 20, 50].filter(function (s) { return duration / s <= 90; })[0] || 50;
  var state = {
    t: TSTART,
    playing: !('t' in P),
    speed: numParam('speed', autoSpeed, 0.01, 1000),
    defl: numParam('defl', D.scales.deflection, 0, 1e6),
    err: numParam('err', D.scales.error, 0, 1e6),
    color: P.color === 'cable' ? 'cable' : 'tension',
    view: ['iso', 'top', 'front', 'side'].indexOf(P.view) >= 0 ? P.view : 'iso',
    inset: P.inset !== '0'
  };
  if ('t' in P) {
    var ts = String(P.t);
    var tv = /%$/.test(ts) ? TSTART + parseFloat(ts) / 100 * duration : parseFloat(ts);
    state.t = isFinite(tv) ? clamp(tv, TSTART, TEND) : TSTART;
  }
  if (P.play === '1') state.playing = true;
  if (P.play === '0') state.playing = false;

  /* ---- frames: interpolation between the two frames around t ---- */
  var cur = { i: 0, a: 0 };
  function locate(t) {
    var lo = 0, hi = NF - 1;
    if (t <= F.t[0]) { cur.i = 0; cur.a = 0; return; }
    if (t >= F.t[hi]) { cur.i = Math.max(hi - 1, 0); cur.a = NF > 1 ? 1 : 0; return; }
    while (hi - lo > 1) { var mid = (lo + hi) >> 1; if (F.t[mid] <= t) lo = mid; else hi = mid; }
    cur.i = lo;
    cur.a = (t - F.t[lo]) / (F.t[lo + 1] - F.t[lo]);
  }
  function val(arr, width, k, unit) {
    var i = cur.i, j = Math.min(i + 1, NF - 1);
    return (arr[i * width + k] * (1 - cur.a) + arr[j * width + k] * cur.a) * unit;
  }

  /* ---- colours ---- */
  var STOPS = [[0.00, 0x3b4cc0], [0.20, 0x2f8fe0], [0.40, 0x21c4b0], [0.55, 0x6fd34f], [0.70, 0xe1d539],
               [0.85, 0xf5902b], [1.00, 0xe03a2f]];
  function rgb(hex) { return [(hex >> 16) & 255, (hex >> 8) & 255, hex & 255]; }
  function tensionRGB(x) { /* x in [0, 1] -> [r, g, b] 0..255 */
    x = clamp(x, 0, 1);
    for (var k = 1; k < STOPS.length; ++k) {
      if (x <= STOPS[k][0]) {
        var a = (x - STOPS[k - 1][0]) / (STOPS[k][0] - STOPS[k - 1][0]), c0 = rgb(STOPS[k - 1][1]), c1 = rgb(STOPS[k][1]);
        return [0, 1, 2].map(function (c) { return Math.round(c0[c] + a * (c1[c] - c0[c])); });
      }
    }
    return rgb(STOPS[STOPS.length - 1][1]);
  }
  /* distinct colours for the cables (colour by cable) */
  var PALETTE = [0xe6194b, 0x3cb44b, 0xffe119, 0x4363d8, 0xf58231, 0x911eb4, 0x46f0f0, 0xf032e6, 0xbcf60c,
                 0xfabebe, 0x008080, 0xe6beff, 0x9a6324, 0xfffac8, 0x800000, 0xaaffc3];
  function cableHex(i) {
    if (i < PALETTE.length) return PALETTE[i];
    var c = new THREE.Color().setHSL((i * 0.618034) % 1, 0.75, 0.55);
    return c.getHex();
  }
  var TMAX = niceCeil(D.scales.tension_max * 1.0001);
  var SLACK = D.scales.slack_below;
  var COLORS = { tower: 0x9aa6b8, towerGhost: 0x5c6776, platform: 0xd8dce2, anchor: 0x39414c, ground: 0x1f252e,
                 grid: 0x323a45, target: 0xa9b4c2, travelled: 0xff5fd2, wind: 0xffffff, damper: 0xffb000,
                 slack: 0xe8ebf0, cursor: 0xff3b6b };

  /* ---- the page around the scene ---- */
  function setupHeader() {
    var src = S && S.scenario ? S.scenario : D.run.dir;
    $('run-title').textContent = src + ' \u2014 ' + D.run.dir;
    document.title = 'cdpr replay \u2014 ' + src;
    var facts = NT + ' towers, ' + NC + ' cables, ' + fmt(duration, 1) + ' s';
    if (S && S.errors) {
      var e = S.errors;
      facts += ' \u00b7 RMS e_x ' + fmt(1e3 * e.ex.rms, 3) + ', e_y ' + fmt(1e3 * e.ey.rms, 3) + ', e_z ' + fmt(1e3 * e.ez.rms, 2) +
               ' mm; e_yaw ' + fmt(DEG * e.eyaw.rms, 4) + '\u00b0';
    }
    if (S && S.status && S.status !== 'complete') facts += ' \u00b7 run ' + S.status;
    $('run-facts').textContent = facts;
    if (D.run.partial) {
      var b = $('banner');
      b.hidden = false;
      b.textContent = 'partial time series of a run that did not finish (' + D.run.series + ')' +
                      (D.run.error ? ': ' + D.run.error.trim() : '');
    }
  }

  /* ---- the 3D scene ---- */
  var renderer = null, scene, camera, insetCam, controls, headlight, canvas = $('scene');
  var towersG = [], cablesG = [], platform = {}, paths = {}, wind = null, insetRect = null;
  var unitCyl, unitSphere, dashTex;
  var bbox = new THREE.Box3(), center = new THREE.Vector3(), radius = 10;
  var Y = new THREE.Vector3(0, 1, 0), tmpA = new THREE.Vector3(), tmpB = new THREE.Vector3(), tmpC = new THREE.Vector3();
  var LAYER_MAIN = 1, LAYER_INSET = 2;

  function v3(a) { return new THREE.Vector3(a[0], a[1], a[2]); }
  function onLayer(obj, layer) { obj.traverse(function (o) { o.layers.set(layer); }); return obj; }

  /* a text sprite: height in world units, or (fixed) as a fraction of the picture's height */
  function label(text, color, height, fixed) {
    var c = document.createElement('canvas'), g = c.getContext('2d'), px = 40;
    g.font = 'bold ' + px + 'px DejaVu Sans, Helvetica, Arial, sans-serif';
    c.width = Math.ceil(g.measureText(text).width) + 16;
    c.height = px + 16;
    g.font = 'bold ' + px + 'px DejaVu Sans, Helvetica, Arial, sans-serif';
    g.fillStyle = color;
    g.textBaseline = 'middle';
    g.fillText(text, 8, c.height / 2);
    var tex = new THREE.CanvasTexture(c);
    tex.minFilter = THREE.LinearFilter;
    var s = new THREE.Sprite(new THREE.SpriteMaterial({ map: tex, depthWrite: false, transparent: true, sizeAttenuation: !fixed }));
    if (fixed) height *= 2 * Math.tan(19 * Math.PI / 180); /* the main camera's 38 degrees */
    s.scale.set(height * c.width / c.height, height, 1);
    s.center.set(0.5, 0);
    return s;
  }

  /* a mesh of unit geometry g stretched from a to b (radius r) */
  function stretch(mesh, a, b, r) {
    tmpC.subVectors(b, a);
    var len = tmpC.length();
    mesh.position.addVectors(a, b).multiplyScalar(0.5);
    if (len > 1e-12) mesh.quaternion.setFromUnitVectors(Y, tmpC.multiplyScalar(1 / len));
    mesh.scale.set(r, Math.max(len, 1e-6), r);
    return len;
  }

  function sceneBounds() {
    R.towers.forEach(function (t) {
      bbox.expandByPoint(v3(t.base));
      bbox.expandByPoint(v3(t.base).add(new THREE.Vector3(0, 0, t.height)));
    });
    R.cables.forEach(function (c) { bbox.expandByPoint(v3(c.proximal)); });
    for (var i = 0; i < NF; ++i)
      bbox.expandByPoint(tmpA.set(F.ref_pos[3 * i], F.ref_pos[3 * i + 1], F.ref_pos[3 * i + 2]).multiplyScalar(U.ref_pos));
    bbox.expandByPoint(new THREE.Vector3(bbox.min.x, bbox.min.y, 0));
    bbox.getCenter(center);
    radius = Math.max(bbox.getSize(tmpA).length() / 2, 1);
  }

  function buildGround() {
    var size = bbox.getSize(new THREE.Vector3()), step = niceStep(Math.max(size.x, size.y), 10);
    var half = Math.ceil((Math.max(size.x, size.y) * 0.65 + step) / step) * step;
    var ground = new THREE.Mesh(new THREE.PlaneGeometry(2 * half, 2 * half),
                                new THREE.MeshLambertMaterial({ color: COLORS.ground, transparent: true, opacity: 0.55 }));
    ground.position.set(center.x, center.y, -0.002);
    scene.add(ground);
    var grid = new THREE.GridHelper(2 * half, Math.round(2 * half / step), COLORS.grid, COLORS.grid);
    grid.rotation.x = Math.PI / 2;
    grid.position.set(center.x, center.y, 0);
    scene.add(grid);
    /* world axes at the origin: x red, y green, and their names */
    var len = 1.5 * step;
    [[1, 0, 0, 0xff6b6b, 'x'], [0, 1, 0, 0x6bdc7b, 'y']].forEach(function (a) {
      var dir = new THREE.Vector3(a[0], a[1], a[2]);
      scene.add(onLayer(new THREE.ArrowHelper(dir, new THREE.Vector3(0, 0, 0.01), len, a[3], 0.25 * len, 0.12 * len), LAYER_MAIN));
      var l = onLayer(label(a[4], '#' + a[3].toString(16), 0.5 * step), LAYER_MAIN);
      l.position.copy(dir).multiplyScalar(len * 1.2);
      scene.add(l);
    });
    /* the towers' footprint */
    if (NT >= 3) {
      var c = new THREE.Vector3();
      R.towers.forEach(function (t) { c.add(v3(t.base)); });
      c.multiplyScalar(1 / NT);
      var pts = R.towers.map(function (t) { return v3(t.base); })
        .sort(function (p, q) { return Math.atan2(p.y - c.y, p.x - c.x) - Math.atan2(q.y - c.y, q.x - c.x); });
      pts.push(pts[0].clone());
      var fp = new THREE.Line(new THREE.BufferGeometry().setFromPoints(pts),
                              new THREE.LineDashedMaterial({ color: 0x4b5563, dashSize: step / 4, gapSize: step / 4 }));
      fp.computeLineDistances();
      scene.add(fp);
    }
  }

  function buildTowers() {
    var r = clamp(0.006 * radius * 2, 0.05, 0.6);
    var mat = new THREE.MeshLambertMaterial({ color: COLORS.tower });
    R.towers.forEach(function (t, j) {
      var g = { def: t, segs: [], joints: [], r: r, base: v3(t.base), points: [] };
      for (var s = 0; s <= t.samples.length; ++s) {
        if (s < t.samples.length) {
          var seg = new THREE.Mesh(unitCyl, mat);
          g.segs.push(seg);
          scene.add(seg);
        }
        var jt = new THREE.Mesh(unitSphere, mat);
        jt.scale.setScalar(r);
        g.joints.push(jt);
        scene.add(jt);
        g.points.push(new THREE.Vector3());
      }
      var foot = new THREE.Mesh(new THREE.CylinderGeometry(2.2 * r, 2.6 * r, 0.3 * r, 20), mat);
      foot.rotation.x = Math.PI / 2;
      foot.position.copy(g.base).add(new THREE.Vector3(0, 0, 0.15 * r));
      scene.add(foot);
      /* the undeformed tower, to see the bending against */
      var ghost = new THREE.Line(new THREE.BufferGeometry().setFromPoints([g.base, g.base.clone().add(new THREE.Vector3(0, 0, t.height))]),
                                 new THREE.LineDashedMaterial({ color: COLORS.towerGhost, dashSize: 0.3, gapSize: 0.2 }));
      ghost.computeLineDistances();
      scene.add(ghost);
      var l = onLayer(label(t.name, '#c9d1dc', 0.024, true), LAYER_MAIN);
      l.position.copy(g.base).add(new THREE.Vector3(0, 0, t.height + 0.02 * radius));
      scene.add(l);
      g.label = l;
      towersG.push(g);
    });
    /* fixed anchors (cables on no tower): a block on a thin pole */
    R.cables.forEach(function (c) {
      if (c.tower >= 0) return;
      var p = v3(c.proximal), block = new THREE.Mesh(new THREE.BoxGeometry(3 * r, 3 * r, 3 * r), mat);
      block.position.copy(p);
      scene.add(block);
      scene.add(new THREE.Line(new THREE.BufferGeometry().setFromPoints([p, new THREE.Vector3(p.x, p.y, 0)]),
                               new THREE.LineBasicMaterial({ color: COLORS.towerGhost })));
    });
  }

  function platformRadius() {
    var p = R.platform;
    var rr = p.solid === 'cylinder' ? Math.sqrt(p.radius * p.radius + p.size[2] * p.size[2] / 4)
                                    : 0.5 * Math.sqrt(p.size[0] * p.size[0] + p.size[1] * p.size[1] + p.size[2] * p.size[2]);
    R.cables.forEach(function (c) { rr = Math.max(rr, v3(c.distal).distanceTo(v3(p.center))); });
    return Math.max(rr, 0.05);
  }

  function solidGeometry() {
    var p = R.platform, g;
    if (p.solid === 'cylinder') {
      g = new THREE.CylinderGeometry(p.radius, p.radius, p.size[2], 48);
      g.rotateX(Math.PI / 2); /* three's cylinder axis is y; the platform's is z */
    } else {
      g = new THREE.BoxGeometry(p.size[0], p.size[1], p.size[2]);
    }
    g.translate(p.center[0], p.center[1], p.center[2]);
    return g;
  }

  function buildPlatform() {
    var p = R.platform, rp = platformRadius(), geo = solidGeometry();
    platform.rp = rp;
    var g = new THREE.Group();
    var body = new THREE.Mesh(geo, new THREE.MeshLambertMaterial({ color: COLORS.platform, transparent: p.solid === 'anchors',
                                                                  opacity: p.solid === 'anchors' ? 0.5 : 1 }));
    g.add(body);
    g.add(new THREE.LineSegments(new THREE.EdgesGeometry(geo, 20), new THREE.LineBasicMaterial({ color: 0x4a5360 })));
    var am = new THREE.MeshLambertMaterial({ color: COLORS.anchor });
    platform.anchors = R.cables.map(function (c) {
      var s = new THREE.Mesh(unitSphere, am);
      s.scale.setScalar(0.045 * rp);
      s.position.copy(v3(c.distal));
      g.add(s);
      return s;
    });
    /* frame axes: long ones for the main view, short ones for the close-up */
    [[LAYER_MAIN, Math.max(2.2 * rp, 0.05 * radius)], [LAYER_INSET, 1.5 * rp]].forEach(function (la) {
      [[1, 0, 0, 0xff5555], [0, 1, 0, 0x50d070], [0, 0, 1, 0x5b9cff]].forEach(function (a) {
        var o = v3(p.center);
        var arrow = new THREE.ArrowHelper(new THREE.Vector3(a[0], a[1], a[2]), o, la[1], a[3], 0.18 * la[1], 0.09 * la[1]);
        g.add(onLayer(arrow, la[0]));
      });
    });
    /* the damper: a disc co-axial with z on the top face, with a bar that shows its rotation */
    if (R.damper.enabled) {
      var top = p.center[2] + (p.solid === 'cylinder' ? p.size[2] / 2 : p.size[2] / 2);
      var rd = R.damper.radius > 0 ? Math.min(R.damper.radius, 0.9 * rp) : 0.6 * rp, th = Math.max(0.04 * rp, 0.01);
      var dg = new THREE.Group();
      var disc = new THREE.Mesh(new THREE.CylinderGeometry(rd, rd, th, 40), new THREE.MeshLambertMaterial({ color: 0x59606b }));
      disc.rotation.x = Math.PI / 2;
      dg.add(disc);
      var bar = new THREE.Mesh(new THREE.BoxGeometry(2 * rd, 0.16 * rd, th * 1.4), new THREE.MeshBasicMaterial({ color: COLORS.damper }));
      dg.add(bar);
      var tick = new THREE.Mesh(new THREE.BoxGeometry(0.16 * rd, 0.5 * rd, th * 1.4), new THREE.MeshBasicMaterial({ color: COLORS.damper }));
      tick.position.set(rd * 0.92, 0, 0);
      dg.add(tick);
      dg.position.set(p.center[0], p.center[1], top + th / 2 + 0.004);
      g.add(dg);
      platform.damper = dg;
    }
    scene.add(g);
    platform.group = g;
    /* the target pose: the same solid as a wire outline */
    var ghost = new THREE.LineSegments(new THREE.EdgesGeometry(geo, 20),
                                       new THREE.LineBasicMaterial({ color: COLORS.target, transparent: true, opacity: 0.8 }));
    scene.add(ghost);
    platform.ghost = ghost;
  }

  function buildCables() {
    var r = clamp(0.0018 * radius * 2, 0.012, 0.2);
    R.cables.forEach(function (c, i) {
      var mat = new THREE.MeshBasicMaterial({ color: 0xffffff });
      var solid = onLayer(new THREE.Mesh(unitCyl, mat), LAYER_MAIN), thin = onLayer(new THREE.Mesh(unitCyl, mat), LAYER_INSET);
      var tex = dashTex.clone();
      tex.needsUpdate = true;
      var dashed = onLayer(new THREE.Mesh(unitCyl, new THREE.MeshBasicMaterial({ color: COLORS.slack, alphaMap: tex, alphaTest: 0.5 })), LAYER_MAIN);
      var tex2 = dashTex.clone();
      tex2.needsUpdate = true;
      var dashedThin = onLayer(new THREE.Mesh(unitCyl, new THREE.MeshBasicMaterial({ color: COLORS.slack, alphaMap: tex2, alphaTest: 0.5 })), LAYER_INSET);
      dashed.visible = dashedThin.visible = false;
      scene.add(solid);
      scene.add(thin);
      scene.add(dashed);
      scene.add(dashedThin);
      /* a sagging rope is drawn in SAG_POINTS + 1 pieces: the first above, the others here */
      var extra = [];
      for (var k = 0; F.sag && c.sags && k < SAG_POINTS; ++k) {
        var e = { solid: onLayer(new THREE.Mesh(unitCyl, mat), LAYER_MAIN), thin: onLayer(new THREE.Mesh(unitCyl, mat), LAYER_INSET),
                  dashed: onLayer(new THREE.Mesh(unitCyl, dashed.material), LAYER_MAIN),
                  dashedThin: onLayer(new THREE.Mesh(unitCyl, dashedThin.material), LAYER_INSET) };
        e.dashed.visible = e.dashedThin.visible = false;
        scene.add(e.solid); scene.add(e.thin); scene.add(e.dashed); scene.add(e.dashedThin);
        extra.push(e);
      }
      cablesG.push({ def: c, solid: solid, thin: thin, dashed: dashed, dashedThin: dashedThin, tex: tex, tex2: tex2, r: r,
                     a: new THREE.Vector3(), b: new THREE.Vector3(), extra: extra,
                     pts: extra.map(function () { return new THREE.Vector3(); }),
                     slack: false, tension: 0 });
    });
  }

  function buildPaths() {
    var n = NF, tgt = new Float32Array(3 * n);
    for (var i = 0; i < n; ++i) for (var k = 0; k < 3; ++k) tgt[3 * i + k] = F.ref_pos[3 * i + k] * U.ref_pos;
    var tg = new THREE.BufferGeometry();
    tg.setAttribute('position', new THREE.BufferAttribute(tgt, 3));
    paths.target = new THREE.Line(tg, new THREE.LineDashedMaterial({ color: COLORS.target, dashSize: 0.12, gapSize: 0.08,
                                                                     transparent: true, opacity: 0.7 }));
    paths.target.computeLineDistances();
    scene.add(paths.target);
    var trav = new THREE.BufferGeometry();
    trav.setAttribute('position', new THREE.BufferAttribute(new Float32Array(3 * n), 3));
    paths.travelled = new THREE.Line(trav, new THREE.LineBasicMaterial({ color: COLORS.travelled }));
    paths.travelled.frustumCulled = false;
    scene.add(paths.travelled);
    fillTravelled();
  }
  function fillTravelled() {
    var a = paths.travelled.geometry.attributes.position;
    for (var i = 0; i < NF; ++i)
      for (var k = 0; k < 3; ++k)
        a.array[3 * i + k] = F.ref_pos[3 * i + k] * U.ref_pos + state.err * F.err_pos[3 * i + k] * U.err_pos;
    a.needsUpdate = true;
    paths.travelled.geometry.computeBoundingSphere();
  }

  function buildWind() {
    if (!F.wind || !(D.scales.wind_max > 0)) return;
    wind = {
      main: onLayer(new THREE.ArrowHelper(new THREE.Vector3(1, 0, 0), new THREE.Vector3(), 1, COLORS.wind), LAYER_MAIN),
      inset: onLayer(new THREE.ArrowHelper(new THREE.Vector3(1, 0, 0), new THREE.Vector3(), 1, COLORS.wind), LAYER_INSET)
    };
    scene.add(wind.main);
    scene.add(wind.inset);
  }

  function buildScene() {
    try {
      renderer = new THREE.WebGLRenderer({ canvas: canvas, antialias: true, alpha: true, preserveDrawingBuffer: true });
    } catch (e) {
      renderer = null;
    }
    if (!renderer || !renderer.getContext()) { $('nogl').hidden = false; renderer = null; return; }
    renderer.setPixelRatio(window.devicePixelRatio || 1);
    renderer.setClearColor(0x000000, 0);
    renderer.autoClear = false;
    scene = new THREE.Scene();
    unitCyl = new THREE.CylinderGeometry(1, 1, 1, 12, 1, true);
    unitSphere = new THREE.SphereGeometry(1, 16, 12);
    var dc = document.createElement('canvas');
    dc.width = 1; dc.height = 8;
    var dg = dc.getContext('2d');
    dg.fillStyle = '#fff'; dg.fillRect(0, 0, 1, 4);
    dg.fillStyle = '#000'; dg.fillRect(0, 4, 1, 4);
    dashTex = new THREE.CanvasTexture(dc);
    dashTex.wrapS = dashTex.wrapT = THREE.RepeatWrapping;
    dashTex.magFilter = THREE.NearestFilter;
    dashTex.minFilter = THREE.NearestFilter;
    /* a sky light, and a light from over the viewer's shoulder (it follows the camera) */
    scene.add(new THREE.HemisphereLight(0xe4ecf7, 0x30353d, 0.55));
    headlight = new THREE.DirectionalLight(0xffffff, 0.75);
    scene.add(headlight);
    sceneBounds();
    buildGround();
    buildTowers();
    buildPlatform();
    buildCables();
    buildPaths();
    buildWind();
    camera = new THREE.PerspectiveCamera(38, 1, 0.01 * radius, 50 * radius);
    camera.up.set(0, 0, 1);
    camera.layers.enable(LAYER_MAIN);
    insetCam = new THREE.PerspectiveCamera(35, 1, 0.01, 50 * radius);
    insetCam.up.set(0, 0, 1);
    insetCam.layers.enable(LAYER_INSET);
    controls = new THREE.OrbitControls(camera, canvas);
    controls.enableDamping = false;
    controls.screenSpacePanning = true;
    controls.addEventListener('change', function () { invalidate(); });
    setupHover();
    setView(state.view);
  }

  /* hovering a cable or a tower names it, with its tension or its tip's deflection now */
  var hover = null;
  function setupHover() {
    var ray = new THREE.Raycaster(), ndc = new THREE.Vector2(), tip = $('tooltip');
    canvas.addEventListener('mousemove', function (ev) {
      var r = canvas.getBoundingClientRect();
      ndc.set((ev.clientX - r.left) / r.width * 2 - 1, -((ev.clientY - r.top) / r.height) * 2 + 1);
      hover = { x: ev.clientX - r.left, y: ev.clientY - r.top };
      ray.setFromCamera(ndc, camera);
      var targets = [];
      cablesG.forEach(function (c, i) {
        [c].concat(c.extra).forEach(function (g) { var m = c.slack ? g.dashed : g.solid; m.userData.pick = { cable: i }; targets.push(m); });
      });
      towersG.forEach(function (g, j) { g.segs.forEach(function (m) { m.userData.pick = { tower: j }; targets.push(m); }); });
      var hit = ray.intersectObjects(targets, false)[0];
      hover.pick = hit ? hit.object.userData.pick : null;
      showTooltip();
    });
    canvas.addEventListener('mouseleave', function () { hover = null; tip.hidden = true; });
  }
  function showTooltip() {
    var tip = $('tooltip');
    if (!hover || !hover.pick) { tip.hidden = true; return; }
    var p = hover.pick, text;
    if (p.cable !== undefined) {
      var c = cablesG[p.cable];
      text = c.def.name + ' (' + c.def.role + '): ' + fmt(c.tension, 1) + ' N' + (c.slack ? ', slack' : '');
    } else {
      var g = towersG[p.tower], n = g.def.samples.length - 1, o = g.def.offset;
      var d = Math.hypot(val(F.deflection, 2 * D.nSamples, 2 * (o + n), U.deflection), val(F.deflection, 2 * D.nSamples, 2 * (o + n) + 1, U.deflection));
      text = g.def.name + ': top deflected ' + fmt(1e3 * d, 2) + ' mm';
    }
    tip.textContent = text;
    tip.style.left = (hover.x + 14) + 'px';
    tip.style.top = (hover.y + 10) + 'px';
    tip.hidden = false;
  }

  /* puts the camera on direction v from the scene's centre, as close as it can be with every corner of
   * the scene's box inside the picture (with a margin) */
  function setView(v) {
    var dir = { iso: [-0.33, -0.87, 0.42], top: [0, -0.0001, 1], front: [0, -1, 0.08], side: [-1, 0, 0.08] }[v];
    var d = new THREE.Vector3(dir[0], dir[1], dir[2]).normalize();
    var ty = Math.tan(camera.fov * Math.PI / 360) * 0.86, tx = ty * fitAspect;
    var right = new THREE.Vector3().crossVectors(d, camera.up);
    if (right.lengthSq() < 1e-12) right.set(1, 0, 0);
    right.normalize().negate();
    var up = new THREE.Vector3().crossVectors(right, d).negate().normalize();
    var need = 0;
    for (var k = 0; k < 8; ++k) {
      var q = new THREE.Vector3(k & 1 ? bbox.max.x : bbox.min.x, k & 2 ? bbox.max.y : bbox.min.y, k & 4 ? bbox.max.z : bbox.min.z).sub(center);
      var z = q.dot(d);
      need = Math.max(need, z + Math.abs(q.dot(right)) / tx, z + Math.abs(q.dot(up)) / ty);
    }
    controls.target.copy(center);
    camera.position.copy(center).addScaledVector(d, need);
    camera.lookAt(center);
    controls.update();
    invalidate();
  }

  /* ---- one instant ---- */
  var euler = new THREE.Euler(0, 0, 0, 'ZYX');
  function updateScene() {
    var i, k, K = state.defl, E = state.err;
    /* towers: base, then each sample height with its deflection times K */
    towersG.forEach(function (g) {
      var t = g.def, off = t.offset;
      g.points[0].copy(g.base);
      for (var s = 0; s < t.samples.length; ++s) {
        var dx = val(F.deflection, 2 * D.nSamples, 2 * (off + s), U.deflection);
        var dy = val(F.deflection, 2 * D.nSamples, 2 * (off + s) + 1, U.deflection);
        g.points[s + 1].set(g.base.x + K * dx, g.base.y + K * dy, g.base.z + t.samples[s]);
      }
      for (var q = 0; q < g.segs.length; ++q) stretch(g.segs[q], g.points[q], g.points[q + 1], g.r);
      for (var p = 0; p < g.joints.length; ++p) g.joints[p].position.copy(g.points[p]);
      g.label.position.copy(g.points[g.points.length - 1]).add(tmpA.set(0, 0, 0.02 * radius));
    });
    /* platform: target pose + E times the error */
    var pos = [], rot = [], refp = [], refr = [];
    for (k = 0; k < 3; ++k) {
      refp[k] = val(F.ref_pos, 3, k, U.ref_pos);
      refr[k] = val(F.ref_rot, 3, k, U.ref_rot);
      pos[k] = refp[k] + E * val(F.err_pos, 3, k, U.err_pos);
      rot[k] = refr[k] + E * val(F.err_rot, 3, k, U.err_rot);
    }
    platform.group.position.set(pos[0], pos[1], pos[2]);
    platform.group.setRotationFromEuler(euler.set(rot[0], rot[1], rot[2], 'ZYX'));
    platform.group.updateMatrixWorld(true);
    platform.ghost.position.set(refp[0], refp[1], refp[2]);
    platform.ghost.setRotationFromEuler(euler.set(refr[0], refr[1], refr[2], 'ZYX'));
    if (platform.damper && F.damper) platform.damper.rotation.z = E * val(F.damper, 1, 0, U.damper);
    /* cables: from the (deflected) anchor, or over a pulley from its exit point, to the platform's anchor */
    for (i = 0; i < NC; ++i) {
      var c = cablesG[i], d = c.def;
      if (d.tower >= 0) c.a.copy(towersG[d.tower].points[d.sample + 1]);
      else c.a.set(d.proximal[0], d.proximal[1], d.proximal[2]);
      if (F.exit) c.a.set(c.a.x + val(F.exit, 3 * NC, 3 * i, U.exit), c.a.y + val(F.exit, 3 * NC, 3 * i + 1, U.exit),
                          c.a.z + val(F.exit, 3 * NC, 3 * i + 2, U.exit));
      c.b.copy(platform.anchors[i].position);
      platform.group.localToWorld(c.b);
      c.tension = val(F.tension, NC, i, U.tension);
      c.slack = c.tension < SLACK;
      var len;
      if (c.extra.length) { /* its shape: points on the chord from b to a, raised by the rope's height over it */
        var o = 2 * SAG_POINTS * i, W = 2 * SAG_POINTS * NC, prev = c.b, sum = 0;
        for (k = 0; k <= SAG_POINTS; ++k) {
          var q = c.a, g = k ? c.extra[k - 1] : c;
          if (k < SAG_POINTS) {
            q = c.pts[k].lerpVectors(c.b, c.a, (k + 1) / (SAG_POINTS + 1) + val(F.sag, W, o + 2 * k, U.sag));
            q.z += val(F.sag, W, o + 2 * k + 1, U.sag);
          }
          sum += stretch(g.solid, prev, q, c.r);
          stretch(g.thin, prev, q, 0.02 * platform.rp);
          stretch(g.dashed, prev, q, c.r * 1.15);
          stretch(g.dashedThin, prev, q, 0.025 * platform.rp);
          prev = q;
        }
        len = sum / (SAG_POINTS + 1); /* the pieces share their textures: dashes of a piece's length */
      } else {
        len = stretch(c.solid, c.a, c.b, c.r);
        stretch(c.thin, c.a, c.b, 0.02 * platform.rp);
        stretch(c.dashed, c.a, c.b, c.r * 1.15);
        stretch(c.dashedThin, c.a, c.b, 0.025 * platform.rp);
      }
      c.tex.repeat.set(1, Math.max(1, len / (0.012 * radius * 2)));
      c.tex2.repeat.set(1, Math.max(1, len / (0.12 * platform.rp)));
      c.solid.visible = c.thin.visible = !c.slack;
      c.dashed.visible = c.dashedThin.visible = c.slack;
      c.extra.forEach(function (e) {
        e.solid.visible = e.thin.visible = !c.slack;
        e.dashed.visible = e.dashedThin.visible = c.slack;
      });
      var col = state.color === 'cable' ? rgb(cableHex(i)) : tensionRGB(c.tension / TMAX);
      c.solid.material.color.setRGB(col[0] / 255, col[1] / 255, col[2] / 255);
    }
    paths.travelled.geometry.setDrawRange(0, cur.i + 1 + (cur.a > 0.5 ? 1 : 0));
    /* wind: the force on the platform, from its centre of mass */
    if (wind) {
      var f = new THREE.Vector3(val(F.wind, 3, 0, U.wind), val(F.wind, 3, 1, U.wind), val(F.wind, 3, 2, U.wind));
      var mag = f.length(), rel = mag / D.scales.wind_max, com = tmpB.set(R.platform.center[0], R.platform.center[1], R.platform.center[2]);
      platform.group.localToWorld(com);
      wind.main.visible = wind.inset.visible = mag > 1e-9;
      if (mag > 1e-9) {
        f.multiplyScalar(1 / mag);
        var lm = (0.03 + 0.09 * rel) * radius, li = (0.6 + 2.0 * rel) * platform.rp;
        wind.main.position.copy(com);
        wind.main.setDirection(f);
        wind.main.setLength(lm, 0.25 * lm, 0.12 * lm);
        wind.inset.position.copy(com);
        wind.inset.setDirection(f);
        wind.inset.setLength(li, 0.25 * li, 0.12 * li);
      }
    }
  }

  /* ---- drawing ---- */
  var dirty = true, viewW = 1, viewH = 1, fitAspect = 1;
  function resize() {
    var el = $('view3d'), w = Math.max(el.clientWidth, 1), h = Math.max(el.clientHeight, 1);
    viewW = w; viewH = h;
    if (renderer) {
      renderer.setSize(w, h, false);
      var iw = Math.round(clamp(0.26 * w, 180, 380)), ih = Math.round(clamp(0.34 * h, 150, 300));
      insetRect = { x: w - iw - 12, y: 12, w: iw, h: ih };
      var fr = $('inset-frame');
      fr.style.width = iw + 'px'; fr.style.height = ih + 'px';
      fr.style.left = insetRect.x + 'px'; fr.style.top = insetRect.y + 'px';
      fr.hidden = !state.inset;
      /* the close-up and the legend stand in a column on the right; the picture's centre is the middle
       * of the part they leave free (on a narrow screen they lie over the picture) */
      var reserved = w > 2.5 * iw ? iw + 24 : 0, lg = $('legend');
      lg.style.width = reserved ? iw + 'px' : '';
      lg.style.left = reserved ? insetRect.x + 'px' : '12px';
      lg.style.top = reserved ? (state.inset ? insetRect.y + ih + 10 : 12) + 'px' : '';
      lg.style.bottom = reserved ? 'auto' : '12px';
      camera.aspect = (w + reserved) / h;
      camera.setViewOffset(w + reserved, h, reserved, 0, w, h);
      camera.updateProjectionMatrix();
      fitAspect = (w - reserved) / h;
      insetCam.aspect = iw / ih;
      insetCam.updateProjectionMatrix();
    }
    layoutPlots();
    invalidate();
  }

  function render() {
    if (!renderer) return;
    renderer.setScissorTest(false);
    renderer.setViewport(0, 0, viewW, viewH);
    headlight.position.subVectors(camera.position, controls.target).normalize();
    headlight.position.z += 0.5;
    renderer.clear();
    renderer.render(scene, camera);
    if (state.inset && insetRect) {
      /* the close-up follows the platform, seen from the main camera's direction */
      var target = tmpA.copy(platform.group.position);
      var dir = tmpB.subVectors(camera.position, controls.target).normalize();
      insetCam.position.copy(target).addScaledVector(dir, 5.2 * platform.rp);
      insetCam.lookAt(target);
      var y = viewH - insetRect.y - insetRect.h; /* WebGL's origin is the bottom left */
      renderer.setScissorTest(true);
      renderer.setScissor(insetRect.x, y, insetRect.w, insetRect.h);
      renderer.setViewport(insetRect.x, y, insetRect.w, insetRect.h);
      renderer.setClearColor(0x12161c, 1);
      renderer.clear();
      renderer.setClearColor(0x000000, 0);
      renderer.render(scene, insetCam);
      renderer.setScissorTest(false);
    }
  }

  /* ---- legend ---- */
  function buildLegend() {
    var el = $('legend'), html = '';
    el.innerHTML = '';
    if (state.color === 'tension') {
      var t = document.createElement('div');
      t.className = 'title';
      t.textContent = 'cable tension (N)';
      el.appendChild(t);
      var cv = document.createElement('canvas'), w = 240, h = 34, dpr = window.devicePixelRatio || 1;
      cv.width = w * dpr; cv.height = h * dpr; cv.style.width = w + 'px'; cv.style.height = h + 'px';
      var g = cv.getContext('2d');
      g.scale(dpr, dpr);
      for (var x = 0; x < w - 20; ++x) {
        var c = tensionRGB(x / (w - 21));
        g.fillStyle = 'rgb(' + c.join(',') + ')';
        g.fillRect(10 + x, 0, 1, 12);
      }
      g.fillStyle = '#c9d1dc';
      g.font = '11px DejaVu Sans, Helvetica, Arial, sans-serif';
      g.textAlign = 'center';
      var step = niceStep(TMAX, 4);
      for (var v = 0; v <= TMAX + 1e-9; v += step) {
        var px = 10 + (w - 21) * v / TMAX;
        g.fillRect(px - 0.5, 12, 1, 4);
        g.fillText(v >= 1e4 ? (v / 1e3) + 'k' : String(Math.round(v * 100) / 100), px, 28);
      }
      el.appendChild(cv);
    } else {
      var grid = document.createElement('div');
      grid.className = 'grid';
      R.cables.forEach(function (c, i) {
        html += '<div class="row"><span class="chip" style="background:#' + ('00000' + cableHex(i).toString(16)).slice(-6) +
                '"></span>' + escapeHtml(c.name) + '</div>';
      });
      grid.innerHTML = html;
      el.appendChild(grid);
    }
    var rows = document.createElement('div');
    rows.innerHTML =
      '<div class="row"><span class="dash"></span>slack cable (tension &lt; ' + SLACK + ' N)</div>' +
      '<div class="row"><span class="chip" style="background:#ff5fd2;height:2px"></span>travelled path, error &times;' +
      '<span id="lg-err"></span></div>' +
      '<div class="row"><span class="chip" style="background:repeating-linear-gradient(90deg,#a9b4c2 0 5px,transparent 5px 8px);height:2px"></span>' +
      'target path and pose</div>' +
      (wind ? '<div class="row"><span class="chip" style="background:#fff"></span>wind force on the platform</div>' : '') +
      (platform.damper ? '<div class="row"><span class="chip" style="background:#ffb000"></span>damper (rotation &times;<span id="lg-dmp"></span>)</div>' : '') +
      '<div class="row"><span class="chip" style="background:linear-gradient(90deg,#ff5555 33%,#50d070 33% 66%,#5b9cff 66%)"></span>platform frame x, y, z</div>';
    el.appendChild(rows);
    updateLegendScales();
  }
  function updateLegendScales() {
    var e = $('lg-err'), d = $('lg-dmp');
    if (e) e.textContent = String(state.err);
    if (d) d.textContent = String(state.err);
  }
  function escapeHtml(s) {
    return String(s).replace(/[&<>"]/g, function (c) { return { '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' }[c]; });
  }

  /* ---- plots: min/max envelopes of every row, a cursor at the current time ---- */
  var plots = [], plotColors = { ez: '#5fb3ff', eroll: '#ffb454', epitch: '#9be564', eyaw: '#d68cff' };
  function buildPlots() {
    var box = $('plots');
    D.plots.series.forEach(function (s) {
      var cell = document.createElement('div'), cv = document.createElement('canvas');
      cell.className = 'plot';
      cell.appendChild(cv);
      box.appendChild(cell);
      var p = { s: s, cv: cv, bg: document.createElement('canvas') };
      plots.push(p);
      function seek(ev) {
        var r = cv.getBoundingClientRect(), x = ev.clientX - r.left;
        var f = (x - p.x0) / (p.x1 - p.x0);
        setTime(TSTART + clamp(f, 0, 1) * duration);
      }
      var down = false;
      cv.addEventListener('mousedown', function (ev) { down = true; seek(ev); });
      window.addEventListener('mousemove', function (ev) { if (down) seek(ev); });
      window.addEventListener('mouseup', function () { down = false; });
    });
  }
  function layoutPlots() {
    plots.forEach(function (p, idx) {
      var dpr = window.devicePixelRatio || 1, w = p.cv.clientWidth, h = p.cv.clientHeight;
      if (w < 10 || h < 10) return;
      p.w = w; p.h = h;
      p.cv.width = p.bg.width = Math.round(w * dpr);
      p.cv.height = p.bg.height = Math.round(h * dpr);
      p.x0 = 54; p.x1 = w - 8; p.y0 = 20; p.y1 = h - (idx === plots.length - 1 ? 24 : 10);
      drawPlotBackground(p, idx === plots.length - 1, dpr);
    });
  }
  function drawPlotBackground(p, last, dpr) {
    var g = p.bg.getContext('2d'), s = p.s, n = D.plots.n, lo = Infinity, hi = -Infinity, b;
    g.setTransform(dpr, 0, 0, dpr, 0, 0);
    g.clearRect(0, 0, p.w, p.h);
    for (b = 0; b < n; ++b) { lo = Math.min(lo, s.min[b]); hi = Math.max(hi, s.max[b]); }
    if (!(hi > lo)) { lo -= 1; hi += 1; }
    var pad = 0.06 * (hi - lo);
    lo -= pad; hi += pad;
    p.lo = lo; p.hi = hi;
    var X = function (f) { return p.x0 + f * (p.x1 - p.x0); }, Yv = function (v) { return p.y1 - (v - lo) / (hi - lo) * (p.y1 - p.y0); };
    p.Y = Yv;
    g.font = '11px DejaVu Sans, Helvetica, Arial, sans-serif';
    /* axes and ticks */
    g.strokeStyle = '#2f3742';
    g.fillStyle = '#8c96a3';
    g.lineWidth = 1;
    var step = niceStep(hi - lo, 3), v;
    g.textAlign = 'right';
    g.textBaseline = 'middle';
    for (v = Math.ceil(lo / step) * step; v <= hi; v += step) {
      var y = Math.round(Yv(v)) + 0.5;
      g.beginPath(); g.moveTo(p.x0, y); g.lineTo(p.x1, y); g.stroke();
      g.fillText(fmtTick(v, step), p.x0 - 5, y);
    }
    var tstep = niceStep(duration, 5);
    g.textAlign = 'center';
    g.textBaseline = 'top';
    for (v = Math.ceil(TSTART / tstep) * tstep; v <= TEND + 1e-9; v += tstep) {
      var x = Math.round(X((v - TSTART) / duration)) + 0.5;
      g.beginPath(); g.moveTo(x, p.y0); g.lineTo(x, p.y1); g.stroke();
      if (last) g.fillText(fmtTick(v, tstep), x, p.y1 + 4);
    }
    if (last) { g.textAlign = 'right'; g.fillText('t (s)', p.x0 - 5, p.y1 + 4); }
    g.strokeStyle = '#4a5360';
    g.strokeRect(p.x0 + 0.5, p.y0 + 0.5, p.x1 - p.x0 - 1, p.y1 - p.y0 - 1);
    /* the envelope: each pixel column spans the rows of its buckets */
    var drawEnv = function (ser, color, width) {
      g.strokeStyle = color;
      g.lineWidth = width;
      g.beginPath();
      var cols = Math.max(1, Math.round(p.x1 - p.x0));
      for (var c = 0; c < cols; ++c) {
        var b0 = Math.floor(c * n / cols), b1 = Math.max(b0 + 1, Math.floor((c + 1) * n / cols)), mn = Infinity, mx = -Infinity;
        for (var q = b0; q < b1 && q < n; ++q) { mn = Math.min(mn, ser.min[q]); mx = Math.max(mx, ser.max[q]); }
        var x = p.x0 + c + 0.5, ya = Yv(mx), yb = Yv(mn);
        if (yb - ya < 1) { ya -= 0.5; yb += 0.5; }
        if (c === 0) g.moveTo(x, ya); else g.lineTo(x, ya);
        g.lineTo(x, yb);
      }
      g.stroke();
    };
    drawEnv(s, plotColors[s.key] || '#ddd', 1.2);
    g.textAlign = 'left';
    g.textBaseline = 'top';
    g.fillStyle = '#d9dee6';
    g.font = 'bold 12px DejaVu Sans, Helvetica, Arial, sans-serif';
    g.fillText(s.label + ' (' + (s.unit === 'deg' ? '\u00b0' : s.unit) + ')', p.x0, 3);
  }
  function fmtTick(v, step) {
    var d = Math.max(0, -Math.floor(Math.log10(step) + 1e-9));
    return fmt(v, Math.min(d, 6));
  }
  var cursorX = [];
  function drawPlots() {
    cursorX = [];
    var f = duration > 0 ? (state.t - TSTART) / duration : 0;
    plots.forEach(function (p) {
      if (!p.w) return;
      var g = p.cv.getContext('2d'), dpr = window.devicePixelRatio || 1;
      g.setTransform(1, 0, 0, 1, 0, 0);
      g.clearRect(0, 0, p.cv.width, p.cv.height);
      g.drawImage(p.bg, 0, 0);
      g.setTransform(dpr, 0, 0, dpr, 0, 0);
      var x = Math.round(p.x0 + f * (p.x1 - p.x0 - 1)) + 0.5;
      g.strokeStyle = '#ff3b6b';
      g.lineWidth = 2;
      g.beginPath(); g.moveTo(x, p.y0); g.lineTo(x, p.y1); g.stroke();
      cursorX.push(x);
      /* the value at the cursor (from the nearest bucket) */
      var b = clamp(Math.floor(f * D.plots.n), 0, D.plots.n - 1), v = 0.5 * (p.s.min[b] + p.s.max[b]);
      g.fillStyle = '#ff8fa8';
      g.font = '12px DejaVu Sans, Helvetica, Arial, sans-serif';
      g.textAlign = 'right';
      g.textBaseline = 'top';
      g.fillText(fmt(v, p.s.unit === 'mm' ? 3 : 4) + (p.s.unit === 'deg' ? '\u00b0' : ' ' + p.s.unit), p.x1, 3);
    });
  }

  /* ---- the values at the current time ---- */
  function updateNow() {
    var E = [0, 1, 2].map(function (k) { return 1e3 * val(F.err_pos, 3, k, U.err_pos); });
    var A = [0, 1, 2].map(function (k) { return DEG * val(F.err_rot, 3, k, U.err_rot); });
    var lo = Infinity, hi = -Infinity, ilo = 0, ihi = 0, slack = [];
    cablesG.forEach(function (c, i) {
      if (c.tension < lo) { lo = c.tension; ilo = i; }
      if (c.tension > hi) { hi = c.tension; ihi = i; }
      if (c.slack) slack.push(c.def.name);
    });
    if (!renderer) { /* no scene: tensions straight from the frames */
      for (var i = 0; i < NC; ++i) {
        var t = val(F.tension, NC, i, U.tension);
        if (t < lo) { lo = t; ilo = i; }
        if (t > hi) { hi = t; ihi = i; }
      }
    }
    var tips = towersG.map(function (g) {
      var n = g.def.samples.length - 1, o = g.def.offset;
      return 1e3 * Math.hypot(val(F.deflection, 2 * D.nSamples, 2 * (o + n), U.deflection),
                              val(F.deflection, 2 * D.nSamples, 2 * (o + n) + 1, U.deflection));
    });
    var rows = [
      ['position error', fmt(E[0], 3) + ', ' + fmt(E[1], 3) + ', ' + fmt(E[2], 3) + ' mm'],
      ['attitude error', fmt(A[0], 4) + ', ' + fmt(A[1], 4) + ', ' + fmt(A[2], 4) + '\u00b0'],
      ['tension min', fmt(lo, 0) + ' N (' + R.cables[ilo].name + ')'],
      ['tension max', fmt(hi, 0) + ' N (' + R.cables[ihi].name + ')'],
      ['slack cables', slack.length ? slack.join(', ') : 'none']
    ];
    if (tips.length) rows.push(['tower tips', tips.map(function (v) { return fmt(v, 2); }).join(', ') + ' mm']);
    if (F.wind) {
      var w = [0, 1, 2].map(function (k) { return val(F.wind, 3, k, U.wind); });
      rows.push(['wind force', fmt(Math.hypot(w[0], w[1], w[2]), 1) + ' N']);
    }
    if (F.damper) rows.push(['damper angle', fmt(DEG * val(F.damper, 1, 0, U.damper), 3) + '\u00b0 (to the platform)']);
    var html = '';
    rows.forEach(function (r) { html += '<tr><td>' + r[0] + '</td><td>' + escapeHtml(r[1]) + '</td></tr>'; });
    $('now').innerHTML = html;
  }

  /* ---- controls ---- */
  var slider = $('time'), playBtn = $('play');
  function setTime(t) {
    state.t = clamp(t, TSTART, TEND);
    invalidate();
  }
  function setPlaying(p) {
    state.playing = p;
    if (p && state.t >= TEND) state.t = TSTART;
    playBtn.innerHTML = p ? '&#10074;&#10074;' : '&#9654;';
    last = performance.now();
    invalidate();
  }
  function setupControls() {
    slider.addEventListener('input', function () { setTime(TSTART + slider.value / 10000 * duration); });
    playBtn.addEventListener('click', function () { setPlaying(!state.playing); });
    var sp = $('speed');
    if (![].some.call(sp.options, function (o) { return parseFloat(o.value) === state.speed; })) {
      var o = document.createElement('option');
      o.value = String(state.speed);
      o.textContent = state.speed + '\u00d7';
      sp.appendChild(o);
    }
    sp.value = String(state.speed);
    sp.addEventListener('change', function () { state.speed = parseFloat(sp.value); });
    var de = $('defl'), er = $('errs');
    de.value = String(state.defl);
    er.value = String(state.err);
    de.addEventListener('input', function () { var v = parseFloat(de.value); if (v >= 0) { state.defl = v; invalidate(); } });
    er.addEventListener('input', function () {
      var v = parseFloat(er.value);
      if (v >= 0) { state.err = v; if (renderer) fillTravelled(); updateLegendScales(); invalidate(); }
    });
    var co = $('color');
    co.value = state.color;
    co.addEventListener('change', function () { state.color = co.value; buildLegend(); invalidate(); });
    var vw = $('view');
    vw.value = state.view;
    vw.addEventListener('change', function () { state.view = vw.value; if (renderer) setView(state.view); });
    $('reset').addEventListener('click', function () { if (renderer) setView(state.view); });
    window.addEventListener('keydown', function (e) {
      if (e.target && (e.target.tagName === 'INPUT' && e.target.type === 'number' || e.target.tagName === 'SELECT')) return;
      if (e.key === ' ') { setPlaying(!state.playing); e.preventDefault(); }
      else if (e.key === 'ArrowRight') setTime(state.t + duration / 200);
      else if (e.key === 'ArrowLeft') setTime(state.t - duration / 200);
      else if (e.key === 'Home') setTime(TSTART);
      else if (e.key === 'End') setTime(TEND);
    });
    window.addEventListener('resize', resize);
    /* the plots' cells change size when the table below them fills or the window changes */
    if (window.ResizeObserver) {
      var ro = new ResizeObserver(function () {
        if (plots.some(function (p) { return p.cv.clientWidth !== p.w || p.cv.clientHeight !== p.h; })) { layoutPlots(); invalidate(); }
      });
      plots.forEach(function (p) { ro.observe(p.cv.parentNode); });
    }
  }

  function updateHud() {
    $('hud-time').textContent = 't = ' + fmt(state.t, 2) + ' s';
    $('hud-note').textContent = 'tower deflection \u00d7' + state.defl + ', platform error \u00d7' + state.err +
                                (state.playing ? ' \u00b7 playing at ' + state.speed + '\u00d7' : '');
    $('time-label').textContent = fmt(state.t, 2) + ' / ' + fmt(TEND, 2) + ' s';
    slider.value = String(Math.round(duration > 0 ? (state.t - TSTART) / duration * 10000 : 0));
  }

  /* what a test (or a curious user) can read: #cdpr-status's data attributes */
  function publishStatus() {
    var st = $('cdpr-status');
    st.setAttribute('data-t', String(state.t));
    st.setAttribute('data-frame', String(cur.i));
    st.setAttribute('data-cursor', JSON.stringify(cursorX));
    st.setAttribute('data-plots', JSON.stringify(plots.map(function (p) {
      var r = p.cv.getBoundingClientRect();
      return { key: p.s.key, left: r.left + p.x0, right: r.left + p.x1 - 1, top: r.top + p.y0, bottom: r.top + p.y1 };
    })));
    if (renderer) {
      var vr = canvas.getBoundingClientRect();
      st.setAttribute('data-camera', JSON.stringify({
        position: camera.position.toArray(), target: controls.target.toArray(), up: camera.up.toArray(), fov: camera.fov,
        offset: camera.view ? [camera.view.fullWidth, camera.view.fullHeight, camera.view.offsetX, camera.view.offsetY] : null,
        free: [vr.left, vr.top, viewW - (camera.view ? camera.view.offsetX : 0), viewH],
        view: [vr.left, vr.top, vr.width, vr.height], inset: state.inset ? [vr.left + insetRect.x, vr.top + insetRect.y, insetRect.w, insetRect.h] : null
      }));
      st.setAttribute('data-cables-drawn', String(cablesG.filter(function (c) { return c.solid.visible || c.dashed.visible; }).length));
      st.setAttribute('data-slack', String(cablesG.filter(function (c) { return c.slack; }).length));
      st.setAttribute('data-palette', JSON.stringify(cablesG.map(function (c, i) { return rgb(cableHex(i)); })));
      st.setAttribute('data-tension-max', String(TMAX));
    }
    st.setAttribute('data-errors', String(errors.length));
    st.setAttribute('data-draws', String(draws));
  }

  /* ---- the loop: a frame is asked for only while playing or after a change (an idle page costs nothing) ---- */
  var last = performance.now(), pending = false;
  function invalidate() {
    dirty = true;
    if (!pending) { pending = true; requestAnimationFrame(frame); }
  }
  function frame(now) {
    pending = false;
    if (state.playing) {
      var dt = Math.min((now - last) / 1000, 0.1);
      state.t += dt * state.speed;
      if (state.t >= TEND) { state.t = TEND; setPlaying(false); }
      dirty = true;
    }
    last = now;
    if (dirty) draw();
    if (state.playing) invalidate();
  }
  var draws = 0;
  function draw() {
    dirty = false;
    draws++;
    locate(state.t);
    if (renderer) { updateScene(); render(); }
    drawPlots();
    updateNow();
    updateHud();
    if (hover) showTooltip();
    publishStatus();
  }

  /* ---- start ---- */
  function start() {
    D.nSamples = 0;
    R.towers.forEach(function (t) { t.offset = D.nSamples; D.nSamples += t.samples.length; });
    setupHeader();
    buildScene();
    TIMES.scene = performance.now();
    buildPlots();
    setupControls();
    buildLegend();
    setPlaying(state.playing);
    locate(state.t);
    updateNow();
    resize();
    if (renderer) setView(state.view);
    draw();
    if (renderer) renderer.getContext().finish();
    TIMES.ready = performance.now();
    var st = $('cdpr-status');
    st.setAttribute('data-times', JSON.stringify(TIMES));
    st.setAttribute('data-load-ms', String(Math.round(performance.now()))); /* since the navigation started */
    st.setAttribute('data-webgl', renderer ? '1' : '0');
    st.setAttribute('data-state', errors.length ? 'error' : 'ready');
    if (state.playing) invalidate();
  }
  try { start(); } catch (e) { report((e && e.stack) || e); }
})();
