// The bake page's lit preview: the site's frame of the normal-map technique (the first
// preset that draws it, as the playground draws it: bumpkit's own chunks in GLSL ES 3.00)
// with the baked map, as RGBA8, in place of its normal map; a y-down map is read by the
// technique's normal_y=down program. Where there is no WebGL2, or the site has no such
// frame, the note says so and the page bakes all the same.
import { fetchBytes, fetchJSON } from './data.js';
import { context, draw, framebuffer, NoWebGL2, prepare, prepareDraw } from './draw.js';
import { dataURL, pngBytes } from './png.js';
import { uniformValues } from './query.js';
import { say } from './words.js';

const TECHNIQUE = 'normal-map';
const SAMPLER = 'normal';

async function load(canvas) {
  const site = await fetchJSON('site.json');
  const preset = Object.keys(site.presets).find(name => site.presets[name].technique === TECHNIQUE);
  if (!preset) throw new Error(say('no_preview', { technique: TECHNIQUE }));
  const frame = await fetchJSON(site.presets[preset].frame);
  let gl;
  try {
    gl = context(canvas);
  } catch (err) {  // what a reader can do, in the page's words
    throw err instanceof NoWebGL2 ? new Error(say('no_webgl2')) : err;
  }
  const states = await prepare(gl, frame);
  const main = states.findIndex(s => s.item.main);
  const programs = { [frame.choices.normal_y.value]: states[main] };
  const target = framebuffer(gl, canvas.width, canvas.height, frame.passes, frame.samples);
  const texture = gl.createTexture();
  return { gl, frame, states, main, programs, target, texture, preset };
}

export function startPreview(canvas, note) {
  const ready = load(canvas).catch(err => {
    note.textContent = String(err.message || err).split('\n')[0];
    return null;
  });
  let latest = null, scheduled = false, busy = Promise.resolve();
  const drawLatest = () => {  // one drawing at a time, in order
    scheduled = false;
    const args = latest;
    busy = busy.then(() => drawMap(...args))
      .then(() => { document.documentElement.dataset.bumpkitPreviewOf = String(args[5]); })
      .catch(err => { note.textContent = String(err.message || err).split('\n')[0]; });
  };
  const drawMap = async (map8, width, height, channels, y) => {
    const p = await ready;
    if (!p) return;
    const { gl, frame } = p;
    if (!p.programs[y]) {  // the choice's program: the frame's variant programs are one blob (variants.py)
      const variant = frame.variants.normal_y[y];
      const programs = JSON.parse(new TextDecoder().decode(await fetchBytes(frame.variant_programs)));
      p.programs[y] = await prepareDraw(gl, { ...frame.draws[p.main], program: programs[variant.program] });
    }
    const rgba = new Uint8Array(width * height * 4);
    for (let i = 0; i < width * height; i++) {
      rgba.set(map8.subarray(i * channels, i * channels + 3), 4 * i);
      rgba[4 * i + 3] = channels === 4 ? map8[i * channels + 3] : 255;
    }
    gl.bindTexture(gl.TEXTURE_2D, p.texture);
    gl.pixelStorei(gl.UNPACK_ALIGNMENT, 1);
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA8, width, height, 0, gl.RGBA, gl.UNSIGNED_BYTE, rgba);
    for (const [name, value] of [[gl.TEXTURE_MIN_FILTER, gl.LINEAR], [gl.TEXTURE_MAG_FILTER, gl.LINEAR],
                                 [gl.TEXTURE_WRAP_S, gl.REPEAT], [gl.TEXTURE_WRAP_T, gl.REPEAT]]) {
      gl.texParameteri(gl.TEXTURE_2D, name, value);
    }
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAX_LEVEL, 0);
    const state = p.programs[y];
    const units = state.units.map(([name, unit, t]) => [name, unit, name === SAMPLER ? { target: gl.TEXTURE_2D, tex: p.texture } : t]);
    const states = p.states.map((s, i) => (i === p.main ? { ...state, units } : s));
    const pixels = draw(gl, frame, states, p.target, frame.phase, uniformValues(frame, []));
    gl.bindFramebuffer(gl.READ_FRAMEBUFFER, (p.target.resolved || p.target).fbo);
    gl.bindFramebuffer(gl.DRAW_FRAMEBUFFER, null);
    gl.blitFramebuffer(0, 0, p.target.width, p.target.height, 0, 0, p.target.width, p.target.height, gl.COLOR_BUFFER_BIT, gl.NEAREST);
    document.documentElement.dataset.bumpkitPreview = dataURL(await pngBytes(pixels, p.target.width, p.target.height));
  };
  return {
    // the newest map is drawn on the next animation frame; maps that came before it are skipped
    show(map8, width, height, channels, y, attempt) {
      latest = [map8, width, height, channels, y, attempt];
      if (!scheduled) {
        scheduled = true;
        requestAnimationFrame(drawLatest);
      }
    },
  };
}
