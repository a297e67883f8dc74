// A student's ggsample09.vert / .frag as GLSL ES 3.00, in the browser, with the rules
// bumpkit/web/glsl_es.py writes into homework.json.gz (student_to_es300 there: the same
// steps in the same order; tests/web/test_homework_page.py holds the two equal), then
// every loop bounded (guardLoops): a loop that never ends would hang the browser's GPU
// process, and with it every page that draws.
import { say } from './words.js';

export function toEs300(text, rules) {
  // comments go first: GLSL allows them before #version (a file's header comment)
  const comment = new RegExp(rules.comment, rules.comment_dotall ? 'gs' : 'g');
  const lines = text.replace(comment, m => '\n'.repeat(m.split('\n').length - 1)).split('\n');
  const i = lines.findIndex(line => line.trim());
  if (i < 0) throw new Error(say('empty_source'));
  if (!new RegExp(rules.student_version).test(lines[i])) {
    throw new Error(say('version_first', { found: lines[i].trim() }));
  }
  lines.splice(i, 1, rules.es_version, ...rules.precision, rules.student_line.replace('{next}', String(i + 2)));
  const text2 = lines.join('\n').replace(new RegExp(rules.drop, 'g'), '');
  const initialised = new RegExp(rules.initialised);
  return text2.split('\n').map(line => line.replace(initialised, '$1;')).join('\n');
}

// The student's initialised uniforms (`uniform float kshi = 40.0;`, which ES forbids and
// toEs300 cuts): name -> components in GL's order, which the page sets after linking as GL
// 4.1 does at link time. Literals and constructors of literals only, a scalar filling a
// vector or a matrix's diagonal, as glsl_es.uniform_defaults reads the chunks (the same
// patterns and sizes, from the rules); anything else throws, naming the uniform (the
// error's `line`: its line in the file; `uniform` and `value`: what the page names).
export function uniformDefaults(text, rules) {
  const initialised = new RegExp(rules.initialised), call = new RegExp(rules.constructor);
  const comment = new RegExp(rules.comment, rules.comment_dotall ? 'gs' : 'g');
  const out = {};
  const lines = text.replace(comment, m => '\n'.repeat(m.split('\n').length - 1)).split('\n');
  for (const [index, line] of lines.entries()) {
    const m = initialised.exec(line);
    if (!m) continue;
    const refuse = message => Object.assign(new Error(message), { line: index + 1, uniform: m[3], value: m[4].trim() });
    const [, , kind, name] = m, value = m[4].trim();
    const size = rules.uniform_sizes[kind];
    if (size === undefined) throw refuse(`uniform ${name}: cannot carry an initialiser of type ${kind} to GLSL ES`);
    const c = call.exec(value);
    const parts = c ? c[2].split(',') : [value];
    let numbers = parts.map(v => (/^\s*[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?\s*$/.test(v) ? Number(v) : NaN));
    if (numbers.some(Number.isNaN)) throw refuse(`uniform ${name} = ${value}: not a literal or a constructor of literals`);
    if (numbers.length === 1 && kind.startsWith('mat')) {
      const side = Number(kind[3]);
      numbers = Array.from({ length: size }, (_, i) => (i % (side + 1) === 0 ? numbers[0] : 0));
    } else if (numbers.length === 1) {
      numbers = Array(size).fill(numbers[0]);
    }
    if (numbers.length !== size) throw refuse(`uniform ${name} = ${value}: ${numbers.length} numbers for a ${kind}`);
    out[name] = numbers;
  }
  return out;
}

export const GUARD = 'bumpkit_more';
// One fragment's (or vertex's) rounds of all its loops together, at first. Enough for any
// loop the homework could want (it needs none); the worker raises it for a fragment shader
// whose loops run out (homework_worker.js), up to LOOP_LIMIT, while a frame stays short.
export const MAX_ROUNDS = 64;
// llvmpipe ends every loop after 65535 rounds (docs/reference/homework.md): no more here
export const LOOP_LIMIT = 65535;

function closing(text, open) {  // the index of the ')' that closes the '(' at open
  let depth = 0;
  for (let i = open; i < text.length; i++) {
    if (text[i] === '(') depth++;
    else if (text[i] === ')' && --depth === 0) return i;
  }
  return -1;
}

// Every while / do-while / for condition made `bumpkit_more() && (condition)`, in place (the
// lines stay where they are); bumpkit_more counts the rounds and ends the loop after
// `rounds` (all loops together). `probe` also renames the student's main and calls it from a
// main that marks the invocations whose loops ran out, so that a frame drawn both ways shows
// where: a fragment shader's discards the fragment (a discard inside bumpkit_more hangs
// SwiftShader: it is only in main, after the loops), a vertex shader's (fragment: false)
// moves the vertex past the far plane (z > w), which clips its triangles.
// The counter and the function go in the header, before the #line that gives the
// student's lines their numbers; the probe's main after the last line.
export function guardLoops(es, { probe = false, fragment = true, rounds = MAX_ROUNDS } = {}) {
  let out = '', at = 0, found = 0;
  const loop = /\b(while|for)\s*\(/g;
  let m;
  while ((m = loop.exec(es)) !== null) {
    const open = m.index + m[0].length - 1, close = closing(es, open);
    if (close < 0) break;  // the compiler will say what is wrong
    let inside = es.slice(open + 1, close);
    if (m[1] === 'while') inside = `${GUARD}() && (${inside})`;
    else {
      const parts = splitTopLevel(inside);
      if (parts.length !== 3) continue;
      parts[1] = parts[1].trim() ? `${GUARD}() && (${parts[1]})` : `${GUARD}()`;
      inside = parts.join(';');
    }
    out += es.slice(at, open + 1) + inside + ')';
    at = close + 1;
    loop.lastIndex = at;
    found++;
  }
  if (!found) return { text: es, loops: 0 };
  out += es.slice(at);
  const header = [`int bumpkit_rounds = 0; bool ${GUARD}() { return ++bumpkit_rounds <= ${rounds}; }`];
  if (probe) header.push('#define main bumpkit_student_main');
  const lines = out.split('\n');
  const line = lines.findIndex(l => /^#line\s/.test(l));
  lines.splice(line, 0, ...header);
  const mark = fragment ? 'discard' : 'gl_Position = vec4(0.0, 0.0, 2.0, 1.0)';
  if (probe) lines.push('#undef main', `void main() { bumpkit_student_main(); if (bumpkit_rounds > ${rounds}) ${mark}; }`);
  return { text: lines.join('\n'), loops: found };
}

function splitTopLevel(text) {  // a for's "init; condition; step", split at its own two ';'
  const parts = [];
  let depth = 0, start = 0;
  for (let i = 0; i < text.length; i++) {
    if (text[i] === '(') depth++;
    else if (text[i] === ')') depth--;
    else if (text[i] === ';' && depth === 0) { parts.push(text.slice(start, i)); start = i + 1; }
  }
  parts.push(text.slice(start));
  return parts;
}

// The driver's log as diagnostics on the student's files, as bumpkit/homework/diagnostics.py
// prints them: "ggsample09.frag:17: error: message" and the line. ANGLE writes
// "ERROR: 0:17: 'nm' : undeclared identifier" (the form diagnostics.py calls the colon form).
export function diagnostics(log, file, source, words) {
  const lines = source.split('\n'), found = [];
  for (const raw of (log || '').split('\n')) {
    const text = raw.replace(/\0/g, '').trim();
    if (!text) continue;
    const m = text.match(/^(ERROR|WARNING):\s*(\d+):(\d+):\s*(.*)$/i);
    if (m) {
      const line = Number(m[3]), severity = m[1].toLowerCase() === 'warning' ? 'warning' : 'error';
      if (severity === 'warning') continue;
      found.push({ file, line, message: m[4], source: lines[line - 1] ?? null,
                   headline: `${file}:${line}: ${words.error}: ${m[4]}` });
    } else if (!/^\d+ compilation errors?/.test(text)) {
      found.push({ file, line: null, message: text, source: null, headline: `${file}: ${words.error}: ${text}` });
    }
  }
  return found;
}

export function formatDiagnostic(d) {
  if (d.line === null || d.source === null) return d.headline;
  return `${d.headline}\n${String(d.line).padStart(5)} | ${d.source}`;
}
