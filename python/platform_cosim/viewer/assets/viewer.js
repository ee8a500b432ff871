// The 3-D view of one run of the SIMPRO platform, drawn from the run's own CSV (a classic
// script: from file://, Chromium refuses ES-module imports of other files).
//
// PlatformView.mount(element, run) draws `run` = {title, csv, geometry, versions} into
// `element`: the base triangle, the three legs coloured by stroke use (red within the guard
// margin), the central column, the moving platform, the driver's head point, the reference
// pose as a ghost, play/pause, a time slider, speed x0.25-x4, orbit and zoom (three's
// OrbitControls), and the run's time series with a cursor that follows the slider.
//
// The geometry is the model's (docs/specification.md sections 2-4, src/kinematics): base
// joints a_i on a circle of base_radius at azimuth[i], platform joints b_i on a circle of
// platform_radius plus the as-built platform_joint_offset, R = R_y(pitch) R_x(roll), the
// platform centre at (0, 0, z0 + heave), z0 = sqrt((l_min + home_stroke)^2 - (base_radius -
// platform_radius)^2); the stroke a leg shows is |p + R b_i - a_i| - l_min - leg_length_offset[i].
// Base frame: x backwards, y right, z up; the camera's up is z.
//
// What is drawn is read back into the element #view-readout (data-time, data-strokes: the
// strokes of the drawn leg meshes, m; data-stage: where the 3-D canvas is on the page, CSS px),
// so a test compares them with the CSV and crops screenshots to the 3-D view.
(function () {
  "use strict";

  var REQUIRED = ["time", "roll_ref", "pitch_ref", "heave_ref", "roll_true", "pitch_true",
    "heave_true", "q[1]", "q[2]", "q[3]"];
  var SPEEDS = [0.25, 0.5, 1, 2, 4];
  var DEG = 180 / Math.PI;
  /** Drawn and CSV strokes further apart than this (m) are flagged. */
  var MISMATCH = 0.5e-3;

  function fail(element, message) {
    var box = document.createElement("div");
    box.className = "pv-error";
    box.textContent = "Cannot show this run: " + message;
    element.appendChild(box);
    throw new Error(message);
  }

  // ---- data ---------------------------------------------------------------------------------

  /** The CSV text as {columns: name -> Float64Array, n}; throws on a malformed file. */
  function parseCsv(text) {
    var lines = text.split(/\r?\n/).filter(function (l) { return l.length > 0; });
    if (lines.length < 2) throw new Error("the CSV has no data rows");
    var names = lines[0].split(",").map(function (s) { return s.trim(); });
    REQUIRED.forEach(function (c) {
      if (names.indexOf(c) < 0) throw new Error("the CSV has no column '" + c + "'");
    });
    var n = lines.length - 1;
    var columns = {};
    names.forEach(function (c) { columns[c] = new Float64Array(n); });
    for (var r = 0; r < n; r++) {
      var cells = lines[r + 1].split(",");
      if (cells.length !== names.length) {
        throw new Error("row " + (r + 2) + " has " + cells.length + " values, the header " +
          names.length);
      }
      for (var k = 0; k < names.length; k++) {
        var v = Number(cells[k]);
        if (!isFinite(v)) throw new Error("row " + (r + 2) + ", column " + names[k] + ": '" +
          cells[k] + "' is not a finite number");
        columns[names[k]][r] = v;
      }
    }
    var t = columns.time;
    for (var i = 1; i < n; i++) {
      if (!(t[i] > t[i - 1])) throw new Error("time does not increase at row " + (i + 2));
    }
    return { columns: columns, n: n, names: names };
  }

  // ---- kinematics (the model's, src/kinematics/geometry.rs) --------------------------------

  function Kinematics(g) {
    ["base_radius", "platform_radius", "l_min", "stroke", "home_stroke"].forEach(function (k) {
      if (!(typeof g[k] === "number" && isFinite(g[k]))) {
        throw new Error("the geometry has no finite " + k);
      }
    });
    this.g = g;
    this.a = [];
    this.b = [];
    for (var i = 0; i < 3; i++) {
      var az = g.azimuth[i], c = Math.cos(az), s = Math.sin(az);
      var off = g.platform_joint_offset ? g.platform_joint_offset[i] : [0, 0];
      this.a.push([g.base_radius * c, g.base_radius * s, 0]);
      this.b.push([g.platform_radius * c + off[0], g.platform_radius * s + off[1], 0]);
    }
    var reach = g.l_min + g.home_stroke, span = g.base_radius - g.platform_radius;
    this.z0 = Math.sqrt(reach * reach - span * span);
    this.offset = g.leg_length_offset || [0, 0, 0];
  }

  /** A point of the platform frame, x' = (x, y, z), in the base frame at pose (roll, pitch, heave). */
  Kinematics.prototype.toBase = function (roll, pitch, heave, x) {
    var st = Math.sin(roll), ct = Math.cos(roll), sp = Math.sin(pitch), cp = Math.cos(pitch);
    // R = R_y(pitch) R_x(roll) = [[cp, sp st, sp ct], [0, ct, -st], [-sp, cp st, cp ct]]
    return [
      cp * x[0] + sp * st * x[1] + sp * ct * x[2],
      ct * x[1] - st * x[2],
      -sp * x[0] + cp * st * x[1] + cp * ct * x[2] + this.z0 + heave,
    ];
  };

  Kinematics.prototype.strokeOfLength = function (i, length) {
    return length - this.g.l_min - this.offset[i];
  };

  // ---- the scene ----------------------------------------------------------------------------

  var COLOURS = {
    base: 0x6b7280, platform: 0x2563eb, ghost: 0xf59e0b, column: 0x9ca3af, rod: 0xd1d5db,
    head: 0xdc2626, guard: 0xdc2626,
  };

  /** Stroke use 0..1 to a colour: blue (retracted) through green (mid) to amber (extended);
   *  red within the guard margin of either end stop. */
  function strokeColour(THREE, s, g) {
    var margin = g.stroke_margin || 0;
    if (s < margin || s > g.stroke - margin) return new THREE.Color(COLOURS.guard);
    var u = Math.min(1, Math.max(0, s / g.stroke));
    var c = new THREE.Color();
    c.setHSL(0.62 - 0.5 * u, 0.75, 0.45);
    return c;
  }

  var Y_AXIS = null;

  /** A cylinder mesh of unit height along y, placed between two points. */
  function placeBetween(mesh, p, q) {
    var THREE = window.THREE;
    var a = new THREE.Vector3(p[0], p[1], p[2]), b = new THREE.Vector3(q[0], q[1], q[2]);
    var d = b.clone().sub(a), len = d.length();
    mesh.position.copy(a).addScaledVector(d, 0.5);
    mesh.scale.set(1, len, 1);
    mesh.quaternion.setFromUnitVectors(Y_AXIS, d.normalize());
    return len;
  }

  /** The mechanism as three.js objects: one for the true pose, one (ghost) for the reference. */
  function Mechanism(THREE, kin, ghost) {
    var g = kin.g;
    this.kin = kin;
    this.ghost = ghost;
    this.group = new THREE.Group();
    var opacity = ghost ? 0.35 : 1;
    function material(colour, extra) {
      var m = new THREE.MeshStandardMaterial(Object.assign({
        color: colour, metalness: 0.2, roughness: 0.6, transparent: ghost, opacity: opacity,
        depthWrite: !ghost,
      }, extra || {}));
      return m;
    }
    // Base triangle through a_1..a_3 and its edges (drawn once).
    var tri = new THREE.BufferGeometry();
    var pts = [];
    kin.a.forEach(function (a) { pts.push(a[0], a[1], a[2] - 0.002); });
    tri.setAttribute("position", new THREE.Float32BufferAttribute(pts, 3));
    tri.setIndex([0, 1, 2]);
    tri.computeVertexNormals();
    this.group.add(new THREE.Mesh(tri, material(ghost ? COLOURS.ghost : COLOURS.base,
      { side: THREE.DoubleSide, opacity: ghost ? 0.15 : 0.55, transparent: true })));
    var edge = new THREE.BufferGeometry();
    edge.setAttribute("position", new THREE.Float32BufferAttribute(pts.concat(pts.slice(0, 3)), 3));
    this.group.add(new THREE.Line(edge, new THREE.LineBasicMaterial({
      color: ghost ? COLOURS.ghost : 0x374151, transparent: ghost, opacity: ghost ? 0.5 : 1 })));
    var unitCylinder = function (r) { return new THREE.CylinderGeometry(r, r, 1, 20, 1); };
    // Joints on the base.
    var joint = new THREE.SphereGeometry(0.022, 16, 12);
    kin.a.forEach(function (a) {
      var m = new THREE.Mesh(joint, material(0x374151));
      m.position.set(a[0], a[1], a[2]);
      this.group.add(m);
    }, this);
    // Legs: a barrel from a_i (coloured by stroke use) and the piston rod to b_i.
    this.barrelLength = Math.min(0.9 * g.l_min, 0.55);
    this.barrels = [];
    this.rods = [];
    this.platformJoints = [];
    for (var i = 0; i < 3; i++) {
      var barrel = new THREE.Mesh(unitCylinder(ghost ? 0.02 : 0.032), material(ghost ? COLOURS.ghost : 0x22c55e));
      var rod = new THREE.Mesh(unitCylinder(ghost ? 0.008 : 0.014), material(COLOURS.rod,
        { metalness: 0.7, roughness: 0.3 }));
      var pj = new THREE.Mesh(joint, material(0x374151));
      this.barrels.push(barrel);
      this.rods.push(rod);
      this.platformJoints.push(pj);
      this.group.add(barrel, rod, pj);
    }
    // The central passive chain (RPSU) from the base centre to the platform centre.
    this.column = new THREE.Mesh(unitCylinder(0.025), material(COLOURS.column));
    this.group.add(this.column);
    // The moving platform: the triangle b_1..b_3 as a plate, and its edges.
    this.plateGeometry = new THREE.BufferGeometry();
    this.plateGeometry.setAttribute("position", new THREE.Float32BufferAttribute(new Array(9).fill(0), 3));
    this.plateGeometry.setIndex([0, 1, 2]);
    this.plate = new THREE.Mesh(this.plateGeometry, material(ghost ? COLOURS.ghost : COLOURS.platform,
      { side: THREE.DoubleSide, transparent: true, opacity: ghost ? 0.25 : 0.8 }));
    this.plateEdges = new THREE.BufferGeometry();
    this.plateEdges.setAttribute("position", new THREE.Float32BufferAttribute(new Array(12).fill(0), 3));
    this.group.add(this.plate, new THREE.Line(this.plateEdges, new THREE.LineBasicMaterial({
      color: ghost ? COLOURS.ghost : 0x1e3a8a })));
    // The driver's head: head_height above the platform centre along z'.
    this.headHeight = typeof g.head_height === "number" ? g.head_height : 0.6;
    this.head = new THREE.Mesh(new THREE.SphereGeometry(ghost ? 0.03 : 0.04, 20, 14),
      material(ghost ? COLOURS.ghost : COLOURS.head));
    this.neck = new THREE.Mesh(unitCylinder(0.006), material(ghost ? COLOURS.ghost : 0x7f1d1d));
    this.group.add(this.head, this.neck);
  }

  /** Moves the mechanism to a pose; returns the drawn legs' strokes (from the meshes). */
  Mechanism.prototype.setPose = function (THREE, roll, pitch, heave) {
    var kin = this.kin, g = kin.g;
    var strokes = [];
    var plate = this.plateGeometry.attributes.position, edges = this.plateEdges.attributes.position;
    for (var i = 0; i < 3; i++) {
      var a = kin.a[i], b = kin.toBase(roll, pitch, heave, kin.b[i]);
      var len = placeBetween(this.rods[i], a, b);
      var f = Math.min(1, this.barrelLength / len);
      var end = [a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]), a[2] + f * (b[2] - a[2])];
      placeBetween(this.barrels[i], a, end);
      this.platformJoints[i].position.set(b[0], b[1], b[2]);
      plate.setXYZ(i, b[0], b[1], b[2]);
      edges.setXYZ(i, b[0], b[1], b[2]);
      if (i === 0) edges.setXYZ(3, b[0], b[1], b[2]);
      var s = kin.strokeOfLength(i, len);
      strokes.push(s);
      if (!this.ghost) this.barrels[i].material.color.copy(strokeColour(THREE, s, g));
    }
    plate.needsUpdate = true;
    edges.needsUpdate = true;
    this.plateGeometry.computeVertexNormals();
    this.plateGeometry.computeBoundingSphere();
    this.plateEdges.computeBoundingSphere();
    var centre = kin.toBase(roll, pitch, heave, [0, 0, 0]);
    placeBetween(this.column, [0, 0, 0], centre);
    var head = kin.toBase(roll, pitch, heave, [0, 0, this.headHeight]);
    this.head.position.set(head[0], head[1], head[2]);
    placeBetween(this.neck, centre, head);
    return strokes;
  };

  /** The strokes of the drawn legs, read back from the rod meshes' world matrices. */
  Mechanism.prototype.drawnStrokes = function (THREE) {
    var out = [];
    for (var i = 0; i < 3; i++) {
      var rod = this.rods[i];
      rod.updateMatrixWorld(true);
      var bottom = new THREE.Vector3(0, -0.5, 0).applyMatrix4(rod.matrixWorld);
      var top = new THREE.Vector3(0, 0.5, 0).applyMatrix4(rod.matrixWorld);
      out.push(this.kin.strokeOfLength(i, top.distanceTo(bottom)));
    }
    return out;
  };

  // ---- the time series ----------------------------------------------------------------------

  var SERIES = [
    { title: "roll, pitch", unit: "deg", scale: DEG, lines: [
      ["roll_ref", "#f59e0b", true], ["roll_true", "#b45309", false],
      ["pitch_ref", "#60a5fa", true], ["pitch_true", "#1d4ed8", false]] },
    { title: "heave", unit: "mm", scale: 1000, lines: [
      ["heave_ref", "#f59e0b", true], ["heave_true", "#1d4ed8", false]] },
    { title: "strokes q (reference dashed)", unit: "mm", scale: 1000, guard: true, lines: [
      ["q_ref[1]", "#16a34a", true], ["q[1]", "#15803d", false],
      ["q_ref[2]", "#a855f7", true], ["q[2]", "#7e22ce", false],
      ["q_ref[3]", "#0ea5e9", true], ["q[3]", "#0369a1", false]] },
    { title: "valve commands u", unit: "V", scale: 1, lines: [
      ["u[1]", "#15803d", false], ["u[2]", "#7e22ce", false], ["u[3]", "#0369a1", false]] },
  ];

  function Plots(container, data, geometry, onSeek) {
    this.data = data;
    this.geometry = geometry;
    this.panels = [];
    var self = this;
    SERIES.forEach(function (spec) {
      var lines = spec.lines.filter(function (l) { return data.columns[l[0]]; });
      if (lines.length === 0) return;
      var panel = document.createElement("div");
      panel.className = "pv-plot";
      var legend = document.createElement("div");
      legend.className = "pv-legend";
      var html = "<b>" + spec.title + "</b> <span class=pv-unit>[" + spec.unit + "]</span>";
      lines.forEach(function (l) {
        html += " <span class=pv-key style='border-color:" + l[1] + ";border-style:" +
          (l[2] ? "dashed" : "solid") + "'></span>" + l[0];
      });
      legend.innerHTML = html;
      var canvas = document.createElement("canvas");
      panel.appendChild(legend);
      panel.appendChild(canvas);
      container.appendChild(panel);
      var p = { spec: spec, lines: lines, canvas: canvas, legend: legend };
      canvas.addEventListener("pointerdown", function (e) { self.seekFrom(p, e, onSeek); });
      canvas.addEventListener("pointermove", function (e) {
        if (e.buttons & 1) self.seekFrom(p, e, onSeek);
      });
      self.panels.push(p);
    });
    this.cursor = 0;
  }

  Plots.prototype.seekFrom = function (p, e, onSeek) {
    var rect = p.canvas.getBoundingClientRect();
    var t = this.timeAt(p, e.clientX - rect.left);
    onSeek(t);
  };

  Plots.prototype.frame = function (p) {
    return { left: 58, right: 10, top: 6, bottom: 18 };
  };

  Plots.prototype.timeAt = function (p, x) {
    var f = this.frame(p), w = p.canvas.clientWidth - f.left - f.right;
    var t = this.data.columns.time;
    return t[0] + (x - f.left) / w * (t[this.data.n - 1] - t[0]);
  };

  Plots.prototype.draw = function (time) {
    var self = this;
    this.panels.forEach(function (p) { self.drawPanel(p, time); });
  };

  function niceTicks(lo, hi, count) {
    var span = hi - lo, step = Math.pow(10, Math.floor(Math.log10(span / count)));
    [1, 2, 5, 10].some(function (m) {
      if (span / (step * m) <= count) { step *= m; return true; }
      return false;
    });
    var ticks = [];
    for (var v = Math.ceil(lo / step) * step; v <= hi + 1e-12; v += step) ticks.push(v);
    return ticks;
  }

  Plots.prototype.drawPanel = function (p, time) {
    var canvas = p.canvas, dpr = window.devicePixelRatio || 1;
    var w = canvas.clientWidth, h = canvas.clientHeight;
    if (canvas.width !== Math.round(w * dpr) || canvas.height !== Math.round(h * dpr)) {
      canvas.width = Math.round(w * dpr);
      canvas.height = Math.round(h * dpr);
      p.cache = null;
    }
    var ctx = canvas.getContext("2d");
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    var cols = this.data.columns, n = this.data.n, t = cols.time, spec = p.spec;
    var f = this.frame(p), pw = w - f.left - f.right, ph = h - f.top - f.bottom;
    var t0 = t[0], t1 = t[n - 1];
    if (!p.range) {
      var lo = Infinity, hi = -Infinity;
      p.lines.forEach(function (l) {
        var c = cols[l[0]];
        for (var i = 0; i < n; i++) { var v = c[i] * spec.scale; if (v < lo) lo = v; if (v > hi) hi = v; }
      });
      if (spec.guard && this.geometry.stroke_margin) {
        lo = Math.min(lo, 0);
        hi = Math.max(hi, this.geometry.stroke * spec.scale);
      }
      if (!(hi - lo > 1e-9)) { lo -= 1; hi += 1; }
      var pad = 0.06 * (hi - lo);
      p.range = [lo - pad, hi + pad];
    }
    var ylo = p.range[0], yhi = p.range[1];
    var X = function (tt) { return f.left + (tt - t0) / (t1 - t0) * pw; };
    var Y = function (v) { return f.top + (1 - (v - ylo) / (yhi - ylo)) * ph; };
    ctx.clearRect(0, 0, w, h);
    ctx.font = "11px system-ui, sans-serif";
    ctx.fillStyle = "#6b7280";
    ctx.strokeStyle = "#e5e7eb";
    ctx.lineWidth = 1;
    ctx.textAlign = "right";
    ctx.textBaseline = "middle";
    niceTicks(ylo, yhi, 4).forEach(function (v) {
      ctx.beginPath(); ctx.moveTo(f.left, Y(v)); ctx.lineTo(f.left + pw, Y(v)); ctx.stroke();
      ctx.fillText(+v.toPrecision(6) + "", f.left - 4, Y(v));
    });
    ctx.textAlign = "center";
    ctx.textBaseline = "top";
    niceTicks(t0, t1, 10).forEach(function (v) {
      ctx.beginPath(); ctx.moveTo(X(v), f.top); ctx.lineTo(X(v), f.top + ph); ctx.stroke();
      ctx.fillText(+v.toPrecision(6) + " s", X(v), f.top + ph + 3);
    });
    if (spec.guard && this.geometry.stroke_margin) {
      var m = this.geometry.stroke_margin * spec.scale, top = this.geometry.stroke * spec.scale;
      ctx.fillStyle = "rgba(220,38,38,0.10)";
      ctx.fillRect(f.left, Y(m), pw, Y(ylo) - Y(m));
      ctx.fillRect(f.left, Y(yhi), pw, Y(top - m) - Y(yhi));
    }
    ctx.save();
    ctx.beginPath(); ctx.rect(f.left, f.top, pw, ph); ctx.clip();
    var step = Math.max(1, Math.floor(n / (2 * pw)));
    p.lines.forEach(function (l) {
      var c = cols[l[0]];
      ctx.strokeStyle = l[1];
      ctx.lineWidth = l[2] ? 1.2 : 1.6;
      ctx.setLineDash(l[2] ? [5, 3] : []);
      ctx.beginPath();
      for (var i = 0; i < n; i += step) {
        var x = X(t[i]), y = Y(c[i] * spec.scale);
        if (i === 0) ctx.moveTo(x, y); else ctx.lineTo(x, y);
      }
      ctx.lineTo(X(t[n - 1]), Y(c[n - 1] * spec.scale));
      ctx.stroke();
    });
    ctx.restore();
    ctx.setLineDash([]);
    ctx.strokeStyle = "#9ca3af";
    ctx.strokeRect(f.left + 0.5, f.top + 0.5, pw, ph);
    ctx.strokeStyle = "#dc2626";
    ctx.lineWidth = 1.5;
    ctx.beginPath(); ctx.moveTo(X(time), f.top); ctx.lineTo(X(time), f.top + ph); ctx.stroke();
  };

  // ---- the view -----------------------------------------------------------------------------

  function fmt(v, digits) { return (v >= 0 ? "\u2007" : "") + v.toFixed(digits); }

  /** Mounts the view of `run` into `element`; returns the view (for the page's own hooks). */
  function mount(element, run) {
    var THREE = window.THREE;
    if (!THREE || !THREE.WebGLRenderer) fail(element, "three.js is not loaded");
    Y_AXIS = new THREE.Vector3(0, 1, 0);
    var data, kin;
    try {
      data = parseCsv(run.csv);
      kin = new Kinematics(run.geometry);
    } catch (e) {
      fail(element, e.message);
    }
    element.classList.add("pv");
    element.innerHTML =
      "<div class=pv-top>" +
      "  <div class=pv-stage><canvas class=pv-canvas></canvas>" +
      "    <div class=pv-overlay><span class=pv-swatch style='background:#2563eb'></span>true pose" +
      "      <span class=pv-swatch style='background:#f59e0b'></span>reference (ghost)" +
      "      <span class=pv-swatch style='background:#dc2626'></span>head / guard margin" +
      "      <div class=pv-hint>drag: orbit \u00b7 wheel: zoom \u00b7 right-drag: pan \u00b7 double-click: reset</div></div>" +
      "  </div>" +
      "  <div class=pv-side>" +
      "    <table class=pv-pose><thead><tr><th></th><th>true</th><th>reference</th><th>error</th></tr></thead><tbody></tbody></table>" +
      "    <table class=pv-legs><thead><tr><th>leg</th><th>stroke drawn</th><th>q (CSV)</th><th>use</th></tr></thead><tbody></tbody></table>" +
      "    <div class=pv-warning hidden>The CSV's strokes q differ from the drawn pose's by more than 0.5 mm: " +
      "the run's geometry is not the one drawn (a plant parameter of its own? platform view --set, " +
      "platform_cosim.viewer(parameters=...)), or q is noisy.</div>" +
      "    <div class=pv-scale><span>0</span><div class=pv-bar></div><span>stroke</span></div>" +
      "    <label class=pv-opt><input type=checkbox class=pv-beside checked> ghost beside (else overlaid)</label>" +
      "    <output id=view-readout class=pv-readout></output>" +
      "  </div>" +
      "</div>" +
      "<div class=pv-controls>" +
      "  <button class=pv-play title='play / pause (space)'>\u25b6</button>" +
      "  <input class=pv-slider type=range min=0 step=1>" +
      "  <span class=pv-time></span>" +
      "  <label>speed <select class=pv-speed></select></label>" +
      "</div>" +
      "<div class=pv-plots></div>";
    var $ = function (sel) { return element.querySelector(sel); };
    var canvas = $(".pv-canvas"), stage = $(".pv-stage");
    var renderer = new THREE.WebGLRenderer({ canvas: canvas, antialias: true, preserveDrawingBuffer: true });
    renderer.setPixelRatio(window.devicePixelRatio || 1);
    var scene = new THREE.Scene();
    scene.background = new THREE.Color(0xf3f4f6);
    var camera = new THREE.PerspectiveCamera(35, 1, 0.05, 50);
    camera.up.set(0, 0, 1);
    scene.add(new THREE.HemisphereLight(0xffffff, 0x8a8f99, 1.6));
    var sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(2, -3, 5);
    scene.add(sun);
    var grid = new THREE.GridHelper(4, 20, 0x9ca3af, 0xd1d5db);
    grid.rotation.x = Math.PI / 2;
    scene.add(grid);
    // Axes of the base frame (x backwards red, y right green), 0.3 m.
    [[1, 0, 0, 0xdc2626], [0, 1, 0, 0x16a34a]].forEach(function (a) {
      var geo = new THREE.BufferGeometry();
      geo.setAttribute("position", new THREE.Float32BufferAttribute([0, 0, 0.001, 0.3 * a[0], 0.3 * a[1], 0.001], 3));
      scene.add(new THREE.Line(geo, new THREE.LineBasicMaterial({ color: a[3] })));
    });
    var real = new Mechanism(THREE, kin, false);
    var ghost = new Mechanism(THREE, kin, true);
    scene.add(real.group, ghost.group);
    var besideOffset = 2.2 * Math.max(kin.g.base_radius, kin.g.platform_radius) + 0.3;
    var beside = $(".pv-beside");
    function placeGhost() {
      ghost.group.position.set(0, beside.checked ? besideOffset : 0, 0);
      real.group.position.set(0, 0, 0);
    }
    placeGhost();
    var controls = new THREE.OrbitControls(camera, canvas);
    controls.enableDamping = false;
    function resetCamera() {
      var cy = beside.checked ? besideOffset / 2 : 0;
      controls.target.set(0, cy, 0.55 * kin.z0);
      camera.position.set(2.9, cy - 1.9, 1.8);
      controls.update();
    }
    resetCamera();
    controls.addEventListener("change", function () { render(); });
    canvas.addEventListener("dblclick", function () { resetCamera(); render(); });
    beside.addEventListener("change", function () { placeGhost(); resetCamera(); render(); });

    var cols = data.columns, n = data.n, t = cols.time;
    var slider = $(".pv-slider"), play = $(".pv-play"), speedSel = $(".pv-speed");
    slider.max = String(n - 1);
    SPEEDS.forEach(function (s) {
      var o = document.createElement("option");
      o.value = String(s); o.textContent = "\u00d7" + s; if (s === 1) o.selected = true;
      speedSel.appendChild(o);
    });
    var plots = new Plots($(".pv-plots"), data, kin.g, function (tt) { seekTime(tt); pause(); });
    var index = 0, playing = false, playClock = 0, playStart = 0;
    var poseBody = $(".pv-pose tbody"), legBody = $(".pv-legs tbody"), readout = $("#view-readout");
    var warning = $(".pv-warning");

    function resize() {
      var w = stage.clientWidth, h = stage.clientHeight;
      renderer.setSize(w, h, false);
      camera.aspect = w / Math.max(1, h);
      camera.updateProjectionMatrix();
    }

    function render() { renderer.render(scene, camera); }

    function show(i) {
      index = Math.max(0, Math.min(n - 1, i));
      slider.value = String(index);
      var r = cols.roll_true[index], p = cols.pitch_true[index], h = cols.heave_true[index];
      var rr = cols.roll_ref[index], pr = cols.pitch_ref[index], hr = cols.heave_ref[index];
      real.setPose(THREE, r, p, h);
      ghost.setPose(THREE, rr, pr, hr);
      var drawn = real.drawnStrokes(THREE);
      var rows = [["roll", r * DEG, rr * DEG, "deg", 3], ["pitch", p * DEG, pr * DEG, "deg", 3],
        ["heave", h * 1000, hr * 1000, "mm", 2]];
      poseBody.innerHTML = rows.map(function (x) {
        return "<tr><th>" + x[0] + " [" + x[3] + "]</th><td>" + fmt(x[1], x[4]) + "</td><td>" +
          fmt(x[2], x[4]) + "</td><td>" + fmt(x[2] - x[1], x[4]) + "</td></tr>";
      }).join("");
      var mismatch = false;
      legBody.innerHTML = drawn.map(function (s, k) {
        var q = cols["q[" + (k + 1) + "]"][index];
        var use = s / kin.g.stroke;
        var colour = strokeColour(THREE, s, kin.g).getStyle();
        // The strokes of the true pose against the measured ones: apart by more than the
        // sensor's noise, the run's geometry is not the one drawn (or q is noisy).
        var off = Math.abs(s - q) > MISMATCH;
        mismatch = mismatch || off;
        return "<tr><th><span class=pv-swatch style='background:" + colour + "'></span>" + (k + 1) +
          "</th><td>" + fmt(s * 1000, 2) + " mm</td><td" + (off ? " class=pv-off" : "") + ">" +
          fmt(q * 1000, 2) + " mm</td><td>" + (100 * use).toFixed(0) + " %</td></tr>";
      }).join("");
      warning.hidden = !mismatch;
      readout.dataset.time = String(t[index]);
      readout.dataset.index = String(index);
      readout.dataset.strokes = JSON.stringify(drawn);
      readout.dataset.csvStrokes = JSON.stringify([cols["q[1]"][index], cols["q[2]"][index], cols["q[3]"][index]]);
      var box = stage.getBoundingClientRect();
      readout.dataset.stage = [box.left + window.scrollX, box.top + window.scrollY, box.width, box.height]
        .map(Math.round).join(",");
      readout.textContent = "t = " + t[index].toFixed(3) + " s";
      $(".pv-time").textContent = t[index].toFixed(2) + " / " + t[n - 1].toFixed(2) + " s";
      plots.draw(t[index]);
      render();
    }

    function indexOfTime(tt) {
      var lo = 0, hi = n - 1;
      while (hi - lo > 1) { var mid = (lo + hi) >> 1; if (t[mid] <= tt) lo = mid; else hi = mid; }
      return Math.abs(t[hi] - tt) < Math.abs(t[lo] - tt) ? hi : lo;
    }
    function seekTime(tt) { show(indexOfTime(tt)); }

    function tick(now) {
      if (!playing) return;
      var speed = Number(speedSel.value);
      var tt = playStart + (now - playClock) / 1000 * speed;
      if (tt >= t[n - 1]) { show(n - 1); pause(); return; }
      show(indexOfTime(tt));
      requestAnimationFrame(tick);
    }
    function start() {
      if (index >= n - 1) index = 0;
      playing = true;
      play.textContent = "\u275a\u275a";
      playStart = t[index];
      playClock = performance.now();
      requestAnimationFrame(tick);
    }
    function pause() { playing = false; play.textContent = "\u25b6"; }
    play.addEventListener("click", function () { if (playing) pause(); else start(); });
    speedSel.addEventListener("change", function () { if (playing) { pause(); start(); } });
    slider.addEventListener("input", function () { pause(); show(Number(slider.value)); });
    element.tabIndex = 0;
    element.addEventListener("keydown", function (e) {
      if (e.key === " ") { e.preventDefault(); if (playing) pause(); else start(); }
    });
    var onResize = function () { resize(); show(index); };
    window.addEventListener("resize", onResize);
    resize();
    var query = new URLSearchParams(window.location.search);
    var at = query.has("t") ? Number(query.get("t")) : NaN;
    show(isFinite(at) ? indexOfTime(at) : 0);
    return {
      seek: seekTime, play: start, pause: pause,
      strokes: function () { return real.drawnStrokes(THREE); },
      time: function () { return t[index]; },
      dispose: function () {
        pause();
        window.removeEventListener("resize", onResize);
        controls.dispose();
        renderer.dispose();
        renderer.forceContextLoss();
      },
    };
  }

  window.PlatformView = { mount: mount, parseCsv: parseCsv, Kinematics: Kinematics };
})();
