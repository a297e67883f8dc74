// The playground's panel, generated from the frame's catalogue data (bumpkit.techniques:
// each parameter with its range, default and help; each choice with its options), plus
// the animation time and orbit / zoom on the canvas. Nothing is listed by hand here.
import { pairWhy } from './library.js';
import { lookAt } from './matrices.js';
import { filled, reason, say } from './words.js';

let WORDS = {};  // the panel's words in the page's language (site.words: pages/words.js)

function element(tag, props = {}, ...children) {
  const e = Object.assign(document.createElement(tag), props);
  e.append(...children);
  return e;
}

// one slider per component; step: a thousandth of the range
function parameterControl(name, p, values, changed) {
  const box = element('fieldset', { title: p.help }, element('legend', { textContent: name }));
  values[name].forEach((value, i) => {
    const input = element('input', { type: 'range', min: p.minimum, max: p.maximum, value,
                                     step: (p.maximum - p.minimum) / 1000, name: `${name}.${i}` });
    const shown = element('output', { textContent: Number(value).toPrecision(4) });
    input.addEventListener('input', () => {
      const next = [...values[name]];
      next[i] = Number(input.value);
      if (p.direction && next.every(v => v === 0)) return;  // a direction must point somewhere
      values[name] = next;
      shown.textContent = next[i].toPrecision(4);
      changed();
    });
    box.append(element('label', {}, input, shown));
  });
  return box;
}

// a menu of names, each option's title its description or why it is not drawn (then disabled)
function menu(name, entries, value) {
  const select = element('select', { name });
  for (const [option, { title = '', why = null } = {}] of entries) {
    select.append(element('option', { value: option, textContent: why ? `${option} ${WORDS.not_drawn}` : option,
                                      title: why ? reason(why) : title, disabled: Boolean(why) }));
  }
  select.value = value;
  return select;
}

// where to go: every preset and technique of the site, every built-in stage and material
// (the library's, bumpkit/web/library_data.py): a new page, with a new program and maps
function navigation(site, where, technique) {
  // the new page keeps the frame's size and time
  const kept = [...new URLSearchParams(location.search)].filter(([name]) => name === 'size' || name === 'time')
    .map(([name, value]) => `&${name}=${value}`).join('');
  const go = (select, url) => select.addEventListener('change', () => { location.search = url(select.value) + kept; });
  const library = site.library;
  const presets = menu('preset', [...(where.library ? [['', { title: WORDS.library_pick }]] : []),
                                  ...Object.entries(site.presets).map(([name, e]) => [name, { title: e.description }])],
                       where.library ? '' : where.preset);
  go(presets, name => `?preset=${name}`);
  const techniques = where.library
    ? menu('technique', [...Object.keys(library.techniques).map(name => [name, { why: pairWhy(library, name, where.material) }]),
                         ...Object.entries(library.not_drawn).filter(([k]) => k.startsWith('technique='))
                           .map(([k, why]) => [k.slice('technique='.length), { why }])], technique)
    : menu('technique', Object.keys(site.techniques).map(name => [name, {}]), technique);
  go(techniques, name => (where.library ? libraryURL({ ...where.library, technique: name })
    : site.techniques[name].frame ? `?technique=${name}` : `?preset=${site.techniques[name].preset}`));
  const notes = Object.entries(site.techniques_not_drawn).filter(([, why]) => why.includes(technique))
    .map(([name, why]) => element('p', { className: 'note', textContent: filled(WORDS.not_in_browser, { name, why: reason(why) }) }));
  const box = element('fieldset', {}, element('legend', { textContent: WORDS.scene }), element('label', {}, presets, ` ${WORDS.preset}`),
                      element('label', {}, techniques, ` ${WORDS.technique}`));
  if (library && where.stage) {
    const pick = { stage: where.stage, material: where.material, technique: where.library ? technique : library.technique };
    if (!where.library && library.techniques[technique]) pick.technique = technique;
    for (const option of ['stage', 'material']) {
      const names = Object.keys(option === 'stage' ? library.stages : library.materials);
      const select = menu(option, names.map(name => [name, {}]), where[option]);
      go(select, name => libraryURL({ ...pick, [option]: name }));
      box.append(element('label', {}, select, ` ${WORDS[option]}`));
    }
  }
  box.append(...notes);
  return box;
}

const libraryURL = pick => `?stage=${pick.stage}&material=${pick.material}&technique=${pick.technique}`;

// the split view: left of the divider the values the page opened with, or another
// technique on the same stage and material (the lecture's "without | with")
function splitControls(site, where, state, changed) {
  const split = element('input', { type: 'checkbox', name: 'split', checked: state.split });
  const divide = element('input', { type: 'range', min: 0, max: 1, step: 0.01, value: state.divide, name: 'divide' });
  split.addEventListener('change', () => { state.split = split.checked; changed(); });
  divide.addEventListener('input', () => { state.divide = Number(divide.value); changed(); });
  const box = element('fieldset', {}, element('legend', { textContent: WORDS.split_view }),
                      element('label', {}, split, ` ${WORDS.split_left}`),
                      element('label', {}, divide, ` ${WORDS.divider}`));
  if (site.library && where.stage) {
    const names = Object.keys(site.library.techniques);
    const compare = menu('compare', [['', { title: WORDS.opened_with }],
                                     ...names.map(name => [name, { why: pairWhy(site.library, name, where.material) }])],
                         state.compare ? state.compare.name : '');
    compare.addEventListener('change', () => where.compare(compare.value).then(() => { split.checked = state.split; }));
    box.append(element('label', {}, compare, ` ${WORDS.left_technique}`));
  }
  return box;
}

// where: the page's preset, or its library pick ({stage, material, technique}), the stage and
// material it is drawn on, and compare(name), which sets the compare split's technique
export function buildPanel(panel, frame, state, changed, choose, site, where) {
  WORDS = site.words;
  panel.replaceChildren(element('h2', { textContent: `${frame.technique}` }), navigation(site, where, frame.technique));
  const time = element('input', { type: 'range', min: 0, max: 1, step: 0.001, value: state.phase, name: 'time' });
  const shown = element('output', { textContent: state.phase.toFixed(3) });
  const play = element('input', { type: 'checkbox', name: 'play' });
  time.addEventListener('input', () => { state.phase = Number(time.value); shown.textContent = state.phase.toFixed(3); changed(); });
  let last = null;
  const tick = now => {  // the animation: one cycle per cycle_seconds, as ggsample09's t
    if (!play.checked) { last = null; return; }
    if (last !== null) state.phase = (state.phase + (now - last) / 1000 / frame.cycle_seconds) % 1;
    last = now;
    time.value = state.phase;
    shown.textContent = state.phase.toFixed(3);
    changed(true);
    requestAnimationFrame(tick);
  };
  play.addEventListener('change', () => requestAnimationFrame(tick));
  panel.append(element('fieldset', {}, element('legend', { textContent: WORDS.time }),
                       element('label', {}, time, shown), element('label', {}, play, ` ${WORDS.play}`)));
  panel.append(splitControls(site, where, state, changed));
  for (const [name, p] of Object.entries(frame.parameters)) panel.append(parameterControl(name, p, state.values, changed));
  // the choices: each option another program, switched one at a time (the others go back
  // to the frame's values); an option the site has no program for says why
  const selects = [];
  const box = element('fieldset', {}, element('legend', { textContent: WORDS.choices }));
  for (const [name, c] of Object.entries(frame.choices)) {
    const select = element('select', { name, title: c.help });
    for (const option of c.options) {
      const why = option === c.value ? null : frame.variants[name]?.[option]?.why ?? (frame.variants[name]?.[option] ? null : say('no_program'));
      select.append(element('option', { value: option, textContent: why ? `${option} ${WORDS.not_in_page}` : option,
                                        disabled: Boolean(why), title: why ? reason(why) : '' }));
    }
    select.value = c.shown ?? c.value;
    select.addEventListener('change', () => {
      for (const other of selects) if (other !== select) other.value = frame.choices[other.name].value;
      choose(name, select.value);
    });
    selects.push(select);
    box.append(element('label', {}, select, ` ${name}`));
  }
  if (selects.length) panel.append(box);
}

// drag: orbit about the target; wheel: zoom (the distance); the first frame keeps the exported view
export function orbit(canvas, frame, state, changed) {
  const cam = frame.camera;
  const offset = cam.eye.map((e, i) => e - cam.target[i]);
  let distance = Math.hypot(...offset);
  let azimuth = Math.atan2(offset[0], offset[2]), elevation = Math.asin(offset[1] / distance);
  const update = () => {
    const eye = [Math.sin(azimuth) * Math.cos(elevation), Math.sin(elevation), Math.cos(azimuth) * Math.cos(elevation)]
      .map((v, i) => cam.target[i] + distance * v);
    state.view = lookAt(eye, cam.target, cam.up);
    changed();
  };
  let drag = null;
  canvas.addEventListener('pointerdown', e => { drag = [e.clientX, e.clientY]; canvas.setPointerCapture(e.pointerId); });
  canvas.addEventListener('pointerup', () => { drag = null; });
  canvas.addEventListener('pointermove', e => {
    if (!drag) return;
    azimuth -= (e.clientX - drag[0]) * 0.01;
    elevation = Math.max(-1.5, Math.min(1.5, elevation + (e.clientY - drag[1]) * 0.01));
    drag = [e.clientX, e.clientY];
    update();
  });
  canvas.addEventListener('wheel', e => {
    e.preventDefault();
    distance = Math.max(cam.near * 1.5, Math.min(cam.far * 0.8, distance * Math.exp(e.deltaY * 0.001)));
    update();
  }, { passive: false });
}
