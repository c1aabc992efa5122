// gnathos interactive 3D view (uses window.GNATHOS3D: three.js, GLTFLoader, OrbitControls and
// <model-viewer> from assets/vendor/gnathos-3d.min.js).
//
// Each <div class="gnathos-view" id=ID> has two data blocks: ID-config (JSON) and ID-glb
// (base64 GLB, metres, Y up, as written by gnathos-io). Parts are the GLB's root nodes; their
// extras.gnathos say which is the colour-mapped one and carry landmarks (child nodes with
// spheres, labelled here) and geodesic paths (LINE_STRIP children, drawn here as tubes).
//
// Colour: the renderer writes sRGB with no tone mapping, and the distance map is unlit, so a
// vertex's pixel is its COLOR_0 (linear) encoded back to sRGB: the colour bar's own colour.
//
// For automated checks every view is in window.gnathosViews[ID] with ready(), orbit(),
// pixelSamples(n); the root element gets data-ready="1" (or data-error) when loaded.
(function () {
  "use strict";
  var G = window.GNATHOS3D;
  var THREE = G && G.THREE;
  window.gnathosViews = window.gnathosViews || {};

  function bytesOfBase64(text) {
    var bin = atob(text.replace(/\s+/g, ""));
    var out = new Uint8Array(bin.length);
    for (var i = 0; i < bin.length; i++) out[i] = bin.charCodeAt(i);
    return out;
  }

  function el(tag, attrs, text) {
    var e = document.createElement(tag);
    for (var k in attrs || {}) e.setAttribute(k, attrs[k]);
    if (text !== undefined) e.textContent = text;
    return e;
  }

  function View(root) {
    this.root = root;
    this.id = root.id;
    this.config = JSON.parse(document.getElementById(this.id + "-config").textContent);
    this.glb = bytesOfBase64(document.getElementById(this.id + "-glb").textContent);
    this.canvas = root.querySelector("canvas.gv-canvas");
    this.labelLayer = root.querySelector(".gv-labels");
    this.readout = root.querySelector(".gv-readout");
    this.parts = {}; // original node name -> Object3D
    this.landmarks = []; // {object, label}
    this.mapMesh = null;
    this.loaded = false;
    var self = this;

    var renderer = new THREE.WebGLRenderer({
      canvas: this.canvas,
      antialias: true,
      preserveDrawingBuffer: true,
    });
    renderer.outputColorSpace = THREE.SRGBColorSpace;
    renderer.toneMapping = THREE.NoToneMapping;
    renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
    this.renderer = renderer;
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0xffffff);
    this.camera = new THREE.PerspectiveCamera(30, 1, 0.0005, 50);
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x55585c, 1.6));
    var key = new THREE.DirectionalLight(0xffffff, 1.8);
    key.position.set(0.4, 0.8, 1.0);
    this.camera.add(key);
    this.scene.add(this.camera);
    this.controls = new G.OrbitControls(this.camera, this.canvas);
    this.controls.addEventListener("change", function () { self.render(); });
    this.controls.addEventListener("end", function () { self.updateOcclusion(); self.render(); });
    this.raycaster = new THREE.Raycaster();

    this.buildToolbar();
    this.resize();
    if (window.ResizeObserver) {
      new ResizeObserver(function () { self.resize(); self.render(); }).observe(this.canvas.parentElement);
    }
    this.canvas.addEventListener("pointermove", function (e) { self.hover(e); });
    this.canvas.addEventListener("pointerleave", function () { self.readout.textContent = ""; });

    var buf = this.glb.buffer.slice(this.glb.byteOffset, this.glb.byteOffset + this.glb.byteLength);
    new G.GLTFLoader().parse(buf, "", function (gltf) {
      try { self.onLoad(gltf); } catch (e) { self.fail(e); }
    }, function (e) { self.fail(e); });
  }

  View.prototype.fail = function (e) {
    this.root.setAttribute("data-error", String(e && e.message || e));
    var msg = this.root.querySelector(".gv-message");
    if (msg) msg.textContent = "The 3D view could not be shown: " + (e && e.message || e);
    console.error("gnathos view " + this.id + ": ", e);
  };

  View.prototype.buildToolbar = function () {
    var self = this;
    var bar = this.root.querySelector(".gv-toolbar");
    (this.config.presets || []).forEach(function (p, i) {
      var b = el("button", { type: "button", "data-preset": String(i) }, p.label);
      b.addEventListener("click", function () { self.applyPreset(i); });
      bar.appendChild(b);
    });
    this.layerBoxes = {};
    (this.config.layers || []).forEach(function (l) {
      var lab = el("label");
      var box = el("input", { type: "checkbox", "data-node": l.node });
      box.checked = !!l.visible;
      box.addEventListener("change", function () { self.setVisible(l.node, box.checked); self.render(); });
      lab.appendChild(box);
      lab.appendChild(document.createTextNode(" " + l.label));
      bar.appendChild(lab);
      self.layerBoxes[l.node] = box;
    });
    var lab = el("label");
    this.labelBox = el("input", { type: "checkbox" });
    this.labelBox.checked = this.config.labels !== false;
    this.labelBox.addEventListener("change", function () { self.render(); });
    lab.appendChild(this.labelBox);
    lab.appendChild(document.createTextNode(" landmark labels"));
    bar.appendChild(lab);
    var reset = el("button", { type: "button" }, "Front view");
    reset.addEventListener("click", function () { self.frame(); self.render(); });
    bar.appendChild(reset);
    var blob = new Blob([this.glb], { type: "model/gltf-binary" });
    this.glbUrl = URL.createObjectURL(blob);
    var dl = el("a", { href: this.glbUrl, download: this.config.download_name || "view.glb" }, "GLB (metres)");
    bar.appendChild(dl);
    if (this.config.ar !== false) this.offerAr(bar);
  };

  // AR through <model-viewer ar> with the same metre-scaled GLB (true size: ar-scale fixed).
  // Offered only where the device can do it (WebXR immersive-ar, or iOS Quick Look).
  View.prototype.offerAr = function (bar) {
    var self = this;
    var quickLook = document.createElement("a").relList.supports("ar");
    var check = navigator.xr && navigator.xr.isSessionSupported
      ? navigator.xr.isSessionSupported("immersive-ar").catch(function () { return false; })
      : Promise.resolve(false);
    check.then(function (xr) {
      if (!xr && !quickLook) return;
      var b = el("button", { type: "button", class: "gv-ar" }, "View in AR (true size)");
      b.addEventListener("click", function () { self.startAr(); });
      bar.appendChild(b);
    });
  };

  View.prototype.startAr = function () {
    var self = this;
    G.loadModelViewer().then(function () {
      var mv = self.modelViewer;
      if (!mv) {
        mv = document.createElement("model-viewer");
        mv.setAttribute("ar", "");
        mv.setAttribute("ar-modes", "webxr quick-look");
        mv.setAttribute("ar-scale", "fixed");
        mv.setAttribute("camera-controls", "");
        mv.setAttribute("alt", self.config.title || "gnathos model");
        mv.className = "gv-model-viewer";
        self.root.appendChild(mv);
        self.modelViewer = mv;
      }
      var go = function () { if (mv.canActivateAR) mv.activateAR(); };
      mv.addEventListener("load", go, { once: true });
      if (mv.getAttribute("src") !== self.glbUrl) mv.setAttribute("src", self.glbUrl);
      else go();
    }).catch(function (e) { self.fail(e); });
  };

  View.prototype.onLoad = function (gltf) {
    var self = this;
    this.model = gltf.scene;
    this.scene.add(this.model);
    var cb = this.config.color_bar;
    this.model.children.forEach(function (n) {
      var name = (n.userData && n.userData.name) || n.name;
      self.parts[name] = n;
    });
    var paths = [];
    this.model.traverse(function (o) {
      var g = o.userData && o.userData.gnathos;
      if (!g) return;
      if (g.role === "landmark") {
        var label = el("span", { class: "gv-label" }, g.id);
        self.labelLayer.appendChild(label);
        self.landmarks.push({ object: o, label: label, hidden: false });
      } else if (g.role === "path" && o.isLine) {
        paths.push(o);
      }
      if (o.isMesh && cb && ((o.userData && o.userData.name) || o.name) === cb.node) {
        self.mapMesh = o;
      }
    });
    // Paths as tubes (WebGL lines are one pixel wide), radius 0.3 mm in the part's units.
    paths.forEach(function (line) {
      var pos = line.geometry.attributes.position;
      var pts = [];
      for (var i = 0; i < pos.count; i++) pts.push(new THREE.Vector3().fromBufferAttribute(pos, i));
      var curve = new THREE.CurvePath();
      for (var k = 1; k < pts.length; k++) {
        if (pts[k].distanceToSquared(pts[k - 1]) > 0) curve.add(new THREE.LineCurve3(pts[k - 1], pts[k]));
      }
      if (curve.curves.length === 0) return;
      var s = new THREE.Vector3();
      line.getWorldScale(s);
      var radius = 0.0003 / (s.x || 1);
      var tube = new THREE.Mesh(
        new THREE.TubeGeometry(curve, Math.max(8, 2 * curve.curves.length), radius, 6, false),
        new THREE.MeshBasicMaterial({ color: line.material.color })
      );
      tube.name = line.name + " tube";
      line.add(tube);
    });
    this.superMaterial = new THREE.MeshStandardMaterial({
      color: 0xe8892b, roughness: 0.7, metalness: 0, transparent: true, opacity: 0.85,
      side: THREE.DoubleSide,
    });
    if (this.mapMesh) this.mapMaterial = this.mapMesh.material;
    (this.config.layers || []).forEach(function (l) { self.setVisible(l.node, !!l.visible); });
    if ((this.config.presets || []).length) this.applyPreset(0);
    this.frame();
    this.loaded = true;
    this.updateOcclusion();
    this.render();
    this.root.setAttribute("data-ready", "1");
  };

  View.prototype.setVisible = function (node, on) {
    var p = this.parts[node];
    if (p) p.visible = on;
    if (this.layerBoxes[node]) this.layerBoxes[node].checked = on;
  };

  // A preset shows some parts; `source_over` draws the colour-mapped part in one translucent
  // colour over the target (the paper's Figure 8 superimposition).
  View.prototype.applyPreset = function (i) {
    var self = this;
    var p = this.config.presets[i];
    Object.keys(this.parts).forEach(function (n) { self.setVisible(n, p.visible.indexOf(n) >= 0); });
    if (this.mapMesh) this.mapMesh.material = p.source_over ? this.superMaterial : this.mapMaterial;
    // The colour bar explains the map only while the map is drawn.
    var bar = this.root.querySelector("img.gv-colorbar");
    if (bar) bar.style.visibility = p.source_over ? "hidden" : "";
    var buttons = this.root.querySelectorAll("button[data-preset]");
    for (var k = 0; k < buttons.length; k++) buttons[k].classList.toggle("on", String(i) === buttons[k].getAttribute("data-preset"));
    this.activePreset = i;
    this.updateOcclusion();
    this.render();
  };

  // Frontal view: glTF's +Z is anterior, +Y superior; the camera looks at the chin.
  View.prototype.frame = function () {
    var box = new THREE.Box3();
    var self = this;
    Object.keys(this.parts).forEach(function (n) {
      if (self.parts[n].visible) box.expandByObject(self.parts[n]);
    });
    if (box.isEmpty()) box.setFromObject(this.model);
    var c = box.getCenter(new THREE.Vector3());
    var r = box.getBoundingSphere(new THREE.Sphere()).radius || 0.1;
    var d = r / Math.sin((this.camera.fov * Math.PI) / 360) * 1.05;
    this.camera.near = d / 100;
    this.camera.far = d * 10;
    this.camera.position.set(c.x, c.y, c.z + d);
    this.camera.up.set(0, 1, 0);
    this.camera.updateProjectionMatrix();
    this.controls.target.copy(c);
    this.controls.update();
  };

  View.prototype.resize = function () {
    var w = this.canvas.clientWidth || 640;
    var h = this.canvas.clientHeight || 480;
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
  };

  View.prototype.visibleMeshes = function () {
    var out = [];
    this.model.traverseVisible(function (o) {
      var g = o.userData && o.userData.gnathos;
      if (o.isMesh && !(g && g.role === "landmark")) out.push(o);
    });
    return out;
  };

  // Hides labels of landmarks that the surface hides (checked when the camera stops).
  View.prototype.updateOcclusion = function () {
    if (!this.loaded && !this.model) return;
    var meshes = this.visibleMeshes();
    var cam = this.camera.position;
    var self = this;
    this.landmarks.forEach(function (l) {
      var p = l.object.getWorldPosition(new THREE.Vector3());
      var dir = p.clone().sub(cam);
      var dist = dir.length();
      self.raycaster.set(cam, dir.normalize());
      self.raycaster.far = dist;
      var hits = self.raycaster.intersectObjects(meshes, false);
      var s = l.object.userData.gnathos.radius || 0;
      var scale = new THREE.Vector3();
      l.object.getWorldScale(scale);
      l.hidden = hits.length > 0 && hits[0].distance < dist - 3 * s * scale.x - 1e-4;
    });
    this.raycaster.far = Infinity;
  };

  View.prototype.render = function () {
    if (!this.model) { this.renderer.render(this.scene, this.camera); return; }
    this.renderer.render(this.scene, this.camera);
    var show = this.labelBox.checked;
    var w = this.canvas.clientWidth, h = this.canvas.clientHeight;
    var v = new THREE.Vector3();
    this.landmarks.forEach(function (l) {
      var visible = show && !l.hidden;
      for (var o = l.object; o && visible; o = o.parent) visible = o.visible;
      if (visible) {
        l.object.getWorldPosition(v).project(this.camera);
        visible = v.z < 1 && Math.abs(v.x) <= 1 && Math.abs(v.y) <= 1;
      }
      l.label.style.display = visible ? "" : "none";
      if (visible) {
        l.label.style.left = ((v.x + 1) / 2 * w).toFixed(1) + "px";
        l.label.style.top = ((1 - v.y) / 2 * h).toFixed(1) + "px";
      }
    }, this);
  };

  // The colour-mapped part's scalar (e.g. distance) under the pointer.
  View.prototype.valueAt = function (clientX, clientY) {
    var cb = this.config.color_bar;
    if (!this.mapMesh || !cb || !this.mapMesh.visible) return null;
    var r = this.canvas.getBoundingClientRect();
    var ndc = new THREE.Vector2(((clientX - r.left) / r.width) * 2 - 1, -((clientY - r.top) / r.height) * 2 + 1);
    this.raycaster.setFromCamera(ndc, this.camera);
    var hits = this.raycaster.intersectObjects(this.visibleMeshes(), false);
    if (!hits.length || hits[0].object !== this.mapMesh) return null;
    var attr = this.mapMesh.geometry.attributes["_" + cb.scalar];
    if (!attr) return null;
    var f = hits[0].face, b = hits[0].barycoord;
    if (!b) return attr.getX(f.a);
    return b.x * attr.getX(f.a) + b.y * attr.getX(f.b) + b.z * attr.getX(f.c);
  };

  View.prototype.hover = function (e) {
    var val = this.valueAt(e.clientX, e.clientY);
    var cb = this.config.color_bar;
    this.readout.textContent = val === null || !cb ? "" : cb.title + ": " + val.toFixed(3) + " " + cb.unit;
  };

  // ---- For automated checks ------------------------------------------------------------
  View.prototype.ready = function () { return this.loaded; };

  /** Turns the camera about the target by azimuth/polar angles (radians). */
  View.prototype.orbit = function (azimuth, polar) {
    var off = this.camera.position.clone().sub(this.controls.target);
    var sph = new THREE.Spherical().setFromVector3(off);
    sph.theta += azimuth;
    sph.phi = Math.min(Math.PI - 0.01, Math.max(0.01, sph.phi + (polar || 0)));
    off.setFromSpherical(sph);
    this.camera.position.copy(this.controls.target).add(off);
    this.camera.lookAt(this.controls.target);
    this.controls.update();
    this.updateOcclusion();
    this.render();
  };

  /**
   * Up to n vertices of the colour-mapped part that the camera sees unoccluded, spread over
   * the value range: their pixel (client coordinates) and value, and where that value sits on
   * the colour bar image (client coordinates).
   */
  View.prototype.pixelSamples = function (n) {
    var cb = this.config.color_bar;
    if (!this.mapMesh || !cb) return [];
    var attr = this.mapMesh.geometry.attributes["_" + cb.scalar];
    var pos = this.mapMesh.geometry.attributes.position;
    var r = this.canvas.getBoundingClientRect();
    // The bar picture's content box (its CSS border is outside the SVG's pixels).
    var imgEl = this.root.querySelector("img.gv-colorbar");
    var ib = imgEl.getBoundingClientRect();
    var img = { left: ib.left + imgEl.clientLeft, top: ib.top + imgEl.clientTop };
    var g = cb.geometry;
    var k = imgEl.clientWidth / cb.size[0];
    // Everything drawn can cover a vertex: landmark spheres and path tubes included.
    var meshes = [];
    this.model.traverseVisible(function (o) { if (o.isMesh) meshes.push(o); });
    var cam = this.camera.position;
    var cands = [];
    var self = this;
    // True when the pixel (client x, y) and its neighbours 3 px away show the map part first
    // (not an edge against the background, a landmark or a path).
    var interior = function (x, y) {
      for (var dx = -3; dx <= 3; dx += 3) {
        for (var dy = -3; dy <= 3; dy += 3) {
          var ndc = new THREE.Vector2(((x + dx - r.left) / r.width) * 2 - 1, -((y + dy - r.top) / r.height) * 2 + 1);
          self.raycaster.setFromCamera(ndc, self.camera);
          var h = self.raycaster.intersectObjects(meshes, false);
          if (!h.length || h[0].object !== self.mapMesh) return false;
        }
      }
      return true;
    };
    var p = new THREE.Vector3(), q = new THREE.Vector3();
    var step = Math.max(1, Math.floor(pos.count / 4000));
    for (var i = 0; i < pos.count; i += step) {
      p.fromBufferAttribute(pos, i);
      this.mapMesh.localToWorld(p);
      q.copy(p).project(this.camera);
      if (q.z >= 1 || Math.abs(q.x) > 0.9 || Math.abs(q.y) > 0.9) continue;
      cands.push({ i: i, v: attr.getX(i), x: r.left + (q.x + 1) / 2 * r.width, y: r.top + (1 - q.y) / 2 * r.height, world: p.clone() });
    }
    // Every vertex in world space, to measure how fast the map changes around a candidate.
    var world = new Float32Array(3 * pos.count);
    for (var w = 0; w < pos.count; w++) {
      p.fromBufferAttribute(pos, w);
      this.mapMesh.localToWorld(p);
      world[3 * w] = p.x; world[3 * w + 1] = p.y; world[3 * w + 2] = p.z;
    }
    var fov = this.camera.fov * Math.PI / 180;
    // Largest value difference between a candidate and the vertices within 6 pixels of it on
    // the surface (a world-space ball of that radius at the candidate's depth: the far side of
    // the bone is not in it). The pixel over a vertex is interpolated from the triangles around
    // it and antialiased, so it shows that vertex's colour only where the map is locally flat:
    // flat spots are sampled first, and the bar is read within the spread.
    var localRise = function (cd) {
      var px = 2 * cd.world.distanceTo(cam) * Math.tan(fov / 2) / r.height;
      var rad2 = (6 * px) * (6 * px), m = 0;
      for (var u = 0; u < pos.count; u++) {
        var dx = world[3 * u] - cd.world.x, dy = world[3 * u + 1] - cd.world.y, dz = world[3 * u + 2] - cd.world.z;
        if (dx * dx + dy * dy + dz * dz <= rad2) m = Math.max(m, Math.abs(attr.getX(u) - cd.v));
      }
      return m;
    };
    var lo = g.low, hi = g.high, out = [];
    for (var s = 0; s < n && cands.length; s++) {
      var want = lo + (hi - lo) * (n === 1 ? 0.5 : 0.15 + 0.7 * s / (n - 1));
      cands.sort(function (a, b) { return Math.abs(a.v - want) - Math.abs(b.v - want); });
      // Among the 400 vertices nearest in value, the flattest first (1 % of the bar's range, then
      // 2 %, 4 %, then any), each seen unoccluded and away from other parts.
      var near = cands.slice(0, Math.min(cands.length, 400));
      var span = hi > lo ? hi - lo : 1;
      near.forEach(function (cd) { if (cd.rise === undefined) cd.rise = localRise(cd); });
      var level = function (cd) {
        var r = cd.rise / span;
        return r <= 0.01 ? 0 : r <= 0.02 ? 1 : r <= 0.04 ? 2 : 3;
      };
      // Array.prototype.sort is stable: within a level, nearest in value first.
      var order = near.slice().sort(function (a, b) { return level(a) - level(b); });
      for (var c = 0; c < order.length; c++) {
        var cand = order[c];
        var dir = cand.world.clone().sub(cam);
        var dist = dir.length();
        self.raycaster.set(cam, dir.normalize());
        var hits = self.raycaster.intersectObjects(meshes, false);
        if (!hits.length || hits[0].object !== this.mapMesh || Math.abs(hits[0].distance - dist) > dist * 1e-4) continue;
        if (!interior(cand.x, cand.y)) continue;
        var barY = function (v) {
          var t = hi > lo ? (v - lo) / (hi - lo) : 0;
          t = Math.min(1, Math.max(0, t));
          return img.top + (g.bottom - t * (g.bottom - g.top)) * k;
        };
        // The pixel blends the values within 6 px of the vertex (at most `rise` away), so
        // the bar is read over [value - rise, value + rise] as well as at the value itself.
        out.push({
          vertex: cand.i, value: cand.v, rise: cand.rise, x: cand.x, y: cand.y,
          bar_x: img.left + (g.x + g.width / 2) * k,
          bar_y: barY(cand.v),
          bar_y_low: barY(cand.v - cand.rise),
          bar_y_high: barY(cand.v + cand.rise),
        });
        cands.splice(cands.indexOf(cand), 1);
        break;
      }
    }
    return out;
  };

  function mountAll() {
    if (!THREE) {
      console.error("gnathos view: the vendored three.js bundle did not load");
      return;
    }
    var roots = document.querySelectorAll(".gnathos-view");
    for (var i = 0; i < roots.length; i++) {
      if (window.gnathosViews[roots[i].id]) continue;
      try {
        window.gnathosViews[roots[i].id] = new View(roots[i]);
      } catch (e) {
        roots[i].setAttribute("data-error", String(e && e.message || e));
        console.error("gnathos view " + roots[i].id + ": ", e);
      }
    }
  }
  window.GnathosView = { mountAll: mountAll };
  if (document.readyState === "loading") document.addEventListener("DOMContentLoaded", mountAll);
  else mountAll();
})();
