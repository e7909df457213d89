/* ompl_scope replay page: decodes the run recorded in #replay-data (zlib, base64; layout in
   benchmarks/harness/ReplayWriter.h) and replays it with three.js. Every string of the run is
   put into the page as text (textContent), never as markup. */
(function () {
  'use strict';
  performance.mark('replay:start');
  const $ = (id) => document.getElementById(id);
  const meta = JSON.parse($('replay-meta').textContent);
  const api = { ready: false, frame: 0, voxelsDrawn: 0, vehicle: [0, 0, 0], loadMs: 0, graphNodes: 0 };
  window.replay = api;

  // ---- decoding -------------------------------------------------------------------------------
  function b64(s) {
    const bin = atob(s.replace(/\s+/g, ''));
    const u = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; ++i) u[i] = bin.charCodeAt(i);
    return u;
  }
  async function inflate(bytes) {
    const stream = new Blob([bytes]).stream().pipeThrough(new DecompressionStream('deflate'));
    return new Uint8Array(await new Response(stream).arrayBuffer());
  }
  class Reader {
    constructor(b, p) { this.b = b; this.p = p || 0; }
    u() {
      let v = 0, m = 1, c;
      do {
        if (this.p >= this.b.length) throw new Error('replay data: truncated');
        c = this.b[this.p++];
        v += (c & 127) * m;
        m *= 128;
      } while (c & 128);
      return v;
    }
    s() { const z = this.u(); return z % 2 ? -(z + 1) / 2 : z / 2; }
    set() {
      const n = this.u(), a = new Uint32Array(n);
      let p = 0;
      for (let i = 0; i < n; ++i) a[i] = p += this.u();
      return a;
    }
    skip(n) {  // n varints, unread: a varint ends at its first byte below 128
      const b = this.b;
      let p = this.p;
      while (n > 0) {
        if (p >= b.length) throw new Error('replay data: truncated');
        if (!(b[p++] & 128)) --n;
      }
      this.p = p;
    }
  }
  // The map's history, in one pass: one instance per cell and stay (the frames it appears and
  // vanishes at), so that the slider sets a uniform and a count instead of rebuilding geometry.
  function decodeHistory(r, n) {
    let cap = 1 << 16, cells = new Uint32Array(cap), spans = new Float32Array(2 * cap), k = 0, removed = 0, live = null;
    const addedUpTo = new Uint32Array(n), removedUpTo = new Uint32Array(n);
    for (let f = 0; f < n; ++f) {
      const na = r.u();
      if (k + na > cap) {
        while (k + na > cap) cap *= 2;
        const c2 = new Uint32Array(cap), s2 = new Float32Array(2 * cap);
        c2.set(cells.subarray(0, k)); s2.set(spans.subarray(0, 2 * k)); cells = c2; spans = s2;
      }
      for (let i = 0, c = 0; i < na; ++i, ++k) {
        cells[k] = c += r.u(); spans[2 * k] = f; spans[2 * k + 1] = 1e9;
        if (live) live.set(c, k);
      }
      const nr = r.u();
      if (nr > 0 && !live) {  // most runs never lose a cell: the index is built at the first loss
        live = new Map();
        for (let j = 0; j < k; ++j) if (spans[2 * j + 1] > f) live.set(cells[j], j);
      }
      for (let i = 0, c = 0; i < nr; ++i) {
        const inst = live.get(c += r.u());
        if (inst !== undefined) { spans[2 * inst + 1] = f; live.delete(c); ++removed; }
      }
      addedUpTo[f] = k; removedUpTo[f] = removed;
    }
    return { cells: cells.subarray(0, k), spans: spans.subarray(0, 2 * k), addedUpTo, removedUpTo };
  }
  function decode(bytes) {
    const r = new Reader(bytes);
    if (r.u() !== 2) throw new Error('replay data: unknown format version');
    const d = { truth: r.set() };
    const n = r.u();
    d.map = decodeHistory(r, n);
    d.t = new Float64Array(n); d.pos = new Float32Array(3 * n); d.yaw = new Float32Array(n); d.speed = new Float32Array(n);
    let t = 0, x = 0, y = 0, z = 0;
    for (let i = 0; i < n; ++i) {
      t += r.s(); x += r.s(); y += r.s(); z += r.s();
      d.t[i] = t / 1e3; d.pos[3 * i] = x / 1e3; d.pos[3 * i + 1] = y / 1e3; d.pos[3 * i + 2] = z / 1e3;
      d.yaw[i] = r.s() / 1e3; d.speed[i] = r.u() / 1e3;
    }
    d.cov = new Float64Array(n);
    let c = 0;
    for (let i = 0; i < n; ++i) { c += r.s(); d.cov[i] = c / 1e3; }
    d.goals = [];
    for (let i = r.u(); i > 0; --i)
      d.goals.push({ t: r.s() / 1e3, p: [r.s() / 1e3, r.s() / 1e3, r.s() / 1e3], yaw: r.s() / 1e3, built: r.u() === 1 });
    // Graph snapshots are only located here; one is decoded when the slider reaches it.
    d.graphs = [];
    for (let i = r.u(); i > 0; --i) {
      const g = { frame: r.u(), iteration: r.u(), at: r.p };
      const m = r.u();
      r.skip(2 * m);  // node cells and tags
      r.skip(2 * r.u());  // edges
      r.skip(2 * r.u());  // regions
      d.graphs.push(g);
    }
    if (r.p !== bytes.length) throw new Error('replay data: trailing bytes');
    d.bytes = bytes;
    return d;
  }
  function decodeGraph(d, gi) {
    const r = new Reader(d.bytes, d.graphs[gi].at), g = { iteration: d.graphs[gi].iteration, nodes: r.set() };
    g.tags = new Uint32Array(g.nodes.length);
    for (let k = 0; k < g.nodes.length; ++k) g.tags[k] = r.u();
    const ne = r.u();
    g.edges = new Uint32Array(2 * ne);
    for (let k = 0, a = 0; k < ne; ++k) { a += r.u(); g.edges[2 * k] = a; g.edges[2 * k + 1] = a + r.u(); }
    g.regions = [];
    for (let k = r.u(); k > 0; --k) g.regions.push({ nExt: r.u(), sIso: r.u() / 1e4, nodes: 0 });
    for (const tag of g.tags) if (tag > 0 && tag <= g.regions.length) ++g.regions[tag - 1].nodes;
    return g;
  }

  // ---- geometry helpers -----------------------------------------------------------------------
  const G = meta.grid, res = G.res, nx = G.dims[0], ny = G.dims[1];
  function centre(i, out, k) {
    const x = i % nx, r = (i - x) / nx, y = r % ny, z = (r - y) / ny;
    out[k] = G.origin[0] + res * (x + 0.5); out[k + 1] = G.origin[1] + res * (y + 0.5); out[k + 2] = G.origin[2] + res * (z + 0.5);
  }
  const zLo = meta.task_box.min[2], zHi = meta.task_box.max[2];
  function ramp(h) {  // blue - green - yellow - red over [0, 1]
    h = Math.min(1, Math.max(0, h));
    return [Math.min(1, Math.max(0, 1.5 * h * 2 - 1.2)), Math.min(1, 0.25 + 1.6 * h - 1.1 * h * h), Math.max(0, 0.95 - 1.4 * h)];
  }
  const palette = [0xe6194b, 0x3cb44b, 0xffe119, 0x4363d8, 0xf58231, 0x911eb4, 0x46f0f0, 0xf032e6, 0xbcf60c, 0xfabebe,
                   0x008080, 0xe6beff, 0x9a6324, 0xfffac8, 0x800000, 0xaaffc3, 0x808000, 0xffd8b1, 0x000075, 0x808080];

  const voxelVert = [
    'attribute vec3 offset; attribute vec2 span;',
    'uniform float frame; uniform float zLo; uniform float zHi; uniform float colourByHeight; uniform vec3 tint; uniform float clipZ; uniform float halfSide;',
    'varying vec3 vColor; varying float vZ;',
    'void main() {',
    '  vec3 p = position + offset; vZ = p.z;',
    '  float h = clamp((offset.z - zLo) / max(zHi - zLo, 1e-3), 0.0, 1.0);',
    '  vec3 base = colourByHeight > 0.5 ? vec3(clamp(3.0 * h - 1.2, 0.0, 1.0), 0.25 + 1.6 * h - 1.1 * h * h, max(0.0, 0.95 - 1.4 * h)) : tint;',
    '  float shade = 0.55 + 0.45 * abs(dot(normal, normalize(vec3(0.4, 0.3, 0.85))));',
    '  vColor = base * shade;',
    '  gl_Position = projectionMatrix * modelViewMatrix * vec4(p, 1.0);',
    // Cells not there at the slider's frame, and cubes wholly above the section, are not rasterised.
    '  if (frame < span.x || frame >= span.y || offset.z - halfSide > clipZ) gl_Position = vec4(2.0, 2.0, 2.0, 1.0);',
    '}'].join('\n');
  const voxelFrag = [
    'uniform float clipZ; uniform float opacity; varying vec3 vColor; varying float vZ;',
    'void main() { if (vZ > clipZ) discard; gl_FragColor = vec4(vColor, opacity); }'].join('\n');

  function voxelMesh(cells, spans, opts) {
    const box = new THREE.BoxBufferGeometry(res * 0.96, res * 0.96, res * 0.96);
    const g = new THREE.InstancedBufferGeometry();
    g.index = box.index;
    g.setAttribute('position', box.attributes.position);
    g.setAttribute('normal', box.attributes.normal);
    const off = new Float32Array(3 * cells.length);
    for (let i = 0; i < cells.length; ++i) centre(cells[i], off, 3 * i);
    g.setAttribute('offset', new THREE.InstancedBufferAttribute(off, 3));
    g.setAttribute('span', new THREE.InstancedBufferAttribute(spans, 2));
    g.maxInstancedCount = cells.length;
    const m = new THREE.ShaderMaterial({
      vertexShader: voxelVert, fragmentShader: voxelFrag, transparent: opts.opacity < 1, depthWrite: opts.opacity >= 1,
      uniforms: { frame: { value: 0 }, zLo: { value: zLo }, zHi: { value: zHi }, clipZ: { value: 1e9 }, halfSide: { value: 0.48 * res }, opacity: { value: opts.opacity },
                  colourByHeight: { value: opts.byHeight ? 1 : 0 }, tint: { value: new THREE.Color(opts.tint || 0x888888) } } });
    const mesh = new THREE.Mesh(g, m);
    mesh.frustumCulled = false;
    return mesh;
  }

  // The truth as faint points of a voxel's size: a single vertex per cell keeps it cheap to draw.
  function truthPoints(cells) {
    const p = new Float32Array(3 * cells.length);
    for (let i = 0; i < cells.length; ++i) centre(cells[i], p, 3 * i);
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(p, 3));
    const m = new THREE.ShaderMaterial({
      // A point is one vertex: the section is decided there, and a clipped point costs no fill.
      vertexShader: 'uniform float scale; uniform float clipZ; void main() { vec4 mv = modelViewMatrix * vec4(position, 1.0);' +
                    ' gl_PointSize = max(1.0, scale / -mv.z); gl_Position = position.z > clipZ ? vec4(2.0, 2.0, 2.0, 1.0) : projectionMatrix * mv; }',
      fragmentShader: 'uniform float opacity; uniform vec3 tint; void main() { gl_FragColor = vec4(tint, opacity); }',
      transparent: true, depthWrite: false,
      uniforms: { scale: { value: 1 }, clipZ: { value: 1e9 }, opacity: { value: 0.16 }, tint: { value: new THREE.Color(0xb8c0d0) } } });
    const pts = new THREE.Points(g, m);
    pts.frustumCulled = false;
    return pts;
  }

  // ---- page ----------------------------------------------------------------------------------
  function text(el, s) { el.textContent = String(s); }
  function infoRows() {
    const r = meta.result;
    const rows = [['problem', meta.problem], ['planner', meta.planner], ['scene', meta.scene], ['seed', meta.seed + (meta.deterministic ? ' (deterministic)' : '')],
      ['ended by', r.terminated_by + (r.completed ? ' (completed)' : '')], ['time', r.exploration_time_s.toFixed(1) + ' s'],
      ['path', r.path_length_m.toFixed(1) + ' m'], ['coverage', r.coverage_m3.toFixed(1) + ' of ' + r.task_box_volume_m3.toFixed(0) + ' m\u00b3'],
      ['iterations', r.iterations], ['collisions', r.collisions]];
    const params = Object.keys(meta.params).sort().map((k) => [k, meta.params[k]]);
    for (const [tb, list] of [[$('info'), rows], [$('params'), params]])
      for (const [k, v] of list) {
        const tr = document.createElement('tr'), a = document.createElement('td'), b = document.createElement('td');
        text(a, k); text(b, v); tr.appendChild(a); tr.appendChild(b); tb.appendChild(tr);
      }
    text($('title'), meta.problem + ' \u00b7 ' + meta.planner);
  }

  // Multisampling is free on a GPU, but a software renderer (SwiftShader, llvmpipe) spends a third of
  // the first frame on it: a probe context asks which renderer draws, then gives its resources back.
  function softwareRenderer() {
    const gl = document.createElement('canvas').getContext('webgl');
    if (!gl) return false;
    const info = gl.getExtension('WEBGL_debug_renderer_info');
    const name = String(gl.getParameter(info ? info.UNMASKED_RENDERER_WEBGL : gl.RENDERER));
    const lose = gl.getExtension('WEBGL_lose_context');
    if (lose) lose.loseContext();
    api.renderer = name;
    return /swiftshader|llvmpipe|softpipe|software/i.test(name);
  }

  // The vehicle's body, its frustum and the trajectory are also on layers of their own: api.pixels()
  // renders one of them alone, so that a test can see what the section view leaves of it.
  const LAYERS = { vehicle: 1, frustum: 2, trajectory: 3 };

  function build(d) {
    const n = d.t.length, hist = d.map;
    const view = $('view');
    // The canvas has its size before the context exists: no drawing buffer is made twice.
    const dpr = Math.min(2, window.devicePixelRatio || 1), canvas = document.createElement('canvas');
    function fitCanvas() {
      const w = Math.max(1, view.clientWidth), h = Math.max(1, view.clientHeight);
      canvas.style.width = w + 'px'; canvas.style.height = h + 'px';
      const pw = Math.round(w * dpr), ph = Math.round(h * dpr), changed = canvas.width !== pw || canvas.height !== ph;
      if (changed && renderer) renderer.setSize(pw, ph, false);
      else if (changed) { canvas.width = pw; canvas.height = ph; }
      return [pw, ph];
    }
    let renderer = null;
    fitCanvas();
    view.appendChild(canvas);
    renderer = new THREE.WebGLRenderer({ canvas, antialias: !softwareRenderer() });
    renderer.setClearColor(0x1b1e23);
    renderer.localClippingEnabled = true;
    performance.mark('replay:context');
    const scene = new THREE.Scene();
    const tb = meta.task_box;
    const ctr = new THREE.Vector3((tb.min[0] + tb.max[0]) / 2, (tb.min[1] + tb.max[1]) / 2, (tb.min[2] + tb.max[2]) / 2);
    const span = Math.max(tb.max[0] - tb.min[0], tb.max[1] - tb.min[1], 4);
    const camera = new THREE.PerspectiveCamera(45, 1, 0.05, 20 * span);
    camera.up.set(0, 0, 1);
    const controls = new THREE.OrbitControls(camera, canvas);
    function view3d() { camera.position.set(ctr.x - 0.5 * span, ctr.y - 1.0 * span, ctr.z + 1.0 * span); controls.target.copy(ctr); controls.update(); }
    function viewTop() { camera.position.set(ctr.x, ctr.y - 1e-3 * span, ctr.z + 1.45 * span); controls.target.copy(ctr); controls.update(); }
    view3d();
    // The section: one plane on every material but the task box's outline (which stays as the frame
    // of reference); the voxel and truth shaders compare the same height themselves.
    const clipPlane = new THREE.Plane(new THREE.Vector3(0, 0, -1), 1e9);
    const clip = [clipPlane];

    // Scene box (a plane that never cuts keeps its program the same as the clipped lines').
    const boxGeo = new THREE.BoxBufferGeometry(tb.max[0] - tb.min[0], tb.max[1] - tb.min[1], tb.max[2] - tb.min[2]);
    const boxLines = new THREE.LineSegments(new THREE.EdgesGeometry(boxGeo),
                                            new THREE.LineBasicMaterial({ color: 0x556070, clippingPlanes: [new THREE.Plane(new THREE.Vector3(0, 0, -1), 1e9)] }));
    boxLines.position.copy(ctr);
    scene.add(boxLines);

    // Truth (faint) and the known occupied cells (instanced cubes, shown by frame).
    const truth = truthPoints(d.truth);
    truth.renderOrder = 2;
    scene.add(truth);
    const known = voxelMesh(hist.cells, hist.spans, { opacity: 1, byHeight: true });
    scene.add(known);

    // Trajectory coloured by speed.
    let vmax = 0.1;
    for (let i = 0; i < n; ++i) vmax = Math.max(vmax, d.speed[i]);
    const tcol = new Float32Array(3 * n);
    for (let i = 0; i < n; ++i) { const c = ramp(d.speed[i] / vmax); tcol[3 * i] = c[0]; tcol[3 * i + 1] = c[1]; tcol[3 * i + 2] = c[2]; }
    const tg = new THREE.BufferGeometry();
    tg.setAttribute('position', new THREE.BufferAttribute(d.pos, 3));
    tg.setAttribute('color', new THREE.BufferAttribute(tcol, 3));
    const traj = new THREE.Line(tg, new THREE.LineBasicMaterial({ vertexColors: THREE.VertexColors, clippingPlanes: clip }));
    traj.frustumCulled = false;
    traj.layers.enable(LAYERS.trajectory);
    scene.add(traj);

    // Vehicle and camera frustum.
    const vehicle = new THREE.Group();
    const body = new THREE.Mesh(new THREE.SphereBufferGeometry(Math.max(0.1, meta.vehicle_radius), 16, 12),
                                new THREE.MeshBasicMaterial({ color: 0xff8c1a, clippingPlanes: clip }));
    body.layers.enable(LAYERS.vehicle);
    vehicle.add(body);
    const R = meta.sensor.range, th = Math.tan(meta.sensor.hfov_deg * Math.PI / 360), tv = Math.tan(meta.sensor.vfov_deg * Math.PI / 360);
    const fx = R / Math.sqrt(1 + th * th + tv * tv);
    const corners = [[fx, fx * th, fx * tv], [fx, -fx * th, fx * tv], [fx, -fx * th, -fx * tv], [fx, fx * th, -fx * tv]];
    const fv = [];
    for (let i = 0; i < 4; ++i) { fv.push(0, 0, 0, ...corners[i], ...corners[i], ...corners[(i + 1) % 4]); }
    const fg = new THREE.BufferGeometry();
    fg.setAttribute('position', new THREE.Float32BufferAttribute(fv, 3));
    const frustum = new THREE.LineSegments(fg, new THREE.LineBasicMaterial({ color: 0xffd080, clippingPlanes: clip }));
    frustum.layers.enable(LAYERS.frustum);
    vehicle.add(frustum);
    scene.add(vehicle);

    // Goals: built (cyan) and failed (red); the current one ringed.
    const gp = new Float32Array(3 * d.goals.length), gc = new Float32Array(3 * d.goals.length);
    d.goals.forEach((g, i) => { gp.set(g.p, 3 * i); gc.set(g.built ? [0.2, 0.9, 1] : [1, 0.25, 0.25], 3 * i); });
    const gg = new THREE.BufferGeometry();
    gg.setAttribute('position', new THREE.BufferAttribute(gp, 3));
    gg.setAttribute('color', new THREE.BufferAttribute(gc, 3));
    const goals = new THREE.Points(gg, new THREE.PointsMaterial({ size: 0.18, vertexColors: THREE.VertexColors, clippingPlanes: clip }));
    goals.frustumCulled = false;
    scene.add(goals);
    const ring = new THREE.Mesh(new THREE.TorusBufferGeometry(0.35, 0.04, 8, 32), new THREE.MeshBasicMaterial({ color: 0x40e0ff, clippingPlanes: clip }));
    scene.add(ring);

    // Skeleton graph and regions (SCOPE): a snapshot is decoded and built when it is shown.
    const graph = new THREE.Group();
    scene.add(graph);
    let shownGraph = -2;
    function showGraph(gi) {
      if (gi === shownGraph) return;
      shownGraph = gi;
      for (const c of graph.children.slice()) { graph.remove(c); c.geometry.dispose(); c.material.dispose(); }
      api.graphNodes = 0;
      api.regions = 0;
      $('legend').replaceChildren();
      if (gi < 0) return;
      const g = decodeGraph(d, gi), m = g.nodes.length;
      const p = new Float32Array(3 * m), col = new Float32Array(3 * m), ai = [];
      for (let i = 0; i < m; ++i) {
        centre(g.nodes[i], p, 3 * i);
        const c = new THREE.Color(g.tags[i] ? palette[(g.tags[i] - 1) % palette.length] : 0x8a94a6);
        col[3 * i] = c.r; col[3 * i + 1] = c.g; col[3 * i + 2] = c.b;
        if (g.tags[i]) ai.push(i);
      }
      const geo = (index) => {
        const b = new THREE.BufferGeometry();
        b.setAttribute('position', new THREE.BufferAttribute(p, 3));
        b.setAttribute('color', new THREE.BufferAttribute(col, 3));
        if (index) b.setIndex(index);
        return b;
      };
      graph.add(new THREE.Points(geo(null), new THREE.PointsMaterial({ size: 0.2, vertexColors: THREE.VertexColors, clippingPlanes: clip })));
      // Activated nodes again, larger: the regions are what SCOPE chose its target among.
      graph.add(new THREE.Points(geo(ai), new THREE.PointsMaterial({ size: 0.55, vertexColors: THREE.VertexColors, clippingPlanes: clip })));
      graph.add(new THREE.LineSegments(geo(new THREE.BufferAttribute(g.edges, 1)),
                                       new THREE.LineBasicMaterial({ color: 0x7f9fff, transparent: true, opacity: 0.55, clippingPlanes: clip })));
      for (const c of graph.children) c.frustumCulled = false;
      api.graphNodes = m;
      api.regions = g.regions.length;
      regionLegend(g, ai.length);
    }
    function graphAt(f) {
      let lo = 0, hi = d.graphs.length - 1, best = -1;
      while (lo <= hi) { const mid = (lo + hi) >> 1; if (d.graphs[mid].frame <= f) { best = mid; lo = mid + 1; } else hi = mid - 1; }
      return best;
    }

    // Coverage curve with a cursor.
    const cv = $('coverage'), cx = cv.getContext('2d');
    const tEnd = n ? d.t[n - 1] : 1, cMax = Math.max(1e-6, meta.result.task_box_volume_m3, n ? d.cov[n - 1] : 0);
    function drawCoverage(f) {
      const W = cv.width, H = cv.height, L = 60, B = 40;
      cx.clearRect(0, 0, W, H);
      cx.strokeStyle = '#556'; cx.strokeRect(L, 8, W - L - 8, H - B - 8);
      cx.fillStyle = '#aab'; cx.font = '20px sans-serif';
      cx.fillText('coverage (m\u00b3) over time (s)', L + 6, 30);
      cx.fillText('0', L - 20, H - B); cx.fillText(cMax.toFixed(0), 2, 26); cx.fillText(tEnd.toFixed(0), W - 60, H - 12);
      cx.strokeStyle = '#7fd0ff'; cx.lineWidth = 2; cx.beginPath();
      for (let i = 0; i < n; i += Math.max(1, Math.floor(n / 1500))) {
        const x = L + (W - L - 8) * d.t[i] / Math.max(tEnd, 1e-6), y = H - B - (H - B - 8) * d.cov[i] / cMax;
        i ? cx.lineTo(x, y) : cx.moveTo(x, y);
      }
      cx.stroke();
      const x = L + (W - L - 8) * (n ? d.t[f] : 0) / Math.max(tEnd, 1e-6);
      cx.strokeStyle = '#ff8c1a'; cx.beginPath(); cx.moveTo(x, 8); cx.lineTo(x, H - B); cx.stroke();
    }

    // State.
    const slider = $('time');
    slider.max = String(Math.max(0, n - 1));
    let frame = 0, playing = false, simT = 0, follow = false, redraw = () => {};
    function setFrame(f) {
      frame = Math.max(0, Math.min(n - 1, f | 0));
      simT = n ? d.t[frame] : 0;
      slider.value = String(frame);
      known.material.uniforms.frame.value = frame;
      known.geometry.maxInstancedCount = n ? hist.addedUpTo[frame] : 0;
      tg.setDrawRange(0, frame + 1);
      const px = d.pos[3 * frame], py = d.pos[3 * frame + 1], pz = d.pos[3 * frame + 2];
      vehicle.position.set(px, py, pz);
      vehicle.rotation.set(0, 0, d.yaw[frame]);
      let ng = 0;
      while (ng < d.goals.length && d.goals[ng].t <= simT + 1e-9) ++ng;
      gg.setDrawRange(0, ng);
      ring.visible = ng > 0 && $('show-goals').checked;
      if (ng > 0) ring.position.set(...d.goals[ng - 1].p);
      showGraph($('show-graph').checked ? graphAt(frame) : -1);
      const drawn = n ? hist.addedUpTo[frame] - hist.removedUpTo[frame] : 0;
      api.frame = frame; api.voxelsDrawn = drawn; api.vehicle = [px, py, pz];
      text($('clock'), 't = ' + simT.toFixed(1) + ' / ' + tEnd.toFixed(1) + ' s');
      text($('status'), 'frame ' + frame + ' of ' + n + ' \u00b7 voxels drawn ' + drawn + ' \u00b7 speed ' + (n ? d.speed[frame] : 0).toFixed(2) +
           ' m/s \u00b7 coverage ' + (n ? d.cov[frame] : 0).toFixed(1) + ' m\u00b3 \u00b7 goals ' + ng + ' of ' + d.goals.length);
      $('status').dataset.voxels = String(drawn);
      drawCoverage(frame);
      if (follow) { controls.target.set(px, py, pz); controls.update(); }
      redraw();
    }
    api.setFrame = setFrame;
    function frameAtTime(t) {
      let lo = 0, hi = n - 1;
      while (lo < hi) { const mid = (lo + hi + 1) >> 1; if (d.t[mid] <= t) lo = mid; else hi = mid - 1; }
      return lo;
    }

    // Controls.
    slider.addEventListener('input', () => setFrame(+slider.value));
    $('play').addEventListener('click', () => {
      playing = !playing;
      if (playing && frame >= n - 1) setFrame(0);
      last = performance.now();
      text($('play'), playing ? 'pause' : 'play');
      redraw();
    });
    cv.addEventListener('click', (e) => {
      const r = cv.getBoundingClientRect(), L = 60 * r.width / cv.width;
      setFrame(frameAtTime(tEnd * (e.clientX - r.left - L) / (r.width - L - 8 * r.width / cv.width)));
    });
    const toggles = { 'show-truth': [truth], 'show-map': [known], 'show-traj': [traj], 'show-goals': [goals, ring], 'show-vehicle': [vehicle], 'show-graph': [graph] };
    for (const id of Object.keys(toggles))
      $(id).addEventListener('change', () => { for (const o of toggles[id]) o.visible = $(id).checked; setFrame(frame); });
    const zs = $('section-z');
    zs.min = String(G.origin[2]); zs.max = String(G.origin[2] + res * G.dims[2]); zs.step = String(res);
    // Ceilings above the task box would hide the view: the section starts at its top.
    let clipZ = zHi;
    zs.value = String(zHi);
    $('section').checked = true;
    function section() {
      const on = $('section').checked, c = on ? clipZ : 1e9;
      known.material.uniforms.clipZ.value = c; truth.material.uniforms.clipZ.value = c;
      clipPlane.constant = c;
      text($('section-label'), on ? 'z \u2264 ' + clipZ.toFixed(2) + ' m' : 'off');
      redraw();
    }
    $('section').addEventListener('change', section);
    zs.addEventListener('input', () => { clipZ = +zs.value; section(); });
    section();
    $('view-top').addEventListener('click', () => { follow = false; viewTop(); });
    $('view-3d').addEventListener('click', () => { follow = false; view3d(); });
    $('view-follow').addEventListener('click', () => { follow = true; setFrame(frame); });
    // The section at any height (the slider's steps are the grid's), or off for null.
    api.section = (z) => { $('section').checked = z !== null; if (z !== null) { clipZ = +z; zs.value = String(z); } section(); };
    api.view = (v) => { follow = v === 'follow'; if (follow) setFrame(frame); else (v === 'top' ? viewTop() : view3d()); };
    api.vehicleRadius = Math.max(0.1, meta.vehicle_radius);
    api.trajectoryZ = [Infinity, -Infinity];
    for (let i = 0; i < n; ++i) api.trajectoryZ = [Math.min(api.trajectoryZ[0], d.pos[3 * i + 2]), Math.max(api.trajectoryZ[1], d.pos[3 * i + 2])];
    // Pixels one part (LAYERS) covers when drawn alone from the current camera, section included.
    api.pixels = (part) => {
      const target = new THREE.WebGLRenderTarget(canvas.width, canvas.height), saved = camera.layers.mask;
      const px = new Uint8Array(4 * canvas.width * canvas.height);
      camera.layers.set(LAYERS[part]);
      renderer.setClearColor(0x000000, 0);
      renderer.setRenderTarget(target);
      renderer.clear();
      renderer.render(scene, camera);
      renderer.readRenderTargetPixels(target, 0, 0, canvas.width, canvas.height, px);
      renderer.setRenderTarget(null);
      renderer.setClearColor(0x1b1e23, 1);
      camera.layers.mask = saved;
      target.dispose();
      let count = 0;
      for (let i = 3; i < px.length; i += 4) if (px[i] > 0) ++count;
      redraw();
      return count;
    };

    function resize() {
      const [pw, ph] = fitCanvas();
      camera.aspect = pw / Math.max(1, ph);
      camera.updateProjectionMatrix();
      truth.material.uniforms.scale.value = res * ph / (2 * Math.tan(camera.fov * Math.PI / 360));
    }
    window.addEventListener('resize', resize);
    resize();
    // Draws on demand: a frame is rendered only after something changed.
    let last = performance.now(), queued = false;
    function tick(now) {
      queued = false;
      const dt = Math.min(0.25, (now - last) / 1000);
      last = now;
      if (playing && n) {
        simT += dt * +$('speed').value;
        if (simT >= tEnd) { simT = tEnd; playing = false; text($('play'), 'play'); }
        const f = frameAtTime(simT);
        if (f !== frame) { const keep = simT; setFrame(f); simT = keep; }
        redraw();
      }
      renderer.render(scene, camera);
    }
    redraw = () => { if (!queued) { queued = true; requestAnimationFrame(tick); } };
    controls.addEventListener('change', redraw);
    window.addEventListener('resize', redraw);
    setFrame(0);
    performance.mark('replay:built');
    renderer.render(scene, camera);
    // Reading a pixel waits until the frame is drawn: the mark is the first frame's, not its order's.
    renderer.getContext().readPixels(0, 0, 1, 1, 6408, 5121, new Uint8Array(4));
    performance.mark('replay:first-frame');
  }

  // The regions of a snapshot, most isolated first: what SCOPE weighed when it chose a target.
  function regionLegend(g, activated) {
    const box = $('legend'), head = document.createElement('div');
    text(head, 'skeleton at iteration ' + g.iteration + ': ' + g.nodes.length + ' nodes, ' + g.edges.length / 2 + ' edges, ' +
         activated + ' activated in ' + g.regions.length + ' regions (activated nodes coloured by region, others grey)');
    box.appendChild(head);
    if (!g.regions.length) return;
    const order = g.regions.map((r, i) => i).sort((a, b) => g.regions[b].sIso - g.regions[a].sIso || a - b);
    const table = document.createElement('table');
    const row = (cells, colour) => {
      const tr = document.createElement('tr');
      cells.forEach((c, k) => {
        const td = document.createElement('td');
        if (k === 0 && colour !== undefined) {
          const sw = document.createElement('span');
          sw.className = 'swatch';
          sw.style.background = '#' + colour.toString(16).padStart(6, '0');
          td.appendChild(sw);
        }
        td.appendChild(document.createTextNode(c));
        tr.appendChild(td);
      });
      table.appendChild(tr);
    };
    row(['region', 'nodes', 'N_ext', 'S_iso']);
    const shown = order.slice(0, 20);
    for (const i of shown) row([String(i + 1), String(g.regions[i].nodes), String(g.regions[i].nExt), g.regions[i].sIso.toFixed(3)], palette[i % palette.length]);
    if (order.length > shown.length) row(['+' + (order.length - shown.length) + ' more', '', '', '']);
    box.appendChild(table);
  }

  function markAt(name) {
    const m = performance.getEntriesByName(name, 'mark');
    return m.length ? Math.round(m[m.length - 1].startTime) : null;
  }

  async function main() {
    infoRows();
    const raw = await inflate(b64($('replay-data').textContent));
    performance.mark('replay:inflated');
    const d = decode(raw);
    performance.mark('replay:decoded');
    build(d);
    api.frames = d.t.length;
    api.truthVoxels = d.truth.length;
    api.graphs = d.graphs.length;
    api.snapshotFrames = d.graphs.map((g) => g.frame);
    // Milliseconds from the navigation's start (performance marks, also in the browser's profiler).
    api.timing = {};
    for (const k of ['start', 'inflated', 'decoded', 'context', 'built', 'first-frame']) api.timing[k] = markAt('replay:' + k);
    api.loadMs = api.timing['first-frame'];
    api.ready = true;
    document.body.dataset.ready = '1';
  }
  main().catch((e) => { text($('error'), 'replay failed: ' + e.message); console.error(e); });
})();
