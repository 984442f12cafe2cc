// contacto's run viewer: draws the frames computed by `contacto view` (link anchors, visuals,
// soles, contact points and forces, CoM, support polygon) on a 2D canvas with a small perspective
// projection and back-to-front ordering, and the cone-ratio plot under it. No library, no network.
(function () {
  "use strict";

  var data = JSON.parse(document.getElementById("contacto-data").textContent);
  var frames = data.frames;
  var F = frames.t.length;
  var P = data.points.length;
  var t0 = frames.t[0], t1 = frames.t[F - 1];

  // ---------- small vector helpers (arrays of 3 numbers) ----------
  function sub(a, b) { return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]; }
  function add(a, b) { return [a[0] + b[0], a[1] + b[1], a[2] + b[2]]; }
  function scale(a, s) { return [a[0] * s, a[1] * s, a[2] * s]; }
  function dot(a, b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
  function cross(a, b) { return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]; }
  function norm(a) { return Math.sqrt(dot(a, a)); }
  function unit(a) { var n = norm(a); return n > 0 ? scale(a, 1 / n) : [0, 0, 1]; }
  function vec(row, i) { return [row[3 * i], row[3 * i + 1], row[3 * i + 2]]; }
  // Rotates v by the unit quaternion (w, x, y, z).
  function rotate(q, v) {
    var u = [q[1], q[2], q[3]], w = q[0];
    var t = scale(cross(u, v), 2);
    return add(add(v, scale(t, w)), cross(u, t));
  }
  function quatMul(a, b) {
    return [a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
            a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
            a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
            a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]];
  }

  // ---------- the state at a time: frames interpolated linearly ----------
  function lerpRows(rows, i, j, w) {
    var a = rows[i], b = rows[j], out = new Array(a.length);
    for (var k = 0; k < a.length; ++k) {
      var x = a[k], y = b[k];
      out[k] = (x === null || y === null) ? (w < 0.5 ? x : y) : x + (y - x) * w;
    }
    return out;
  }
  function frameAt(t) {
    var lo = 0, hi = F - 1;
    if (t <= frames.t[0]) hi = 0;
    else if (t >= frames.t[F - 1]) lo = hi = F - 1;
    else {
      while (hi - lo > 1) { var mid = (lo + hi) >> 1; if (frames.t[mid] <= t) lo = mid; else hi = mid; }
    }
    var w = hi === lo ? 0 : (t - frames.t[lo]) / (frames.t[hi] - frames.t[lo]);
    var s = { t: t, nearest: w < 0.5 ? lo : hi };
    ["anchors", "com", "sole_corners", "positions", "forces", "normals", "cone_ratio", "cone_margin"]
      .forEach(function (key) { s[key] = lerpRows(frames[key], lo, hi, w); });
    var vp = lerpRows(frames.visual_poses, lo, hi, w);
    for (var v = 0; 7 * v < vp.length; ++v) {  // renormalize the interpolated quaternions
      var q = vp.slice(7 * v + 3, 7 * v + 7), n = Math.hypot(q[0], q[1], q[2], q[3]) || 1;
      for (var k = 0; k < 4; ++k) vp[7 * v + 3 + k] = q[k] / n;
    }
    s.visual_poses = vp;
    s.hull = frames.support_hull[s.nearest];
    s.com_distance = frames.com_support_distance[s.nearest];
    return s;
  }

  // ---------- scene extent, scales ----------
  var box = { lo: [Infinity, Infinity, Infinity], hi: [-Infinity, -Infinity, -Infinity] };
  function grow(p) { for (var k = 0; k < 3; ++k) { box.lo[k] = Math.min(box.lo[k], p[k]); box.hi[k] = Math.max(box.hi[k], p[k]); } }
  for (var f = 0; f < F; f += Math.max(1, Math.floor(F / 20))) {
    var row = frames.anchors[f];
    for (var i = 0; 3 * i < row.length; ++i) grow(vec(row, i));
    var sc = frames.sole_corners[f];
    for (i = 0; 3 * i < sc.length; ++i) grow(vec(sc, i));
    var vp = frames.visual_poses[f];
    for (i = 0; 7 * i < vp.length; ++i) grow(vp.slice(7 * i, 7 * i + 3));
  }
  if (!isFinite(box.lo[0])) { box.lo = [-0.5, -0.5, 0]; box.hi = [0.5, 0.5, 1]; }
  var height = Math.max(0.3, box.hi[2] - data.ground_z);
  var center = scale(add(box.lo, box.hi), 0.5);
  var maxForce = 0;
  frames.forces.forEach(function (r) { for (var i = 0; i < P; ++i) maxForce = Math.max(maxForce, norm(vec(r, i))); });
  var arrowScale = maxForce > 0 ? 0.35 * height / maxForce : 0;  // m per N: the largest force is 35 % of the height
  var coneHeight = 0.08 * height;

  // ---------- camera ----------
  var canvas = document.getElementById("scene"), ctx = canvas.getContext("2d");
  var camera = {};
  function resetCamera() {
    camera.azimuth = 35 * Math.PI / 180;   // eye in front of the robot (+x) and to its left (+y)
    camera.elevation = 12 * Math.PI / 180;
    camera.fov = 35 * Math.PI / 180;
    camera.target = [center[0], center[1], data.ground_z + 0.5 * height];
    camera.distance = 0.62 * height / Math.tan(camera.fov / 2);
  }
  resetCamera();
  var view = {};
  function setupView(w, h) {
    var ce = Math.cos(camera.elevation);
    var dir = [ce * Math.cos(camera.azimuth), ce * Math.sin(camera.azimuth), Math.sin(camera.elevation)];
    view.eye = add(camera.target, scale(dir, camera.distance));
    view.forward = scale(dir, -1);
    view.right = unit(cross(view.forward, [0, 0, 1]));
    view.up = cross(view.right, view.forward);
    view.focal = 0.5 * h / Math.tan(camera.fov / 2);
    view.cx = 0.5 * w; view.cy = 0.5 * h;
    view.light = unit(add(add(scale(view.up, 0.8), scale(view.right, -0.5)), scale(view.forward, -0.6)));
  }
  // Screen point [x, y, depth]; depth <= 0: behind the eye.
  function project(p) {
    var v = sub(p, view.eye), z = dot(v, view.forward);
    var zc = Math.max(z, 1e-3);
    return [view.cx + view.focal * dot(v, view.right) / zc, view.cy - view.focal * dot(v, view.up) / zc, z];
  }
  function pixels(r, depth) { return view.focal * r / Math.max(depth, 1e-3); }

  // ---------- colours ----------
  function shadeRgb(rgb, k) {
    return "rgb(" + Math.round(Math.min(255, rgb[0] * k)) + "," + Math.round(Math.min(255, rgb[1] * k)) + "," +
      Math.round(Math.min(255, rgb[2] * k)) + ")";
  }
  var linkRgb = [176, 188, 206];
  // Cone ratio 0 -> green, 0.5 -> yellow, 1 -> red; beyond (or no push: null / f_n <= 0) -> magenta.
  function ratioColor(ratio, alpha) {
    if (ratio === null || !(ratio <= 1)) return "rgba(200,0,200," + alpha + ")";
    var hue = 120 * (1 - Math.max(0, ratio));
    return "hsla(" + hue.toFixed(0) + ",80%,45%," + alpha + ")";
  }
  var contactNames = [];
  data.points.forEach(function (p) { if (contactNames.indexOf(p.contact) < 0) contactNames.push(p.contact); });
  function pointColor(k) {
    var c = contactNames.indexOf(data.points[k].contact);
    var inContact = data.points.filter(function (p) { return p.contact === data.points[k].contact; });
    var j = inContact.indexOf(data.points[k]);
    var hue = [215, 25, 140, 280, 60, 180][c % 6];
    return "hsl(" + hue + ",70%," + (30 + 35 * j / Math.max(1, inContact.length - 1)).toFixed(0) + "%)";
  }

  // ---------- drawables: {depth, draw()} sorted far to near ----------
  function capsuleItem(a, b, r, rgb) {
    var pa = project(a), pb = project(b);
    return { depth: 0.5 * (pa[2] + pb[2]), draw: function () {
      var ra = pixels(r, pa[2]), rb = pixels(r, pb[2]), rw = Math.max(1, 0.5 * (ra + rb));
      var dx = pb[0] - pa[0], dy = pb[1] - pa[1], len = Math.hypot(dx, dy);
      ctx.lineCap = "round";
      if (len < 0.5) {  // seen end-on, or a sphere
        var g = ctx.createRadialGradient(pa[0] - 0.35 * rw, pa[1] - 0.35 * rw, 0.1 * rw, pa[0], pa[1], rw);
        g.addColorStop(0, shadeRgb(rgb, 1.15)); g.addColorStop(1, shadeRgb(rgb, 0.55));
        ctx.fillStyle = g; ctx.beginPath(); ctx.arc(pa[0], pa[1], rw, 0, 2 * Math.PI); ctx.fill();
        ctx.strokeStyle = shadeRgb(rgb, 0.45); ctx.lineWidth = 1; ctx.stroke();
        return;
      }
      var nx = -dy / len, ny = dx / len, mx = 0.5 * (pa[0] + pb[0]), my = 0.5 * (pa[1] + pb[1]);
      ctx.strokeStyle = shadeRgb(rgb, 0.45); ctx.lineWidth = 2 * rw + 2;
      ctx.beginPath(); ctx.moveTo(pa[0], pa[1]); ctx.lineTo(pb[0], pb[1]); ctx.stroke();
      var g2 = ctx.createLinearGradient(mx + nx * rw, my + ny * rw, mx - nx * rw, my - ny * rw);
      g2.addColorStop(0, shadeRgb(rgb, 0.62)); g2.addColorStop(0.35, shadeRgb(rgb, 1.12)); g2.addColorStop(1, shadeRgb(rgb, 0.58));
      ctx.strokeStyle = g2; ctx.lineWidth = 2 * rw;
      ctx.beginPath(); ctx.moveTo(pa[0], pa[1]); ctx.lineTo(pb[0], pb[1]); ctx.stroke();
    } };
  }
  // Points within r of the convex hull of 3 or more world points: the projected hull, stroked
  // with round joins at the (mean) projected radius.
  function roundedHullItem(points, r, rgb) {
    var pr = points.map(project), depth = 0;
    pr.forEach(function (p) { depth += p[2]; });
    depth /= pr.length;
    return { depth: depth, draw: function () {
      var hull = convexHull2(pr), rw = Math.max(1, pixels(r, depth));
      var cx = 0, cy = 0;
      hull.forEach(function (p) { cx += p[0]; cy += p[1]; });
      cx /= hull.length; cy /= hull.length;
      var extent = rw;
      hull.forEach(function (p) { extent = Math.max(extent, Math.hypot(p[0] - cx, p[1] - cy) + rw); });
      function outline() {
        ctx.beginPath();
        hull.forEach(function (p, i) { if (i) ctx.lineTo(p[0], p[1]); else ctx.moveTo(p[0], p[1]); });
        ctx.closePath();
      }
      ctx.lineJoin = "round";
      outline(); ctx.strokeStyle = shadeRgb(rgb, 0.45); ctx.lineWidth = 2 * rw + 2; ctx.stroke();
      var g = ctx.createRadialGradient(cx - 0.3 * extent, cy - 0.35 * extent, 0.05 * extent, cx, cy, extent);
      g.addColorStop(0, shadeRgb(rgb, 1.15)); g.addColorStop(1, shadeRgb(rgb, 0.62));
      outline(); ctx.strokeStyle = g; ctx.fillStyle = g; ctx.lineWidth = 2 * rw; ctx.fill(); ctx.stroke();
      ctx.lineJoin = "miter";
    } };
  }
  function solidItem(points, r, rgb) {
    if (points.length >= 3) return roundedHullItem(points, r, rgb);
    return capsuleItem(points[0], points[points.length - 1], r, rgb);
  }
  // A flat polygon (world points), Lambert-shaded; culled when seen from behind if `cull`.
  function faceItem(points, rgb, alpha, cull, outline) {
    var n = unit(cross(sub(points[1], points[0]), sub(points[2], points[0])));
    var c = [0, 0, 0];
    points.forEach(function (p) { c = add(c, p); });
    c = scale(c, 1 / points.length);
    var toEye = sub(view.eye, c);
    if (cull && dot(n, toEye) <= 0) return null;
    if (dot(n, toEye) < 0) n = scale(n, -1);
    var lambert = 0.55 + 0.55 * Math.max(0, dot(n, view.light));
    var pr = points.map(project);
    return { depth: project(c)[2], draw: function () {
      ctx.beginPath();
      pr.forEach(function (p, i) { if (i) ctx.lineTo(p[0], p[1]); else ctx.moveTo(p[0], p[1]); });
      ctx.closePath();
      ctx.globalAlpha = alpha; ctx.fillStyle = shadeRgb(rgb, lambert); ctx.fill(); ctx.globalAlpha = 1;
      if (outline) { ctx.strokeStyle = shadeRgb(rgb, 0.5); ctx.lineWidth = 1; ctx.stroke(); }
    } };
  }
  function pushAll(items, list) { list.forEach(function (x) { if (x) items.push(x); }); }

  function visualItems(items, s) {
    data.visuals.forEach(function (v) {
      var base = s.visual_poses.slice(7 * v.pose_index, 7 * v.pose_index + 7);
      var q = quatMul(base.slice(3), v.quat), o = add(base.slice(0, 3), rotate(base.slice(3), v.xyz));
      var rgb = v.rgba ? [255 * v.rgba[0], 255 * v.rgba[1], 255 * v.rgba[2]] : linkRgb;
      var alpha = v.rgba ? v.rgba[3] : 1;
      function at(x, y, z) { return add(o, rotate(q, [x, y, z])); }
      if (v.shape === "sphere") {
        items.push(capsuleItem(o, o, v.size[0], rgb));
      } else if (v.shape === "box") {
        var hx = v.size[0] / 2, hy = v.size[1] / 2, hz = v.size[2] / 2;
        var c = [at(-hx, -hy, -hz), at(hx, -hy, -hz), at(hx, hy, -hz), at(-hx, hy, -hz),
                 at(-hx, -hy, hz), at(hx, -hy, hz), at(hx, hy, hz), at(-hx, hy, hz)];
        [[0, 3, 2, 1], [4, 5, 6, 7], [0, 1, 5, 4], [1, 2, 6, 5], [2, 3, 7, 6], [3, 0, 4, 7]].forEach(function (fc) {
          pushAll(items, [faceItem(fc.map(function (i) { return c[i]; }), rgb, alpha, true, true)]);
        });
      } else if (v.shape === "cylinder") {
        var r = v.size[0], h = v.size[1] / 2, m = 20, bottom = [], top = [];
        for (var k = 0; k < m; ++k) {
          var a = 2 * Math.PI * k / m;
          bottom.push(at(r * Math.cos(a), r * Math.sin(a), -h));
          top.push(at(r * Math.cos(a), r * Math.sin(a), h));
        }
        for (k = 0; k < m; ++k) {
          var k2 = (k + 1) % m;
          pushAll(items, [faceItem([bottom[k], bottom[k2], top[k2], top[k]], rgb, alpha, true, false)]);
        }
        pushAll(items, [faceItem(top.slice(), rgb, alpha, true, true), faceItem(bottom.slice().reverse(), rgb, alpha, true, true)]);
      }
    });
  }

  // The soles in contact as dark patches on the ground (the feet's slabs stand on them), the
  // lifted ones as faint shadows.
  function drawContactPatches(s) {
    var offset = 0;
    data.soles.forEach(function (sole) {
      var corners = [];
      for (var k = 0; k < sole.corners; ++k) corners.push(project(vec(s.sole_corners, offset + k)));
      offset += sole.corners;
      if (corners.length < 3) return;
      if (!sole.in_contact) {  // a lifted foot: its shadow straight below, to show how high it is
        corners = [];
        for (k = 0; k < sole.corners; ++k) {
          var c = vec(s.sole_corners, offset - sole.corners + k);
          corners.push(project([c[0], c[1], data.ground_z]));
        }
      }
      var hull = convexHull2(corners);
      ctx.beginPath();
      hull.forEach(function (p, i) { if (i) ctx.lineTo(p[0], p[1]); else ctx.moveTo(p[0], p[1]); });
      ctx.closePath();
      ctx.fillStyle = sole.in_contact ? "rgba(60,66,80,0.55)" : "rgba(60,66,80,0.18)"; ctx.fill();
    });
  }

  // ---------- overlays: cones, forces, CoM (drawn after the body so that they stay visible) ----------
  function convexHull2(pts) {
    pts = pts.slice().sort(function (a, b) { return a[0] - b[0] || a[1] - b[1]; });
    if (pts.length < 3) return pts;
    function turn(o, a, b) { return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]); }
    var lower = [], upper = [];
    pts.forEach(function (p) { while (lower.length >= 2 && turn(lower[lower.length - 2], lower[lower.length - 1], p) <= 0) lower.pop(); lower.push(p); });
    for (var i = pts.length - 1; i >= 0; --i) {
      var p = pts[i];
      while (upper.length >= 2 && turn(upper[upper.length - 2], upper[upper.length - 1], p) <= 0) upper.pop();
      upper.push(p);
    }
    return lower.slice(0, -1).concat(upper.slice(0, -1));
  }
  function drawCone(apex, axis, mu, ratio) {
    axis = unit(axis);
    var e1 = unit(cross(axis, Math.abs(axis[0]) < 0.9 ? [1, 0, 0] : [0, 1, 0])), e2 = cross(axis, e1);
    var radius = coneHeight * mu, rim = [], pts = [project(apex)];
    for (var k = 0; k < 24; ++k) {
      var a = 2 * Math.PI * k / 24;
      var p = add(add(apex, scale(axis, coneHeight)), add(scale(e1, radius * Math.cos(a)), scale(e2, radius * Math.sin(a))));
      var pp = project(p);
      rim.push(pp); pts.push(pp);
    }
    var hull = convexHull2(pts);
    ctx.beginPath();
    hull.forEach(function (p, i) { if (i) ctx.lineTo(p[0], p[1]); else ctx.moveTo(p[0], p[1]); });
    ctx.closePath();
    ctx.fillStyle = ratioColor(ratio, 0.28); ctx.fill();
    ctx.strokeStyle = ratioColor(ratio, 0.9); ctx.lineWidth = 1; ctx.stroke();
    ctx.beginPath();
    rim.forEach(function (p, i) { if (i) ctx.lineTo(p[0], p[1]); else ctx.moveTo(p[0], p[1]); });
    ctx.closePath(); ctx.stroke();
  }
  function drawArrow(from, to, color, width) {
    var a = project(from), b = project(to), dx = b[0] - a[0], dy = b[1] - a[1], len = Math.hypot(dx, dy);
    if (len < 1) return;
    var ux = dx / len, uy = dy / len, head = Math.min(10, 0.35 * len);
    ctx.strokeStyle = color; ctx.fillStyle = color; ctx.lineWidth = width; ctx.lineCap = "round";
    ctx.beginPath(); ctx.moveTo(a[0], a[1]); ctx.lineTo(b[0] - ux * head * 0.8, b[1] - uy * head * 0.8); ctx.stroke();
    ctx.beginPath(); ctx.moveTo(b[0], b[1]);
    ctx.lineTo(b[0] - ux * head - uy * head * 0.45, b[1] - uy * head + ux * head * 0.45);
    ctx.lineTo(b[0] - ux * head + uy * head * 0.45, b[1] - uy * head - ux * head * 0.45);
    ctx.closePath(); ctx.fill();
  }

  function drawGround(s) {
    var g = data.ground_z, step = 0.1, half = Math.ceil(Math.max(1.0, 0.8 * height) / step) * step;
    var cx = Math.round(center[0] / step) * step, cy = Math.round(center[1] / step) * step;
    ctx.lineWidth = 1; ctx.lineCap = "butt";
    for (var k = -half; k <= half + 1e-9; k += step) {
      var major = Math.abs(Math.round(k / step)) % 5 === 0;
      ctx.strokeStyle = major ? "rgba(90,100,120,0.35)" : "rgba(90,100,120,0.16)";
      var a = project([cx + k, cy - half, g]), b = project([cx + k, cy + half, g]);
      ctx.beginPath(); ctx.moveTo(a[0], a[1]); ctx.lineTo(b[0], b[1]); ctx.stroke();
      a = project([cx - half, cy + k, g]); b = project([cx + half, cy + k, g]);
      ctx.beginPath(); ctx.moveTo(a[0], a[1]); ctx.lineTo(b[0], b[1]); ctx.stroke();
    }
    if (!show.support) return;
    var inside = s.com_distance !== null && s.com_distance > 0;
    if (s.hull.length >= 2) {
      ctx.beginPath();
      s.hull.forEach(function (i, n) {
        var p = vec(s.positions, i), q = project([p[0], p[1], g]);
        if (n) ctx.lineTo(q[0], q[1]); else ctx.moveTo(q[0], q[1]);
      });
      ctx.closePath();
      ctx.fillStyle = inside ? "rgba(30,142,62,0.16)" : "rgba(197,34,31,0.14)"; ctx.fill();
      ctx.strokeStyle = inside ? "rgba(30,142,62,0.85)" : "rgba(197,34,31,0.85)"; ctx.lineWidth = 1.5; ctx.stroke();
    }
  }
  function drawCom(s) {
    var c = s.com, ground = [c[0], c[1], data.ground_z];
    var inside = s.com_distance !== null && s.com_distance > 0;
    var pc = project(c), pg = project(ground);
    ctx.setLineDash([5, 4]); ctx.strokeStyle = "rgba(40,40,40,0.7)"; ctx.lineWidth = 1.2;
    ctx.beginPath(); ctx.moveTo(pc[0], pc[1]); ctx.lineTo(pg[0], pg[1]); ctx.stroke(); ctx.setLineDash([]);
    var r = Math.max(4, pixels(0.012 * height, pg[2]));
    ctx.fillStyle = inside ? "#1e8e3e" : "#c5221f"; ctx.strokeStyle = "#fff"; ctx.lineWidth = 1.5;
    ctx.beginPath(); ctx.arc(pg[0], pg[1], r, 0, 2 * Math.PI); ctx.fill(); ctx.stroke();
    // The CoM marker: a black and white disc.
    var rc = Math.max(6, pixels(0.022 * height, pc[2]));
    ctx.fillStyle = "#fff"; ctx.beginPath(); ctx.arc(pc[0], pc[1], rc, 0, 2 * Math.PI); ctx.fill();
    ctx.fillStyle = "#111";
    ctx.beginPath(); ctx.moveTo(pc[0], pc[1]); ctx.arc(pc[0], pc[1], rc, 0, Math.PI / 2); ctx.closePath(); ctx.fill();
    ctx.beginPath(); ctx.moveTo(pc[0], pc[1]); ctx.arc(pc[0], pc[1], rc, Math.PI, 1.5 * Math.PI); ctx.closePath(); ctx.fill();
    ctx.strokeStyle = "#111"; ctx.lineWidth = 1.2; ctx.beginPath(); ctx.arc(pc[0], pc[1], rc, 0, 2 * Math.PI); ctx.stroke();
  }

  var show = { robot: true, forces: true, cones: true, support: true };
  function drawScene(s) {
    var dpr = window.devicePixelRatio || 1, w = canvas.clientWidth, h = canvas.clientHeight;
    if (canvas.width !== Math.round(w * dpr) || canvas.height !== Math.round(h * dpr)) {
      canvas.width = Math.round(w * dpr); canvas.height = Math.round(h * dpr);
    }
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.clearRect(0, 0, w, h);
    setupView(w, h);
    drawGround(s);
    var items = [];
    if (show.robot) {
      drawContactPatches(s);
      data.solids.forEach(function (c) {
        items.push(solidItem(c.anchors.map(function (a) { return vec(s.anchors, a); }), c.r, linkRgb));
      });
      visualItems(items, s);
    }
    items.sort(function (a, b) { return b.depth - a.depth; });
    items.forEach(function (it) { it.draw(); });
    for (var k = 0; k < P; ++k) {
      var p = vec(s.positions, k);
      if (show.cones) drawCone(p, vec(s.normals, k), data.points[k].mu, s.cone_ratio[k]);
    }
    for (k = 0; k < P; ++k) {
      p = vec(s.positions, k);
      if (show.forces && arrowScale > 0) drawArrow(p, add(p, scale(vec(s.forces, k), arrowScale)), "#d35400", 2.2);
      var pp = project(p);
      ctx.fillStyle = pointColor(k); ctx.beginPath(); ctx.arc(pp[0], pp[1], 3.2, 0, 2 * Math.PI); ctx.fill();
    }
    if (show.support) drawCom(s);
  }

  // ---------- cone-ratio plot ----------
  var plot = document.getElementById("plot"), pctx = plot.getContext("2d");
  var plotRatioMax = 1.1;
  data.plot.ratio.forEach(function (r) { r.forEach(function (x) { if (x !== null) plotRatioMax = Math.max(plotRatioMax, Math.min(x * 1.05, 3)); }); });
  var plotArea = {};
  function plotX(t) { return plotArea.x0 + (t - t0) / Math.max(1e-12, t1 - t0) * (plotArea.x1 - plotArea.x0); }
  function plotY(r) { return plotArea.y1 - Math.min(r, plotRatioMax) / plotRatioMax * (plotArea.y1 - plotArea.y0); }
  function niceStep(range, target) {
    var raw = range / target, p = Math.pow(10, Math.floor(Math.log10(raw))), m = raw / p;
    return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * p;
  }
  var plotImage = null;
  function drawPlotBase() {
    var dpr = window.devicePixelRatio || 1, w = plot.clientWidth, h = plot.clientHeight;
    plot.width = Math.round(w * dpr); plot.height = Math.round(h * dpr);
    pctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    pctx.fillStyle = "#fff"; pctx.fillRect(0, 0, w, h);
    plotArea = { x0: 52, x1: w - 150, y0: 14, y1: h - 30 };
    pctx.font = "11px system-ui, sans-serif"; pctx.fillStyle = "#444"; pctx.strokeStyle = "#e3e6ea"; pctx.lineWidth = 1;
    var ys = niceStep(plotRatioMax, 5);
    for (var y = 0; y <= plotRatioMax + 1e-9; y += ys) {
      pctx.beginPath(); pctx.moveTo(plotArea.x0, plotY(y)); pctx.lineTo(plotArea.x1, plotY(y)); pctx.stroke();
      pctx.textAlign = "right"; pctx.fillText(y.toFixed(ys < 0.1 ? 2 : 1), plotArea.x0 - 5, plotY(y) + 4);
    }
    var xs = niceStep(t1 - t0, 8);
    for (var x = Math.ceil(t0 / xs) * xs; x <= t1 + 1e-9; x += xs) {
      pctx.beginPath(); pctx.moveTo(plotX(x), plotArea.y0); pctx.lineTo(plotX(x), plotArea.y1); pctx.stroke();
      pctx.textAlign = "center"; pctx.fillText(x.toFixed(xs < 0.1 ? 2 : 1), plotX(x), plotArea.y1 + 14);
    }
    pctx.fillText("t [s]", 0.5 * (plotArea.x0 + plotArea.x1), plotArea.y1 + 27);
    pctx.save(); pctx.translate(14, 0.5 * (plotArea.y0 + plotArea.y1)); pctx.rotate(-Math.PI / 2);
    pctx.textAlign = "center"; pctx.fillText("|f_t| / (\u03bc f_n)", 0, 0); pctx.restore();
    pctx.strokeStyle = "#8a9099"; pctx.strokeRect(plotArea.x0, plotArea.y0, plotArea.x1 - plotArea.x0, plotArea.y1 - plotArea.y0);
    // The limit.
    pctx.setLineDash([6, 4]); pctx.strokeStyle = "#c5221f"; pctx.lineWidth = 1.2;
    pctx.beginPath(); pctx.moveTo(plotArea.x0, plotY(1)); pctx.lineTo(plotArea.x1, plotY(1)); pctx.stroke(); pctx.setLineDash([]);
    // One line per point; null (no push) drawn at the top.
    var T = data.plot.t;
    for (var k = 0; k < P; ++k) {
      pctx.strokeStyle = pointColor(k); pctx.lineWidth = 1.3; pctx.beginPath();
      for (var i = 0; i < T.length; ++i) {
        var r = data.plot.ratio[i][k], yy = plotY(r === null ? plotRatioMax : r);
        if (i) pctx.lineTo(plotX(T[i]), yy); else pctx.moveTo(plotX(T[i]), yy);
      }
      pctx.stroke();
    }
    // Legend: one entry per point.
    pctx.textAlign = "left";
    for (k = 0; k < P; ++k) {
      var ly = plotArea.y0 + 4 + 13 * k;
      if (ly > h - 8) break;
      pctx.fillStyle = pointColor(k); pctx.fillRect(plotArea.x1 + 10, ly - 4, 14, 3);
      pctx.fillStyle = "#333"; pctx.fillText(data.points[k].contact + "." + data.points[k].index, plotArea.x1 + 28, ly);
    }
    plotImage = pctx.getImageData(0, 0, plot.width, plot.height);
  }
  function drawPlotCursor(t) {
    if (!plotImage) drawPlotBase();
    pctx.putImageData(plotImage, 0, 0);
    var x = plotX(t);
    pctx.strokeStyle = "#1a56db"; pctx.lineWidth = 2;
    pctx.beginPath(); pctx.moveTo(x, plotArea.y0); pctx.lineTo(x, plotArea.y1); pctx.stroke();
  }

  // ---------- text panels ----------
  function fmt(x, d) { return x === null || x === undefined ? "n/a" : Number(x).toFixed(d); }
  document.getElementById("title").textContent =
    data.scenario + " \u2014 " + data.robot + " (" + fmt(data.mass_kg, 1) + " kg), " + fmt(data.duration_s, 2) + " s";
  (function summary() {
    var dc = data.dense_check || {}, solved = /^solved/.test(data.status);
    var el = document.getElementById("summary");
    var badge = document.createElement("span");
    badge.className = "badge " + (solved ? "ok" : "bad"); badge.textContent = data.status;
    el.appendChild(badge);
    el.appendChild(document.createTextNode("  " + data.formulation + " \u00b7 dense check: " +
      (dc.passed ? "passed" : "FAILED") + ", min cone margin " + fmt(dc.min_cone_margin, 4) + " N, max cone ratio " +
      fmt(dc.max_cone_ratio, 4) + ", max FED residual " + (dc.max_fed_residual === undefined ? "n/a" : Number(dc.max_fed_residual).toExponential(2)) +
      " (" + (dc.samples || 0) + " samples)" + (data.description ? " \u00b7 " + data.description : "")));
  })();
  document.getElementById("legend").innerHTML =
    "<div><span class=\"swatch\" style=\"background:#d35400\"></span>force, arrow " + (arrowScale > 0 ? (0.1 / arrowScale).toFixed(0) : "n/a") + " N per 10 cm</div>" +
    "<div><span class=\"bar\"></span> cone ratio 0 \u2192 1</div>" +
    "<div><span class=\"swatch\" style=\"background:#1e8e3e\"></span>CoM over the support polygon</div>" +
    (data.mesh_links.length ? "<div>mesh visuals not drawn: " + data.mesh_links.length + " links</div>" : "");

  function overlayText(s) {
    var worst = -1, worstRatio = -1;
    for (var k = 0; k < P; ++k) {
      var r = s.cone_ratio[k] === null ? Infinity : s.cone_ratio[k];
      if (r > worstRatio) { worstRatio = r; worst = k; }
    }
    var minMargin = Infinity;
    s.cone_margin.forEach(function (m) { if (m !== null) minMargin = Math.min(minMargin, m); });
    var d = s.com_distance;
    return "t = " + s.t.toFixed(3) + " s\n" +
      "CoM " + (d === null ? "n/a" : d > 0 ? "inside the support polygon by " + (100 * d).toFixed(1) + " cm"
        : "OUTSIDE the support polygon by " + (-100 * d).toFixed(1) + " cm") + "\n" +
      (worst >= 0 ? "max cone ratio " + (isFinite(worstRatio) ? worstRatio.toFixed(3) : "inf") + " (" +
        data.points[worst].contact + "." + data.points[worst].index + "), min margin " + minMargin.toFixed(2) + " N" : "");
  }

  // ---------- time, playback, input ----------
  var slider = document.getElementById("slider"), playButton = document.getElementById("play");
  var clock = document.getElementById("clock"), overlay = document.getElementById("overlay");
  slider.min = String(t0); slider.max = String(t1); slider.step = "any";
  var state = { t: t0, playing: false, speed: 1, last: null };

  function render() {
    var s = frameAt(state.t);
    drawScene(s);
    drawPlotCursor(state.t);
    overlay.textContent = overlayText(s);
    clock.textContent = "t = " + state.t.toFixed(3) + " / " + t1.toFixed(3) + " s";
    slider.value = String(state.t);
    document.body.setAttribute("data-time", state.t.toFixed(6));
    document.body.setAttribute("data-frame", String(s.nearest));
  }
  function setTime(t) { state.t = Math.min(t1, Math.max(t0, t)); render(); }
  function tick(now) {
    if (!state.playing) return;
    if (state.last !== null) {
      var t = state.t + (now - state.last) / 1000 * state.speed;
      if (t > t1) t = t0 + (t - t1) % Math.max(1e-9, t1 - t0);  // loop
      state.t = t;
      render();
    }
    state.last = now;
    requestAnimationFrame(tick);
  }
  function setPlaying(on) {
    state.playing = on && t1 > t0;
    state.last = null;
    playButton.innerHTML = state.playing ? "&#10074;&#10074;" : "&#9654;";
    document.body.setAttribute("data-playing", state.playing ? "1" : "0");
    if (state.playing) requestAnimationFrame(tick);
  }
  playButton.addEventListener("click", function () { setPlaying(!state.playing); });
  slider.addEventListener("input", function () { setPlaying(false); setTime(parseFloat(slider.value)); });
  document.getElementById("speed").addEventListener("change", function (e) { state.speed = parseFloat(e.target.value); });
  [["show-robot", "robot"], ["show-forces", "forces"], ["show-cones", "cones"], ["show-support", "support"]].forEach(function (pair) {
    document.getElementById(pair[0]).addEventListener("change", function (e) { show[pair[1]] = e.target.checked; render(); });
  });
  document.addEventListener("keydown", function (e) {
    if (e.target && e.target.tagName === "INPUT" && e.target.type !== "checkbox") return;
    var dt = (t1 - t0) / Math.max(1, F - 1);
    if (e.key === " ") { setPlaying(!state.playing); e.preventDefault(); }
    else if (e.key === "ArrowRight") { setPlaying(false); setTime(state.t + dt); }
    else if (e.key === "ArrowLeft") { setPlaying(false); setTime(state.t - dt); }
  });
  var drag = null;
  canvas.addEventListener("mousedown", function (e) { drag = { x: e.clientX, y: e.clientY, az: camera.azimuth, el: camera.elevation }; });
  window.addEventListener("mouseup", function () { drag = null; });
  window.addEventListener("mousemove", function (e) {
    if (!drag) return;
    camera.azimuth = drag.az - (e.clientX - drag.x) * 0.008;
    camera.elevation = Math.max(2 * Math.PI / 180, Math.min(85 * Math.PI / 180, drag.el + (e.clientY - drag.y) * 0.008));
    if (!state.playing) render();
  });
  canvas.addEventListener("wheel", function (e) {
    camera.distance *= Math.exp(0.0015 * e.deltaY);
    e.preventDefault();
    if (!state.playing) render();
  }, { passive: false });
  canvas.addEventListener("dblclick", function () { resetCamera(); if (!state.playing) render(); });
  function seekFromPlot(e) {
    var rect = plot.getBoundingClientRect(), x = e.clientX - rect.left;
    setPlaying(false);
    setTime(t0 + (x - plotArea.x0) / (plotArea.x1 - plotArea.x0) * (t1 - t0));
  }
  plot.addEventListener("mousedown", function (e) { seekFromPlot(e); plot.dragging = true; });
  window.addEventListener("mouseup", function () { plot.dragging = false; });
  plot.addEventListener("mousemove", function (e) { if (plot.dragging) seekFromPlot(e); });
  window.addEventListener("resize", function () { plotImage = null; render(); });

  // URL hash: #t=1.25 opens paused at that time (used by the browser test); otherwise it plays.
  var hashTime = /(?:^#|&)t=([0-9.eE+-]+)/.exec(window.location.hash);
  if (hashTime) setTime(parseFloat(hashTime[1])); else setTime(t0);
  setPlaying(!hashTime);
  document.body.setAttribute("data-ready", "1");
})();
