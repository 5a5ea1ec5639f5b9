// brume.js - the page `brume web` writes (docs/web.md): the scene's generated fragment shader
// on a full-screen triangle, an orbit camera, a slider per tweakable, the frame time.
//
// manifest.json says what to load and how: the shaders, the textures (the bytes the GLES path
// uploads, in its formats), the uniforms with their values and slider ranges. The scene pass
// draws into an RGBA32F texture of the image's size (EXT_color_buffer_float), exactly the
// target `brume render --backend gles` reads back; a display pass maps it to the canvas as
// brume render's PNG does. Every failure is a message on the page, never a blank canvas.
//
// Test hooks (query parameters, used by tests/tools/web_browser.cpp):
//   ?readback        after each step, the pixels and the uniform values into #brume-readback
//   &set=U,C,V       then set component C of uniform U's slider to V, as a user does
//   &drag=DX,DY      then drag the canvas by DX, DY pixels
//   &wheel=D         then turn the wheel by D
'use strict';

(function () {
  const params = new URLSearchParams(location.search);
  const testing = params.has('readback');
  const $ = (id) => document.getElementById(id);

  class PageError extends Error {}

  // Shows the message instead of the canvas and stops the page.
  function fail(title, detail) {
    const box = $('message');
    box.hidden = false;
    box.querySelector('h2').textContent = title;
    box.querySelector('pre').textContent = detail || '';
    $('view').classList.add('failed');
    $('stats').textContent = 'stopped';
    if (testing) report({ error: title + (detail ? '\n' + detail : '') });
    throw new PageError(title);
  }

  function report(result) {
    const out = $('brume-readback');
    out.textContent = JSON.stringify(result);
    out.hidden = false;
  }

  async function fetchFile(name, kind) {
    let response;
    try {
      response = await fetch(name, { cache: 'no-store' });
    } catch (e) {
      fail('Cannot load ' + name, String(e));
    }
    if (!response.ok) fail('Cannot load ' + name, 'HTTP ' + response.status + ' ' + response.statusText);
    return kind === 'json' ? response.json() : kind === 'text' ? response.text() : response.arrayBuffer();
  }

  function compile(gl, type, source, what) {
    const shader = gl.createShader(type);
    gl.shaderSource(shader, source);
    gl.compileShader(shader);
    if (!gl.getShaderParameter(shader, gl.COMPILE_STATUS))
      fail('The ' + what + ' failed to compile', gl.getShaderInfoLog(shader) || '(the driver gave no log)');
    return shader;
  }

  function link(gl, vertex, fragment, what) {
    const program = gl.createProgram();
    gl.attachShader(program, compile(gl, gl.VERTEX_SHADER, vertex, what + ' (vertex)'));
    gl.attachShader(program, compile(gl, gl.FRAGMENT_SHADER, fragment, what + ' (fragment)'));
    gl.linkProgram(program);
    if (!gl.getProgramParameter(program, gl.LINK_STATUS))
      fail('The ' + what + ' failed to link', gl.getProgramInfoLog(program) || '(the driver gave no log)');
    return program;
  }

  function checkError(gl, what) {
    const e = gl.getError();
    if (e !== gl.NO_ERROR) fail('WebGL error while ' + what, 'glGetError() = 0x' + e.toString(16));
  }

  // The display pass: brume render's PNG mapping (render/image.hpp, tonemap): exposure 1,
  // Reinhard c / (1 + c) per channel, the sRGB OETF; the canvas quantises to 8 bits.
  const displayShader = `#version 300 es
precision highp float;
uniform highp sampler2D brume_image;
out vec4 colour;
float oetf(float c) { return c <= 0.0031308 ? 12.92 * c : 1.055 * pow(c, 1.0 / 2.4) - 0.055; }
void main() {
    vec3 c = texelFetch(brume_image, ivec2(gl_FragCoord.xy), 0).rgb;
    c = c / (1.0 + c);
    colour = vec4(oetf(c.r), oetf(c.g), oetf(c.b), 1.0);
}
`;

  // ---- small vector helpers (orbit camera) ---------------------------------------------------
  const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
  const add = (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
  const scale = (a, s) => [a[0] * s, a[1] * s, a[2] * s];
  const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
  const norm = (a) => scale(a, 1 / Math.hypot(a[0], a[1], a[2]));

  // Orbits the eye around the target on a sphere, the scene's up vector as the pole. The eye
  // stays the scene's own value (bit for bit) until the first drag or wheel turn.
  class Orbit {
    constructor(camera) {
      this.target = camera.target;
      this.up = norm(camera.up);
      this.eye = camera.eye.slice();
      const offset = sub(camera.eye, camera.target);
      this.radius = Math.hypot(offset[0], offset[1], offset[2]);
      this.radius0 = this.radius;
      const d = scale(offset, 1 / this.radius);
      this.elevation = Math.asin(Math.max(-1, Math.min(1, dot(d, this.up))));
      this.azimuth = 0;
      let flat = sub(d, scale(this.up, dot(d, this.up)));
      if (Math.hypot(flat[0], flat[1], flat[2]) < 1e-9) flat = cross(this.up, [1, 0, 0]);
      if (Math.hypot(flat[0], flat[1], flat[2]) < 1e-9) flat = cross(this.up, [0, 0, 1]);
      this.e1 = norm(flat);
      this.e2 = cross(this.up, this.e1);
    }
    update() {
      const c = Math.cos(this.elevation);
      const dir = add(add(scale(this.e1, c * Math.cos(this.azimuth)), scale(this.e2, c * Math.sin(this.azimuth))),
                      scale(this.up, Math.sin(this.elevation)));
      this.eye = add(this.target, scale(dir, this.radius));
    }
    drag(dx, dy) {
      const limit = 1.55;  // below the pole, where up and the view direction would align
      this.azimuth -= dx * 0.01;
      this.elevation = Math.max(-limit, Math.min(limit, this.elevation + dy * 0.01));
      this.update();
    }
    zoom(delta) {
      this.radius = Math.max(0.05 * this.radius0, Math.min(20 * this.radius0, this.radius * Math.exp(delta * 0.001)));
      this.update();
    }
  }

  const glConst = (gl, name) => {
    const v = gl[name];
    if (typeof v !== 'number') fail('The manifest names an unknown WebGL constant', name);
    return v;
  };

  function base64(bytes) {
    let s = '';
    for (let k = 0; k < bytes.length; k += 0x8000) s += String.fromCharCode.apply(null, bytes.subarray(k, k + 0x8000));
    return btoa(s);
  }

  // Rows from the bottom (GL's order) to rows from the top (brume's image order).
  function flipRows(data, width, height, channels) {
    const out = new data.constructor(data.length);
    const row = width * channels;
    for (let y = 0; y < height; ++y) out.set(data.subarray((height - 1 - y) * row, (height - y) * row), y * row);
    return out;
  }

  const format = (v) => (Number.isInteger(v) ? String(v) : v.toPrecision(4).replace(/\.?0+$/, ''));

  async function main() {
    if (location.protocol === 'file:')
      fail('Open this page through a web server',
           'A page opened as a file may not load the files next to it (its shaders and data).\n' +
           'In this folder run\n    python3 -m http.server 8000\nthen open http://localhost:8000/');
    const canvas = $('canvas');
    const gl = canvas.getContext('webgl2', {
      alpha: false, antialias: false, depth: false, stencil: false, premultipliedAlpha: false,
      preserveDrawingBuffer: testing,
    });
    if (!gl)
      fail('WebGL2 is not available',
           'This browser or its settings give the page no WebGL2 context. Enable hardware ' +
           'acceleration (or software WebGL), or open the page in a browser with WebGL2.');
    const m = await fetchFile('manifest.json', 'json');
    if (m.brume_web !== 1) fail('Unsupported manifest.json', 'brume_web is ' + m.brume_web + '; this page reads version 1');
    document.title = m.title + ' - brume';
    $('title').textContent = m.title;
    for (const e of m.extensions)
      if (!gl.getExtension(e.name)) fail('The WebGL2 extension ' + e.name + ' is missing', e.why);
    const timer = gl.getExtension('EXT_disjoint_timer_query_webgl2');

    const [vertex, fragment] = await Promise.all([fetchFile(m.shaders.vertex, 'text'), fetchFile(m.shaders.fragment, 'text')]);
    const scene = link(gl, vertex, fragment, 'scene shader');
    const display = link(gl, vertex, displayShader, 'display shader');
    gl.bindVertexArray(gl.createVertexArray());  // the triangle has no attributes

    // Textures: the scene's samplers on their units, the image after them.
    const width = m.image.width, height = m.image.height;
    canvas.width = width;
    canvas.height = height;
    gl.useProgram(scene);
    for (const s of m.samplers) {
      const buffer = await fetchFile(s.file, 'binary');
      if (buffer.byteLength !== s.bytes) fail('Cannot use ' + s.file, 'it has ' + buffer.byteLength + ' bytes; the manifest says ' + s.bytes);
      const type = glConst(gl, s.type);
      const data = type === gl.FLOAT ? new Float32Array(buffer) : type === gl.HALF_FLOAT ? new Uint16Array(buffer) : new Uint8Array(buffer);
      const target = glConst(gl, s.target);
      const filter = glConst(gl, s.filter);
      const texture = gl.createTexture();
      gl.activeTexture(gl.TEXTURE0 + s.unit);
      gl.bindTexture(target, texture);
      gl.pixelStorei(gl.UNPACK_ALIGNMENT, 1);
      if (target === gl.TEXTURE_3D)
        gl.texImage3D(target, 0, glConst(gl, s.internal_format), s.width, s.height, s.depth, 0, glConst(gl, s.format), type, data);
      else
        gl.texImage2D(target, 0, glConst(gl, s.internal_format), s.width, s.height, 0, glConst(gl, s.format), type, data);
      gl.texParameteri(target, gl.TEXTURE_MIN_FILTER, filter);
      gl.texParameteri(target, gl.TEXTURE_MAG_FILTER, filter);
      for (const wrap of [gl.TEXTURE_WRAP_S, gl.TEXTURE_WRAP_T, gl.TEXTURE_WRAP_R]) gl.texParameteri(target, wrap, gl.CLAMP_TO_EDGE);
      checkError(gl, 'uploading ' + s.file + ' (' + s.internal_format + ', ' + s.width + 'x' + s.height + 'x' + s.depth + ')');
      const at = gl.getUniformLocation(scene, s.name);
      if (at === null) fail('The scene shader has no sampler ' + s.name, 'the manifest and the shader disagree');
      gl.uniform1i(at, s.unit);
    }
    const imageUnit = m.samplers.length;
    const image = gl.createTexture();
    gl.activeTexture(gl.TEXTURE0 + imageUnit);
    gl.bindTexture(gl.TEXTURE_2D, image);
    gl.texStorage2D(gl.TEXTURE_2D, 1, gl.RGBA32F, width, height);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
    const framebuffer = gl.createFramebuffer();
    gl.bindFramebuffer(gl.FRAMEBUFFER, framebuffer);
    gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, image, 0);
    const status = gl.checkFramebufferStatus(gl.FRAMEBUFFER);
    if (status !== gl.FRAMEBUFFER_COMPLETE)
      fail('Cannot render into an RGBA32F texture', 'checkFramebufferStatus() = 0x' + status.toString(16));
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
    gl.useProgram(display);
    gl.uniform1i(gl.getUniformLocation(display, 'brume_image'), imageUnit);
    checkError(gl, 'creating the image target');

    // Uniforms: the image size, the camera (the orbit), a slider per component of the others.
    gl.useProgram(scene);
    gl.uniform1i(gl.getUniformLocation(scene, m.size_uniforms.width), width);
    gl.uniform1i(gl.getUniformLocation(scene, m.size_uniforms.height), height);
    const orbit = new Orbit(m.camera);
    const uniforms = m.uniforms.map((u) => {
      const at = gl.getUniformLocation(scene, u.name);
      if (at === null) fail('The scene shader has no uniform ' + u.name, 'the manifest and the shader disagree');
      return { ...u, at, current: u.value.slice() };
    });
    const camera = uniforms.find((u) => u.control === 'orbit');
    const sliders = $('sliders');
    if (uniforms.some((u) => u.control === 'slider')) sliders.textContent = '';
    for (const u of uniforms) {
      if (u.control !== 'slider') continue;
      u.value.forEach((v, c) => {
        const row = document.createElement('div');
        row.className = 'slider';
        const label = document.createElement('label');
        label.textContent = u.path + (u.value.length > 1 ? '[' + c + ']' : '');
        const input = document.createElement('input');
        input.type = 'range';
        input.min = u.min[c];
        input.max = u.max[c];
        input.step = u.type === 'int' ? '1' : 'any';
        input.value = v;
        input.dataset.uniform = u.name;
        input.dataset.component = c;
        const out = document.createElement('output');
        out.textContent = format(v);
        input.addEventListener('input', () => {
          u.current[c] = u.type === 'int' ? Math.round(Number(input.value)) : Number(input.value);
          out.textContent = format(u.current[c]);
          changed = true;
        });
        label.htmlFor = input.id = 'slider-' + u.name + '-' + c;
        row.append(label, input, out);
        sliders.append(row);
      });
    }

    // Orbit: drag rotates, the wheel zooms.
    let dragging = null;
    canvas.addEventListener('pointerdown', (e) => { dragging = [e.clientX, e.clientY]; e.preventDefault(); });
    window.addEventListener('pointermove', (e) => {
      if (!dragging) return;
      orbit.drag(e.clientX - dragging[0], e.clientY - dragging[1]);
      dragging = [e.clientX, e.clientY];
      moved = true;
    });
    window.addEventListener('pointerup', () => { dragging = null; });
    canvas.addEventListener('wheel', (e) => { orbit.zoom(e.deltaY); moved = true; e.preventDefault(); }, { passive: false });

    let changed = true, moved = false;
    function upload() {
      if (camera && moved) camera.current = orbit.eye.slice();
      for (const u of uniforms) {
        let v = u.current;
        if (u.normalize) {
          const n = Math.hypot(v[0], v[1], v[2]);
          v = n > 0 ? v.map((x) => x / n) : u.value;
        }
        u.uploaded = Array.from(new Float32Array(v));  // what the shader receives
        if (u.type === 'int') gl.uniform1i(u.at, v[0]);
        else if (v.length === 3) gl.uniform3f(u.at, v[0], v[1], v[2]);
        else gl.uniform1f(u.at, v[0]);
      }
    }

    function draw() {
      gl.useProgram(scene);
      upload();
      gl.bindFramebuffer(gl.FRAMEBUFFER, framebuffer);
      gl.viewport(0, 0, width, height);
      gl.drawArrays(gl.TRIANGLES, 0, 3);
      gl.bindFramebuffer(gl.FRAMEBUFFER, null);
      gl.useProgram(display);
      gl.drawArrays(gl.TRIANGLES, 0, 3);
    }

    const renderer = (() => {
      const info = gl.getExtension('WEBGL_debug_renderer_info');
      return info ? gl.getParameter(info.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER);
    })();
    const settings = $('settings');
    function showSettings() {
      settings.textContent = '';
      const rows = [['renderer', renderer], ['image', width + ' × ' + height + ' (canvas scaled to fit)']];
      rows.push(...m.settings);
      for (const u of uniforms) rows.push([u.path + (u.control === 'orbit' ? ' (orbit)' : ''), (u.uploaded || u.current).map(format).join(', ')]);
      for (const [k, v] of rows) {
        const tr = settings.insertRow();
        tr.insertCell().textContent = k;
        tr.insertCell().textContent = v;
      }
    }

    if (testing) {
      runTest();
      return;
    }

    // Frame time: the GPU timer where the browser offers one, else draw to a 1-pixel read-back.
    const times = [];
    let query = null, lastShown = 0;
    function frame(now) {
      const start = performance.now();
      if (timer && !query) {
        query = gl.createQuery();
        gl.beginQuery(timer.TIME_ELAPSED_EXT, query);
        draw();
        gl.endQuery(timer.TIME_ELAPSED_EXT);
      } else {
        draw();
      }
      if (timer && query && gl.getQueryParameter(query, gl.QUERY_RESULT_AVAILABLE)) {
        if (!gl.getParameter(timer.GPU_DISJOINT_EXT)) times.push(gl.getQueryParameter(query, gl.QUERY_RESULT) / 1e6);
        gl.deleteQuery(query);
        query = null;
      } else if (!timer) {
        gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, new Uint8Array(4));
        times.push(performance.now() - start);
      }
      while (times.length > 30) times.shift();
      if (now - lastShown > 250 || changed) {
        const mean = times.length ? times.reduce((a, b) => a + b, 0) / times.length : NaN;
        $('stats').textContent = (isFinite(mean) ? mean.toFixed(2) + ' ms' : '…') + ' per frame, mean of ' + times.length +
          (timer ? ' (GPU timer)' : ' (draw to read-back)');
        showSettings();
        lastShown = now;
        changed = false;
      }
      checkError(gl, 'drawing');
      requestAnimationFrame(frame);
    }
    requestAnimationFrame(frame);

    // The test hooks: each step through the page's own handlers, then the pixels.
    function runTest() {
      const frames = [];
      const capture = (label) => {
        draw();
        checkError(gl, 'drawing');
        const f = new Float32Array(width * height * 4);
        gl.bindFramebuffer(gl.FRAMEBUFFER, framebuffer);
        gl.readPixels(0, 0, width, height, gl.RGBA, gl.FLOAT, f);
        gl.bindFramebuffer(gl.FRAMEBUFFER, null);
        const b = new Uint8Array(width * height * 4);
        gl.readPixels(0, 0, width, height, gl.RGBA, gl.UNSIGNED_BYTE, b);
        checkError(gl, 'reading the pixels back');
        const values = {};
        for (const u of uniforms) values[u.name] = u.uploaded;
        frames.push({
          label, uniforms: values,
          rgba32f: base64(new Uint8Array(flipRows(f, width, height, 4).buffer)),
          canvas_rgba8: base64(flipRows(b, width, height, 4)),
        });
      };
      capture('default');
      for (const s of params.getAll('set')) {
        const [name, component, value] = s.split(',');
        const input = sliders.querySelector(`input[data-uniform="${name}"][data-component="${component}"]`);
        if (!input) fail('Test hook: no slider for ' + s, 'the sliders are: ' + Array.from(sliders.querySelectorAll('input')).map((i) => i.dataset.uniform + ',' + i.dataset.component).join(' '));
        input.value = value;
        input.dispatchEvent(new Event('input'));
      }
      if (params.has('set')) capture('set');
      if (params.has('drag') || params.has('wheel')) {
        if (params.has('drag')) {
          const [dx, dy] = params.get('drag').split(',').map(Number);
          const r = canvas.getBoundingClientRect();
          const x = r.left + r.width / 2, y = r.top + r.height / 2;
          canvas.dispatchEvent(new PointerEvent('pointerdown', { clientX: x, clientY: y, bubbles: true }));
          window.dispatchEvent(new PointerEvent('pointermove', { clientX: x + dx, clientY: y + dy, bubbles: true }));
          window.dispatchEvent(new PointerEvent('pointerup', { clientX: x + dx, clientY: y + dy, bubbles: true }));
        }
        if (params.has('wheel'))
          canvas.dispatchEvent(new WheelEvent('wheel', { deltaY: Number(params.get('wheel')), bubbles: true, cancelable: true }));
        capture('orbit');
      }
      showSettings();
      $('stats').textContent = 'test read-back: ' + frames.length + ' frames';
      // Where the canvas lies in the page's viewport (CSS pixels): the test finds it in its
      // screenshot there.
      const r = canvas.getBoundingClientRect();
      report({ renderer, width, height, canvas_rect: [r.left, r.top, r.width, r.height], frames });
    }
  }

  main().catch((e) => {
    if (e instanceof PageError) return;
    try {
      fail('The page stopped with an error', String((e && e.stack) || e));
    } catch (ignored) { /* shown */ }
  });
})();
