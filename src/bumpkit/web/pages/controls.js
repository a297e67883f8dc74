// The playground's panel, generated from the frame's catalogue data (bumpkit.techniques:
// each parameter with its range, default and help; each choice with its options), plus
// the animation time and orbit / zoom on the canvas. Nothing is listed by hand here.
import { lookAt } from './matrices.js';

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

// where to go: every preset and technique of the site (a new page: a new program and maps)
function navigation(site, preset, technique) {
  const go = (select, url) => select.addEventListener('change', () => { location.search = url(select.value); });
  const presets = element('select', { name: 'preset' });
  for (const [name, entry] of Object.entries(site.presets)) presets.append(element('option', { value: name, textContent: name, title: entry.description }));
  presets.value = preset;
  go(presets, name => `?preset=${name}`);
  const techniques = element('select', { name: 'technique' });
  for (const [name, entry] of Object.entries(site.techniques)) {
    techniques.append(element('option', { value: name, textContent: name }));
    if (name === technique) techniques.value = name;
  }
  go(techniques, name => (site.techniques[name].frame ? `?technique=${name}` : `?preset=${site.techniques[name].preset}`));
  const notes = Object.entries(site.techniques_not_drawn).filter(([, why]) => why.includes(technique))
    .map(([name, why]) => element('p', { className: 'note', textContent: `${name} is not drawn in the browser: ${why}` }));
  return element('fieldset', {}, element('legend', { textContent: 'scene' }), element('label', {}, presets, ' preset'),
                 element('label', {}, techniques, ' technique'), ...notes);
}

export function buildPanel(panel, frame, state, changed, choose, site, preset) {
  panel.replaceChildren(element('h2', { textContent: `${frame.technique}` }), navigation(site, preset, frame.technique));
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
  panel.append(element('fieldset', {}, element('legend', { textContent: 'animation time t' }),
                       element('label', {}, time, shown), element('label', {}, play, ' play')));
  const split = element('input', { type: 'checkbox', name: 'split' });
  const divide = element('input', { type: 'range', min: 0, max: 1, step: 0.01, value: state.divide, name: 'divide' });
  split.addEventListener('change', () => { state.split = split.checked; changed(); });
  divide.addEventListener('input', () => { state.divide = Number(divide.value); changed(); });
  panel.append(element('fieldset', {}, element('legend', { textContent: 'split view' }),
                       element('label', {}, split, ' left: the values the page opened with; right: these'),
                       element('label', {}, divide, ' divider')));
  for (const [name, p] of Object.entries(frame.parameters)) panel.append(parameterControl(name, p, state.values, changed));
  // the choices: each option another program, switched one at a time (the others go back
  // to the frame's values); an option the site has no program for says why
  const selects = [];
  const box = element('fieldset', {}, element('legend', { textContent: 'choices (one at a time)' }));
  for (const [name, c] of Object.entries(frame.choices)) {
    const select = element('select', { name, title: c.help });
    for (const option of c.options) {
      const why = option === c.value ? null : frame.variants[name]?.[option]?.why ?? (frame.variants[name]?.[option] ? null : 'no program');
      select.append(element('option', { value: option, textContent: why ? `${option} (not in the page)` : option,
                                        disabled: Boolean(why), title: why || '' }));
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
