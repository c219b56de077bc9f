// The replay page's script: decodes the embedded flights, builds one three.js scene for all of
// them, and plays them back. Its state is on window.__replay so a headless browser can check it.
(function () {
  'use strict';
  const R = (window.__replay = { ready: false, error: null });
  const $ = (id) => document.getElementById(id);

  function fail(e) {
    R.error = String((e && e.stack) || e);
    $('message').textContent = 'The replay could not start: ' + ((e && e.message) || e);
    console.error(e);
  }

  // three.js is an ES module; from file:// a module cannot import a bare name, so it is loaded
  // from a Blob URL of the inert copy in the page.
  const url = URL.createObjectURL(new Blob([$('three-src').textContent], { type: 'text/javascript' }));
  import(url).then((THREE) => {
    URL.revokeObjectURL(url);
    try {
      start(THREE, JSON.parse($('flight-data').textContent));
    } catch (e) {
      fail(e);
    }
  }, fail);

  function decode(b64, Type) {
    const bin = atob(b64);
    const bytes = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
    return new Type(bytes.buffer);
  }

  const PALETTE = ['#1f77b4', '#d62728', '#2ca02c', '#9467bd', '#ff7f0e', '#8c564b', '#e377c2', '#17becf'];
  // viridis at five stops: dark (no error) to yellow (largest error).
  const VIRIDIS = [[0.267, 0.005, 0.329], [0.229, 0.322, 0.546], [0.128, 0.567, 0.551], [0.369, 0.789, 0.383], [0.993, 0.906, 0.144]];
  function viridis(u, out) {
    const x = Math.min(Math.max(u, 0), 1) * 4;
    const i = Math.min(Math.floor(x), 3);
    const f = x - i;
    const a = VIRIDIS[i], b = VIRIDIS[i + 1];
    out[0] = a[0] + (b[0] - a[0]) * f;
    out[1] = a[1] + (b[1] - a[1]) * f;
    out[2] = a[2] + (b[2] - a[2]) * f;
    return out;
  }
  const cssColour = (rgb) => 'rgb(' + rgb.map((c) => Math.round(c * 255)).join(',') + ')';

  function seriesRange(arrays) {
    let lo = Infinity, hi = -Infinity;
    for (const a of arrays) for (let i = 0; i < a.length; i++) { if (a[i] < lo) lo = a[i]; if (a[i] > hi) hi = a[i]; }
    return lo <= hi ? [lo, hi] : [0, 1];
  }

  // The [lo, hi] quantiles of the values (from at most 20000 of them), so that a few outliers
  // do not wash out a colour scale.
  function percentileRange(arrays, lo, hi) {
    const all = [];
    for (const a of arrays) { const step = Math.max(1, Math.floor(a.length / 5000)); for (let i = 0; i < a.length; i += step) all.push(a[i]); }
    all.sort((x, y) => x - y);
    if (!all.length) return [0, 1];
    return [all[Math.floor(lo * (all.length - 1))], all[Math.ceil(hi * (all.length - 1))]];
  }

  // Index of the last sample at or before time t (0 before the first).
  function sampleAt(ts, t) {
    let lo = 0, hi = ts.length - 1;
    if (t <= ts[0]) return 0;
    if (t >= ts[hi]) return hi;
    while (hi - lo > 1) {
      const mid = (lo + hi) >> 1;
      if (ts[mid] <= t) lo = mid; else hi = mid;
    }
    return lo;
  }

  function start(THREE, data) {
    const opened = performance.now();
    THREE.Object3D.DEFAULT_UP.set(0, 0, 1); // the simulator's world: z up

    // ---- data -------------------------------------------------------------------------------
    const flights = data.flights.map((f, k) => {
      const c = {};
      for (const name in f.columns) c[name] = decode(f.columns[name], Float32Array);
      const t = decode(f.t, Float64Array);
      const speeds = [c.w1, c.w2, c.w3, c.w4];
      const force = c.fx ? { v: [c.fx, c.fy, c.fz], unit: 'N', what: 'external force' } : null;
      const wind = c.wind_x ? { v: [c.wind_x, c.wind_y, c.wind_z], unit: 'm/s', what: 'wind' } : null;
      return {
        name: f.name, source: f.source, vehicle: f.vehicle, plan: f.plan, n: t.length, t, c, speeds,
        push: force || wind, colour: new THREE.Color(PALETTE[k % PALETTE.length]), css: PALETTE[k % PALETTE.length],
        speedRange: percentileRange(speeds, 0.02, 0.98),
      };
    });
    const t0 = Math.min(...flights.map((f) => f.t[0]));
    const t1 = Math.max(...flights.map((f) => f.t[f.n - 1]));
    const crossMax = Math.max(1e-6, ...flights.filter((f) => f.c.cross_track).map((f) => seriesRange([f.c.cross_track])[1]));

    function softwareRenderer() {
      const gl = document.createElement('canvas').getContext('webgl2');
      const info = gl && gl.getExtension('WEBGL_debug_renderer_info');
      const name = info ? String(gl.getParameter(info.UNMASKED_RENDERER_WEBGL)) : '';
      if (gl) { const lose = gl.getExtension('WEBGL_lose_context'); if (lose) lose.loseContext(); }
      return /swiftshader|llvmpipe|software/i.test(name);
    }

    // ---- scene ------------------------------------------------------------------------------
    const holder = $('scene');
    // Multisampling is dear on a software renderer (SwiftShader, as in headless Chromium: it
    // cost about a sixth of the frame rate there), so there the page draws without it.
    const software = softwareRenderer();
    const renderer = new THREE.WebGLRenderer({ antialias: !software });
    const devicePixels = Math.min(window.devicePixelRatio || 1, 2);
    let renderScale = 1; // the fraction of the device's pixels drawn; lowered when frames are late
    renderer.setPixelRatio(devicePixels);
    holder.appendChild(renderer.domElement);
    const scene = new THREE.Scene();
    scene.background = new THREE.Color(0xeef2f6);
    scene.add(new THREE.HemisphereLight(0xffffff, 0x8090a0, 2.2));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(3, -5, 10);
    scene.add(sun);

    const box = new THREE.Box3();
    for (const f of flights) {
      for (let i = 0; i < f.n; i++) box.expandByPoint(new THREE.Vector3(f.c.x[i], f.c.y[i], f.c.z[i]));
      if (f.plan) { box.expandByPoint(new THREE.Vector3(...f.plan.start)); box.expandByPoint(new THREE.Vector3(...f.plan.goal)); }
    }
    // The camera looks at the middle of the flights; the scale includes the ground below them.
    const centre = box.getCenter(new THREE.Vector3());
    const flightSize = Math.max(0.5, box.getSize(new THREE.Vector3()).length());
    box.expandByPoint(new THREE.Vector3(box.min.x, box.min.y, 0));
    const size = Math.max(1, box.getSize(new THREE.Vector3()).length());

    // Ground grid at z = 0 with metre marks: a step of 1, 2, 5, 10 ... m, about 10-25 lines.
    const span = Math.max(box.max.x - box.min.x, box.max.y - box.min.y) + 0.3 * size;
    const step = [1, 2, 5, 10, 20, 50, 100, 200, 500].find((s) => span / s <= 25) || 1000;
    const cells = Math.ceil(span / step / 2) * 2;
    const gx = Math.round(centre.x / step) * step, gy = Math.round(centre.y / step) * step;
    const grid = new THREE.GridHelper(cells * step, cells, 0x8a96a3, 0xc3ccd6);
    grid.rotation.x = Math.PI / 2;
    grid.position.set(gx, gy, 0);
    scene.add(grid);
    // A ground plane under the grid, so the ground reads as ground (and the screenshot
    // test sees two large areas, sky and ground, in any frame that rendered).
    const ground = new THREE.Mesh(new THREE.PlaneGeometry(cells * step, cells * step),
      new THREE.MeshBasicMaterial({ color: 0xdde3e8, depthWrite: false }));
    ground.position.set(gx, gy, 0);
    ground.renderOrder = -1; // drawn first and never hiding the grid drawn on it
    scene.add(ground);
    function label(text, scale) {
      const canvas = document.createElement('canvas');
      canvas.width = 128; canvas.height = 48;
      const g = canvas.getContext('2d');
      g.font = '600 30px system-ui, sans-serif';
      g.fillStyle = '#3d4a57'; g.textAlign = 'center'; g.textBaseline = 'middle';
      g.fillText(text, 64, 24);
      const tex = new THREE.CanvasTexture(canvas);
      tex.colorSpace = THREE.SRGBColorSpace;
      const s = new THREE.Sprite(new THREE.SpriteMaterial({ map: tex, depthWrite: false }));
      s.scale.set(scale * 2.67, scale, 1);
      return s;
    }
    const half = (cells / 2) * step;
    for (let k = -cells / 2; k <= cells / 2; k += 2) {
      const lx = label((gx + k * step).toFixed(0) + ' m', step * 0.28);
      lx.position.set(gx + k * step, gy - half - step * 0.4, 0);
      scene.add(lx);
      const ly = label((gy + k * step).toFixed(0) + ' m', step * 0.28);
      ly.position.set(gx - half - step * 0.7, gy + k * step, 0);
      scene.add(ly);
    }
    const ax = label('x', step * 0.5); ax.position.set(gx + half + step * 0.6, gy - half, 0); scene.add(ax);
    const ay = label('y', step * 0.5); ay.position.set(gx - half, gy + half + step * 0.6, 0); scene.add(ay);

    const marker = Math.max(0.03, size * 0.008);
    const ballGeometry = new THREE.SphereGeometry(1, 16, 12);
    const tmp = [0, 0, 0];
    for (const f of flights) {
      if (f.plan) {
        const g = new THREE.BufferGeometry().setFromPoints([new THREE.Vector3(...f.plan.start), new THREE.Vector3(...f.plan.goal)]);
        const line = new THREE.Line(g, new THREE.LineDashedMaterial({ color: 0x202830, dashSize: size * 0.01, gapSize: size * 0.006 }));
        line.computeLineDistances();
        scene.add(line);
        for (const [p, colour] of [[f.plan.start, 0x1d9a3c], [f.plan.goal, 0xc62020]]) {
          const m = new THREE.Mesh(ballGeometry, new THREE.MeshLambertMaterial({ color: colour }));
          m.scale.setScalar(marker);
          m.position.set(...p);
          scene.add(m);
        }
      } else {
        const m = new THREE.Mesh(ballGeometry, new THREE.MeshLambertMaterial({ color: 0x1d9a3c }));
        m.scale.setScalar(marker);
        m.position.set(f.c.x[0], f.c.y[0], f.c.z[0]);
        scene.add(m);
      }
      // The flown path, thinned for drawing to at most 6000 vertices: faint in full, solid up to now.
      const stride = Math.max(1, Math.ceil(f.n / 6000));
      const idx = [];
      for (let i = 0; i < f.n; i += stride) idx.push(i);
      if (idx[idx.length - 1] !== f.n - 1) idx.push(f.n - 1);
      const pos = new Float32Array(idx.length * 3);
      const col = new Float32Array(idx.length * 3);
      idx.forEach((i, j) => { pos[3 * j] = f.c.x[i]; pos[3 * j + 1] = f.c.y[i]; pos[3 * j + 2] = f.c.z[i]; });
      const g = new THREE.BufferGeometry();
      g.setAttribute('position', new THREE.BufferAttribute(pos, 3));
      g.setAttribute('color', new THREE.BufferAttribute(col, 3));
      f.pathIndex = idx;
      f.pathColours = (mode) => {
        idx.forEach((i, j) => {
          if (mode === 'cross' && f.c.cross_track) viridis(f.c.cross_track[i] / crossMax, tmp);
          else { tmp[0] = f.colour.r; tmp[1] = f.colour.g; tmp[2] = f.colour.b; }
          col[3 * j] = tmp[0]; col[3 * j + 1] = tmp[1]; col[3 * j + 2] = tmp[2];
        });
        g.attributes.color.needsUpdate = true;
      };
      f.pathColours(flights.length > 1 || !flights.some((g) => g.plan) ? 'flight' : 'cross');
      scene.add(new THREE.Line(g, new THREE.LineBasicMaterial({ vertexColors: true, transparent: true, opacity: 0.28 })));
      f.flown = new THREE.Line(g, new THREE.LineBasicMaterial({ vertexColors: true }));
      scene.add(f.flown);
      f.vehicleGroup = buildVehicle(f);
      scene.add(f.vehicleGroup);
      if (f.push) {
        let big = 0;
        for (let i = 0; i < f.n; i++) big = Math.max(big, Math.hypot(f.push.v[0][i], f.push.v[1][i], f.push.v[2][i]));
        f.push.max = big;
        f.arrow = new THREE.ArrowHelper(new THREE.Vector3(1, 0, 0), new THREE.Vector3(), 1, f.push.unit === 'N' ? 0xe07000 : 0x0090c0);
        scene.add(f.arrow);
      }
      const drop = new THREE.BufferGeometry().setFromPoints([new THREE.Vector3(), new THREE.Vector3()]);
      f.drop = new THREE.Line(drop, new THREE.LineBasicMaterial({ color: f.colour, transparent: true, opacity: 0.5 }));
      scene.add(f.drop);
    }

    // The vehicle to scale: body, arms to the rotor hubs, rotor discs coloured by speed, body axes.
    function buildVehicle(f) {
      const group = new THREE.Group();
      const rotors = f.vehicle.rotors.map((p) => new THREE.Vector3(...p));
      const arm = Math.max(...rotors.map((p) => Math.hypot(p.x, p.y)));
      const bodyMaterial = new THREE.MeshLambertMaterial({ color: f.colour });
      const body = new THREE.Mesh(new THREE.BoxGeometry(arm * 0.5, arm * 0.5, arm * 0.18), bodyMaterial);
      group.add(body);
      const up = new THREE.Vector3(0, 1, 0);
      f.discs = [];
      for (const p of rotors) {
        const len = p.length();
        const armMesh = new THREE.Mesh(new THREE.CylinderGeometry(arm * 0.035, arm * 0.035, len, 6), bodyMaterial);
        armMesh.quaternion.setFromUnitVectors(up, p.clone().normalize());
        armMesh.position.copy(p).multiplyScalar(0.5);
        group.add(armMesh);
        const disc = new THREE.Mesh(
          new THREE.CylinderGeometry(f.vehicle.rotor_radius, f.vehicle.rotor_radius, arm * 0.02, 24),
          new THREE.MeshLambertMaterial({ color: 0x888888, transparent: true, opacity: 0.75 }));
        disc.rotation.x = Math.PI / 2;
        disc.position.copy(p).add(new THREE.Vector3(0, 0, arm * 0.06));
        group.add(disc);
        f.discs.push(disc);
      }
      const axes = [[1, 0, 0, 0xd62020], [0, 1, 0, 0x20a020], [0, 0, 1, 0x2050e0]];
      for (const [x, y, z, colour] of axes) {
        const g = new THREE.BufferGeometry().setFromPoints([new THREE.Vector3(), new THREE.Vector3(x, y, z).multiplyScalar(arm * 1.6)]);
        group.add(new THREE.Line(g, new THREE.LineBasicMaterial({ color: colour })));
      }
      f.arm = arm;
      return group;
    }

    // ---- camera and a small orbit control (z up) ---------------------------------------------
    const camera = new THREE.PerspectiveCamera(45, 1, size * 0.001, size * 50);
    const view = { target: centre.clone(), radius: flightSize * 1.6, theta: -Math.PI / 2 - 0.6, phi: 1.05, mode: 'orbit' };
    function placeCamera() {
      const s = Math.sin(view.phi);
      camera.position.set(
        view.target.x + view.radius * s * Math.cos(view.theta),
        view.target.y + view.radius * s * Math.sin(view.theta),
        view.target.z + view.radius * Math.cos(view.phi));
      camera.lookAt(view.target);
      dirty = true;
    }
    function setView(mode) {
      view.mode = mode;
      if (mode === 'top') { view.target.copy(centre); view.theta = -Math.PI / 2; view.phi = 0.0001; view.radius = size * 1.6; }
      if (mode === 'side') { view.target.copy(centre); view.theta = -Math.PI / 2; view.phi = Math.PI / 2 - 0.0001; view.radius = size * 1.6; }
      if (mode === 'follow') view.radius = Math.max(flights[0].arm * 12, 0.5);
      if (mode === 'orbit') { view.target.copy(centre); view.radius = flightSize * 1.6; view.theta = -Math.PI / 2 - 0.6; view.phi = 1.05; }
      markView(mode);
      placeCamera();
    }
    function markView(mode) {
      view.mode = mode;
      document.querySelectorAll('[data-view]').forEach((b) => b.classList.toggle('on', b.dataset.view === mode));
    }
    const canvas = renderer.domElement;
    let drag = null;
    canvas.addEventListener('contextmenu', (e) => e.preventDefault());
    canvas.addEventListener('pointerdown', (e) => {
      drag = { x: e.clientX, y: e.clientY, pan: e.button === 2 || e.shiftKey };
      canvas.setPointerCapture(e.pointerId);
    });
    canvas.addEventListener('pointerup', () => { drag = null; });
    canvas.addEventListener('pointermove', (e) => {
      if (!drag) return;
      const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
      drag.x = e.clientX; drag.y = e.clientY;
      if (drag.pan) {
        if (view.mode === 'follow') markView('orbit'); // keep the camera where it is
        const k = (view.radius * 2 * Math.tan((camera.fov * Math.PI) / 360)) / canvas.clientHeight;
        const right = new THREE.Vector3().setFromMatrixColumn(camera.matrix, 0);
        const upv = new THREE.Vector3().setFromMatrixColumn(camera.matrix, 1);
        view.target.addScaledVector(right, -dx * k).addScaledVector(upv, dy * k);
      } else {
        view.theta -= dx * 0.008;
        view.phi = Math.min(Math.max(view.phi - dy * 0.008, 0.0001), Math.PI - 0.0001);
      }
      placeCamera();
    });
    canvas.addEventListener('wheel', (e) => {
      e.preventDefault();
      view.radius = Math.min(Math.max(view.radius * Math.exp(e.deltaY * 0.001), size * 0.005), size * 20);
      placeCamera();
    }, { passive: false });

    // ---- panel: readout, legend, plots -----------------------------------------------------
    const hasPlan = flights.some((f) => f.plan);
    const readout = $('readout');
    readout.innerHTML = '<tr><th>flight</th>' + (hasPlan ? '<th>pos err m</th><th>cross m</th>' : '') + '<th>tilt &deg;</th><th>push</th></tr>' +
      flights.map((f, k) => '<tr><td><span class="swatch" style="background:' + f.css + '"></span>' + escapeHtml(f.name) + '</td>' +
        (hasPlan ? '<td id="pe' + k + '"></td><td id="ct' + k + '"></td>' : '') + '<td id="ti' + k + '"></td><td id="pu' + k + '"></td></tr>' +
        '<tr><td colspan="5" style="font-size:11px;color:#556">rotors rad/s: <span id="ro' + k + '"></span></td></tr>').join('');
    function escapeHtml(s) { return String(s).replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' })[c]); }

    const legend = $('legend');
    function drawLegend(mode) {
      let html = '';
      if (mode === 'cross' && hasPlan) {
        const stops = [0, 0.25, 0.5, 0.75, 1].map((u) => cssColour(viridis(u, [0, 0, 0])));
        html += '<div>path colour: cross-track error</div><div class="bar" style="background:linear-gradient(to right,' + stops.join(',') + ')"></div>' +
          '<div class="ends"><span>0 m</span><span>' + (crossMax / 2).toFixed(4) + '</span><span>' + crossMax.toFixed(4) + ' m</span></div>';
      } else {
        html += '<div>path colour: flight</div>';
      }
      html += '<div>' + flights.map((f) => '<span class="item"><span class="swatch" style="background:' + f.css + '"></span>' + escapeHtml(f.name) + '</span>').join('') + '</div>';
      html += '<div><span class="item"><span class="swatch" style="background:#1d9a3c"></span>start</span><span class="item"><span class="swatch" style="background:#c62020"></span>goal</span>' +
        '<span class="item">- - planned line</span></div>';
      const pushes = [...new Set(flights.filter((f) => f.push).map((f) => f.push.what))];
      if (pushes.length) html += '<div>arrow: ' + pushes.map((w) => w + (w === 'wind' ? ' (cyan, to scale of its largest)' : ' (orange, to scale of its largest)')).join('; ') + '</div>';
      const lo = Math.min(...flights.map((f) => f.speedRange[0])), hi = Math.max(...flights.map((f) => f.speedRange[1]));
      html += '<div>rotor disc colour: speed (2nd to 98th percentile)</div><div class="bar" style="background:linear-gradient(to right,#3050d0,#e0e0e0,#d03020)"></div><div class="ends"><span>' +
        lo.toFixed(0) + '</span><span>' + hi.toFixed(0) + ' rad/s</span></div>';
      legend.innerHTML = html;
    }
    const colourSelect = $('colour');
    colourSelect.value = flights.length > 1 || !hasPlan ? 'flight' : 'cross';
    if (!hasPlan) colourSelect.querySelector('[value=cross]').disabled = true;
    colourSelect.addEventListener('change', () => { for (const f of flights) f.pathColours(colourSelect.value); drawLegend(colourSelect.value); dirty = true; });
    drawLegend(colourSelect.value);

    const notes = flights.filter((f) => !f.plan).map((f) => escapeHtml(f.name) + ': no plan in the file (a trajectory CSV), so no planned line, position error or cross-track error.');
    notes.push(...flights.filter((f) => !f.push).map((f) => escapeHtml(f.name) + ': no wind or external force recorded.'));
    $('notes').innerHTML = notes.join('<br>');

    const plotSpecs = [];
    if (hasPlan) {
      plotSpecs.push({ label: 'position error (m)', get: (f) => f.c.position_error });
      plotSpecs.push({ label: 'cross-track error (m)', get: (f) => f.c.cross_track });
    }
    plotSpecs.push({ label: 'tilt (deg)', get: (f) => f.c.tilt });
    for (let r = 0; r < 4; r++) plotSpecs.push({ label: 'rotor ' + (r + 1) + ' speed (rad/s)', get: (f) => f.speeds[r] });
    const plots = plotSpecs.map((spec) => {
      const div = document.createElement('div');
      div.className = 'plot';
      div.innerHTML = '<div class="label">' + spec.label + '</div>';
      const c = document.createElement('canvas');
      div.appendChild(c);
      $('plots').appendChild(div);
      return { spec, canvas: c, ctx: c.getContext('2d'), back: document.createElement('canvas') };
    });
    const dpr = Math.min(window.devicePixelRatio || 1, 2);
    // Each plot's curves are drawn once into a back canvas (min and max of each pixel column, so
    // that thinning hides no spike); a frame copies it and adds the cursor.
    function drawPlotBacks() {
      for (const p of plots) {
        const w = Math.max(50, p.canvas.clientWidth), h = 54;
        p.canvas.width = p.back.width = Math.round(w * dpr);
        p.canvas.height = p.back.height = Math.round(h * dpr);
        const g = p.back.getContext('2d');
        g.setTransform(dpr, 0, 0, dpr, 0, 0);
        g.fillStyle = '#fafbfc'; g.fillRect(0, 0, w, h);
        const series = flights.map((f) => p.spec.get(f)).filter(Boolean);
        let [lo, hi] = seriesRange(series);
        if (hi - lo < 1e-9) { lo -= 0.5; hi += 0.5; }
        p.lo = lo; p.hi = hi; p.w = w; p.h = h;
        const X = (t) => ((t - t0) / Math.max(t1 - t0, 1e-9)) * (w - 2) + 1;
        const Y = (v) => h - 12 - ((v - lo) / (hi - lo)) * (h - 16);
        p.X = X; p.Y = Y;
        g.strokeStyle = '#d5dbe2'; g.lineWidth = 1;
        g.strokeRect(0.5, 0.5, w - 1, h - 1);
        g.fillStyle = '#667'; g.font = '10px system-ui, sans-serif';
        g.fillText(hi.toPrecision(3), 3, 10);
        g.fillText(lo.toPrecision(3), 3, h - 2);
        g.fillText(t1.toFixed(1) + ' s', w - 34, h - 2);
        flights.forEach((f) => {
          const v = p.spec.get(f);
          if (!v) return;
          g.strokeStyle = f.css; g.lineWidth = 1.2; g.beginPath();
          let col = -1, mn = 0, mx = 0, started = false;
          const flush = () => {
            if (col < 0) return;
            if (!started) { g.moveTo(col, Y(mn)); started = true; }
            g.lineTo(col, Y(mn)); g.lineTo(col, Y(mx));
          };
          for (let i = 0; i < f.n; i++) {
            const cx = Math.round(X(f.t[i]));
            if (cx !== col) { flush(); col = cx; mn = mx = v[i]; } else { if (v[i] < mn) mn = v[i]; if (v[i] > mx) mx = v[i]; }
          }
          flush();
          g.stroke();
        });
      }
    }
    function drawPlots(states) {
      for (const p of plots) {
        const g = p.ctx;
        g.setTransform(1, 0, 0, 1, 0, 0);
        g.drawImage(p.back, 0, 0);
        g.setTransform(dpr, 0, 0, dpr, 0, 0);
        const x = p.X(R.t);
        g.strokeStyle = '#1d2530'; g.lineWidth = 1; g.beginPath(); g.moveTo(x, 0); g.lineTo(x, p.h); g.stroke();
        flights.forEach((f, k) => {
          const v = p.spec.get(f);
          if (!v) return;
          g.fillStyle = f.css; g.beginPath(); g.arc(x, p.Y(v[states[k].i]), 2.5, 0, 7); g.fill();
        });
      }
    }

    // ---- playback ---------------------------------------------------------------------------
    const slider = $('slider');
    slider.min = t0; slider.max = t1;
    $('duration').textContent = t1.toFixed(2);
    const speedSelect = $('speed');
    const SPEEDS = [0.25, 0.5, 1, 2, 4, 8];
    let speed = 1, playing = false, dirty = true;
    R.t = t0;
    const qa = new THREE.Quaternion(), qb = new THREE.Quaternion(), dir = new THREE.Vector3();
    const lowColour = new THREE.Color(0x3050d0), midColour = new THREE.Color(0xe0e0e0), highColour = new THREE.Color(0xd03020);

    // Puts every vehicle at time R.t: position and rotor speeds interpolated, attitude slerped.
    function pose() {
      return flights.map((f, k) => {
        const i = sampleAt(f.t, R.t);
        const j = Math.min(i + 1, f.n - 1);
        const span = f.t[j] - f.t[i];
        const u = span > 0 ? Math.min(Math.max((R.t - f.t[i]) / span, 0), 1) : 0;
        const lerp = (a) => a[i] + (a[j] - a[i]) * u;
        const x = lerp(f.c.x), y = lerp(f.c.y), z = lerp(f.c.z);
        const g = f.vehicleGroup;
        g.position.set(x, y, z);
        qa.set(f.c.qx[i], f.c.qy[i], f.c.qz[i], f.c.qw[i]);
        qb.set(f.c.qx[j], f.c.qy[j], f.c.qz[j], f.c.qw[j]);
        g.quaternion.slerpQuaternions(qa, qb, u);
        const [lo, hi] = f.speedRange;
        const w = f.speeds.map(lerp);
        w.forEach((s, r) => {
          const v = hi > lo ? Math.min(Math.max((s - lo) / (hi - lo), 0), 1) : 0.5;
          const m = f.discs[r].material.color;
          if (v < 0.5) m.copy(lowColour).lerp(midColour, v * 2); else m.copy(midColour).lerp(highColour, (v - 0.5) * 2);
        });
        let push = null;
        if (f.push) {
          const v = f.push.v.map(lerp);
          const mag = Math.hypot(v[0], v[1], v[2]);
          push = mag;
          if (mag > 1e-9 && f.push.max > 0) {
            f.arrow.visible = true;
            f.arrow.position.set(x, y, z);
            f.arrow.setDirection(dir.set(v[0] / mag, v[1] / mag, v[2] / mag));
            const len = Math.max((mag / f.push.max) * size * 0.12, f.arm * 2);
            f.arrow.setLength(len, len * 0.25, len * 0.12);
          } else f.arrow.visible = false;
        }
        const d = f.drop.geometry.attributes.position;
        d.setXYZ(0, x, y, z); d.setXYZ(1, x, y, 0); d.needsUpdate = true;
        // The solid path reaches the thinned vertex at or before now.
        let hiIdx = 0, loIdx = f.pathIndex.length - 1;
        if (i >= f.pathIndex[loIdx]) hiIdx = loIdx; else {
          let a = 0, b = loIdx;
          while (b - a > 1) { const mid = (a + b) >> 1; if (f.pathIndex[mid] <= i) a = mid; else b = mid; }
          hiIdx = a;
        }
        f.flown.geometry.setDrawRange(0, hiIdx + 1);
        const tilt = lerp(f.c.tilt);
        const st = { i, position: [x, y, z], tilt, rotors: w, push };
        if (f.c.cross_track) { st.crossTrack = lerp(f.c.cross_track); st.positionError = lerp(f.c.position_error); }
        return st;
      });
    }
    function updatePanel(states) {
      $('time').textContent = R.t.toFixed(2);
      slider.value = R.t;
      states.forEach((s, k) => {
        const f = flights[k];
        if (hasPlan) {
          $('pe' + k).textContent = s.positionError === undefined ? 'n/a' : s.positionError.toFixed(4);
          $('ct' + k).textContent = s.crossTrack === undefined ? 'n/a' : s.crossTrack.toFixed(4);
        }
        $('ti' + k).textContent = s.tilt.toFixed(2);
        $('pu' + k).textContent = s.push === null ? '-' : s.push.toFixed(2) + ' ' + f.push.unit;
        $('ro' + k).textContent = s.rotors.map((w) => w.toFixed(0)).join(' / ');
      });
      drawPlots(states);
    }

    function seek(t) {
      R.t = Math.min(Math.max(Number(t), t0), t1);
      dirty = true;
    }
    function setPlaying(on) {
      if (on && R.t >= t1) R.t = t0;
      playing = on;
      $('play').innerHTML = on ? '&#10074;&#10074;' : '&#9654;';
      dirty = true;
    }
    function setSpeed(s) {
      speed = s;
      speedSelect.value = String(s);
      $('rate').textContent = s + 'x';
    }
    // Buttons give up the focus after a click, so that space and the arrows stay the page's keys.
    $('play').addEventListener('click', (e) => { setPlaying(!playing); e.currentTarget.blur(); });
    slider.addEventListener('input', () => seek(slider.value));
    speedSelect.addEventListener('change', () => setSpeed(Number(speedSelect.value)));
    document.querySelectorAll('[data-view]').forEach((b) => b.addEventListener('click', () => { setView(b.dataset.view); b.blur(); }));
    window.addEventListener('keydown', (e) => {
      if (e.target && e.target.tagName === 'SELECT') return;
      const k = e.key;
      let used = true;
      if (k === ' ') setPlaying(!playing);
      else if (k === 'ArrowRight') seek(R.t + (e.shiftKey ? 1 : 0.1));
      else if (k === 'ArrowLeft') seek(R.t - (e.shiftKey ? 1 : 0.1));
      else if (k === 'ArrowUp') setSpeed(SPEEDS[Math.min(SPEEDS.indexOf(speed) + 1, SPEEDS.length - 1)]);
      else if (k === 'ArrowDown') setSpeed(SPEEDS[Math.max(SPEEDS.indexOf(speed) - 1, 0)]);
      else if (k === 'Home') seek(t0);
      else if (k === 'End') seek(t1);
      else if (k === 'f') setView('follow');
      else if (k === 't') setView('top');
      else if (k === 's') setView('side');
      else if (k === 'o') setView('orbit');
      else used = false;
      if (used) e.preventDefault();
    });

    function resize() {
      const w = holder.clientWidth, h = holder.clientHeight;
      renderer.setSize(w, h, false);
      camera.aspect = w / Math.max(h, 1);
      camera.updateProjectionMatrix();
      drawPlotBacks();
      dirty = true;
    }
    window.addEventListener('resize', resize);

    // Frame times: the interval between animation frames while playing, and the script's own
    // work in each frame (pose, panel, render).
    const frames = { intervals: [], work: [] };
    const keep = (a, v) => { a.push(v); if (a.length > 1200) a.shift(); };
    function stats(a) {
      if (!a.length) return null;
      const s = [...a].sort((x, y) => x - y);
      const mean = a.reduce((x, y) => x + y, 0) / a.length;
      return { n: a.length, mean, median: s[s.length >> 1], p95: s[Math.floor(s.length * 0.95)], max: s[s.length - 1] };
    }
    let last = null, fpsShown = 0, panelFrame = 0;
    // Dynamic resolution: a software renderer (or a busy machine) spends its frame filling
    // pixels, so when 30 frames in a row average over 18.5 ms the scene is drawn with a quarter
    // fewer pixels per side, down to half; never back up in a session, so it cannot oscillate.
    const recent = [];
    function adapt(dt) {
      recent.push(dt);
      if (recent.length < 30) return;
      const mean = recent.reduce((x, y) => x + y, 0) / recent.length;
      recent.length = 0;
      if (mean > 18.5 && renderScale > 0.5) {
        renderScale = Math.max(0.5, renderScale - 0.25);
        renderer.setPixelRatio(devicePixels * renderScale);
        renderer.setSize(holder.clientWidth, holder.clientHeight, false);
        R.renderScale = renderScale;
      }
    }
    function frame(now) {
      requestAnimationFrame(frame);
      if (playing) {
        if (last !== null) {
          const dt = now - last;
          keep(frames.intervals, dt);
          adapt(dt);
          R.t += (dt / 1000) * speed;
          if (R.t >= t1) { R.t = t1; setPlaying(false); }
        }
        last = now;
        dirty = true;
      } else last = null;
      draw(now);
    }
    function draw(now) {
      if (!dirty) return;
      const w0 = performance.now();
      const states = pose();
      if (view.mode === 'follow') { view.target.copy(flights[0].vehicleGroup.position); placeCamera(); }
      dirty = false;
      // The panel (text and plots) follows at most every third frame while playing: it is
      // a fifth of a frame's cost in a software renderer, and 20 Hz reads as live.
      if (!playing || ++panelFrame % 3 === 0) updatePanel(states);
      renderer.render(scene, camera);
      R.state = states;
      R.flights.forEach((f, k) => { f.position = states[k].position; f.sample = states[k].i; });
      if (playing) keep(frames.work, performance.now() - w0);
      if (playing && now - fpsShown > 500 && frames.intervals.length > 10) {
        const last30 = frames.intervals.slice(-30);
        $('fps').textContent = (1000 / (last30.reduce((x, y) => x + y, 0) / last30.length)).toFixed(0) + ' fps' +
          (renderScale < 1 ? ' at ' + Math.round(renderScale * 100) + ' % res' : '');
        fpsShown = now;
      }
    }

    Object.assign(R, {
      start: t0, end: t1, three: THREE.REVISION, antialias: !software, renderScale,
      flights: flights.map((f) => ({
        name: f.name, samples: f.n, plan: f.plan,
        first: [f.c.x[0], f.c.y[0], f.c.z[0]], last: [f.c.x[f.n - 1], f.c.y[f.n - 1], f.c.z[f.n - 1]],
        position: null, sample: 0,
      })),
      seek, play: () => setPlaying(true), pause: () => setPlaying(false), setSpeed, setView,
      frames, frameStats: () => ({ interval: stats(frames.intervals), work: stats(frames.work) }),
      resetFrames: () => { frames.intervals.length = 0; frames.work.length = 0; },
      // Renders now (without waiting for an animation frame) and returns the vehicles' state.
      renderNow: () => { dirty = true; draw(performance.now()); return R.state; },
    });
    Object.defineProperties(R, {
      playing: { get: () => playing },
      speed: { get: () => speed },
      view: { get: () => view.mode },
    });
    resize();
    setView('orbit');
    setSpeed(1);
    requestAnimationFrame((now) => {
      frame(now);
      R.openMs = performance.now();
      R.setupMs = performance.now() - opened;
      R.ready = true;
    });
  }
})();
