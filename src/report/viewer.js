// Deep Trails report viewer: WebGL 1, no libraries. Flat-shaded triangles coloured by height,
// drag to rotate, wheel to zoom. Writes its state into #viewer-status.
(function () {
  'use strict';
  var status = document.getElementById('viewer-status');
  function say(state, text) { status.dataset.state = state; status.textContent = text; }
  try {
    var data = document.getElementById('mesh-data');
    var canvas = document.getElementById('viewer');
    if (!data) { canvas.style.display = 'none'; say('none', 'no shell mesh in this run'); return; }
    function buffer(s) {
      var bin = atob(s), u = new Uint8Array(bin.length);
      for (var i = 0; i < bin.length; i++) u[i] = bin.charCodeAt(i);
      return u.buffer;
    }
    var pos = new Float32Array(buffer(data.dataset.positions));
    var idx = new Uint32Array(buffer(data.dataset.indices));
    var nt = idx.length / 3;
    if (nt < 1) { say('none', 'the shell mesh has no faces'); return; }
    // bounding box
    var lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
    for (var i = 0; i < pos.length; i += 3)
      for (var k = 0; k < 3; k++) { lo[k] = Math.min(lo[k], pos[i + k]); hi[k] = Math.max(hi[k], pos[i + k]); }
    var c = [0, 1, 2].map(function (k) { return 0.5 * (lo[k] + hi[k]); });
    var r = 0.5 * Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]) || 1;
    var zr = (hi[2] - lo[2]) || 1;
    // unshared vertices: position (centred), face normal, height colour
    var P = new Float32Array(nt * 9), N = new Float32Array(nt * 9), C = new Float32Array(nt * 9);
    for (var t = 0; t < nt; t++) {
      var v = [0, 1, 2].map(function (j) {
        var o = idx[3 * t + j] * 3;
        return [pos[o] - c[0], pos[o + 1] - c[1], pos[o + 2] - c[2]];
      });
      var e1 = [0, 1, 2].map(function (k) { return v[1][k] - v[0][k]; });
      var e2 = [0, 1, 2].map(function (k) { return v[2][k] - v[0][k]; });
      var n = [e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]];
      var l = Math.hypot(n[0], n[1], n[2]) || 1;
      for (var j = 0; j < 3; j++) {
        var h = (v[j][2] + c[2] - lo[2]) / zr;
        for (var k = 0; k < 3; k++) {
          P[9 * t + 3 * j + k] = v[j][k];
          N[9 * t + 3 * j + k] = n[k] / l;
        }
        C[9 * t + 3 * j] = 0.25 + 0.7 * h; C[9 * t + 3 * j + 1] = 0.45 + 0.25 * (1 - Math.abs(2 * h - 1));
        C[9 * t + 3 * j + 2] = 0.95 - 0.7 * h;
      }
    }
    var gl = canvas.getContext('webgl', { preserveDrawingBuffer: true, antialias: true }) ||
      canvas.getContext('experimental-webgl', { preserveDrawingBuffer: true });
    if (!gl) { say('error', 'WebGL is not available in this browser'); return; }
    function shader(type, src) {
      var s = gl.createShader(type);
      gl.shaderSource(s, src); gl.compileShader(s);
      if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) throw new Error(gl.getShaderInfoLog(s));
      return s;
    }
    var prog = gl.createProgram();
    gl.attachShader(prog, shader(gl.VERTEX_SHADER,
      'attribute vec3 p; attribute vec3 n; attribute vec3 col; uniform mat4 mvp; uniform mat4 rot;' +
      'varying vec3 vn; varying vec3 vc;' +
      'void main(){ gl_Position = mvp * vec4(p, 1.0); vn = (rot * vec4(n, 0.0)).xyz; vc = col; }'));
    gl.attachShader(prog, shader(gl.FRAGMENT_SHADER,
      'precision mediump float; varying vec3 vn; varying vec3 vc;' +
      'void main(){ float d = abs(dot(normalize(vn), normalize(vec3(0.4, 0.5, 1.0))));' +
      ' gl_FragColor = vec4(vc * (0.3 + 0.7 * d), 1.0); }'));
    gl.linkProgram(prog);
    if (!gl.getProgramParameter(prog, gl.LINK_STATUS)) throw new Error(gl.getProgramInfoLog(prog));
    gl.useProgram(prog);
    function attrib(name, arr) {
      var b = gl.createBuffer();
      gl.bindBuffer(gl.ARRAY_BUFFER, b); gl.bufferData(gl.ARRAY_BUFFER, arr, gl.STATIC_DRAW);
      var loc = gl.getAttribLocation(prog, name);
      gl.enableVertexAttribArray(loc); gl.vertexAttribPointer(loc, 3, gl.FLOAT, false, 0, 0);
    }
    attrib('p', P); attrib('n', N); attrib('col', C);
    var uMvp = gl.getUniformLocation(prog, 'mvp'), uRot = gl.getUniformLocation(prog, 'rot');
    // column-major 4x4 matrices
    function mul(a, b) {
      var o = new Float32Array(16);
      for (var i = 0; i < 4; i++) for (var j = 0; j < 4; j++) {
        var s = 0; for (var k = 0; k < 4; k++) s += a[k * 4 + j] * b[i * 4 + k]; o[i * 4 + j] = s;
      }
      return o;
    }
    function rotX(a) { var c = Math.cos(a), s = Math.sin(a); return new Float32Array([1,0,0,0, 0,c,s,0, 0,-s,c,0, 0,0,0,1]); }
    function rotZ(a) { var c = Math.cos(a), s = Math.sin(a); return new Float32Array([c,s,0,0, -s,c,0,0, 0,0,1,0, 0,0,0,1]); }
    function perspective(fov, aspect, near, far) {
      var f = 1 / Math.tan(fov / 2), nf = 1 / (near - far);
      return new Float32Array([f / aspect,0,0,0, 0,f,0,0, 0,0,(far + near) * nf,-1, 0,0,2 * far * near * nf,0]);
    }
    var yaw = -0.6, pitch = -1.0, zoom = 1;
    function draw() {
      var dist = 2.8 * r / zoom;
      var rot = mul(rotX(pitch), rotZ(yaw));
      var view = mul(new Float32Array([1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,-dist,1]), rot);
      var proj = perspective(Math.PI / 4, canvas.width / canvas.height, Math.max(dist - 2 * r, dist * 0.01), dist + 2 * r);
      gl.viewport(0, 0, canvas.width, canvas.height);
      gl.clearColor(0.97, 0.97, 0.97, 1); gl.enable(gl.DEPTH_TEST);
      gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
      gl.uniformMatrix4fv(uMvp, false, mul(proj, view));
      gl.uniformMatrix4fv(uRot, false, rot);
      gl.drawArrays(gl.TRIANGLES, 0, nt * 3);
    }
    var drag = null;
    canvas.addEventListener('pointerdown', function (e) { drag = [e.clientX, e.clientY]; canvas.setPointerCapture(e.pointerId); });
    canvas.addEventListener('pointerup', function () { drag = null; });
    canvas.addEventListener('pointermove', function (e) {
      if (!drag) return;
      yaw += (e.clientX - drag[0]) * 0.01; pitch += (e.clientY - drag[1]) * 0.01;
      pitch = Math.max(-Math.PI, Math.min(0, pitch)); drag = [e.clientX, e.clientY]; draw();
    });
    canvas.addEventListener('wheel', function (e) {
      e.preventDefault(); zoom *= Math.exp(-e.deltaY * 0.001); zoom = Math.max(0.2, Math.min(20, zoom)); draw();
    }, { passive: false });
    draw();
    // read the frame back: how many pixels differ from the background
    var w = canvas.width, hgt = canvas.height, px = new Uint8Array(w * hgt * 4), covered = 0;
    gl.readPixels(0, 0, w, hgt, gl.RGBA, gl.UNSIGNED_BYTE, px);
    for (var q = 0; q < px.length; q += 4)
      if (Math.abs(px[q] - 247) > 8 || Math.abs(px[q + 1] - 247) > 8 || Math.abs(px[q + 2] - 247) > 8) covered++;
    var frac = covered / (w * hgt);
    say(frac > 0.01 ? 'ok' : 'blank', 'drawn: ' + nt + ' triangles cover ' + covered + ' of ' + (w * hgt) + ' pixels');
    status.dataset.covered = String(frac);
  } catch (err) {
    say('error', 'viewer error: ' + err.message);
    throw err;
  }
})();
