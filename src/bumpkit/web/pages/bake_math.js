// bumpkit bake normal in the page: the same float32 operations, in the same order, as
// bumpkit.maps (sources.height_from_pixels, filters.gaussian_blur, gradients._reference,
// normal_from_height's alpha, unorm.encode_map), each rounded to float32 with Math.fround.
// A float32 sum, product, quotient or square root computed in double and rounded once is
// the float32 result itself, so the page's map equals the command's, bit for bit but for
// the blur's exp() (the weights may differ in the last double bit, rarely a float32 one).
import { say } from './words.js';

const f = Math.fround;
const KERNELS = {  // bumpkit.maps.kernels: derivative (d1, d2), smoothing (s0, s1, s2)
  central: [[1, 0], [1, 0, 0]], sobel: [[1, 0], [2, 1, 0]], scharr: [[1, 0], [10, 3, 0]], sobel5: [[2, 1], [6, 4, 1]],
};
const LUMA = [0.2126, 0.7152, 0.0722];  // maps.color_space.REC709_LUMA
const SCALE_510 = 510;  // maps.conventions.GGSAMPLE09_SCALE: strength * nz
const DEFAULT_NZ = 10;

// image: {width, height, channels (1..4: L, LA, RGB, RGBA), bits, samples}; the height
// samples as maps.sources.height_from_pixels picks them: {values: Float32Array, scale}
// (integer samples with scale 255 or 65535, or Rec. 709 luma in [0, 1] with scale 1)
export function heightFromPixels(image, channel) {
  const { width, height, channels: c, samples } = image;
  const n = width * height, top = image.bits === 16 ? 65535 : 255;
  const pick = k => { const out = new Float32Array(n); for (let i = 0; i < n; i++) out[i] = samples[i * c + k]; return out; };
  if (channel === 'a') {
    if (c !== 2 && c !== 4) throw new Error(say('no_alpha_channel', { channels: c }));
    return { values: pick(c - 1), scale: top };
  }
  if (c <= 2) return { values: pick(0), scale: top };
  if (channel !== 'luminance') return { values: pick('rgb'.indexOf(channel)), scale: top };
  let grey = true;
  for (let i = 0; i < n && grey; i++) grey = samples[i * c] === samples[i * c + 1] && samples[i * c + 1] === samples[i * c + 2];
  if (grey) return { values: pick(0), scale: top };
  const out = new Float32Array(n);  // float64 luma, divided, clipped, then float32 (as numpy does)
  for (let i = 0; i < n; i++) {
    const y = (LUMA[0] * samples[i * c] + LUMA[1] * samples[i * c + 1] + LUMA[2] * samples[i * c + 2]) / top;
    out[i] = Math.min(1, Math.max(0, y));
  }
  return { values: out, scale: 1 };
}

export function alphaSamples(image) {
  const { width, height, channels: c, samples } = image;
  if (c !== 2 && c !== 4) return null;
  const out = new Float32Array(width * height);
  for (let i = 0; i < out.length; i++) out[i] = samples[i * c + c - 1];
  return { values: out, scale: image.bits === 16 ? 65535 : 255 };
}

// numpy's pairwise summation of float64 (what w.sum() computes), so the weights are its own
function pairwiseSum(a, start, n) {
  if (n < 8) { let s = 0; for (let i = 0; i < n; i++) s += a[start + i]; return s; }  // numpy starts from -0.0; same sum
  if (n <= 128) {
    const r = a.slice(start, start + 8);
    let i = 8;
    for (; i < n - (n % 8); i += 8) for (let j = 0; j < 8; j++) r[j] += a[start + i + j];
    let s = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]));
    for (; i < n; i++) s += a[start + i];
    return s;
  }
  let half = Math.floor(n / 2);
  half -= half % 8;
  return pairwiseSum(a, start, half) + pairwiseSum(a, start + half, n - half);
}

// maps.filters.gaussian_weights: exp(-k^2 / 2 sigma^2), |k| <= max(1, ceil(3 sigma)), normalised, float32
export function gaussianWeights(sigma) {
  const radius = Math.max(1, Math.ceil(3 * sigma));
  const w = new Float64Array(2 * radius + 1);
  for (let i = 0; i < w.length; i++) { const k = i - radius; w[i] = Math.exp(-(k * k) / (2 * sigma * sigma)); }
  const sum = pairwiseSum(w, 0, w.length);
  return Float32Array.from(w, v => v / sum);
}

const index = (i, n, wrap) => (wrap ? ((i % n) + n) % n : Math.min(n - 1, Math.max(0, i)));

// maps.filters.gaussian_blur: along the rows, then the columns; each tap added in float32
function blur(values, width, height, sigma, wrap) {
  const weights = gaussianWeights(sigma), radius = (weights.length - 1) / 2;
  let src = values;
  for (const axis of [1, 0]) {
    const out = new Float32Array(src.length);
    for (let t = 0; t < weights.length; t++) {
      const wt = weights[t], k = t - radius;
      for (let r = 0; r < height; r++) {
        for (let x = 0; x < width; x++) {
          const from = axis === 1 ? r * width + index(x + k, width, wrap) : index(r + k, height, wrap) * width + x;
          out[r * width + x] = f(out[r * width + x] + f(src[from] * wt));
        }
      }
    }
    src = out;
  }
  return src;
}

// gradients.gradient_sums_reference: the kernel's unnormalised sums (Σx right, Σy down)
function gradientSums(p, width, height, method, wrap) {
  const [[d1, d2], [s0, s1, s2]] = KERNELS[method];
  const n = width * height, gx = new Float32Array(n), gy = new Float32Array(n);
  const at = (a, r, x) => a[index(r, height, wrap) * width + index(x, width, wrap)];
  if (method === 'central') {
    for (let r = 0; r < height; r++) for (let x = 0; x < width; x++) {
      gx[r * width + x] = f(at(p, r, x + 1) - at(p, r, x - 1));
      gy[r * width + x] = f(at(p, r + 1, x) - at(p, r - 1, x));
    }
    return [gx, gy];
  }
  const two = d2 !== 0 || s2 !== 0;
  const dx = new Float32Array(n), sx = new Float32Array(n);
  for (let r = 0; r < height; r++) for (let x = 0; x < width; x++) {
    let d = f(d1 * f(at(p, r, x + 1) - at(p, r, x - 1)));
    let s = f(f(s0 * at(p, r, x)) + f(s1 * f(at(p, r, x + 1) + at(p, r, x - 1))));
    if (two) {
      d = f(d + f(d2 * f(at(p, r, x + 2) - at(p, r, x - 2))));
      s = f(s + f(s2 * f(at(p, r, x + 2) + at(p, r, x - 2))));
    }
    dx[r * width + x] = d;
    sx[r * width + x] = s;
  }
  for (let r = 0; r < height; r++) for (let x = 0; x < width; x++) {
    let g = f(f(s0 * at(dx, r, x)) + f(s1 * f(at(dx, r + 1, x) + at(dx, r - 1, x))));
    let h = f(d1 * f(at(sx, r + 1, x) - at(sx, r - 1, x)));
    if (two) {
      g = f(g + f(s2 * f(at(dx, r + 2, x) + at(dx, r - 2, x))));
      h = f(h + f(d2 * f(at(sx, r + 2, x) - at(sx, r - 2, x))));
    }
    gx[r * width + x] = g;
    gy[r * width + x] = h;
  }
  return [gx, gy];
}

// maps.conventions.slope_nz: the one float32 nz, whichever spelling gave it
export function slopeNz(strength, nz) {
  if (strength != null && nz != null) throw new Error(say('strength_or_nz'));
  if (strength != null) return f(SCALE_510 / strength);
  return f(nz ?? DEFAULT_NZ);
}

// maps.normal_from_height: (H*W*channels) float32, the signed unit normal (+ alpha);
// options: {method, strength, nz, invert, border, y, blur, alpha: 'height' | 'none' | {values, scale}}
export function normalFromHeight(heights, width, height, options) {
  const wrap = options.border === 'wrap';
  const [[d1, d2], [s0, s1, s2]] = KERNELS[options.method];
  let samples = heights.values, scale = heights.scale;
  if (options.blur > 0) {
    const unit = scale === 1 ? samples : Float32Array.from(samples, v => f(v / scale));
    samples = blur(unit, width, height, options.blur, wrap);
    scale = 1;
  }
  const nz32 = slopeNz(options.strength, options.nz);
  const norm = 2 * (d1 + 2 * d2) * (s0 + 2 * s1 + 2 * s2);  // kernels.GradientKernel.norm
  const sign = options.invert ? 1 : -1, flip = options.y === 'up' ? -1 : 1;
  const z = f(nz32 * (norm * scale / SCALE_510)), z2 = f(z * z);
  const [gx, gy] = gradientSums(samples, width, height, options.method, wrap);
  let alpha = null, rule = [0, 1, 1];
  if (options.alpha === 'height') {
    alpha = heights.values;
    rule = options.invert ? [heights.scale, -1, heights.scale] : [0, 1, heights.scale];
  } else if (options.alpha !== 'none') {
    alpha = options.alpha.values;
    rule = [0, 1, options.alpha.scale];
  }
  const channels = alpha ? 4 : 3, out = new Float32Array(width * height * channels);
  const [offset, alphaSign, divisor] = rule.map(f);
  for (let i = 0; i < width * height; i++) {
    const x = f(f(sign * gx[i]) + 0), y = f(flip * f(f(sign * gy[i]) + 0));
    const length = f(Math.sqrt(f(f(f(x * x) + f(y * y)) + z2)));
    out[i * channels] = f(x / length);
    out[i * channels + 1] = f(y / length);
    out[i * channels + 2] = f(z / length);
    if (alpha) out[i * channels + 3] = f(f(offset + f(alphaSign * alpha[i])) / divisor);
  }
  return { values: out, channels };
}

// round half to even, as np.rint
function rint(v) {
  const r = Math.round(v);
  return (r - v === 0.5 && r % 2 !== 0) ? r - 1 : r;
}

// maps.unorm.encode_map with 3 signed channels: c = rint((0.5 v + 0.5) T), alpha rint(v T), clipped
export function encodeMap(map, bits) {
  const top = bits === 16 ? 65535 : 255, out = bits === 16 ? new Uint16Array(map.values.length) : new Uint8Array(map.values.length);
  for (let i = 0; i < out.length; i++) {
    const v = map.values[i], signed = i % map.channels < 3;
    const biased = signed ? f(f(v * 0.5) + 0.5) : v;
    out[i] = Math.min(top, Math.max(0, rint(f(biased * top))));
  }
  return out;
}
