// The bake page (docs/reference/web.md#baking-in-the-browser): a height image in, its
// normal map out, with bumpkit bake normal's controls (generated from the command's own
// declaration: bumpkit/web/bake_controls.py), baked by bake_math.js. When a bake is done
// <html> carries data-bumpkit-bake (the PNG's data URL, the bytes of the download),
// data-bumpkit-command (the equivalent command's options, JSON) and data-bumpkit-input;
// a problem puts one line into data-bumpkit-error; data-bumpkit-done counts the attempts,
// and data-bumpkit-preview-of names the attempt whose map data-bumpkit-preview shows lit.
import { alphaSamples, encodeMap, heightFromPixels, normalFromHeight } from './bake_math.js';
import { pngBytes } from './png.js';
import { decodePNG, isPNG, pngHeader } from './png_read.js';
import { startPreview } from './bake_preview.js';
import { chooseLanguage, say, useWords } from './words.js';

const root = document.documentElement;
const status = document.getElementById('status');
const spec = JSON.parse(document.getElementById('bumpkit-bake').textContent);
const form = document.getElementById('controls');
const download = document.getElementById('download');
let image = null, done = 0, url = null;

// the page's words in its language (bumpkit/web/bake_texts.py); a lang= the site lacks is
// refused in English, and the page bakes all the same
const languages = Object.keys(spec.texts);
useWords(spec.texts[languages[0]]);
let lang = languages[0], refused = null;
try {
  lang = chooseLanguage(languages);
} catch (err) {
  refused = err;
}
useWords(spec.texts[lang]);
for (const el of document.querySelectorAll('[data-label]')) el.textContent = say(el.dataset.label);
for (const el of document.querySelectorAll('[data-html]')) el.innerHTML = spec.html[lang][el.dataset.html];
document.title = `bumpkit: ${say('heading')}`;
const preview = startPreview(document.getElementById('preview'), document.getElementById('preview-note'));

document.getElementById('max-texels').textContent = `${Math.sqrt(spec.max_texels)} x ${Math.sqrt(spec.max_texels)}`;

// one control per option of the command (bake_controls.bake_controls)
for (const c of spec.controls) {
  const label = document.createElement('label');
  label.title = c.help;
  const name = c.flag || Object.values(c.switches).join(' / ');
  let input;
  if (c.kind === 'choice') {
    input = document.createElement('select');
    for (const option of c.options) input.add(new Option(option, option, false, option === String(c.default)));
  } else if (c.kind === 'flag') {
    input = Object.assign(document.createElement('input'), { type: 'checkbox' });
  } else {
    input = Object.assign(document.createElement('input'), { type: 'number', step: 'any', min: c.minimum, max: c.maximum,
                                                             placeholder: say('default_value', { value: c.default }) });
  }
  input.name = c.name;
  label.append(`${name} `, input);
  form.append(label);
}
// mutually exclusive options (--strength / --nz): giving one clears the others
for (const names of spec.exclusive) {
  for (const name of names) {
    form.elements[name].addEventListener('input', () => {
      for (const other of names) if (other !== name) form.elements[other].value = '';
    });
  }
}
// one bake (or file) at a time, in the order asked for: the page shows the newest settings' map
let queue = Promise.resolve();
const serial = job => { queue = queue.then(job); };
form.addEventListener('change', () => serial(() => (image ? bake() : null)));
form.addEventListener('submit', e => e.preventDefault());

// the settings, checked as the command checks them; and the options the command needs for them
function settings() {
  const values = {}, flags = [];
  for (const c of spec.controls) {
    const input = form.elements[c.name];
    if (c.kind === 'flag') {
      values[c.name] = input.checked;
      if (input.checked) flags.push(c.flag);
    } else if (c.kind === 'choice') {
      values[c.name] = input.value;
      if (input.value !== String(c.default)) flags.push(...(c.switches ? [c.switches[input.value]] : [c.flag, input.value]));
    } else {
      const text = input.value.trim();
      values[c.name] = null;
      if (text === '') continue;
      const number = Number(text);
      if (!Number.isFinite(number) || number < c.minimum || number > c.maximum) {
        throw new Error(say('not_a_number', { flag: c.flag, minimum: c.minimum, maximum: c.maximum, text: JSON.stringify(text) }));
      }
      values[c.name] = number;
      flags.push(c.flag, String(number));
    }
  }
  return { values, flags };
}

// which decoder read the image (data-bumpkit-input's decoder; the status line says it in words)
const PAGE_DECODER = 'page (PNG)', BROWSER_DECODER = 'browser (8 bits)';

async function readImage(file) {
  const bytes = new Uint8Array(await file.arrayBuffer());
  const limit = (w, h) => {
    if (w * h > spec.max_texels) {
      throw new Error(say('too_large', { name: file.name, width: w, height: h, limit: spec.max_texels }));
    }
  };
  if (isPNG(bytes)) {
    const header = pngHeader(bytes);
    limit(header.width, header.height);  // before anything is inflated
    if (header.width === 0 || header.height === 0) throw new Error(say('zero_size', { name: file.name }));
    try {
      return { ...await decodePNG(bytes), decoder: PAGE_DECODER };
    } catch (err) {
      throw new Error(`${file.name}: ${err.message}`);
    }
  }
  let bitmap;
  try {
    bitmap = await createImageBitmap(new Blob([bytes]), { colorSpaceConversion: 'none', premultiplyAlpha: 'none' });
  } catch {
    throw new Error(say('not_decoded', { name: file.name }));
  }
  limit(bitmap.width, bitmap.height);
  const canvas = new OffscreenCanvas(bitmap.width, bitmap.height), context = canvas.getContext('2d');
  context.drawImage(bitmap, 0, 0);
  const rgba = context.getImageData(0, 0, bitmap.width, bitmap.height).data;
  const opaque = rgba.every((v, i) => i % 4 !== 3 || v === 255);
  const channels = opaque ? 3 : 4, samples = new Uint8Array(bitmap.width * bitmap.height * channels);
  for (let i = 0; i < bitmap.width * bitmap.height; i++) samples.set(rgba.subarray(4 * i, 4 * i + channels), i * channels);
  return { width: bitmap.width, height: bitmap.height, channels, bits: 8, samples, decoder: BROWSER_DECODER };
}

function show(map8, width, height, channels) {
  const canvas = document.getElementById('map');
  [canvas.width, canvas.height] = [width, height];
  const rgba = new ImageData(width, height);
  for (let i = 0; i < width * height; i++) {
    rgba.data.set(map8.subarray(i * channels, i * channels + 3), 4 * i);
    rgba.data[4 * i + 3] = 255;
  }
  canvas.getContext('2d').putImageData(rgba, 0, 0);
}

async function bake() {
  try {
    const { values, flags } = settings();
    const { width, height } = image;
    let heights;
    try {
      heights = heightFromPixels(image, values.channel);
    } catch (err) {
      throw new Error(`${image.name}: ${err.message}`);
    }
    let alpha = values.alpha;
    if (alpha === 'keep') {
      alpha = alphaSamples(image);
      if (!alpha) throw new Error(say('no_alpha_to_keep', { name: image.name }));
    }
    const started = performance.now();
    const map = normalFromHeight(heights, width, height, { method: values.method, strength: values.strength, nz: values.nz,
                                                           invert: values.invert_height, border: values.border, y: values.y,
                                                           blur: values.blur ?? 0, alpha });
    const bits = Number(values.bits), samples = encodeMap(map, bits), map8 = bits === 8 ? samples : encodeMap(map, 8);
    const png = await pngBytes(samples, width, height, map.channels, bits);
    const ms = performance.now() - started;
    const out = `${image.name.replace(/\.[^.]*$/, '')}_normal.png`;
    if (url) URL.revokeObjectURL(url);
    url = URL.createObjectURL(new Blob([png], { type: 'image/png' }));
    Object.assign(download, { href: url, download: out, hidden: false });
    const layout = map.channels === 4 ? 'RGBA' : 'RGB';
    download.textContent = say('download', { file: out, width, height, layout, bits });
    document.getElementById('command').textContent = ['bumpkit bake normal', image.name, '-o', out, ...flags].join(' ');
    show(map8, width, height, map.channels);
    root.dataset.bumpkitCommand = JSON.stringify(flags);
    root.dataset.bumpkitBake = await new Promise(resolve => {  // the browser's own base64, not a string built here
      const reader = new FileReader();
      reader.onload = () => resolve(reader.result);
      reader.readAsDataURL(new Blob([png], { type: 'image/png' }));
    });
    delete root.dataset.bumpkitError;
    status.className = '';
    status.textContent = say(image.decoder === PAGE_DECODER ? 'baked_by_page' : 'baked_by_browser',
                             { name: image.name, width, height, channels: image.channels, bits: image.bits, ms: ms.toFixed(0) });
    done += 1;
    preview.show(map8, width, height, map.channels, values.y, done);  // drawn on the next animation frame
  } catch (err) {
    done += 1;
    fail(err);
  } finally {
    root.dataset.bumpkitDone = String(done);
  }
}

async function open(file) {
  try {
    image = { ...await readImage(file), name: file.name };
    root.dataset.bumpkitInput = JSON.stringify({ name: file.name, width: image.width, height: image.height,
                                                 channels: image.channels, bits: image.bits, decoder: image.decoder });
  } catch (err) {
    image = null;
    download.hidden = true;
    fail(err);
    root.dataset.bumpkitDone = String(++done);
    return;
  }
  await bake();
}

function fail(err) {
  const line = String(err && err.message || err).split('\n')[0];
  root.dataset.bumpkitError = line;
  status.textContent = line;
  status.className = 'error';
}

document.getElementById('file').addEventListener('change', e => {
  const file = e.target.files[0];
  e.target.value = '';  // so that opening the same file again (after a drop, or edited on disk) opens it
  if (file) serial(() => open(file));
});
document.addEventListener('dragover', e => e.preventDefault());
document.addEventListener('drop', e => {
  e.preventDefault();
  const file = e.dataTransfer.files[0];
  if (file) serial(() => open(file));
});
if (refused) fail(refused);
root.dataset.bumpkitReady = '1';
