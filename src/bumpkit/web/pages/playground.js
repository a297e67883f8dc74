// The playground page: playground.html?preset=NAME&size=WxH&time=T&set=name:value,...
// draws exactly that frame (bumpkit render's; docs/reference/web.md), puts its PNG
// data URL into <html data-bumpkit-frame>, or a one-line reason into data-bumpkit-error.
// The panel's controls (controls.js) then redraw it; data-bumpkit-frames counts the
// frames drawn, and data-bumpkit-frame is the newest still frame's.
import { buildPanel, orbit } from './controls.js';
import { fetchBytes, fetchJSON } from './data.js';
import { context, draw, framebuffer, NoWebGL2, prepare, prepareDraw } from './draw.js';
import { attachModelInput } from './gltf_view.js';
import { libraryFrame } from './library.js';
import { pngDataURL } from './png.js';
import { chosenVariant, parseQuery, uniformValues, withProducts } from './query.js';
import { pageWords, say } from './words.js';

// the turning object drawn with a choice's program (variants.py writes them all in one
// compressed JSON blob): its maps read in linear light decoded on the GPU (srgb), the environment's
// textures and values where it lights with them
let variantPrograms = null;  // the frame's choices' programs, one blob for all (fetched once)
async function variantDraw(frame, item, variant) {
  variantPrograms = variantPrograms || fetchBytes(frame.variant_programs).then(b => JSON.parse(new TextDecoder().decode(b)));
  const program = (await variantPrograms)[variant.program];
  const samplers = { ...item.samplers };
  for (const name of variant.srgb || []) samplers[name] = { ...samplers[name], srgb: true };
  if (!variant.environment) return { ...item, program, samplers };
  return { ...item, program, samplers: { ...samplers, ...frame.environment.samplers }, environment: frame.environment };
}

const root = document.documentElement;
const status = document.getElementById('status');

// the page's stages, milliseconds after navigation (data-bumpkit-timings: where a slow first frame goes)
const timings = {};
const mark = name => { timings[name] = Math.round(performance.now()); };

async function main() {
  mark('module');
  // the site's index is in the page (bumpkit web writes it there): no round trip before the frame's
  const site = JSON.parse(document.getElementById('bumpkit-site').textContent);
  site.words = pageWords(site);
  document.title = site.words.title;
  document.getElementById('status').textContent = site.words.loading;
  const query = parseQuery(new URLSearchParams(location.search), site);
  // a glTF file dropped or opened (gltf_view.js); ?model=URL draws that instead of a preset
  if (attachModelInput(site.words.model_file, query.size, query.time, site.words)) return;
  const pick = query.library;
  const frame = pick ? await libraryFrame(site.library, pick.stage, pick.material, pick.technique)
                     : (await window.bumpkitFrameFile) ?? await fetchJSON(query.frame);
  mark('json');
  // the stage and material the compare split draws its technique on: the page's own
  const [stageName, materialName] = pick ? [pick.stage, pick.material] : site.library?.preset_scenes[query.preset] ?? [];
  const title = pick ? `${pick.stage} / ${pick.material}` : query.preset;
  const main = frame.draws.findIndex(d => d.main);
  const original = frame.draws[main];
  const chosen = chosenVariant(frame, query.set);
  if (chosen) {
    frame.draws[main] = await variantDraw(frame, original, chosen.variant);
    frame.choices[chosen.name].shown = chosen.option;
  }
  const canvas = document.getElementById('frame');
  [canvas.width, canvas.height] = query.size;
  let gl;
  try {
    gl = context(canvas);
  } catch (err) {
    throw err instanceof NoWebGL2 ? new Error(site.words.no_webgl2) : err;
  }
  const resources = await prepare(gl, frame, mark);
  const target = framebuffer(gl, ...query.size, frame.passes, frame.samples);
  const state = { phase: query.time ?? frame.phase, values: uniformValues(frame, query.set), view: frame.view,
                  split: false, divide: 0.5, before: uniformValues(frame, query.set), compare: null };
  let other = null;  // the split view's second target: the values the page opened with
  let frames = 0, pending = false;
  // the compare split: another technique on the same stage and material, at its own values
  const compareWith = async name => {
    if (!name) { state.compare = null; return; }
    const left = await libraryFrame(site.library, stageName, materialName, name, 'compare');
    state.compare = { name, frame: left, resources: await prepare(gl, left), values: uniformValues(left, []),
                      target: framebuffer(gl, ...query.size, left.passes, left.samples) };
    state.split = true;
  };
  if (query.compare) await compareWith(query.compare);

  // draw, show, time it; a still frame (not the animation) is also encoded for the attribute
  const redraw = async (animating = false) => {
    const start = performance.now();
    const pixels = draw(gl, frame, resources, target, state.phase, withProducts(frame, state.values), state.view);
    const ms = performance.now() - start;
    const [w, h] = query.size, x = Math.round(state.divide * w);
    gl.bindFramebuffer(gl.DRAW_FRAMEBUFFER, null);
    if (state.split) {  // left of the divider: the compared technique, else the values the page opened with
      const left = state.compare;
      if (left) {
        draw(gl, left.frame, left.resources, left.target, state.phase, left.values, state.view);
      } else {
        other = other || framebuffer(gl, w, h, frame.passes, frame.samples);
        draw(gl, frame, resources, other, state.phase, withProducts(frame, state.before), state.view);
      }
      const shown = left ? left.target : other;
      gl.bindFramebuffer(gl.READ_FRAMEBUFFER, (shown.resolved || shown).fbo);
      gl.bindFramebuffer(gl.DRAW_FRAMEBUFFER, null);
      gl.blitFramebuffer(0, 0, x, h, 0, 0, x, h, gl.COLOR_BUFFER_BIT, gl.NEAREST);
    }
    const from = state.split ? x : 0;
    gl.bindFramebuffer(gl.READ_FRAMEBUFFER, (target.resolved || target).fbo);
    gl.blitFramebuffer(from, 0, w, h, from, 0, w, h, gl.COLOR_BUFFER_BIT, gl.NEAREST);
    frames += 1;
    root.dataset.bumpkitFrameMs = ms.toFixed(1);
    const line = { title, technique: frame.technique, size: query.size.join('x'), phase: state.phase.toFixed(3), ms: ms.toFixed(1),
                   after: performance.now().toFixed(0) };
    status.textContent = (state.split && state.compare ? `${state.compare.name} | ` : '') + say(frames === 1 ? 'first_frame' : 'preset_frame', line);
    if (frames === 1) {
      mark('drawn');
      // performance.now() counts from the navigation's start: the first frame's delay as a reader waits it
      root.dataset.bumpkitFirstFrameMs = performance.now().toFixed(1);
    }
    if (!animating) {
      const png = await pngDataURL(pixels, ...query.size);
      root.dataset.bumpkitFrame = png;
      root.dataset.bumpkitSplit = state.split ? (state.compare ? `compare:${state.compare.name}` : 'values') : 'off';
      root.dataset.bumpkitFrames = String(frames);
    }
  };
  // one redraw per animation frame however many inputs arrive
  const changed = (animating = false) => {
    if (animating) return redraw(true);
    if (pending) return;
    pending = true;
    requestAnimationFrame(() => { pending = false; redraw().catch(fail); });
  };
  await redraw();
  mark('png');
  root.dataset.bumpkitTimings = JSON.stringify(timings);
  // a choice from the panel: its program (the others back at the frame's values)
  const choose = async (name, option) => {
    const item = option === frame.choices[name].value ? original : await variantDraw(frame, original, frame.variants[name][option]);
    resources[main] = await prepareDraw(gl, item);
    changed();
  };
  const compare = name => compareWith(name).then(() => changed()).catch(fail);
  buildPanel(document.getElementById('controls'), frame, state, changed, (name, option) => choose(name, option).catch(fail),
             site, { preset: query.preset, library: pick, stage: stageName, material: materialName, compare });
  orbit(canvas, frame, state, changed);
}

function fail(err) {
  const line = String(err && err.message || err).split('\n')[0];
  root.dataset.bumpkitError = line;
  status.textContent = line;
  status.className = 'error';
}

main().catch(fail);
