// The homework page: a student's ggsample09.vert / .frag (edited here, opened from disk,
// or named by ?vert=URL&frag=URL on this site) translated to GLSL ES 3.00, drawn in a
// worker, turning beside the answer's frames, and judged as `bumpkit homework check`
// judges (homework_check.js). When a check is done <html> carries data-bumpkit-verdict
// (pass, fail, compile-error, timeout), data-bumpkit-hint (the level-1 hint, or the
// first error), data-bumpkit-mistake (the hint's name) and data-bumpkit-comparisons (each
// phase's PSNR, largest error and differing share against the answer), data-bumpkit-seconds
// (the check frames' draw times, the student's, the answer's and the base's, the ratio
// judged, the rounds the student's loops were bounded at and whether they had ended by
// then); data-bumpkit-error for a page that cannot check at all.

import { fetchJSON } from './data.js';
import { diagnostics, formatDiagnostic, guardLoops, toEs300, uniformDefaults } from './homework_es.js';
import { frameRatio, judge, loops, slots } from './homework_check.js';
import { codeOnly, unwrittenHint } from './homework_unwritten.js';
import { say, useWords } from './words.js';

const TIME_LIMIT_MS = 20000;  // a check that draws no answer by then is ended with its worker
const root = document.documentElement;
const $ = id => document.getElementById(id);

function language(data) {
  const asked = new URLSearchParams(location.search).get('lang');
  if (asked && data.languages.includes(asked)) return asked;
  const browser = (navigator.language || '').slice(0, 2).toLowerCase();
  return data.languages.includes(browser) && browser !== data.languages[0] && !asked ? browser : data.languages[0];
}

function label(data, lang) {
  const words = data.texts.labels[lang];
  root.lang = lang;
  for (const el of document.querySelectorAll('[data-label]')) el.textContent = words[el.dataset.label];
  document.title = `bumpkit: ${words.title}`;
  return words;
}

function show(canvas, frame, [width, height]) {
  canvas.getContext('2d').putImageData(new ImageData(new Uint8ClampedArray(frame), width, height), 0, 0);
}

function sameOrigin(url) {
  const u = new URL(url, location.href);
  if (u.origin !== location.origin) throw new Error(say('not_this_site', { url, origin: location.origin }));
  return u;
}

async function fetchText(url) {
  const response = await fetch(sameOrigin(url));
  if (!response.ok) throw new Error(say('http', { file: url, status: response.status }));
  return response.text();
}

function finish(state) {
  for (const key of ['bumpkitVerdict', 'bumpkitHint', 'bumpkitMistake', 'bumpkitComparisons', 'bumpkitSeconds']) delete root.dataset[key];
  if (state.seconds) root.dataset.bumpkitSeconds = JSON.stringify(state.seconds);
  if (state.comparisons) {  // the phase table's numbers (PSNR, max error, differing share), for a script
    root.dataset.bumpkitComparisons = JSON.stringify(state.comparisons.map(c => [c.psnr === Infinity ? 'inf' : c.psnr, c.max_error, c.differing_share]));
  }
  root.dataset.bumpkitMistake = state.mistake ?? '';
  root.dataset.bumpkitHint = state.hint ?? '';
  root.dataset.bumpkitVerdict = state.verdict;  // last: a test waits for it
}

// the worker that draws (made on the first check, kept for the next: it keeps the
// reference's and the mistakes' frames), ended with everything it holds at the time limit
let worker = null;
let drawHere = null;  // answer() on the page's own canvas, where a worker has no WebGL2
async function drawInWorker(message) {
  if (drawHere) return drawHere(message);
  const reply = await drawInOwnWorker(message);
  // WebKit makes WebGL2 in workers only with AllowWebGLInWorkers (off in WebKitGTK): the page
  // then draws itself; an endless loop still ends at the guard's rounds (homework_worker.js's
  // bounded), but a slow shader holds the page until it is done
  if (reply.kind !== 'error' || !reply.webgl2 || !document.createElement('canvas').getContext('webgl2')) return reply;
  const { answer } = await import('./homework_worker.js');
  drawHere = data => answer(data, (width, height) => Object.assign(document.createElement('canvas'), { width, height }));
  return drawHere(message);
}

function drawInOwnWorker(message) {
  if (!worker) worker = new Worker('homework_worker.js', { type: 'module' });
  const own = worker;
  return new Promise(resolve => {
    const done = reply => { clearTimeout(timer); resolve(reply); };
    const timer = setTimeout(() => { own.terminate(); if (worker === own) worker = null; done({ kind: 'timeout' }); }, TIME_LIMIT_MS);
    own.onmessage = ({ data }) => done(data);
    own.onerror = event => { own.terminate(); if (worker === own) worker = null; done({ kind: 'error', message: event.message }); };
    own.postMessage(message);
  });
}

async function main() {
  const data = await fetchJSON('homework.json.gz');
  const lang = language(data);
  useWords(data.texts.page[lang]);  // what the shared scripts say (homework_es.js, draw.js, data.js)
  const words = label(data, lang);
  const [width, height] = data.size;
  for (const id of ['student', 'answer']) Object.assign($(id), { width, height });
  $('vertex-name').textContent = data.files.vertex;
  $('fragment-name').textContent = data.files.fragment;
  const checks = data.check_phases.length;
  for (const level of data.texts.hint_levels) $('level').append(new Option(String(level), String(level)));
  let turning = null, tick = 0, result = null;
  setInterval(() => {  // both planets turn: the last check's frames of the student's and the answer's
    if (!turning) return;
    tick = (tick + 1) % turning.reference.length;
    show($('answer'), turning.reference[tick], data.size);
    if (turning.student) show($('student'), turning.student[tick % turning.student.length], data.size);
  }, 150);

  const render = () => {
    if (!result) return;
    const level = Number($('level').value || 1);
    const out = [...result.lines];
    if (result.hint) out.push(...result.hint.slice(0, level).map((text, i) => slots(words.hint, { label: words.hint_names[i], hint: text })));
    $('verdict').textContent = out.join('\n');
    $('verdict').className = result.verdict === 'pass' ? '' : 'error';
  };
  $('level').onchange = render;

  const sources = () => ({ vertex: $('vertex').value, fragment: $('fragment').value });
  let running = null;
  const check = async () => {
    if (running) return running;
    running = (async () => {
      $('verdict').textContent = words.checking;
      root.removeAttribute('data-bumpkit-verdict');
      result = await checkOnce(data, lang, words, sources(), checks);
      if (result.turning) turning = result.turning;
      render();
      finish({ verdict: result.verdict, mistake: result.mistake, hint: result.hint ? result.hint[0] : result.first,
               comparisons: result.comparisons, seconds: result.seconds });
    })().finally(() => { running = null; });
    return running;
  };
  $('check').onclick = check;
  $('open').onchange = async event => {
    for (const file of event.target.files) {
      const key = file.name.endsWith('.vert') ? 'vertex' : 'fragment';
      $(key).value = await file.text();
      $(`${key}-name`).textContent = file.name;
    }
    check();
  };

  const query = new URLSearchParams(location.search);
  $('vertex').value = query.has('vert') ? await fetchText(query.get('vert')) : data.starter.vertex;
  $('fragment').value = query.has('frag') ? await fetchText(query.get('frag')) : data.starter.fragment;
  await check();
}

// translate, compile, draw, judge
async function checkOnce(data, lang, words, source, checks) {
  const names = { vertex: $('vertex-name').textContent, fragment: $('fragment-name').textContent };  // the files' own
  const es = {}, problems = [];
  let defaults = {};
  for (const key of ['vertex', 'fragment']) {
    try {
      es[key] = toEs300(source[key], data.rules);
      defaults = { ...defaults, ...uniformDefaults(source[key], data.rules) };
    } catch (error) {
      const line = error.line ?? 1;
      const message = error.uniform ? slots(words.initialiser, { name: error.uniform, value: error.value }) : error.message;
      problems.push({ headline: `${names[key]}:${line}: ${words.error}: ${message}`, line,
                      source: source[key].split('\n')[line - 1] });
    }
  }
  if (problems.length) return compileError(problems, words);
  // the fragment's loops are bounded by the worker, at as many rounds as they need, the vertex's at
  // MAX_ROUNDS (homework_worker.js)
  const student = { vertex: es.vertex, fragment: es.fragment, loops: guardLoops(es.fragment).loops,
                    vertexLoops: guardLoops(es.vertex, { fragment: false }).loops, defaults };
  const reply = await drawInWorker({ scene: data.scene, reference: data.reference, base: data.base, size: data.size, checks,
                                     mistakes: data.mistakes.map(m => m.program), phases: data.turn_phases, student,
                                     maxTimeRatio: data.thresholds.max_time_ratio, timeLimit: data.time_limit,
                                     words: data.texts.page[lang] });
  if (reply.kind === 'compile-error' && !reply.logs.vertex && !reply.logs.fragment) {
    // WebGL refuses to link an `in` of the fragment shader that the vertex shader does not
    // declare, which the desktop links (and the check then names as unwritten): named so here too
    const unwritten = unwrittenHint(source.vertex, source.fragment, data, lang);
    if (unwritten) {
      return { verdict: 'fail', mistake: unwritten.mistake, hint: unwritten.hint, lines: data.texts.verdicts[lang].unwritten };
    }
  }
  if (reply.kind === 'compile-error') {
    for (const [key, file] of [['vertex', names.vertex], ['fragment', names.fragment]]) {
      problems.push(...diagnostics(reply.logs[key], file, source[key], words));
    }
    if (reply.logs.link) problems.push({ headline: `${words.do_not_link}: ${reply.logs.link.trim()}`, line: null, source: null });
    return compileError(problems, words);
  }
  if (reply.kind === 'vertex-rounds') {  // the frames would not be the student's: no verdict on them
    const text = slots(words.vertex_rounds, { rounds: String(reply.rounds) });
    return { verdict: 'timeout', mistake: null, hint: [text], first: text, lines: [] };
  }
  if (reply.kind === 'endless' || reply.kind === 'timeout') {
    // the too-slow hint's loop and fix after the page's words (no ratio: the frame never ended;
    // 'timeout': the page's own time limit ended the worker, at rounds it does not know)
    const text = reply.kind === 'timeout' ? slots(words.timer, { seconds: String(TIME_LIMIT_MS / 1000) })
      : slots(words.timeout, { rounds: String(reply.rounds) });
    const [line, code] = loops(source.fragment)[0] ?? [];
    const levels = line ? data.texts.too_slow_loop[lang] : data.texts.too_slow[lang];
    const hint = [text, ...levels.slice(1).map(t => slots(t, { line: String(line), code }))];
    return { verdict: 'timeout', mistake: 'too-slow', hint, first: text, lines: [] };
  }
  if (reply.kind !== 'frames') {  // no WebGL2 in a worker (draw.js's context() says so), or a failure of the page
    // no context at all (draw.js's NoWebGL2): the page's words; a WebGL2 that lacks something: those words and what
    if (reply.webgl2) reply.message = reply.webgl2 === 'none' ? words.no_webgl2 : `${words.no_webgl2} (${reply.message})`;
    root.dataset.bumpkitError = reply.message;
    return { verdict: 'error', mistake: null, hint: null, first: reply.message, lines: [reply.message] };
  }
  const output = outputProblem(data, lang, words, names.fragment, source.fragment);
  if (output) return compileError([output], words);
  const gallery = data.mistakes.map((m, i) => ({ name: m.name, hint: m.hint, frames: reply.mistakes[i] }));
  const speed = { ratio: frameRatio(reply.seconds, reply.answerSeconds, reply.baseSeconds, reply.renderer) };
  const unwritten = unwrittenHint(source.vertex, source.fragment, data, lang);
  const verdict = judge(data, lang, reply.student.slice(0, checks), reply.reference, gallery,
                        { speed, fragment: source.fragment, unwritten });
  // loops cut where they had not ended (the frame was already too slow there): said after the verdict
  const lines = reply.ended ? verdict.lines : [...verdict.lines, slots(words.cut, { rounds: String(reply.rounds) })];
  return { ...verdict, lines, turning: { student: reply.student, reference: reply.reference },
           seconds: { student: reply.seconds, answer: reply.answerSeconds, base: reply.baseSeconds, ratio: speed.ratio,
                      rounds: reply.rounds, ended: reply.ended, renderer: reply.renderer } };
}

// program.interface_problems' first check, after a program that builds: ggsample09 draws
// the output named fc (WebGL would draw a single output of any name)
function outputProblem(data, lang, words, file, fragment) {
  const o = data.texts.output, code = codeOnly(fragment), lines = fragment.split('\n');
  const outputs = [...code.matchAll(new RegExp(o.pattern, 'g'))].map(m => ({
    type: m[1], name: m[2], line: code.slice(0, m.index).split('\n').length }));
  if (outputs.some(d => d.name === o.output)) return null;
  const message = outputs.length
    ? slots(o.others[lang], { found: outputs.map(d => `\`out ${d.type} ${d.name}\``).join(', ') }) : o.none[lang];
  const line = outputs.length ? outputs[0].line : null;
  return { headline: `${file}${line ? `:${line}` : ''}: ${words.error}: ${message}`, line, source: line ? lines[line - 1] : null };
}

function compileError(problems, words) {
  return { verdict: 'compile-error', mistake: null, hint: null, first: problems[0]?.headline ?? words.error,
           lines: problems.map(formatDiagnostic) };
}

main().catch(error => {
  root.dataset.bumpkitError = String(error.message || error);
  $('verdict').textContent = String(error.message || error);
  $('verdict').className = 'error';
});
