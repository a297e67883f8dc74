// A glTF file's animations sampled at a time, as bumpkit samples them (bumpkit/mesh/
// gltf_animation.py, ported; its docstring has the formulas): each channel moves one
// node's translation, rotation, scale or morph weights by key times t_0 < ... < t_{K-1};
// before t_0 the first value holds, after t_{K-1} the last; between two keys, with
// Δ = t_{k+1} - t_k and u = (t - t_k) / Δ: STEP v_k; LINEAR (1 - u) v_k + u v_{k+1}, a
// rotation by slerp on the shorter arc; CUBICSPLINE the Hermite form of (in-tangent a,
// value v, out-tangent b) keys, a rotation normalised after.
import { say } from './words.js';

export const PATH_WIDTHS = { translation: 3, rotation: 4, scale: 3, weights: null };
export const INTERPOLATIONS = ['LINEAR', 'STEP', 'CUBICSPLINE'];

const unit = v => {
  const norm = Math.hypot(...v);
  return norm > 0 ? v.map(x => x / norm) : v;
};

// spherical linear interpolation of unit quaternions (x, y, z, w), the shorter arc
export function slerp(a, b, u) {
  const q0 = unit(Array.from(a));
  let q1 = unit(Array.from(b));
  let dot = q0.reduce((s, x, i) => s + x * q1[i], 0);
  if (dot < 0) { q1 = q1.map(x => -x); dot = -dot; }
  if (dot > 0.9995) return unit(q0.map((x, i) => (1 - u) * x + u * q1[i]));  // nearly the same: the chord is the arc
  const angle = Math.acos(dot), s = Math.sin(angle);
  return q0.map((x, i) => (Math.sin((1 - u) * angle) * x + Math.sin(u * angle) * q1[i]) / s);
}

// a track's value at time t: { path, times: [K], values: K keys, each [n] (CUBICSPLINE: [a, v, b]), interpolation }
export function sample(track, t) {
  const { times, values, interpolation, path } = track;
  const cubic = interpolation === 'CUBICSPLINE';
  const key = k => (cubic ? values[k][1] : values[k]).slice();
  if (t <= times[0] || times.length === 1) return key(0);
  if (t >= times[times.length - 1]) return key(times.length - 1);
  let k = 0;  // the last key at or before t (numpy's searchsorted, side right, less one)
  while (k + 1 < times.length && times[k + 1] <= t) k++;
  const delta = times[k + 1] - times[k], u = (t - times[k]) / delta;
  if (interpolation === 'STEP') return key(k);
  if (cubic) {
    const [, v0, b0] = values[k], [a1, v1] = values[k + 1];
    const value = v0.map((_, i) => (2 * u ** 3 - 3 * u ** 2 + 1) * v0[i] + (u ** 3 - 2 * u ** 2 + u) * delta * b0[i]
                                   + (-2 * u ** 3 + 3 * u ** 2) * v1[i] + (u ** 3 - u ** 2) * delta * a1[i]);
    return path === 'rotation' ? unit(value) : value;
  }
  if (path === 'rotation') return slerp(values[k], values[k + 1], u);
  return values[k].map((x, i) => (1 - u) * x + u * values[k + 1][i]);
}

// node -> { path: value } at time t of a clip ({ name, tracks, duration })
export function pose(clip, t) {
  const out = new Map();
  for (const track of clip.tracks) {
    if (!out.has(track.node)) out.set(track.node, {});
    out.get(track.node)[track.path] = sample(track, t);
  }
  return out;
}

// the file's animations, each checked as read_clips checks them (one line naming the animation)
export function readClips(doc) {
  return (doc.json.animations || []).map((animation, a) => {
    const name = animation.name || `animation ${a}`;
    const where = animation.name ? `animation ${a} (${name})` : `animation ${a}`;
    const tracks = [];
    (animation.channels || []).forEach((channel, c) => {
      const target = channel.target;
      if (!target || target.node === undefined) return;  // a channel for an extension: nothing to move
      doc.item('nodes', target.node, `${where} channel ${c}`);
      if (!(target.path in PATH_WIDTHS)) {
        throw doc.error(say('anim_path', { where, channel: c, path: JSON.stringify(target.path), paths: Object.keys(PATH_WIDTHS).join(', ') }));
      }
      const samplers = animation.samplers || [];
      if (!Number.isInteger(channel.sampler) || channel.sampler < 0 || channel.sampler >= samplers.length) {
        throw doc.error(say('anim_sampler', { where, channel: c, sampler: channel.sampler, count: samplers.length }));
      }
      tracks.push(track(doc, samplers[channel.sampler], target, `${where} channel ${c}`));
    });
    const duration = Math.max(0, ...tracks.map(t => t.times[t.times.length - 1]));
    return { name, tracks, duration };
  });
}

function track(doc, sampler, target, where) {
  const interpolation = sampler.interpolation || 'LINEAR';
  if (!INTERPOLATIONS.includes(interpolation)) throw doc.error(say('anim_interpolation', { where, interpolation: JSON.stringify(interpolation), choices: INTERPOLATIONS.join(', ') }));
  const times = Array.from(doc.accessor(sampler.input).values);
  if (!times.length || !times.every(Number.isFinite) || times.some((t, i) => i > 0 && t <= times[i - 1])) {
    throw doc.error(say('anim_times', { where, accessor: sampler.input }));
  }
  const values = Array.from(doc.accessor(sampler.output).values);
  const perKey = interpolation === 'CUBICSPLINE' ? 3 : 1;
  let width = PATH_WIDTHS[target.path];
  if (width === null) {  // weights: the output holds every target's weight per key
    if (values.length % (times.length * perKey)) throw doc.error(say('anim_weights', { where, count: values.length, keys: times.length }));
    width = values.length / (times.length * perKey);
  }
  if (values.length !== times.length * perKey * width) {
    throw doc.error(say('anim_values', { where, count: values.length, keys: times.length, path: target.path, each: perKey * width }));
  }
  const row = i => values.slice(i * width, (i + 1) * width);
  const keys = times.map((_, k) => (perKey === 3 ? [0, 1, 2].map(j => row(3 * k + j)) : row(k)));
  return { node: target.node, path: target.path, times, values: keys, interpolation };
}
