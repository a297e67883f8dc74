// Values a student's shaders read but never write, found in the source text: a port of
// bumpkit/homework/unwritten.py (its module notes say what counts as a read and a write),
// on its own patterns and hints as homework_page.unwritten_texts writes them into
// homework.json.gz. tests/web/test_homework_page.py holds the two equal on the gallery's cases.

import { slots } from './homework_check.js';

// diagnostics.code_only: comments blanked, newlines and offsets kept
export function codeOnly(text) {
  return text.replace(/\/\/[^\n]*|\/\*[\s\S]*?(\*\/|$)/g, m => m.replace(/[^\n]/g, ' '));
}

const CALLED = /([A-Za-z_]\w*)\s*\(/g;

// unwritten.ShaderText.read: the global in/out declarations, the functions' bodies (the
// rest blanked, the #defines after them), the names of the functions
export function shaderText(source, patterns) {
  const text = codeOnly(source);
  const macros = (text.match(/^[ \t]*#[ \t]*define\b.*$/gm) || []).join('\n');
  const code = text.replace(/^[ \t]*#.*$/gm, m => ' '.repeat(m.length));
  const declaration = new RegExp(patterns.declaration, 's'), namePattern = new RegExp(patterns.name);
  const body = [], declared = [], functions = new Set();
  let depth = 0, start = 0;
  for (let i = 0; i < code.length; i++) {
    const c = code[i];
    body.push(depth > 0 || c === '\n' ? c : ' ');
    if (c === '{') {
      if (depth === 0) for (const m of code.slice(start, i).matchAll(CALLED)) functions.add(m[1]);
      depth++;
    } else if (c === '}') {
      depth = Math.max(depth - 1, 0);
      if (depth === 0) start = i + 1;
    } else if (c === ';' && depth === 0) {
      const raw = code.slice(start, i), statement = raw.trim();
      const before = code.slice(0, start + raw.length - raw.trimStart().length);
      const line = before.split('\n').length;
      const m = statement.match(declaration);
      if (m) {
        for (const part of m[3].split(',')) {
          const name = part.match(namePattern);
          if (name && name.index === 0) declared.push({ qualifier: m[1], type: m[2], name: name[1], line });
        }
      } else if (statement.includes('(')) {
        const first = [...statement.matchAll(CALLED)][0];
        if (first) functions.add(first[1]);
      }
      start = i + 1;
    }
  }
  return { declared, body: body.join('') + '\n' + macros, functions };
}

const escape = name => name.replace(/[.*+?^${}()|[\]\\]/g, '\\$&');

export function reads(shader, name) {
  return new RegExp(`(?<![\\w.])${escape(name)}(?!\\w)`).test(shader.body);
}

function calledAt(code, at) {  // unwritten._called_at: the function whose arguments hold `at`
  let depth = 0;
  for (let i = at; i >= 0; i--) {
    if (code[i] === ')') depth++;
    else if (code[i] === '(') {
      if (depth === 0) {
        const m = code.slice(0, i).match(/([A-Za-z_]\w*)\s*$/);
        return m ? m[1] : null;
      }
      depth--;
    }
  }
  return null;
}

export function writes(shader, name, builtins) {
  const n = escape(name);
  const target = `(?<![\\w.])${n}\\s*(?:\\[[^\\]]*\\]\\s*)*(?:\\.\\s*[A-Za-z_]\\w*\\s*)?`;
  if (new RegExp(`${target}(?:<<|>>|[-+*/%&|^])?=(?!=)`).test(shader.body) ||
      new RegExp(`(?:\\+\\+|--)\\s*${n}(?!\\w)|${target}(?:\\+\\+|--)`).test(shader.body)) return true;
  for (const m of shader.body.matchAll(new RegExp(`[(,]\\s*${n}\\s*(?=[,)])`, 'g'))) {
    const called = calledAt(shader.body, m.index);
    if (called && (shader.functions.has(called) || builtins.includes(called))) return true;
  }
  return false;
}

const find = (shader, qualifier, name) => shader.declared.find(d => d.qualifier === qualifier && d.name === name) ?? null;

// unwritten.unwritten_hint: {mistake, hint: [3 levels]} for the first value read and never
// written, or null
export function unwrittenHint(vertexText, fragmentText, data, lang) {
  const u = data.texts.unwritten, builtins = u.out_parameter_builtins;
  const fragment = shaderText(fragmentText, u.patterns), vertex = shaderText(vertexText, u.patterns);
  const output = find(fragment, 'out', u.output);
  if (output && !writes(fragment, output.name, builtins)) {
    return { mistake: u.names.fc, hint: u.fc[lang].map(t => slots(t, { line: String(output.line), type: output.type })) };
  }
  for (const read of fragment.declared.filter(d => d.qualifier === 'in')) {
    if (!reads(fragment, read.name)) continue;
    const written = find(vertex, 'out', read.name);
    if (written && writes(vertex, read.name, builtins)) continue;
    const handed = vertex.declared.filter(d => d.qualifier === 'out' && writes(vertex, d.name, builtins)).map(d => d.name);
    const texts = u.input[written ? 'declared' : 'undeclared'][u.shipped.includes(read.name) ? read.name : 'other'][lang];
    const values = { line: String(read.line), type: read.type, name: read.name, names: handed.join(', ') || u.none[lang] };
    return { mistake: u.names.input, hint: texts.map(t => slots(t, values)) };
  }
  return null;
}
