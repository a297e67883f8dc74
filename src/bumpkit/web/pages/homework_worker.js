// Draws a student's program in the homework scene, away from the page (a module Worker
// with an OffscreenCanvas): the page stays usable while a slow shader draws, and ends
// the worker when it runs past its time limit. Where a worker has no WebGL2 (WebKit
// without its AllowWebGLInWorkers feature, as WebKitGTK ships), the page imports this
// module and calls answer() with a canvas of its own. Frames are drawn as draw.js draws a
// preset's (the Renderer's state), the student's program in the scene's one object.
//
// A message {scene, reference, base, mistakes, size, phases, checks, student, maxTimeRatio,
// timeLimit, words} (answer(data, canvas); words: the shared scripts' texts in the page's
// language, bumpkit/web/page_errors.py) answers with
//   {kind: 'error', message, webgl2?}  a failure, webgl2 'none' or 'lacks' where WebGL2 is the cause
//   {kind: 'compile-error', logs: {vertex, fragment, link}}       the driver's logs
//   {kind: 'endless', rounds}  the fragment's loops had not ended after `rounds`, and run to
//                              llvmpipe's end the frame would take past `timeLimit` seconds
//   {kind: 'vertex-rounds', rounds}  the vertex shader's loops had not ended after `rounds`
//   {kind: 'frames', student, reference, mistakes, seconds, answerSeconds, baseSeconds,
//    rounds, ended}
// the student's (at the check's phases only where `ended` is false) and the reference's
// frames at `phases` (the first `checks` are the check's), each mistake's at the check's
// phases; `seconds` are the student's check
// frames' draw times (frameSeconds), `answerSeconds` the reference's and `baseSeconds` the
// base's (`base`: a constant colour on the scene's sphere), each phase's drawn in turn (where
// `ended` is false: the times the loops were cut by, the answer's beside it and its least)
// (homework_check.js's frameRatio takes the three); `rounds` the bound the student's
// fragment loops were drawn with (null: no loop), `ended` false where they had not ended
// by then (the frames and times are then those of the loops cut there). `student` is
// {vertex, fragment (both translated, their loops not yet bounded), loops (the fragment's
// count), vertexLoops (the vertex's), defaults}.
//
// The fragment's loops are bounded (bounded()): MAX_ROUNDS at first, then more, up to
// LOOP_LIMIT (llvmpipe's), while the fragments whose loops ran out show in the frame (the
// probe): ROUND_STEP times more, or as many more as keep the next frame, predicted from
// this one, within ROUND_STEP * maxTimeRatio (the check's limit) answer frames or within
// FRAME_S seconds, whichever allows more (a frame still short on a fast renderer: where an
// answer frame takes 1.7 ms, as on llvmpipe, a loop of 2000 rounds passes the first long
// before it ends, and would otherwise be predicted as if it ran to LOOP_LIMIT). A loop that
// ends within that is so drawn whole and timed as the desktop check times it (llvmpipe
// runs a loop of thousands of rounds to its end). One still running when the rounds can no
// longer be doubled within it is timed cut there: its frame already takes more than
// ROUND_STEP * maxTimeRatio / 2 answer frames, too slow whatever the rest; its whole frame
// is predicted (loopFrameSeconds) and past `timeLimit` (the desktop check's time limit per
// frame, at which its drawing process stops the frame) it is 'endless'. No frame is drawn
// much longer than that, so the GPU process, which every page shares, is never held long.
// The vertex shader's loops are bounded at MAX_ROUNDS (the sphere's every vertex runs
// them; the homework needs none): where a probe shows that they ran out, the frame is not
// the student's and the page says so ('vertex-rounds').

import { context, draw, framebuffer, NoWebGL2, prepare, prepareDraw, render, WebGL2Lacks } from './draw.js';
import { guardLoops, LOOP_LIMIT, MAX_ROUNDS } from './homework_es.js';
import { say, useWords } from './words.js';

const ROUND_STEP = 8;  // each bound of the loops' rounds is at most this times the last
const BATCH_S = 0.03;  // a timed batch of frames lasts at least this: the wait for the GPU is lost in it
const BATCHES_S = 0.1;  // batches are timed until they have lasted this together
const MAX_BATCH = 64;
const FRAME_S = 0.5;  // the rounds are raised while a frame is shorter than this, whatever the answer's

let gl = null;

function compileLogs(source) {
  const logs = { vertex: '', fragment: '', link: '' };
  const shaders = [];
  for (const [key, kind] of [['vertex', gl.VERTEX_SHADER], ['fragment', gl.FRAGMENT_SHADER]]) {
    const s = gl.createShader(kind);
    gl.shaderSource(s, source[key]);
    gl.compileShader(s);
    if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) logs[key] = gl.getShaderInfoLog(s) || say('no_log');
    shaders.push(s);
  }
  let ok = !logs.vertex && !logs.fragment;
  if (ok) {
    const p = gl.createProgram();
    shaders.forEach(s => gl.attachShader(p, s));
    gl.bindAttribLocation(p, 0, 'pv');
    gl.linkProgram(p);
    if (!gl.getProgramParameter(p, gl.LINK_STATUS)) { logs.link = gl.getProgramInfoLog(p) || say('link_no_log'); ok = false; }
    gl.deleteProgram(p);
  }
  shaders.forEach(s => gl.deleteShader(s));
  return ok ? null : logs;
}

async function prepared(scene, source) {
  return prepareDraw(gl, { ...scene.draws[0], program: { defaults: {}, ...source } });
}

function drawn(frame, states, target, phases, values = {}) {
  return phases.map(phase => draw(gl, frame, states, target, phase, values));
}

// until the GPU has drawn what was asked: a one-pixel read (WebGL's finish() returns at once
// in Chromium; a fence's status is only seen after the worker's task ends)
const pixel = new Uint8Array(4);
function waitForGpu(target) {
  gl.bindFramebuffer(gl.FRAMEBUFFER, target.fbo);
  gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel);
}

// The seconds of one frame at `phase`, the draw alone (not the read-back, nor the JS that
// turns the pixels round): T_k / k, the time of k frames drawn in a row with one wait for the
// GPU after them, k doubled from 1 until the batch lasts BATCH_S (or k is MAX_BATCH), so that
// the wait (a fraction of a millisecond) is at most a few per cent of it. Batches of that k
// are timed until BATCHES_S have gone by and the shortest counts: another process taking
// the CPU (SwiftShader draws on it) lengthens a short batch far more, in proportion, than a
// long one, and the least of a few is one it spared (speed.py takes the least for that).
function frameSeconds(frame, states, target, phase, values = {}) {
  const batch = k => {
    waitForGpu(target);
    const start = performance.now();
    for (let i = 0; i < k; i++) render(gl, frame, states, target, phase, values);
    waitForGpu(target);
    return (performance.now() - start) / 1000;
  };
  let k = 1, seconds = batch(k);
  while (seconds < BATCH_S && k < MAX_BATCH) seconds = batch(k *= 2);
  let least = seconds, spent = seconds;
  while (spent < BATCHES_S) {
    const next = batch(k);
    least = Math.min(least, next);
    spent += next;
  }
  return least / k;
}

// The student's program with its fragment's loops bounded (see the module notes): {state,
// rounds, ended}; ended is false where the loops had not ended after
// `rounds` and twice the rounds would take more than ROUND_STEP * maxRatio answer frames
// (`seconds`: the frame's time at `rounds`, `answer` the answer's timed right after it,
// `fastest` the least of the answer's so far, which counts for the bound: a moment of load
// on the machine does not raise it). Each program made is put in `own` (released by
// the caller).
async function bounded(scene, student, target, phase, timeAnswer, maxRatio, own) {
  const vertex = guardLoops(student.vertex, { fragment: false }).text;
  const made = async text => { const s = await prepared(scene, { ...student, vertex, fragment: text }); own.push(s); return s; };
  if (!student.loops) return { state: await made(student.fragment), rounds: null, ended: true };
  let fastest = Infinity;
  for (let rounds = MAX_ROUNDS; ;) {
    const state = await made(guardLoops(student.fragment, { rounds }).text);
    const probe = await made(guardLoops(student.fragment, { rounds, probe: true }).text);
    const ended = !differ(drawn(scene, [state], target, [phase])[0], drawn(scene, [probe], target, [phase])[0]);
    // llvmpipe ends a loop at LOOP_LIMIT rounds: one cut there is drawn as it draws it
    if (ended || rounds === LOOP_LIMIT) return { state, rounds, ended: true };
    // the least of two (a busy machine does not end a loop early); the rounds' share of the
    // frame grows at most in proportion to them
    const seconds = Math.min(frameSeconds(scene, [state], target, phase), frameSeconds(scene, [state], target, phase));
    const answer = timeAnswer(phase);
    fastest = Math.min(fastest, answer);
    const step = Math.min(ROUND_STEP, Math.max(ROUND_STEP * maxRatio * fastest, FRAME_S) / seconds);
    if (step < 2) return { state, rounds, ended: false, seconds, answer, fastest };
    rounds = Math.min(Math.floor(rounds * step), LOOP_LIMIT);
  }
}

// Whether the vertex shader's loops, bounded at MAX_ROUNDS, had not ended at `phase`: the
// frame differs from one whose vertices that ran out are moved past the far plane (the
// probe of guardLoops), both drawn with the fragment's loops bounded at MAX_ROUNDS.
async function vertexCut(scene, student, target, phase, own) {
  if (!student.vertexLoops) return false;
  const fragment = guardLoops(student.fragment).text;
  const made = async vertex => { const s = await prepared(scene, { ...student, vertex, fragment }); own.push(s); return s; };
  const state = await made(guardLoops(student.vertex, { fragment: false }).text);
  const probe = await made(guardLoops(student.vertex, { fragment: false, probe: true }).text);
  return differ(drawn(scene, [state], target, [phase])[0], drawn(scene, [probe], target, [phase])[0]);
}

// The seconds of a frame whose every fragment runs its loops to llvmpipe's end (LOOP_LIMIT
// rounds), from the frame cut at `rounds` (`seconds`) and the base's (`base`): the loops'
// share of the frame, seconds - base, grows in proportion to the rounds,
//     base + (seconds - base) * LOOP_LIMIT / rounds
// (an upper bound: a fragment whose loops end sooner costs less).
export function loopFrameSeconds(seconds, base, rounds) {
  return base + Math.max(seconds - base, 0) * (LOOP_LIMIT / rounds);
}

function differ(a, b) {
  for (let i = 0; i < a.length; i++) if (a[i] !== b[i]) return true;
  return false;
}

// what does not change from one check to the next: the reference's and the mistakes'
// programs and frames (the reference is drawn again at each check, for its time)
let kept = null;

function release(state) {
  gl.deleteProgram(state.program);
  gl.deleteVertexArray(state.vao);
  for (const [, , t] of state.units) gl.deleteTexture(t.tex);
}

// The drawing renderer's name (the unmasked one where the browser tells it: Chromium's is
// "ANGLE (... SwiftShader ...)", Firefox's "llvmpipe, or similar"): homework_check.js's
// frameRatio takes the check's own ratio where it is the check's renderer
function rendererName(gl) {
  const info = gl.getExtension('WEBGL_debug_renderer_info');
  return String((info && gl.getParameter(info.UNMASKED_RENDERER_WEBGL)) || gl.getParameter(gl.RENDERER) || '');
}

export async function answer(data, canvas) {
  const own = [];
  useWords(data.words);  // the page's language (draw.js's errors)
  try {
    const [width, height] = data.size;
    if (!gl) gl = context(canvas(width, height));
    const student = data.student;
    const logs = compileLogs({ ...student, vertex: guardLoops(student.vertex, { fragment: false }).text,
                               fragment: guardLoops(student.fragment).text });
    if (logs) return { kind: 'compile-error', logs };
    const scene = data.scene, checks = data.phases.slice(0, data.checks);
    if (!kept) {
      const target = framebuffer(gl, width, height);
      const reference = await prepare(gl, data.reference);
      const mistakes = [];
      for (const program of data.mistakes) {
        const state = await prepared(scene, program);
        mistakes.push(drawn(scene, [state], target, checks));
        release(state);
      }
      const base = await prepared(scene, data.base);
      kept = { target, reference, mistakes, base, frames: drawn(data.reference, reference, target, data.phases, data.reference.uniforms) };
    }
    const target = kept.target;
    const timeAnswer = phase => frameSeconds(data.reference, kept.reference, target, phase, data.reference.uniforms);
    const timeBase = phase => frameSeconds(scene, [kept.base], target, phase);
    if (await vertexCut(scene, student, target, data.phases[0], own)) return { kind: 'vertex-rounds', rounds: MAX_ROUNDS };
    const { state, rounds, ended, ...cut } = await bounded(scene, student, target, data.phases[0], timeAnswer, data.maxTimeRatio, own);
    if (!ended) {
      // the whole frame on this machine unloaded: predicted from the cut one, scaled by the
      // answer's least time over its time beside it (a load slows both alike)
      const base = timeBase(data.phases[0]);
      if (loopFrameSeconds(cut.seconds, base, rounds) * (cut.fastest / cut.answer) > data.timeLimit) return { kind: 'endless', rounds };
      // else too slow whatever the rest (past ROUND_STEP * maxTimeRatio / 2 of the fastest
      // answer's frames): the times it was cut by, and the check's phases drawn, no more, so
      // that a check of such a shader ends well within the page's time limit
      return { kind: 'frames', student: drawn(scene, [state], target, checks), reference: kept.frames, mistakes: kept.mistakes,
               seconds: [cut.seconds], answerSeconds: [cut.answer, cut.fastest], baseSeconds: [base], rounds, ended,
               renderer: rendererName(gl) };
    }
    const frames = drawn(scene, [state], target, data.phases);
    // each phase's base, answer and student's in turn: a load on the machine that comes and
    // goes (SwiftShader draws on the CPU) then weighs on the three alike
    const baseSeconds = [], answerSeconds = [], seconds = [];
    for (const phase of checks) {
      baseSeconds.push(timeBase(phase));
      answerSeconds.push(timeAnswer(phase));
      seconds.push(frameSeconds(scene, [state], target, phase));
    }
    return { kind: 'frames', student: frames, reference: kept.frames, mistakes: kept.mistakes, seconds, answerSeconds,
             baseSeconds, rounds, ended, renderer: rendererName(gl) };
  } catch (error) {
    // webgl2: 'none' (no context), 'lacks' (an extension), else absent (a failure of the page)
    const webgl2 = error instanceof NoWebGL2 ? 'none' : error instanceof WebGL2Lacks ? 'lacks' : undefined;
    return { kind: 'error', message: String(error && error.message || error), ...(webgl2 ? { webgl2 } : {}) };
  } finally {
    own.forEach(release);
  }
}

// in a worker (not when the page imports the module): each message is answered on an OffscreenCanvas
if (typeof WorkerGlobalScope !== 'undefined') {
  onmessage = async ({ data }) => postMessage(await answer(data, (width, height) => new OffscreenCanvas(width, height)));
}
