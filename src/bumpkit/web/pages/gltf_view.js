// A glTF or GLB file shown in the playground: dropped onto the page (a .glb; a .gltf
// with its .bin and images, dropped together; a .gltf with data: URIs alone), opened with
// the file button, or playground.html?model=URL (same origin; &size=WxH; &time=T: posed at
// T seconds of its first animation, as bumpkit render --seconds T poses it). It is drawn
// with glTF's core as bumpkit render --mesh FILE draws it (gltf_draw.js), on a canvas of
// its own that takes the old one's place once the frame is drawn: a file the page cannot
// draw leaves the previous frame as it was, with the one-line reason in the status line
// and <html data-bumpkit-error>. Drag orbits, the wheel zooms, as on the other stages. A
// file with an animation is drawn posed in the vertex stage (gltf_pose.js), as bumpkit
// render --animate draws it, and the panel's time and play move through its first clip.
import { orbit } from './controls.js';
import { draw, framebuffer } from './draw.js';
import { drawBehind } from './gltf_behind.js';
import { pngDataURL } from './png.js';
import { say } from './words.js';

const root = document.documentElement;

function report(line, error) {
  const status = document.getElementById('status');
  status.textContent = line;
  status.className = error ? 'error' : '';
  if (error) root.dataset.bumpkitError = line;
  else delete root.dataset.bumpkitError;
}

let shown = 0;  // models shown so far: a later drop's frame replaces an earlier one's

// read, prepare and draw source (a URL or a list of Files) at width x height, posed at
// seconds of its first animation (null: as stored); the canvas is swapped in only once the
// first frame is drawn
export async function showModel(source, [width, height], seconds = null, words = {}) {
  // the reader and the drawing are loaded when a file comes, not with every playground page
  const [{ gltfData, prepareModel }, { openGltf }, { poseUniforms, vertexStage }, { punctualUniforms }] = await Promise.all(
    [import('./gltf_draw.js'), import('./gltf_read.js'), import('./gltf_pose.js'), import('./gltf_lights.js')]);
  const [data, doc] = await Promise.all([gltfData(), openGltf(source)]);
  const model = await doc.model(seconds);  // posed on the CPU: what bumpkit render --seconds frames
  if (seconds !== null && !model.clip) {
    throw new Error(say('time_still', { time: seconds, name: model.name }));
  }
  const staged = model.clip ? await vertexStage(doc, data.deformation_limits) : null;
  const posable = staged && !staged.whyNot;
  const canvas = document.createElement('canvas');
  canvas.id = 'frame';
  [canvas.width, canvas.height] = [width, height];
  const gl = canvas.getContext('webgl2', { antialias: false, premultipliedAlpha: false, preserveDrawingBuffer: true });
  if (!gl) throw new Error(say('no_webgl2_short'));
  gl.getExtension('OES_texture_float_linear');
  const { frame, states, values } = await prepareModel(gl, data, posable ? staged.model : model, Math.fround(width / height), model);
  const target = framebuffer(gl, width, height);
  const state = { view: frame.view, seconds: seconds ?? 0, lights: model.lights };
  // each deformed mesh's pose at the clip's time (null: the nodes as stored) into its uniforms
  const posedAt = at => {
    if (!posable) return;
    state.lights = staged.lights(at);  // the lights move with their nodes
    const order = [...staged.model.meshes.keys()];
    order.push(order.shift());  // prepareModel's order: the first mesh drawn last
    staged.poses(at).forEach((p, i) => p && Object.assign(states[order.indexOf(i)].item.uniforms, poseUniforms(p)));
  };
  posedAt(seconds);
  const number = ++shown;
  let pending = false;
  const redraw = async (animating = false) => {
    const start = performance.now();
    // the file's lights (bumpkit render's default: each object lit by them) in eye space for this view
    const lit = punctualUniforms(state.lights, state.view);
    for (const s of states) Object.assign(s.item.uniforms, lit);
    if (frame.behind) drawBehind(gl, frame, frame.behind, [width, height], values, state.view);
    const pixels = draw(gl, frame, states, target, 0, values, state.view);
    gl.bindFramebuffer(gl.READ_FRAMEBUFFER, target.fbo);
    gl.bindFramebuffer(gl.DRAW_FRAMEBUFFER, null);
    gl.blitFramebuffer(0, 0, width, height, 0, 0, width, height, gl.COLOR_BUFFER_BIT, gl.NEAREST);
    const ms = performance.now() - start;
    const clip = model.clip && { clip: model.clip.name, duration: model.clip.duration };
    report([say('model_frame', { name: model.name, meshes: model.meshes.length, size: `${width}x${height}`, ms: ms.toFixed(1),
                                 triangles: model.meshes.reduce((n, m) => n + m.indices.length / 3, 0) }),
            ...(model.posed !== null ? [say('posed', { ...clip, seconds: model.posed })] : clip ? [say('at_rest', clip)] : []),
            ...(staged?.whyNot ? [say('not_played', { why: staged.whyNot })] : [])].join('; '), false);
    if (animating) return;
    const png = await pngDataURL(pixels, width, height);
    if (number !== shown) return;  // a newer model took its place meanwhile
    root.dataset.bumpkitFrame = png;
    root.dataset.bumpkitModel = model.name;
    // each object's defines in draw order (the static ones, then the first mesh): a test holds them to the native recipes'
    root.dataset.bumpkitDefines = JSON.stringify(states.map(s => s.item.program.defines));
    root.dataset.bumpkitSeconds = String(state.seconds);
    root.dataset.bumpkitFrames = String(Number(root.dataset.bumpkitFrames || 0) + 1);
  };
  await redraw();
  if (number !== shown) return;
  document.getElementById('frame').replaceWith(canvas);  // the old canvas's listeners go with it
  // the preset's panel drew the old canvas; a model the vertex stage poses gets its clip's time
  document.getElementById('controls').replaceChildren(...(posable ? [clock(model.clip, state, words, animating => {
    posedAt(state.seconds);
    if (animating) redraw(true).catch(err => report(oneLine(err), true));
    else redraw().catch(err => report(oneLine(err), true));
  })] : []));
  orbit(canvas, { ...frame, camera: { ...frame.camera, up: frame.camera.orbit_up } }, state, () => {
    if (pending) return;
    pending = true;
    requestAnimationFrame(() => { pending = false; redraw().catch(err => report(oneLine(err), true)); });
  });
}

// the clip's time (seconds) and play, which loops it at its own speed
function clock(clip, state, words, changed) {
  const element = (tag, props, ...children) => {
    const e = Object.assign(document.createElement(tag), props);
    e.append(...children);
    return e;
  };
  const time = element('input', { type: 'range', min: 0, max: clip.duration, step: 0.001, value: state.seconds, name: 'time' });
  const shown = element('output', { textContent: `${state.seconds.toFixed(3)} s` });
  const play = element('input', { type: 'checkbox', name: 'play' });
  const show = () => { time.value = state.seconds; shown.textContent = `${state.seconds.toFixed(3)} s`; };
  time.addEventListener('input', () => { state.seconds = Number(time.value); show(); changed(false); });
  let last = null;
  const tick = now => {
    if (!play.checked || !time.isConnected) { last = null; return; }
    if (last !== null) state.seconds = clip.duration > 0 ? (state.seconds + (now - last) / 1000) % clip.duration : 0;
    last = now;
    show();
    changed(true);
    requestAnimationFrame(tick);
  };
  play.addEventListener('change', () => {
    if (play.checked) requestAnimationFrame(tick);
    else changed(false);  // the still frame where it stopped
  });
  return element('fieldset', {}, element('legend', { textContent: `${words.clip_time || 'time (s)'}: ${clip.name}` }),
                 element('label', {}, time, shown), element('label', {}, play, ` ${words.play || 'play'}`));
}

const oneLine = err => String(err && err.message || err).split('\n')[0];

// the file button and the drop target (the whole page); ?model=URL drawn at once
export function attachModelInput(label, size, seconds = null, words = {}) {
  const input = Object.assign(document.createElement('input'), { type: 'file', multiple: true, id: 'model-file',
                                                                  accept: '.gltf,.glb,.bin,image/png,image/jpeg' });
  const box = Object.assign(document.createElement('label'), { className: 'note' });
  box.append(input, ` ${label}`);
  document.getElementById('status').after(box);
  const open = files => {
    if (!files.length) return;
    const current = document.getElementById('frame');
    showModel(files, [current.width, current.height], null, words).catch(err => report(oneLine(err), true));
  };
  input.addEventListener('change', () => open([...input.files]));
  document.addEventListener('dragover', e => e.preventDefault());
  document.addEventListener('drop', e => {
    e.preventDefault();
    open([...(e.dataTransfer?.files || [])]);
  });
  const url = new URLSearchParams(location.search).get('model');
  if (url !== null) {
    if (new URL(url, location.href).origin !== location.origin) {
      report(say('same_origin', { url }), true);
    } else {
      showModel(url, size, seconds, words).catch(err => report(`model=${url}: ${oneLine(err)}`, true));
    }
  }
  return url !== null;
}
