// The playground's URL, checked option by option; each problem is one line naming the
// option and what is wrong (the CLI's words where it has the same option).
import { checkLibraryName } from './library.js';
import { reason, say } from './words.js';

const MAX_SIDE = 4096;

// stage=S&material=M&technique=T (any of them; the others the default preset's): the
// library's parts (library.js), with the default preset's settings; null without stage= or material=
function libraryChoice(params, site) {
  const given = ['stage', 'material'].filter(name => params.has(name));
  if (!given.length) return null;
  const library = site.library;
  if (!library) throw new Error(say('presets_only', { option: given[0], value: params.get(given[0]) }));
  if (params.has('preset')) {
    throw new Error(say('preset_with_library', { preset: params.get('preset'), library: library.preset }));
  }
  const choice = { stage: params.get('stage') ?? library.stage, material: params.get('material') ?? library.material,
                   technique: params.get('technique') ?? library.technique };
  for (const [option, value] of Object.entries(choice)) checkLibraryName(library, option, value);
  return choice;
}

export function parseQuery(params, site) {
  const library = libraryChoice(params, site);
  if (library) return { library, preset: library.preset, ...common(params, site) };
  const names = Object.keys(site.presets);
  const named = params.get('technique') && site.techniques[params.get('technique')];
  const preset = params.get('preset') ?? (named ? named.preset : site.default_preset);
  if (!names.includes(preset)) {
    const why = site.not_drawn[preset];
    throw new Error(why ? say('not_in_browser_option', { option: 'preset', value: preset, why: reason(why) })
                        : say('unknown_name', { option: 'preset', value: preset, choices: names.join(', ') }));
  }
  let frame = site.presets[preset].frame;
  if (params.has('technique') && params.get('technique') !== site.presets[preset].technique) {
    const name = params.get('technique'), entry = site.techniques[name];
    if (!entry) {
      const why = site.techniques_not_drawn[name];
      throw new Error(why ? say('not_in_browser_option', { option: 'technique', value: name, why: reason(why) })
                          : say('unknown_name', { option: 'technique', value: name, choices: Object.keys(site.techniques).join(', ') }));
    }
    if (!entry.frame || entry.preset !== preset) {
      throw new Error(say('technique_elsewhere', { name, preset: entry.preset }));
    }
    frame = entry.frame;
  }
  return { preset, frame, ...common(params, site) };
}

// the options every page takes: size, time, set, compare
function common(params, site) {
  const size = (params.get('size') ?? '640x480').match(/^(\d+)x(\d+)$/);
  if (!size || +size[1] < 1 || +size[2] < 1 || +size[1] > MAX_SIDE || +size[2] > MAX_SIDE) {
    throw new Error(say('bad_size', { size: params.get('size'), limit: MAX_SIDE }));
  }
  let time = null;
  if (params.has('time')) {
    time = Number(params.get('time'));
    if (params.get('time').trim() === '' || !Number.isFinite(time) || time < 0) {
      throw new Error(say('bad_time', { time: params.get('time') }));
    }
  }
  const set = [];
  for (const item of (params.get('set') ?? '').split(',').filter(s => s.trim())) {
    const [name, ...rest] = item.split(':');
    if (!rest.length) throw new Error(say('bad_set', { item }));
    set.push([name.trim(), rest.join(':').split(';').map(v => v.trim())]);
  }
  const compare = params.get('compare');
  if (compare !== null) {
    if (!site.library) throw new Error(say('presets_only', { option: 'compare', value: compare }));
    checkLibraryName(site.library, 'compare', compare);
  }
  return { size: [+size[1], +size[2]], time, set, compare };
}

// set='s choices (name:option): at most one away from the frame's values, and one the
// site wrote a program for (bumpkit/web/variants.py); null when none is changed
export function chosenVariant(frame, set) {
  const changes = set.filter(([name]) => name in frame.choices)
    .map(([name, [option]]) => [name, option]).filter(([name, option]) => option !== frame.choices[name].value);
  if (changes.length > 1) throw new Error(say('one_choice', { changes: changes.map(c => c.join(':')).join(',') }));
  if (!changes.length) return null;
  const [name, option] = changes[0], choice = frame.choices[name];
  if (!choice.options.includes(option)) throw new Error(say('choose_option', { name, option, choices: choice.options.join(', ') }));
  const variant = frame.variants[name]?.[option];
  if (!variant || variant.why) throw new Error(say('set_not_in_page', { name, option, why: variant ? reason(variant.why) : say('no_program') }));
  return { name, option, variant };
}

// The frame's uniforms with the set= values applied: each checked against the technique's
// parameter (its range, its number of components), then the lighting products recomputed
// as renderer.lighting_products does, in float32.
export function uniformValues(frame, set) {
  const values = structuredClone(frame.uniforms);
  for (const [name, texts] of set) {
    if (name in frame.choices) continue;  // chosenVariant's
    const p = frame.parameters[name];
    if (!p) throw new Error(say('no_parameter', { name, technique: frame.technique, parameters: Object.keys(frame.parameters).join(', ') }));
    let numbers = texts.map(Number);
    if (numbers.length === 1 && p.components > 1) numbers = Array(p.components).fill(numbers[0]);
    if (numbers.length !== p.components || numbers.some(v => !Number.isFinite(v) || v < p.minimum || v > p.maximum)) {
      throw new Error(say('parameter_numbers', { name, values: texts.join(';'), count: p.components, low: p.minimum, high: p.maximum }));
    }
    if (p.direction && numbers.every(v => v === 0)) throw new Error(say('zero_direction', { name }));
    values[name] = numbers;
  }
  return withProducts(frame, values);
}

export function withProducts(frame, values) {
  for (const [product, [k, l]] of Object.entries(frame.products)) {
    values[product] = values[k].map((v, i) => Math.fround(Math.fround(v) * Math.fround(values[l][i])));
  }
  return values;
}
