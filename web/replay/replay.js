// cmasim replay page: plays a recorded run (embedded by `cmasim view`) with three.js.
// World frame W: z up, metres. Data: Float32 arrays in base64, one row per frame.
"use strict";
(function () {
  const data = JSON.parse(document.getElementById("cmasim-data").textContent);
  const b64 = (s, Type) => {
    const bin = atob(s);
    const bytes = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
    return new Type(bytes.buffer);
  };
  const times = b64(data.times, Float32Array);
  const nf = times.length, nd = data.drones.length, no = data.obstacles.length;
  const dPos = b64(data.drone_pos, Float32Array), dQuat = b64(data.drone_quat, Float32Array);
  const oPos = b64(data.obstacle_pos, Float32Array), oQuat = b64(data.obstacle_quat, Float32Array);
  const events = b64(data.events, Float32Array);
  const t0 = nf ? times[0] : 0, t1 = nf ? times[nf - 1] : 0;

  // --- scene -------------------------------------------------------------------------------
  const view = document.getElementById("view");
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(1);
  view.appendChild(renderer.domElement);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xf4f4f2);
  const [ax, ay, az] = data.arena;
  // The arena may be up to 1e6 m a side (cmasim view checks it): the camera's depth range and
  // the zoom follow its size.
  const arenaDiagonal = Math.hypot(ax, ay, az);
  const far = Math.max(1000, 4 * arenaDiagonal);
  const camera = new THREE.PerspectiveCamera(50, 1, Math.max(0.05, far / 1e6), far);
  camera.up.set(0, 0, 1);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x777777, 2.2));
  const sun = new THREE.DirectionalLight(0xffffff, 1.6);
  sun.position.set(0.3, -0.5, 1);
  scene.add(sun);

  const floor = new THREE.Mesh(new THREE.PlaneGeometry(ax, ay),
    new THREE.MeshLambertMaterial({ color: 0xdcdcd6 }));
  floor.position.set(ax / 2, ay / 2, 0);
  scene.add(floor);
  // A grid on the floor, exactly the arena's extent: 1 m, or 10 m, 100 m, ... so that it has at
  // most 200 lines a side.
  let gridStep = 1;
  while (Math.max(ax, ay) / gridStep > 200) gridStep *= 10;
  const gridPoints = [];
  for (let i = 0; i * gridStep <= ax + 1e-9; i++) gridPoints.push(i * gridStep, 0, 0.002, i * gridStep, ay, 0.002);
  for (let i = 0; i * gridStep <= ay + 1e-9; i++) gridPoints.push(0, i * gridStep, 0.002, ax, i * gridStep, 0.002);
  const gridGeometry = new THREE.BufferGeometry();
  gridGeometry.setAttribute("position", new THREE.Float32BufferAttribute(gridPoints, 3));
  scene.add(new THREE.LineSegments(gridGeometry, new THREE.LineBasicMaterial({ color: 0xbdbdb5 })));
  const box = new THREE.LineSegments(new THREE.EdgesGeometry(new THREE.BoxGeometry(ax, ay, az)),
    new THREE.LineBasicMaterial({ color: 0x55575c }));
  box.position.set(ax / 2, ay / 2, az / 2);
  scene.add(box);

  const meshGeometry = (m) => {
    const g = new THREE.BufferGeometry();
    g.setAttribute("position", new THREE.BufferAttribute(b64(m.vertices, Float32Array), 3));
    g.setIndex(new THREE.BufferAttribute(b64(m.triangles, Uint32Array), 1));
    g.computeVertexNormals();
    return g;
  };
  const meshes = (data.meshes || []).map(meshGeometry);
  const obstacleMaterial = new THREE.MeshLambertMaterial({ color: 0x9ea3ad });
  const staticMaterial = new THREE.MeshLambertMaterial({ color: 0x7d818a });
  const obstacles = data.obstacles.map((o) => {
    let g;
    if (o.shape === "sphere") g = new THREE.SphereGeometry(o.radius, 32, 16);
    else if (o.shape === "cylinder") {
      g = new THREE.CylinderGeometry(o.radius, o.radius, o.height, 32);
      g.rotateX(Math.PI / 2);  // three's cylinders stand along y; ours along z_O
    } else if (o.shape === "mesh" && meshes[o.mesh]) g = meshes[o.mesh];
    else g = new THREE.BoxGeometry(o.size[0], o.size[1], o.size[2]);
    const m = new THREE.Mesh(g, o.static ? staticMaterial : obstacleMaterial);
    scene.add(m);
    return m;
  });

  // Drones: unlit spheres in their community's colour (exact colour on screen: the browser
  // test finds them by it), at least a few pixels wide.
  // The palette is sRGB, as on the paths plot: converted once into three's working space, so the
  // screen shows the palette's exact values.
  const colorOf = (c) => new THREE.Color().setRGB(...data.communities[c].color, THREE.SRGBColorSpace);
  const droneColor = data.drones.map((d) => colorOf(d.community));
  const drones = data.drones.map((d, i) => {
    const r = Math.max(d.radius, 0.12);
    const m = new THREE.Mesh(new THREE.SphereGeometry(r, 20, 12),
      new THREE.MeshBasicMaterial({ color: droneColor[i] }));
    scene.add(m);
    return m;
  });
  // Trails: the last trailSeconds of each path.
  const trailSeconds = 8;
  const frameDt = nf > 1 ? (t1 - t0) / (nf - 1) : 1;
  const trailFrames = Math.max(2, Math.min(nf, Math.round(trailSeconds / frameDt)));
  const trails = data.drones.map((d, i) => {
    const g = new THREE.BufferGeometry();
    g.setAttribute("position", new THREE.BufferAttribute(new Float32Array(trailFrames * 3), 3));
    const line = new THREE.Line(g, new THREE.LineBasicMaterial({ color: droneColor[i], transparent: true, opacity: 0.7 }));
    line.frustumCulled = false;
    scene.add(line);
    return line;
  });

  // --- time --------------------------------------------------------------------------------
  let t = t0, playing = true, speed = 1;
  const frameIndex = (time) => {  // last frame with times[k] <= time
    let lo = 0, hi = nf - 1;
    if (time <= times[0]) return 0;
    while (lo < hi) {
      const mid = (lo + hi + 1) >> 1;
      if (times[mid] <= time + 1e-6) lo = mid; else hi = mid - 1;
    }
    return lo;
  };
  const q = new THREE.Quaternion(), qb = new THREE.Quaternion();
  function pose(pos, quat, n, i, time, obj) {
    const k = frameIndex(time), k1 = Math.min(k + 1, nf - 1);
    const span = times[k1] - times[k];
    const a = span > 0 ? Math.min(1, Math.max(0, (time - times[k]) / span)) : 0;
    const p = (k * n + i) * 3, p1 = (k1 * n + i) * 3;
    obj.position.set(pos[p] + a * (pos[p1] - pos[p]), pos[p + 1] + a * (pos[p1 + 1] - pos[p + 1]),
      pos[p + 2] + a * (pos[p1 + 2] - pos[p + 2]));
    const r = (k * n + i) * 4, r1 = (k1 * n + i) * 4;
    q.set(quat[r], quat[r + 1], quat[r + 2], quat[r + 3]);
    qb.set(quat[r1], quat[r1 + 1], quat[r1 + 2], quat[r1 + 3]);
    obj.quaternion.copy(q).slerp(qb, a);
  }
  function update() {
    for (let i = 0; i < nd; i++) pose(dPos, dQuat, nd, i, t, drones[i]);
    for (let i = 0; i < no; i++) pose(oPos, oQuat, no, i, t, obstacles[i]);
    const k = frameIndex(t), first = Math.max(0, k - trailFrames + 1);
    for (let i = 0; i < nd; i++) {
      const attr = trails[i].geometry.attributes.position;
      let n = 0;
      for (let f = first; f <= k; f++, n++) {
        const p = (f * nd + i) * 3;
        attr.array[n * 3] = dPos[p]; attr.array[n * 3 + 1] = dPos[p + 1]; attr.array[n * 3 + 2] = dPos[p + 2];
      }
      attr.needsUpdate = true;
      trails[i].geometry.setDrawRange(0, n);
      trails[i].visible = trailsBox.checked && n > 1;
    }
    clock.textContent = `t = ${t.toFixed(2)} s / ${t1.toFixed(2)} s` + (playing ? "" : "  (paused)");
    scrub.value = String(Math.round(1000 * (t1 > t0 ? (t - t0) / (t1 - t0) : 0)));
  }

  // --- cameras -----------------------------------------------------------------------------
  const orbit = { target: new THREE.Vector3(ax / 2, ay / 2, az * 0.3), dist: 1.25 * arenaDiagonal, az: -Math.PI / 2 + 0.5, el: 0.75 };
  const cameraSelect = document.getElementById("camera");
  cameraSelect.add(new Option("orbit", "orbit"));
  data.drones.forEach((d, i) => cameraSelect.add(new Option(`follow drone ${i} (${data.communities[d.community].name})`, String(i))));
  function placeCamera() {
    const mode = cameraSelect.value;
    if (mode === "orbit") {
      const c = Math.cos(orbit.el);
      camera.position.set(orbit.target.x + orbit.dist * c * Math.cos(orbit.az),
        orbit.target.y + orbit.dist * c * Math.sin(orbit.az), orbit.target.z + orbit.dist * Math.sin(orbit.el));
      camera.lookAt(orbit.target);
    } else {
      // Behind and above the drone, along its direction of travel (or the orbit direction).
      const i = Number(mode), d = drones[i].position;
      const k = frameIndex(t), kb = Math.max(0, k - Math.round(1 / frameDt));
      const back = new THREE.Vector3(dPos[(kb * nd + i) * 3] - d.x, dPos[(kb * nd + i) * 3 + 1] - d.y, 0);
      if (back.length() < 0.05) back.set(-Math.cos(orbit.az), -Math.sin(orbit.az), 0);
      back.normalize().multiplyScalar(3);
      camera.position.set(d.x + back.x, d.y + back.y, d.z + 1.5);
      camera.lookAt(d);
    }
    camera.updateMatrixWorld();
  }
  let drag = null;
  renderer.domElement.addEventListener("pointerdown", (e) => { drag = { x: e.clientX, y: e.clientY }; });
  window.addEventListener("pointerup", () => { drag = null; });
  window.addEventListener("pointermove", (e) => {
    if (!drag || cameraSelect.value !== "orbit") return;
    orbit.az -= 0.006 * (e.clientX - drag.x);
    orbit.el = Math.min(1.55, Math.max(-0.2, orbit.el + 0.006 * (e.clientY - drag.y)));
    drag = { x: e.clientX, y: e.clientY };
  });
  renderer.domElement.addEventListener("wheel", (e) => {
    e.preventDefault();
    orbit.dist = Math.min(Math.max(500, 2 * arenaDiagonal), Math.max(1, orbit.dist * Math.exp(0.001 * e.deltaY)));
  }, { passive: false });

  // --- controls ----------------------------------------------------------------------------
  const clock = document.getElementById("clock");
  const scrub = document.getElementById("scrub");
  const playButton = document.getElementById("play");
  const trailsBox = document.getElementById("trails");
  const setPlaying = (p) => { playing = p; playButton.innerHTML = p ? "&#10074;&#10074;" : "&#9654;"; };
  playButton.addEventListener("click", () => { if (t >= t1) t = t0; setPlaying(!playing); });
  window.addEventListener("keydown", (e) => { if (e.code === "Space") { e.preventDefault(); playButton.click(); } });
  scrub.addEventListener("input", () => { t = t0 + (t1 - t0) * Number(scrub.value) / 1000; });
  document.getElementById("speed").addEventListener("change", (e) => { speed = Number(e.target.value); });
  document.getElementById("title").textContent =
    `${data.world}  \u00b7  seed ${data.seed}  \u00b7  ${data.planners.join(", ")}`;
  // Drone contacts by kind (each one is a crash, the arena's walls, floor and ceiling included),
  // apart from the obstacles' own, which are elastic and harmless.
  const byKind = [0, 0, 0, 0, 0];
  for (let e = 1; e < events.length; e += 4) byKind[events[e]] += 1;
  document.getElementById("status").textContent =
    `${nd} drones, ${no} obstacles, ${data.outcome}\n` +
    `drone contacts: ${byKind[0]} drone\u2013obstacle, ${byKind[1]} drone\u2013drone, ` +
    `${byKind[2]} drone\u2013arena; ${byKind[3] + byKind[4]} obstacle contacts` +
    // The page's frames are a sample of the recorded ones: say so when some were left out.
    (nf < data.recorded_frames
      ? `\n${nf} of ${data.recorded_frames} recorded frames shown (at most ${data.rate} per second` +
        (data.stride > 1 ? `, at most 1 in ${data.stride} recorded, to fit the page` : "") + "); every contact shown"
      : "");
  const legend = document.getElementById("legend");
  data.communities.forEach((c) => {
    const row = document.createElement("div");
    const sw = document.createElement("span");
    sw.className = "swatch";
    sw.style.background = `rgb(${c.color.map((v) => Math.round(255 * v)).join(",")})`;
    row.append(sw, document.createTextNode(c.name));
    legend.append(row);
  });
  const kindColors = ["#d62728", "#ff7f0e", "#9467bd", "#8c8c8c", "#c7c7c7"];
  function drawMarks() {
    const c = document.getElementById("marks");
    c.width = c.clientWidth;
    c.height = c.clientHeight;
    const g = c.getContext("2d");
    g.clearRect(0, 0, c.width, c.height);
    // Obstacle contacts first (faint), drone contacts over them.
    for (const pass of [1, 0]) {
      for (let e = 0; e < events.length; e += 4) {
        const kind = events[e + 1];
        if ((kind >= 3) !== (pass === 1)) continue;
        const x = Math.round(8 + (c.width - 16) * (t1 > t0 ? (events[e] - t0) / (t1 - t0) : 0));
        g.fillStyle = kindColors[kind] || "#000";
        g.fillRect(x, kind >= 3 ? 6 : 0, 2, kind >= 3 ? 6 : 12);
      }
    }
  }

  function resize() {
    const w = view.clientWidth, h = view.clientHeight;
    renderer.setSize(w, h, true);
    camera.aspect = w / Math.max(1, h);
    camera.updateProjectionMatrix();
    drawMarks();
  }
  window.addEventListener("resize", resize);
  resize();

  function draw() {
    update();
    placeCamera();
    renderer.render(scene, camera);
  }
  let last = performance.now();
  function frame(now) {
    const dt = Math.min(0.25, (now - last) / 1000);
    last = now;
    if (playing) {
      t += dt * speed;
      if (t >= t1) { t = t1; setPlaying(false); }
    }
    draw();
    requestAnimationFrame(frame);
  }
  setPlaying(!/[?&#]paused/.test(location.href));
  requestAnimationFrame(frame);

  // For tests and scripting: seek, pause, and the camera that drew the last frame.
  window.cmasimReplay = {
    ready: true,
    frames: nf,
    duration: t1,
    seek(time) { t = Math.min(t1, Math.max(t0, time)); draw(); return t; },
    pause() { setPlaying(false); draw(); },
    setCamera(mode) { cameraSelect.value = String(mode); draw(); },
    camera() {
      return { view: camera.matrixWorldInverse.elements.slice(), projection: camera.projectionMatrix.elements.slice(),
        width: renderer.domElement.width, height: renderer.domElement.height,
        left: renderer.domElement.getBoundingClientRect().left, top: renderer.domElement.getBoundingClientRect().top };
    },
    time() { return t; },
  };
})();
