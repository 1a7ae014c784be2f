// The gltfanim web viewer: the C core (gltfanim_viewer.wasm, web/viewer_api.c) loads, validates,
// samples and computes world and joint matrices; this file draws them with WebGL2 and runs the UI.
// The test contract (docs/WEB.md): index.html?asset=URL&t=T&dump=world|joints[&animation=N].
'use strict';

(async function main() {
    const params = new URLSearchParams(location.search);
    const $ = (id) => document.getElementById(id);
    const dumpEl = $('dump');
    if (params.get('view') === 'canvas') document.body.classList.add('canvas-only');
    const writeDump = (value) => {
        document.body.classList.add('dumping');
        dumpEl.textContent = typeof value === 'string' ? value : JSON.stringify(value);
    };

    // ?bench=1 loads everything synchronously (XHR, WebAssembly.Module) so that the whole run ends
    // before the load event: headless Chromium's --dump-dom then shows the result without virtual
    // time, which would freeze performance.now.
    const bench = params.get('bench') === '1';
    const syncBytes = (url) => {
        const xhr = new XMLHttpRequest();
        xhr.open('GET', url, false);
        xhr.overrideMimeType('text/plain; charset=x-user-defined');
        xhr.send();
        if (xhr.status !== 200) throw new Error('HTTP ' + xhr.status + ' for ' + url);
        const text = xhr.responseText, bytes = new Uint8Array(text.length);
        for (let i = 0; i < text.length; i++) bytes[i] = text.charCodeAt(i) & 0xff;
        return bytes;
    };
    const moduleOptions = bench ? {
        instantiateWasm(imports, done) {
            const module = new WebAssembly.Module(syncBytes('gltfanim_viewer.wasm'));
            done(new WebAssembly.Instance(module, imports), module);
            return {};
        },
    } : {};

    let M;
    try {
        M = await createGltfanimViewer(moduleOptions);
    } catch (e) {
        writeDump({error: 'wasm: ' + e});
        return;
    }
    const c = (name, ret, args) => M.cwrap(name, ret, args);
    const api = {
        clear: c('gav_clear', null, []),
        addFile: c('gav_add_file', 'number', ['string', 'number']),
        load: c('gav_load', 'number', ['string']),
        report: c('gav_report', 'string', []),
        info: c('gav_info', 'string', []),
        sample: c('gav_sample', 'number', ['number', 'number']),
        nodeCount: c('gav_node_count', 'number', []),
        world: c('gav_world', 'number', []),
        joints: c('gav_joints', 'number', ['number']),
        dump: c('gav_dump', 'string', ['number', 'number', 'number', 'number']),
        pointers: c('gav_pointers', 'string', ['number']),
        arrayCount: c('gav_array_count', 'number', []),
        accessor: c('gav_accessor', 'number', ['number']),
        curve: c('gav_curve', 'number', ['number', 'number', 'number', 'number', 'number']),
        mixerStart: c('gav_mixer_start', 'number', ['number', 'number']),
        mixerCrossFade: c('gav_mixer_cross_fade', null, ['number', 'number']),
        mixerUpdate: c('gav_mixer_update', null, ['number', 'number', 'number']),
        mixerState: c('gav_mixer_state', 'string', []),
        mixerStop: c('gav_mixer_stop', null, []),
        bench: c('gav_bench', 'number', ['number', 'number', 'number']),
    };
    // Float arrays are read straight out of the wasm heap (copied: the heap may grow and move).
    const floats = (ptr, count) => (ptr ? new Float32Array(M.HEAPF32.buffer, ptr, count).slice() : null);
    const accessorFloats = (index) => {
        const ptr = api.accessor(index);
        return ptr ? floats(ptr, api.arrayCount()) : null;
    };

    // ---- state ----------------------------------------------------------------------------------
    let info = null;          // gav_info()
    let anim = -1;            // the clip shown
    let duration = 0;
    let time = 0;
    let playing = false;
    let direction = 1;        // ping-pong direction of the sample mode
    let mixerOn = false;
    let selected = -1;        // selected node
    let world = null;         // Float32Array(16 n), glTF node order
    let dirty = true;         // draw at the next animation frame
    const redraw = () => { dirty = true; };
    const setStatus = (text) => { $('status').textContent = text; };

    // ---- files ----------------------------------------------------------------------------------
    function addBytes(name, bytes) {
        const ptr = api.addFile(name, bytes.length);
        if (!ptr) throw new Error('out of memory for ' + name);
        M.HEAPU8.set(bytes, ptr);
    }
    const isGlb = (bytes) => bytes.length >= 4 && bytes[0] === 0x67 && bytes[1] === 0x6c && bytes[2] === 0x54 && bytes[3] === 0x46;

    // External buffers of a .gltf: URIs that are not data: URIs, fetched relative to the asset.
    function externalUris(bytes) {
        try {
            const json = JSON.parse(new TextDecoder().decode(bytes));
            return (json.buffers || []).map((b) => b && b.uri).filter((u) => typeof u === 'string' && !/^data:/i.test(u));
        } catch (e) {
            return []; // the C loader reports the JSON error with its offset
        }
    }

    async function loadUrl(url) {
        const base = new URL(url, location.href);
        if (bench) { // synchronous (see moduleOptions); a .glb only
            const name = decodeURIComponent(base.pathname.split('/').pop() || 'asset');
            api.clear();
            addBytes(name, syncBytes(base));
            return openLoaded(name);
        }
        const response = await fetch(base);
        if (!response.ok) throw new Error('HTTP ' + response.status + ' for ' + url);
        const bytes = new Uint8Array(await response.arrayBuffer());
        const name = decodeURIComponent(base.pathname.split('/').pop() || 'asset');
        api.clear();
        addBytes(name, bytes);
        if (!isGlb(bytes)) {
            for (const uri of externalUris(bytes)) {
                const r = await fetch(new URL(uri, base));
                if (r.ok) addBytes(safeDecode(uri), new Uint8Array(await r.arrayBuffer()));
            }
        }
        return openLoaded(name);
    }
    const safeDecode = (s) => { try { return decodeURIComponent(s); } catch (e) { return s; } };

    async function loadFiles(fileList) {
        const files = Array.from(fileList);
        const main = files.find((f) => /\.glb$/i.test(f.name)) || files.find((f) => /\.gltf$/i.test(f.name));
        if (!main) { setStatus('no .glb or .gltf among the files'); return false; }
        api.clear();
        for (const f of files) addBytes(f.webkitRelativePath || f.name, new Uint8Array(await f.arrayBuffer()));
        return openLoaded(main.webkitRelativePath || main.name);
    }

    function openLoaded(name) {
        const result = api.load(name);
        const report = JSON.parse(api.report());
        showReport(report);
        renderer.clearMeshes();
        if (result !== 0) {
            info = null;
            setStatus(name + ': ' + report.result);
            return false;
        }
        info = JSON.parse(api.info());
        setStatus(name + ': ' + info.nodes.length + ' nodes, ' + info.animations.length + ' animations, ' +
                  info.skins.length + ' skins (gltfanim ' + info.version + ', ' + info.kernel + ' kernels)');
        $('drop-hint').style.display = 'none';
        buildClipLists();
        buildTree();
        renderer.buildMeshes(info, accessorFloats);
        mixerOn = false;
        selectClip(Math.min(Math.max(0, parseInt(params.get('animation') || '0', 10) || 0), info.animations.length - 1));
        renderer.frame(sceneBounds());
        return true;
    }

    // ---- panels ---------------------------------------------------------------------------------
    function el(tag, attrs, ...children) {
        const e = document.createElement(tag);
        Object.assign(e, attrs || {});
        for (const child of children) e.append(child);
        return e;
    }

    function showReport(report) {
        const box = $('report');
        box.textContent = '';
        box.append(el('div', {}, report.result + ': ' + report.errors + ' errors, ' + report.warnings + ' warnings, ' +
                       (report.infos + report.hints) + ' infos/hints'));
        for (const d of report.diagnostics) {
            const where = d.pointer !== null ? (d.pointer === '' ? '(root)' : d.pointer) : '@' + d.offset;
            box.append(el('div', {className: d.severity}, d.severity + ' ', el('code', {}, d.code), ' ',
                          el('code', {}, where), ' ' + d.message));
        }
    }

    function buildClipLists() {
        for (const id of ['clip', 'clip-b']) {
            const select = $(id);
            select.textContent = '';
            info.animations.forEach((a, i) => {
                select.append(el('option', {value: i, disabled: !a.ok},
                                 i + ': ' + (a.name || '(unnamed)') + ' (' + a.duration.toFixed(2) + ' s)'));
            });
            if (info.animations.length === 0) select.append(el('option', {value: -1}, 'rest pose (no animations)'));
        }
        if (info.animations.length > 1) $('clip-b').value = 1;
    }

    function buildTree() {
        const tree = $('tree');
        tree.textContent = '';
        const seen = new Set();
        const item = (n) => {
            seen.add(n);
            const node = info.nodes[n];
            const tags = (node.mesh >= 0 ? ' mesh ' + node.mesh : '') + (node.skin >= 0 ? ' skin ' + node.skin : '');
            const label = el('span', {}, n + ' ' + (node.name || '(unnamed)'));
            label.dataset.node = n;
            label.onclick = () => selectNode(n);
            const li = el('li', {}, label, el('span', {className: 'tag'}, tags));
            if (node.children.length) li.append(el('ul', {}, ...node.children.filter((k) => !seen.has(k)).map(item)));
            return li;
        };
        const roots = [];
        for (const s of info.scenes) for (const r of s.nodes) if (!seen.has(r)) roots.push(item(r));
        info.nodes.forEach((node, n) => { if (node.parent < 0 && !seen.has(n)) roots.push(item(n)); });
        tree.append(el('ul', {}, ...roots));
    }

    function selectNode(n) {
        selected = n;
        for (const span of document.querySelectorAll('#tree li > span[data-node]'))
            span.classList.toggle('selected', +span.dataset.node === n);
        $('curve-node').textContent = n >= 0 ? n + ' ' + (info.nodes[n].name || '(unnamed)') : '';
        curveCache = null;
        dirty = true;
    }

    function selectClip(a) {
        anim = info.animations.length ? a : -1;
        $('clip').value = anim;
        duration = anim >= 0 ? info.animations[anim].duration : 0;
        time = Math.min(time, duration);
        $('scrub').max = duration || 1;
        if (mixerOn) { api.mixerStop(); mixerOn = false; }
        // Select the first animated node so the curve panel shows something.
        if (anim >= 0) {
            const ch = info.animations[anim].channels.find((x) => x.node >= 0);
            if (ch && (selected < 0 || !info.animations[anim].channels.some((x) => x.node === selected))) selectNode(ch.node);
        }
        curveCache = null;
        update(0);
    }

    // ---- time -----------------------------------------------------------------------------------
    const loopMode = () => +$('loop').value; // 0 repeat, 1 once, 2 ping-pong (ga_loop_mode)

    function advance(dt) {
        if (mixerOn) {
            api.mixerUpdate(playing ? dt : 0, playing ? +$('speed').value || 0 : 0, loopMode());
            const state = JSON.parse(api.mixerState());
            time = state.actions.reduce((best, a) => (a.weight > best.w ? {w: a.weight, t: a.time} : best), {w: -1, t: 0}).t;
            $('mixer-state').textContent = state.actions.map((a) => 'clip ' + a.animation + ': weight ' +
                                                                   a.weight.toFixed(2) + ' t ' + a.time.toFixed(2)).join(', ');
            return;
        }
        if (playing && duration > 0) {
            time += dt * (+$('speed').value || 0) * direction;
            const mode = loopMode();
            if (mode === 0) time = ((time % duration) + duration) % duration;
            else if (mode === 1) {
                if (time > duration || time < 0) { time = Math.min(Math.max(time, 0), duration); setPlaying(false); }
            } else {
                if (time > duration) { time = 2 * duration - time; direction = -direction; }
                if (time < 0) { time = -time; direction = -direction; }
                time = Math.min(Math.max(time, 0), duration);
            }
        }
        api.sample(anim, time);
    }

    function update(dt) {
        if (!info) return;
        advance(dt);
        world = floats(api.world(), 16 * info.nodes.length);
        dirty = true;
        $('scrub').value = time;
        $('time-label').textContent = time.toFixed(3) + ' / ' + duration.toFixed(3) + ' s';
    }

    function setPlaying(on) {
        playing = on;
        $('play').textContent = on ? 'pause' : 'play';
    }

    $('play').onclick = () => setPlaying(!playing);
    $('scrub').oninput = () => { time = +$('scrub').value; if (mixerOn) { api.mixerStop(); mixerOn = false; } update(0); };
    const step = (sign) => {
        if (mixerOn) { api.mixerStop(); mixerOn = false; }
        setPlaying(false);
        time = Math.min(Math.max(time + sign / Math.max(1, +$('fps').value || 30), 0), duration);
        update(0);
    };
    $('back').onclick = () => step(-1);
    $('fwd').onclick = () => step(1);
    $('clip').onchange = () => selectClip(+$('clip').value);
    $('curve-path').onchange = () => { curveCache = null; };
    $('cross-fade').onclick = () => {
        if (!info) return;
        const b = +$('clip-b').value;
        if (!mixerOn) {
            if (!api.mixerStart(anim, b)) { $('mixer-state').textContent = 'both clips must be usable'; return; }
            mixerOn = true;
        }
        api.mixerCrossFade(Math.max(0, +$('fade').value || 0), 0);
        setPlaying(true);
    };
    $('mixer-off').onclick = () => { if (mixerOn) api.mixerStop(); mixerOn = false; $('mixer-state').textContent = ''; update(0); };
    document.addEventListener('keydown', (e) => {
        if (e.target.tagName === 'INPUT' || e.target.tagName === 'SELECT') return;
        if (e.key === ' ') { setPlaying(!playing); e.preventDefault(); }
        if (e.key === 'ArrowLeft') step(-1);
        if (e.key === 'ArrowRight') step(1);
    });

    // ---- open / drop ----------------------------------------------------------------------------
    $('open').onchange = (e) => loadFiles(e.target.files).catch((err) => setStatus(String(err)));
    const view = document.body;
    view.addEventListener('dragover', (e) => { e.preventDefault(); document.body.classList.add('dragging'); });
    view.addEventListener('dragleave', () => document.body.classList.remove('dragging'));
    view.addEventListener('drop', (e) => {
        e.preventDefault();
        document.body.classList.remove('dragging');
        loadFiles(e.dataTransfer.files).catch((err) => setStatus(String(err)));
    });

    // ---- rendering (WebGL2) ---------------------------------------------------------------------
    const renderer = createRenderer($('gl'), redraw);

    function sceneBounds() {
        const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
        const add = (x, y, z) => { const p = [x, y, z]; for (let i = 0; i < 3; i++) { lo[i] = Math.min(lo[i], p[i]); hi[i] = Math.max(hi[i], p[i]); } };
        if (world) for (let n = 0; n < info.nodes.length; n++) add(world[16 * n + 12], world[16 * n + 13], world[16 * n + 14]);
        for (const m of renderer.meshBounds()) {
            if (m.skin >= 0 || !world) continue; // skinned meshes are framed by their joints
            const b = m.bounds, w = world.subarray(16 * m.node, 16 * m.node + 16);
            for (let corner = 0; corner < 8; corner++) {
                const p = [b[corner & 1 ? 3 : 0], b[corner & 2 ? 4 : 1], b[corner & 4 ? 5 : 2]];
                add(w[0] * p[0] + w[4] * p[1] + w[8] * p[2] + w[12], w[1] * p[0] + w[5] * p[1] + w[9] * p[2] + w[13],
                    w[2] * p[0] + w[6] * p[1] + w[10] * p[2] + w[14]);
            }
        }
        if (!isFinite(lo[0])) return [-1, -1, -1, 1, 1, 1];
        return lo.concat(hi);
    }

    function draw() {
        if (!info || !world) { renderer.clear(); return; }
        renderer.begin();
        const n = info.nodes.length;
        const b = sceneBounds();
        const size = Math.max(b[3] - b[0], b[4] - b[1], b[5] - b[2], 1e-3);
        if ($('show-mesh').checked) renderer.drawMeshes(world, (skin) => floats(api.joints(skin), 16 * info.skins[skin].joints.length));
        const lines = [];
        const push = (a, bb, col) => lines.push(a[0], a[1], a[2], col[0], col[1], col[2], bb[0], bb[1], bb[2], col[0], col[1], col[2]);
        const pos = (k) => [world[16 * k + 12], world[16 * k + 13], world[16 * k + 14]];
        if ($('show-bones').checked) {
            for (let k = 0; k < n; k++) {
                const p = info.nodes[k].parent;
                if (p >= 0) push(pos(p), pos(k), k === selected ? [1, 0.85, 0.2] : [0.85, 0.85, 0.9]);
            }
        }
        if ($('show-axes').checked) {
            const len = size * 0.04;
            for (let k = 0; k < n; k++) {
                const o = pos(k), scale = k === selected ? 2.5 : 1;
                for (let axis = 0; axis < 3; axis++) {
                    const v = [world[16 * k + 4 * axis], world[16 * k + 4 * axis + 1], world[16 * k + 4 * axis + 2]];
                    const l = Math.hypot(v[0], v[1], v[2]) || 1;
                    const e = [o[0] + v[0] / l * len * scale, o[1] + v[1] / l * len * scale, o[2] + v[2] / l * len * scale];
                    push(o, e, axis === 0 ? [1, 0.3, 0.3] : axis === 1 ? [0.3, 1, 0.3] : [0.35, 0.5, 1]);
                }
            }
        }
        renderer.drawLines(new Float32Array(lines), /*on top*/ true);
    }

    // ---- curve panel ----------------------------------------------------------------------------
    let curveCache = null;
    function drawCurve() {
        const canvas = $('curve');
        const dpr = window.devicePixelRatio || 1;
        const w = Math.max(1, Math.round(canvas.clientWidth * dpr)), h = Math.max(1, Math.round(canvas.clientHeight * dpr));
        if (canvas.width !== w || canvas.height !== h) { canvas.width = w; canvas.height = h; }
        const g = canvas.getContext('2d');
        g.fillStyle = '#101216';
        g.fillRect(0, 0, w, h);
        if (!info || anim < 0 || selected < 0 || duration <= 0) return;
        const path = +$('curve-path').value;
        if (!curveCache) {
            const samples = 300;
            const data = floats(api.curve(anim, selected, samples, 0, duration), 10 * samples);
            const ch = info.animations[anim].channels.find((x) => x.node === selected && x.path === ['translation', 'rotation', 'scale'][path]);
            curveCache = {data, samples, keys: ch && ch.input >= 0 ? accessorFloats(ch.input) : null, interpolation: ch ? ch.interpolation : ''};
        }
        const {data, samples, keys} = curveCache;
        if (!data) return;
        const first = [0, 3, 7][path], width = [3, 4, 3][path];
        let lo = Infinity, hi = -Infinity;
        for (let i = 0; i < samples; i++) for (let k = 0; k < width; k++) { const v = data[10 * i + first + k]; lo = Math.min(lo, v); hi = Math.max(hi, v); }
        if (hi - lo < 1e-6) { lo -= 1; hi += 1; }
        const pad = 8 * dpr, X = (t) => pad + (w - 2 * pad) * t / duration, Y = (v) => h - pad - (h - 2 * pad) * (v - lo) / (hi - lo);
        g.strokeStyle = '#343842';
        g.beginPath(); g.moveTo(pad, Y(0)); g.lineTo(w - pad, Y(0)); g.stroke();
        if (keys) {
            g.strokeStyle = '#2a2e37';
            for (const t of keys) { g.beginPath(); g.moveTo(X(t), pad); g.lineTo(X(t), h - pad); g.stroke(); }
        }
        const colors = ['#ff6b6b', '#6bdc6b', '#6b9bff', '#e0e0e0'];
        g.lineWidth = 1.5 * dpr;
        for (let k = 0; k < width; k++) {
            g.strokeStyle = colors[k];
            g.beginPath();
            for (let i = 0; i < samples; i++) {
                const x = X(duration * i / (samples - 1)), y = Y(data[10 * i + first + k]);
                if (i) g.lineTo(x, y); else g.moveTo(x, y);
            }
            g.stroke();
        }
        g.lineWidth = 1;
        g.strokeStyle = '#4fa3ff';
        g.beginPath(); g.moveTo(X(time), 0); g.lineTo(X(time), h); g.stroke();
        g.fillStyle = '#8a90a0';
        g.font = 11 * dpr + 'px sans-serif';
        g.fillText(hi.toPrecision(4) + ' .. ' + lo.toPrecision(4) + (curveCache.interpolation ? '  ' + curveCache.interpolation : '') +
                   (keys ? '  ' + keys.length + ' keys' : ''), pad, pad + 10 * dpr);
    }

    function showPointers() {
        if (!info || anim < 0) return;
        const list = JSON.parse(api.pointers(anim));
        const box = $('pointers');
        box.textContent = '';
        if (!list.length) { box.textContent = 'none'; return; }
        for (const p of list)
            box.append(el('div', {}, el('code', {}, p.pointer), ' = ' + (p.value ? p.value.map((v) => +v.toFixed(4)).join(', ') : '(not sampled)')));
    }

    // ---- start ----------------------------------------------------------------------------------
    const asset = params.get('asset');
    const dump = params.get('dump');
    if (asset) {
        let ok = false;
        try {
            ok = await loadUrl(asset);
        } catch (e) {
            setStatus(String(e));
            if (dump) { writeDump({error: String(e)}); return; }
        }
        if (dump) {
            if (dump === 'report') { writeDump(api.report()); return; }
            if (!ok) { writeDump({error: JSON.parse(api.report()).result}); return; }
            if (dump === 'info') { writeDump(api.info()); return; }
            const what = dump === 'joints' ? 1 : 0;
            const float32 = params.get('float32') === '1' ? 1 : 0;
            // Batch form (one page load for many samples): `times=T1,T2,...` with `animation=N`, a list
            // `N1,N2` or `all` dumps a JSON array of the same objects plus "animation" and "time".
            const times = params.get('times');
            if (times) {
                const list = params.get('animation') === 'all' ? info.animations.map((a, i) => i)
                                                              : (params.get('animation') || '0').split(',').map(Number);
                const out = [];
                for (const a of list)
                    for (const t of times.split(','))
                        out.push('{"animation":' + a + ',"time":' + t + ',' + api.dump(a, +t, what, float32).slice(1));
                writeDump('[' + out.join(',') + ']');
            } else writeDump(api.dump(anim, +(params.get('t') || 0), what, float32));
            return;
        }
        if (bench) {
            // Wall-clock time on a possibly busy machine: the minimum (and the median) of `reps` short runs.
            const ms = +(params.get('ms') || 2000), reps = Math.max(1, +(params.get('reps') || 9));
            // Warm-up: V8 tiers hot wasm functions up from Liftoff to TurboFan on background threads,
            // which take seconds on a busy machine (sample + world is 2-3x slower until then).
            api.bench(anim, +(params.get('warmup') || 3000), 0);
            const measure = (what) => {
                const runs = [];
                for (let i = 0; i < reps; i++) runs.push(api.bench(anim, ms / reps, what));
                runs.sort((a, b) => a - b);
                return {min: runs[0], median: runs[reps >> 1]};
            };
            const world = measure(0), sampleOnly = measure(1);
            const result = {animation: anim, nodes: info ? info.nodes.length : 0, kernel: info ? info.kernel : '', reps,
                            sample_world_ns_per_node: world.min, sample_world_median: world.median,
                            sample_ns_per_node: sampleOnly.min, sample_median: sampleOnly.median,
                            user_agent: navigator.userAgent};
            writeDump(result);
            setStatus('bench: ' + JSON.stringify(result));
        }
        const t = params.get('t');
        if (t !== null) { time = +t; update(0); }
        if (params.get('play') === '1') setPlaying(true);
    }

    // Frames are drawn on demand (playing, or something changed): an idle page costs nothing, which
    // also keeps headless screenshot runs short.
    let last = performance.now();
    function frame(now) {
        const dt = Math.min(0.1, (now - last) / 1000);
        last = now;
        if (info && (playing || mixerOn)) update(dt);
        if (dirty) {
            dirty = false;
            draw();
            drawCurve();
            showPointers();
        }
        requestAnimationFrame(frame);
    }
    for (const id of ['show-mesh', 'show-bones', 'show-axes', 'curve-path']) $(id).addEventListener('change', redraw);
    window.addEventListener('resize', redraw);
    // One synchronous frame first, so a screenshot right after loading shows the pose.
    draw();
    drawCurve();
    requestAnimationFrame(frame);
})();

// ---- WebGL2 renderer ------------------------------------------------------------------------------
function createRenderer(canvas, onChange) {
    const gl = canvas.getContext('webgl2', {antialias: true, preserveDrawingBuffer: true});
    if (!gl) {
        document.getElementById('status').textContent = 'WebGL2 is not available';
        const dummy = () => [];
        return {clear: dummy, begin: dummy, drawLines: dummy, drawMeshes: dummy, buildMeshes: dummy, clearMeshes: dummy, meshBounds: dummy, frame: dummy};
    }
    const compile = (vs, fs) => {
        const p = gl.createProgram();
        for (const [type, src] of [[gl.VERTEX_SHADER, vs], [gl.FRAGMENT_SHADER, fs]]) {
            const s = gl.createShader(type);
            gl.shaderSource(s, '#version 300 es\nprecision highp float;\nprecision highp int;\n' + src);
            gl.compileShader(s);
            if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) throw new Error(gl.getShaderInfoLog(s));
            gl.attachShader(p, s);
        }
        gl.linkProgram(p);
        if (!gl.getProgramParameter(p, gl.LINK_STATUS)) throw new Error(gl.getProgramInfoLog(p));
        return p;
    };
    const lineProgram = compile(
        'layout(location=0) in vec3 pos; layout(location=1) in vec3 col; uniform mat4 viewProj; out vec3 vCol;\n' +
        'void main() { vCol = col; gl_Position = viewProj * vec4(pos, 1.0); }',
        'in vec3 vCol; out vec4 color; void main() { color = vec4(vCol, 1.0); }');
    // GPU skinning: joint matrices (world(joint) * inverseBind, from the C core) in an RGBA32F
    // texture, 4 texels per joint; skinned vertices come out in world space.
    const meshProgram = compile(
        'layout(location=0) in vec3 pos; layout(location=1) in vec4 joints; layout(location=2) in vec4 weights;\n' +
        'uniform mat4 viewProj; uniform mat4 model; uniform bool skinned; uniform highp sampler2D jointTex; out vec3 vWorld;\n' +
        'mat4 joint(float j) { int r = int(j); return mat4(texelFetch(jointTex, ivec2(0, r), 0), texelFetch(jointTex, ivec2(1, r), 0),\n' +
        '  texelFetch(jointTex, ivec2(2, r), 0), texelFetch(jointTex, ivec2(3, r), 0)); }\n' +
        'void main() { mat4 m = model; if (skinned) { m = weights.x * joint(joints.x) + weights.y * joint(joints.y) +\n' +
        '  weights.z * joint(joints.z) + weights.w * joint(joints.w); }\n' +
        '  vec4 w = m * vec4(pos, 1.0); vWorld = w.xyz; gl_Position = viewProj * w; }',
        'in vec3 vWorld; out vec4 color; uniform vec3 eye;\n' +
        'void main() { vec3 n = normalize(cross(dFdx(vWorld), dFdy(vWorld))); vec3 l = normalize(eye - vWorld);\n' +
        '  float d = abs(dot(n, l)); color = vec4(vec3(0.25, 0.32, 0.42) + vec3(0.45, 0.45, 0.42) * d, 1.0); }');
    const U = (p, name) => gl.getUniformLocation(p, name);
    const lineVao = gl.createVertexArray(), lineBuf = gl.createBuffer();
    gl.bindVertexArray(lineVao);
    gl.bindBuffer(gl.ARRAY_BUFFER, lineBuf);
    gl.enableVertexAttribArray(0);
    gl.vertexAttribPointer(0, 3, gl.FLOAT, false, 24, 0);
    gl.enableVertexAttribArray(1);
    gl.vertexAttribPointer(1, 3, gl.FLOAT, false, 24, 12);
    gl.bindVertexArray(null);
    const jointTex = gl.createTexture();
    gl.bindTexture(gl.TEXTURE_2D, jointTex);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);

    // Orbit camera: drag rotates, shift-drag or right-drag pans, the wheel zooms.
    const cam = {yaw: 0.6, pitch: 0.35, dist: 5, target: [0, 0, 0], near: 0.01, far: 1000};
    let viewProj = new Float32Array(16), eye = [0, 0, 5];
    let dragging = null;
    canvas.addEventListener('contextmenu', (e) => e.preventDefault());
    canvas.addEventListener('pointerdown', (e) => { dragging = {x: e.clientX, y: e.clientY, pan: e.shiftKey || e.button === 2}; canvas.setPointerCapture(e.pointerId); });
    canvas.addEventListener('pointerup', () => { dragging = null; });
    canvas.addEventListener('pointermove', (e) => {
        if (!dragging) return;
        const dx = e.clientX - dragging.x, dy = e.clientY - dragging.y;
        dragging.x = e.clientX; dragging.y = e.clientY;
        if (dragging.pan) {
            const s = cam.dist * 0.002, cy = Math.cos(cam.yaw), sy = Math.sin(cam.yaw);
            cam.target[0] -= (dx * cy) * s; cam.target[2] += (dx * sy) * s; cam.target[1] += dy * s;
        } else {
            cam.yaw -= dx * 0.01;
            cam.pitch = Math.max(-1.55, Math.min(1.55, cam.pitch + dy * 0.01));
        }
        onChange();
    });
    canvas.addEventListener('wheel', (e) => { e.preventDefault(); cam.dist *= Math.exp(e.deltaY * 0.001); onChange(); }, {passive: false});

    function computeCamera() {
        const dpr = window.devicePixelRatio || 1;
        const w = Math.max(1, Math.round(canvas.clientWidth * dpr)), h = Math.max(1, Math.round(canvas.clientHeight * dpr));
        if (canvas.width !== w || canvas.height !== h) { canvas.width = w; canvas.height = h; }
        gl.viewport(0, 0, w, h);
        const cp = Math.cos(cam.pitch);
        eye = [cam.target[0] + cam.dist * cp * Math.sin(cam.yaw), cam.target[1] + cam.dist * Math.sin(cam.pitch),
               cam.target[2] + cam.dist * cp * Math.cos(cam.yaw)];
        viewProj = mul(perspective(0.8, w / h, cam.dist * 0.01, cam.dist * 100), lookAt(eye, cam.target, [0, 1, 0]));
    }

    let meshes = [];  // {node, skin, vao, count, indexed, bounds}
    const api = {
        clear() { gl.clearColor(0.063, 0.071, 0.086, 1); gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT); },
        begin() { computeCamera(); api.clear(); },
        frame(b) {
            cam.target = [(b[0] + b[3]) / 2, (b[1] + b[4]) / 2, (b[2] + b[5]) / 2];
            cam.dist = Math.max(1e-3, Math.hypot(b[3] - b[0], b[4] - b[1], b[5] - b[2])) * 1.3;
        },
        drawLines(data, onTop) {
            if (!data.length) return;
            gl.useProgram(lineProgram);
            gl.uniformMatrix4fv(U(lineProgram, 'viewProj'), false, viewProj);
            gl.bindVertexArray(lineVao);
            gl.bindBuffer(gl.ARRAY_BUFFER, lineBuf);
            gl.bufferData(gl.ARRAY_BUFFER, data, gl.STREAM_DRAW);
            if (onTop) gl.disable(gl.DEPTH_TEST);
            gl.drawArrays(gl.LINES, 0, data.length / 6);
            gl.enable(gl.DEPTH_TEST);
            gl.bindVertexArray(null);
        },
        clearMeshes() {
            for (const m of meshes) gl.deleteVertexArray(m.vao);
            meshes = [];
        },
        meshBounds() { return meshes; },
        // One VAO per triangle primitive of every mesh node; the data come through
        // ga_accessor_unpack_floats (normalized and sparse data decoded by the C core).
        buildMeshes(info, read) {
            api.clearMeshes();
            info.nodes.forEach((node, n) => {
                if (node.mesh < 0) return;
                for (const prim of info.meshes[node.mesh].primitives) {
                    if (prim.mode !== 4 || !prim.POSITION || prim.POSITION.components !== 3) continue;
                    const positions = read(prim.POSITION.accessor);
                    if (!positions) continue;
                    const skinned = node.skin >= 0 && prim.JOINTS_0 && prim.WEIGHTS_0 && prim.JOINTS_0.components === 4 &&
                                    prim.WEIGHTS_0.components === 4;
                    const vao = gl.createVertexArray();
                    gl.bindVertexArray(vao);
                    const attrib = (loc, data, size) => {
                        const b = gl.createBuffer();
                        gl.bindBuffer(gl.ARRAY_BUFFER, b);
                        gl.bufferData(gl.ARRAY_BUFFER, data, gl.STATIC_DRAW);
                        gl.enableVertexAttribArray(loc);
                        gl.vertexAttribPointer(loc, size, gl.FLOAT, false, 0, 0);
                    };
                    attrib(0, positions, 3);
                    if (skinned) { attrib(1, read(prim.JOINTS_0.accessor), 4); attrib(2, read(prim.WEIGHTS_0.accessor), 4); }
                    let count = positions.length / 3, indexed = false;
                    if (prim.indices) {
                        const idx = read(prim.indices.accessor);
                        if (idx) {
                            const b = gl.createBuffer();
                            gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, b);
                            gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, Uint32Array.from(idx), gl.STATIC_DRAW);
                            count = idx.length;
                            indexed = true;
                        }
                    }
                    gl.bindVertexArray(null);
                    const bounds = [Infinity, Infinity, Infinity, -Infinity, -Infinity, -Infinity];
                    for (let i = 0; i < positions.length; i += 3)
                        for (let k = 0; k < 3; k++) { bounds[k] = Math.min(bounds[k], positions[i + k]); bounds[3 + k] = Math.max(bounds[3 + k], positions[i + k]); }
                    meshes.push({node: n, skin: skinned ? node.skin : -1, vao, count, indexed, bounds, jointCount: skinned ? info.skins[node.skin].joints.length : 0});
                }
            });
        },
        drawMeshes(world, jointsOf) {
            if (!meshes.length) return;
            gl.useProgram(meshProgram);
            gl.enable(gl.DEPTH_TEST);
            gl.uniformMatrix4fv(U(meshProgram, 'viewProj'), false, viewProj);
            gl.uniform3fv(U(meshProgram, 'eye'), eye);
            gl.uniform1i(U(meshProgram, 'jointTex'), 0);
            gl.activeTexture(gl.TEXTURE0);
            gl.bindTexture(gl.TEXTURE_2D, jointTex);
            const uploaded = new Set();
            for (const m of meshes) {
                if (m.skin >= 0) {
                    if (!uploaded.has(m.skin)) {
                        const joints = jointsOf(m.skin);
                        if (!joints) continue;
                        gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA32F, 4, m.jointCount, 0, gl.RGBA, gl.FLOAT, joints);
                        uploaded.clear();
                        uploaded.add(m.skin);
                    }
                    gl.uniform1i(U(meshProgram, 'skinned'), 1);
                } else {
                    gl.uniform1i(U(meshProgram, 'skinned'), 0);
                    gl.uniformMatrix4fv(U(meshProgram, 'model'), false, world.subarray(16 * m.node, 16 * m.node + 16));
                }
                gl.bindVertexArray(m.vao);
                if (m.indexed) gl.drawElements(gl.TRIANGLES, m.count, gl.UNSIGNED_INT, 0);
                else gl.drawArrays(gl.TRIANGLES, 0, m.count);
            }
            gl.bindVertexArray(null);
        },
    };
    return api;

    function perspective(fovy, aspect, near, far) {
        const f = 1 / Math.tan(fovy / 2), nf = 1 / (near - far);
        return [f / aspect, 0, 0, 0, 0, f, 0, 0, 0, 0, (far + near) * nf, -1, 0, 0, 2 * far * near * nf, 0];
    }
    function lookAt(e, t, up) {
        const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
        const norm = (a) => { const l = Math.hypot(a[0], a[1], a[2]) || 1; return [a[0] / l, a[1] / l, a[2] / l]; };
        const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
        const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
        const z = norm(sub(e, t)), x = norm(cross(up, z)), y = cross(z, x);
        return [x[0], y[0], z[0], 0, x[1], y[1], z[1], 0, x[2], y[2], z[2], 0, -dot(x, e), -dot(y, e), -dot(z, e), 1];
    }
    function mul(a, b) {
        const o = new Float32Array(16);
        for (let col = 0; col < 4; col++)
            for (let row = 0; row < 4; row++) {
                let s = 0;
                for (let k = 0; k < 4; k++) s += a[4 * k + row] * b[4 * col + k];
                o[4 * col + row] = s;
            }
        return o;
    }
}
