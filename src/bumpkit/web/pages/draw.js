// One preset's frame with WebGL2, as bumpkit's Renderer draws it (render/renderer.py, render/gl_state.py):
// an RGBA8 + 24-bit depth framebuffer cleared to the scene's clear colour, depth test
// "<", back faces culled (counter-clockwise front), the program's uniform defaults, the
// samplers on their units, mw / mc / mg, the clock, then the technique's uniforms; an
// alpha-blended technique with straight-alpha blending and no depth writes. The picture
// is read back from the framebuffer (not the canvas: no colour management, no
// premultiplication) and turned into straight alpha as Renderer.render does.

import { fetchBytes } from './data.js';
import { glMatrix, modelMatrix, multiply, objectMatrices } from './matrices.js';
import { say } from './words.js';

const FORMATS = {  // moderngl dtype + components -> WebGL2 internal format, format, type
  f1: [['R8', 'RED'], ['RG8', 'RG'], ['RGB8', 'RGB'], ['RGBA8', 'RGBA']],
  f2: [['R16F', 'RED'], ['RG16F', 'RG'], ['RGB16F', 'RGB'], ['RGBA16F', 'RGBA']],
  f4: [['R32F', 'RED'], ['RG32F', 'RG'], ['RGB32F', 'RGB'], ['RGBA32F', 'RGBA']],
};
const TYPES = { f1: 'UNSIGNED_BYTE', f2: 'HALF_FLOAT', f4: 'FLOAT' };

// no WebGL2 context at all: each page says, in its language, what a reader can do (page_texts.NO_WEBGL2)
export class NoWebGL2 extends Error {}
// a WebGL2 that lacks an extension a frame needs (the homework page then tries its own canvas)
export class WebGL2Lacks extends Error {}

export function context(canvas) {
  const gl = canvas.getContext('webgl2', { antialias: false, premultipliedAlpha: false, preserveDrawingBuffer: true });
  if (!gl) throw new NoWebGL2(say('no_webgl2_short'));
  if (!gl.getExtension('OES_texture_float_linear')) throw new WebGL2Lacks(say('float_linear'));
  return gl;
}

function shader(gl, kind, text, what) {
  const s = gl.createShader(kind);
  gl.shaderSource(s, text);
  gl.compileShader(s);
  if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) {
    const log = (gl.getShaderInfoLog(s) || say('no_log')).split('\n')[0];
    throw new Error(say(what === 'vertex' ? 'vertex_shader' : 'fragment_shader', { log }));
  }
  return s;
}

export function program(gl, source) {
  const p = gl.createProgram();
  gl.attachShader(p, shader(gl, gl.VERTEX_SHADER, source.vertex, 'vertex'));
  gl.attachShader(p, shader(gl, gl.FRAGMENT_SHADER, source.fragment, 'fragment'));
  gl.linkProgram(p);
  if (!gl.getProgramParameter(p, gl.LINK_STATUS)) {
    throw new Error(say('link_failed', { log: (gl.getProgramInfoLog(p) || say('link_no_log')).split('\n')[0] }));
  }
  return p;
}

// every active uniform by name: location and type
export function activeUniforms(gl, p) {
  const out = {};
  for (let i = 0; i < gl.getProgramParameter(p, gl.ACTIVE_UNIFORMS); i++) {
    const info = gl.getActiveUniform(p, i);
    out[info.name.replace(/\[0\]$/, '')] = { location: gl.getUniformLocation(p, info.name), type: info.type, size: info.size };
  }
  return out;
}

function setUniform(gl, u, name, values) {
  const v = Array.isArray(values) ? values : [values];
  const setters = {
    [gl.FLOAT]: [1, x => gl.uniform1fv(u.location, x)], [gl.FLOAT_VEC2]: [2, x => gl.uniform2fv(u.location, x)],
    [gl.FLOAT_VEC3]: [3, x => gl.uniform3fv(u.location, x)], [gl.FLOAT_VEC4]: [4, x => gl.uniform4fv(u.location, x)],
    [gl.INT]: [1, x => gl.uniform1iv(u.location, x)], [gl.BOOL]: [1, x => gl.uniform1iv(u.location, x)],
    [gl.SAMPLER_2D]: [1, x => gl.uniform1iv(u.location, x)], [gl.SAMPLER_CUBE]: [1, x => gl.uniform1iv(u.location, x)],
    [gl.SAMPLER_2D_ARRAY]: [1, x => gl.uniform1iv(u.location, x)],
    [gl.FLOAT_MAT3]: [9, x => gl.uniformMatrix3fv(u.location, false, x)],
    [gl.FLOAT_MAT4]: [16, x => gl.uniformMatrix4fv(u.location, false, x)],
  };
  const [count, set] = setters[u.type] || [];
  if (!set) throw new Error(say('uniform_type', { name, type: u.type.toString(16) }));
  if (v.length !== count * u.size) throw new Error(say('uniform_count', { name, count: v.length, expected: count * u.size }));
  set(v);
}

// the texels are fetched first, then uploaded with no await between bind and upload:
// textures are made concurrently, and GL's binding is shared state
export async function texture(gl, info, fetched) {
  const [internal, format] = FORMATS[info.dtype][info.components - 1];
  const type = gl[TYPES[info.dtype]];
  const view = bytes => info.dtype === 'f4' ? new Float32Array(bytes.buffer) : info.dtype === 'f2' ? new Uint16Array(bytes.buffer) : bytes;
  const data = await fetched;
  const tex = gl.createTexture();
  gl.pixelStorei(gl.UNPACK_ALIGNMENT, 1);
  if (info.kind === 'cube') {
    gl.bindTexture(gl.TEXTURE_CUBE_MAP, tex);
    const faces = data;
    faces.forEach((bytes, face) => gl.texImage2D(gl.TEXTURE_CUBE_MAP_POSITIVE_X + face, 0, gl[internal], info.width,
                                                  info.height, 0, gl[format], type, view(bytes)));
    gl.texParameteri(gl.TEXTURE_CUBE_MAP, gl.TEXTURE_MIN_FILTER, gl[info.min]);
    gl.texParameteri(gl.TEXTURE_CUBE_MAP, gl.TEXTURE_MAG_FILTER, gl[info.mag]);
    return { target: gl.TEXTURE_CUBE_MAP, tex };
  }
  gl.bindTexture(gl.TEXTURE_2D, tex);
  let levels = data;
  if (info.srgb) {
    // the 8-bit texels read in linear light (variants.py): the GPU decodes them, as the
    // Renderer's SRGB8_ALPHA8 maps; the mipmaps made again from the decoded base level
    levels = data.slice(0, 1);
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.SRGB8_ALPHA8, info.width, info.height, 0, gl.RGBA, gl.UNSIGNED_BYTE, data[0]);
    if (info.min.includes('MIPMAP')) gl.generateMipmap(gl.TEXTURE_2D);
  } else {
    levels.forEach((bytes, level) => gl.texImage2D(gl.TEXTURE_2D, level, gl[internal], Math.max(1, info.width >> level),
                                                    Math.max(1, info.height >> level), 0, gl[format], type, view(bytes)));
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAX_LEVEL, levels.length - 1);
  }
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl[info.min]);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl[info.mag]);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_S, info.repeat[0] ? gl.REPEAT : gl.CLAMP_TO_EDGE);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_T, info.repeat[1] ? gl.REPEAT : gl.CLAMP_TO_EDGE);
  return { target: gl.TEXTURE_2D, tex };
}

async function mesh(gl, p, info, fetched) {
  const [vertices, indices] = await fetched;
  const vao = gl.createVertexArray();
  gl.bindVertexArray(vao);
  gl.bindBuffer(gl.ARRAY_BUFFER, gl.createBuffer());
  gl.bufferData(gl.ARRAY_BUFFER, vertices, gl.STATIC_DRAW);
  for (const [name, [count, offset]] of Object.entries(info.layout)) {
    const location = gl.getAttribLocation(p, name);
    if (location < 0) continue;  // optimised out, as the Renderer pads over it
    gl.enableVertexAttribArray(location);
    gl.vertexAttribPointer(location, count, gl.FLOAT, false, info.stride * 4, offset * 4);
  }
  gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, gl.createBuffer());
  gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, indices, gl.STATIC_DRAW);
  gl.bindVertexArray(null);
  return vao;
}

// everything one object needs on the GPU, made once per preset
export async function prepareDraw(gl, item, mark = () => {}) {
  const texels = {};  // asked for before the compile, which blocks the page: they arrive meanwhile
  for (const info of Object.values(item.samplers)) texels[info.unit] = Promise.all((info.faces || info.levels).map(fetchBytes));
  const buffers = Promise.all([fetchBytes(item.mesh.vertices), fetchBytes(item.mesh.indices)]);
  const p = program(gl, item.program);
  mark('compiled');
  const samplers = Object.entries(item.samplers);
  const [vao, ...textures] = await Promise.all([mesh(gl, p, item.mesh, buffers),
                                                ...samplers.map(([, info]) => texture(gl, info, texels[info.unit]))]);
  mark('uploaded');
  return { item, program: p, vao, uniforms: activeUniforms(gl, p), units: samplers.map(([name, info], i) => [name, info.unit, textures[i]]) };
}

export async function prepare(gl, frame, mark = () => {}) {
  return Promise.all(frame.draws.map(item => prepareDraw(gl, item, mark)));
}

// RGBA8 (or, for a multi-pass technique, RGBA16F: EXT_color_buffer_float) + 24-bit depth;
// samples > 0 (alpha-to-coverage): multisampled with a stencil, and an RGBA8 target to resolve into
export function framebuffer(gl, width, height, float = false, samples = 0) {
  if (float && !gl.getExtension('EXT_color_buffer_float')) throw new WebGL2Lacks(say('float_target'));
  const fbo = gl.createFramebuffer();
  gl.bindFramebuffer(gl.FRAMEBUFFER, fbo);
  const depth = samples ? [gl.DEPTH_STENCIL_ATTACHMENT, gl.DEPTH24_STENCIL8] : [gl.DEPTH_ATTACHMENT, gl.DEPTH_COMPONENT24];
  for (const [attachment, format] of [[gl.COLOR_ATTACHMENT0, float ? gl.RGBA16F : gl.RGBA8], depth]) {
    const rb = gl.createRenderbuffer();
    gl.bindRenderbuffer(gl.RENDERBUFFER, rb);
    gl.renderbufferStorageMultisample(gl.RENDERBUFFER, samples, format, width, height);
    gl.framebufferRenderbuffer(gl.FRAMEBUFFER, attachment, gl.RENDERBUFFER, rb);
  }
  const resolved = samples ? framebuffer(gl, width, height) : null;
  return { fbo, width, height, float, samples, resolved };
}

// GL_SAMPLE_ALPHA_TO_ONE, which WebGL2 lacks: the samples alpha-to-coverage kept (marked in
// the stencil by the draw) get alpha 1, so that the resolved alpha is the share of the pixel
// covered, as the Renderer's. A viewport-filling triangle writing alpha only: a stand-in
// for fixed-function state, not a shader of the catalogue.
let alphaToOne = null;
function samplesAlphaToOne(gl) {
  if (!alphaToOne) {
    alphaToOne = program(gl, {
      vertex: '#version 300 es\nvoid main() { vec2 c = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));' +
              ' gl_Position = vec4(c * 2.0 - 1.0, 0.0, 1.0); }\n',
      fragment: '#version 300 es\nprecision highp float;\nout vec4 fc;\nvoid main() { fc = vec4(0.0, 0.0, 0.0, 1.0); }\n',
    });
  }
  gl.useProgram(alphaToOne);
  gl.disable(gl.DEPTH_TEST);
  gl.disable(gl.CULL_FACE);
  gl.stencilFunc(gl.EQUAL, 1, 0xff);
  gl.stencilOp(gl.KEEP, gl.KEEP, gl.KEEP);
  gl.colorMask(false, false, false, true);
  gl.drawArrays(gl.TRIANGLES, 0, 3);
  gl.colorMask(true, true, true, true);
  gl.disable(gl.STENCIL_TEST);
  gl.enable(gl.DEPTH_TEST);
}

function issue(gl, frame, state, model, values, phase, size, view) {
  const [width, height] = size;
  gl.useProgram(state.program);
  const u = state.uniforms;
  const set = (name, v) => { if (u[name]) setUniform(gl, u[name], name, v); };
  for (const [name, v] of Object.entries(state.item.program.defaults)) set(name, v);
  for (const [name, unit, t] of state.units) {
    gl.activeTexture(gl.TEXTURE0 + unit);
    gl.bindTexture(t.target, t.tex);
    set(name, unit);
  }
  const m = objectMatrices(frame, model, width, height, view);
  for (const name of ['mw', 'mc', 'mg']) set(name, glMatrix(m[name]));
  set('anim_phase', phase);
  set('anim_time', phase * frame.cycle_seconds);
  set('viewport_size', [width, height]);
  for (const [name, v] of Object.entries(values)) set(name, v);
  const environment = state.item.environment;
  if (environment) {  // bind_environment's: the coefficients, the chain's levels, eye_to_world = R^T of the view
    set('sh_irradiance', environment.sh_irradiance);
    set('environment_levels', environment.environment_levels);
    set('eye_to_world', [0, 1, 2, 4, 5, 6, 8, 9, 10].map(i => view[i]));
  }
  state.item.double_sided ? gl.disable(gl.CULL_FACE) : gl.enable(gl.CULL_FACE);
  gl.bindVertexArray(state.vao);
  gl.drawElements(gl.TRIANGLES, state.item.mesh.count, gl.UNSIGNED_INT, 0);
  gl.bindVertexArray(null);
}

// draw at phase t with these uniform values for the turning object (the frame's, changed
// by the controls); returns the picture, row 0 = top, straight alpha (render, then read).
export function draw(gl, frame, states, target, phase, values, view = frame.view) {
  render(gl, frame, states, target, phase, values, view);
  return read(gl, target, frame.clear_color);
}

// draw's frame into `target`, not read back (the homework page times the draw alone). The
// order is the Renderer's: opaque static objects, the turning one if opaque, then the blended
// ones back to front (farthest eye-space z of the model's origin first), depth writes off.
export function render(gl, frame, states, target, phase, values, view = frame.view) {
  const { width, height } = target;
  gl.bindFramebuffer(gl.FRAMEBUFFER, target.fbo);
  gl.viewport(0, 0, width, height);
  gl.disable(gl.BLEND);
  gl.enable(gl.DEPTH_TEST);
  gl.depthFunc(gl.LESS);
  gl.depthMask(true);
  gl.frontFace(gl.CCW);
  gl.cullFace(gl.BACK);
  gl.clearColor(...frame.clear_color);
  gl.clearDepth(1);
  gl.clearStencil(0);
  gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT | gl.STENCIL_BUFFER_BIT);
  const items = states.map(s => ({ s, model: s.item.main ? modelMatrix(frame, phase) : s.item.model,
                                   values: s.item.main ? values : s.item.uniforms }));
  const run = ({ s, model, values: v }) => issue(gl, frame, s, model, v, phase, [width, height], view);
  if (frame.passes) {  // render/gl_state.pass_state: replace, then add or subtract (target - fragment) at depth <=
    for (const i of items) {
      if (i.s.item.blend !== 'replace') {
        gl.enable(gl.BLEND);
        gl.blendFunc(gl.ONE, gl.ONE);
        gl.blendEquation(i.s.item.blend === 'subtract' ? gl.FUNC_REVERSE_SUBTRACT : gl.FUNC_ADD);
        gl.depthFunc(gl.LEQUAL);
        gl.depthMask(false);
      }
      run(i);
      gl.disable(gl.BLEND);
      gl.blendEquation(gl.FUNC_ADD);
      gl.depthFunc(gl.LESS);
      gl.depthMask(true);
    }
  }
  for (const i of items.filter(i => !frame.passes && i.s.item.blend === 'opaque')) {
    const coverage = frame.samples && i.s.item.main;
    if (coverage) {  // alpha-to-coverage, the covered samples marked for samplesAlphaToOne
      gl.enable(gl.SAMPLE_ALPHA_TO_COVERAGE);
      gl.enable(gl.STENCIL_TEST);
      gl.stencilFunc(gl.ALWAYS, 1, 0xff);
      gl.stencilOp(gl.KEEP, gl.KEEP, gl.REPLACE);
    }
    run(i);
    if (coverage) {
      gl.disable(gl.SAMPLE_ALPHA_TO_COVERAGE);
      samplesAlphaToOne(gl);
    }
  }
  const blended = items.filter(i => !frame.passes && i.s.item.blend !== 'opaque');
  const depth = i => multiply(view, i.model)[11];  // (view · model · (0, 0, 0, 1)).z
  blended.sort((a, b) => depth(a) - depth(b));
  if (blended.length) {
    gl.enable(gl.BLEND);
    gl.blendFuncSeparate(gl.SRC_ALPHA, gl.ONE_MINUS_SRC_ALPHA, gl.ONE, gl.ONE_MINUS_SRC_ALPHA);
    gl.depthMask(false);
    blended.forEach(run);
    gl.disable(gl.BLEND);
    gl.depthMask(true);
  }
  if (target.samples) {  // resolved as the Renderer's copy_framebuffer does
    gl.bindFramebuffer(gl.READ_FRAMEBUFFER, target.fbo);
    gl.bindFramebuffer(gl.DRAW_FRAMEBUFFER, target.resolved.fbo);
    gl.blitFramebuffer(0, 0, width, height, 0, 0, width, height, gl.COLOR_BUFFER_BIT, gl.NEAREST);
    gl.bindFramebuffer(gl.FRAMEBUFFER, target.resolved.fbo);
  }
}

// the picture render drew into `target` (bound by it), row 0 = top, straight alpha
function read(gl, target, clear) {
  const { width, height } = target;
  let pixels = new Uint8Array(width * height * 4);
  if (target.float) {  // the Renderer copies the float target into its RGBA8 one: clamped, rounded
    const values = new Float32Array(width * height * 4);
    gl.readPixels(0, 0, width, height, gl.RGBA, gl.FLOAT, values);
    pixels = pixels.map((_, i) => Math.round(Math.min(1, Math.max(0, values[i])) * 255));
  } else {
    gl.readPixels(0, 0, width, height, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
  }
  return straightAlpha(flipRows(pixels, width, height), clear);
}

// glReadPixels gives the bottom row first; a picture starts at the top
function flipRows(pixels, width, height) {
  const out = new Uint8Array(pixels.length), row = width * 4;
  for (let y = 0; y < height; y++) out.set(pixels.subarray((height - 1 - y) * row, (height - y) * row), y * row);
  return out;
}

// render/picture.py's straight_alpha: S = (P - (1 - a) B) / a where 0 < a < 1, P unchanged elsewhere
export function straightAlpha(pixels, clear) {
  for (let i = 0; i < pixels.length; i += 4) {
    const alpha = pixels[i + 3];
    if (alpha === 0 || alpha === 255) continue;
    const a = Math.fround(alpha / 255);
    for (let c = 0; c < 3; c++) {
      const value = (pixels[i + c] - (1 - a) * Math.fround(clear[c] * 255)) / a;
      pixels[i + c] = Math.min(255, Math.max(0, Math.round(value)));
    }
  }
  return pixels;
}
