// KHR_lights_punctual as bumpkit reads and shines it (bumpkit/mesh/gltf_lights.py and
// render/punctual_lights.py, ported; their docstrings have the units and the formulas):
// each light at its node's world position, shining down the node's -Z (on a node scaled to
// 0 along it, down -Z turned by the node chain's rotations), checked as the
// importer checks it; and the lights as common/punctual_lights.glsl's uniform arrays in eye
// space (positions by the view matrix, directions by its rotation).
import { say } from './words.js';

const EXTENSION = 'KHR_lights_punctual';
const TYPES = ['directional', 'point', 'spot'];
const g = v => String(v);  // Python's {:g} for the numbers these messages show

function numbers(doc, where, name, value, count) {
  const list = Array.isArray(value) ? value : null;
  if (!list || !list.every(v => typeof v === 'number')) throw doc.error(say('light_numbers', { where, name, count }));
  if (list.length !== count || !list.every(v => Number.isFinite(v) && v >= 0)) throw doc.error(say('light_finite', { where, name, count }));
  return list;
}

function light(doc, data, number, world, index) {
  const where = `${EXTENSION} light ${number}`;
  if (!data || typeof data !== 'object' || Array.isArray(data)) throw doc.error(say('light_object', { where }));
  const kind = data.type;
  if (!TYPES.includes(kind)) throw doc.error(say('light_type', { where, type: kind === undefined ? 'None' : `'${kind}'`, types: TYPES.join(', ') }));
  const colour = numbers(doc, where, 'color', data.color ?? [1, 1, 1], 3);
  const [intensity] = numbers(doc, where, 'intensity', [data.intensity ?? 1], 1);
  let range = data.range ?? null;
  if (range !== null) {
    [range] = numbers(doc, where, 'range', [range], 1);
    if (range <= 0) throw doc.error(say('light_range', { where }));
  }
  let [inner, outer] = [0, Math.PI / 4];
  if (kind === 'spot') {
    const spot = data.spot || {};
    [inner, outer] = numbers(doc, where, say('spot_angles'), [spot.innerConeAngle ?? 0, spot.outerConeAngle ?? Math.PI / 4], 2);
    if (!(inner < outer && outer <= Math.PI / 2)) {
      throw doc.error(say('light_spot', { where, inner: g(inner), outer: g(outer) }));
    }
  }
  const axis = [-world[2], -world[6], -world[10]], length = Math.hypot(...axis);  // the node's -Z
  let direction = length > 1e-12 ? axis.map(v => v / length) : [0, 0, -1];
  if (kind !== 'point' && !(length > 1e-12)) {  // flattened by a scale of 0: the chain's rotations of -Z
    const turned = worldOrientation(doc, index);
    if (!turned) throw doc.error(say('light_singular', { where }));
    direction = [-turned[2], -turned[5], -turned[8]];
  }
  return { name: typeof data.name === 'string' ? data.name : `light ${number}`, kind, position: [world[3], world[7], world[11]],
           direction, radiance: colour.map(c => c * intensity), range,
           cone: kind === 'spot' ? [Math.cos(outer), Math.cos(inner)] : [-2, -1] };
}

// 3x3 matrices row by row: a · b, and a's inverse transposed (its cofactors over det a)
const mul3 = (a, b) => [0, 1, 2].flatMap(r => [0, 1, 2].map(c => a[r * 3] * b[c] + a[r * 3 + 1] * b[3 + c] + a[r * 3 + 2] * b[6 + c]));
const det3x3 = m => m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6]) + m[2] * (m[3] * m[7] - m[4] * m[6]);
function inverseTransposed(m) {
  const d = det3x3(m);
  return [m[4] * m[8] - m[5] * m[7], m[5] * m[6] - m[3] * m[8], m[3] * m[7] - m[4] * m[6],
          m[2] * m[7] - m[1] * m[8], m[0] * m[8] - m[2] * m[6], m[1] * m[6] - m[0] * m[7],
          m[1] * m[5] - m[2] * m[4], m[2] * m[3] - m[0] * m[5], m[0] * m[4] - m[1] * m[3]].map(v => v / d);
}

// node index's world orientation, its scales' sizes left out (gltf_nodes.world_orientation):
// the product, root first, of each node's R · sign(S) (posed by doc.pose), a matrix node's
// orthogonal polar factor (Newton's X <- (X + X^-T) / 2, which converges to SVD's U V^T);
// null where a matrix node is itself flattened
function worldOrientation(doc, index) {
  const nodes = doc.json.nodes, parent = new Map(), seen = new Set();
  nodes.forEach((node, i) => (node.children || []).forEach(child => parent.set(child, i)));
  let out = [1, 0, 0, 0, 1, 0, 0, 0, 1];
  for (let at = index; at !== undefined && !seen.has(at); at = parent.get(at)) {
    seen.add(at);
    const node = nodes[at], posed = Object.fromEntries(Object.entries(doc.pose?.get(at) || {}).filter(([p]) => p !== 'weights'));
    let own = [1, 0, 0, 0, 1, 0, 0, 0, 1];
    if (node.matrix && !Object.keys(posed).length) {
      own = [0, 1, 2].flatMap(r => [0, 1, 2].map(c => node.matrix[c * 4 + r]));
      if (!(Math.abs(det3x3(own)) >= 1e-12)) return null;
      for (let k = 0; k < 40; k++) { const t = inverseTransposed(own); own = own.map((v, i) => (v + t[i]) / 2); }
    } else {
      const rotation = posed.rotation ?? node.rotation, scale = posed.scale ?? node.scale;
      if (rotation) {
        const n = Math.hypot(...rotation) || 1, [x, y, z, w] = rotation.map(v => v / n);
        own = [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w),
               2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
               2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)];
      }
      if (scale) own = own.map((v, i) => (scale[i % 3] < 0 ? -v : v));  // column c times sign(s_c)
    }
    out = mul3(own, out);
  }
  return out;
}

// the lights the scene's nodes hold (nodes: [index, world matrix row by row], depth first)
export function sceneLights(doc, nodes) {
  const lights = doc.json.extensions?.[EXTENSION]?.lights ?? [];
  if (!Array.isArray(lights)) throw doc.error(say('lights_list', { extension: EXTENSION }));
  const out = [];
  for (const [index, world] of nodes) {
    const ref = doc.json.nodes[index].extensions?.[EXTENSION];
    if (ref === undefined) continue;
    const number = ref && typeof ref === 'object' ? ref.light : undefined;
    if (!Number.isInteger(number) || number < 0 || number >= lights.length) {
      throw doc.error(say('light_missing', { node: index, extension: EXTENSION, light: number ?? 'None', count: lights.length }));
    }
    out.push(light(doc, lights[number], number, world, index));
  }
  return out;
}

// the lights seen through view (world -> eye, row by row) as the shader's arrays
export function punctualUniforms(lights, view) {
  if (!lights.length) return {};
  const rotate = v => [0, 1, 2].map(r => view[r * 4] * v[0] + view[r * 4 + 1] * v[1] + view[r * 4 + 2] * v[2]);
  const out = { punctual_vector: [], punctual_axis: [], punctual_radiance: [], punctual_cone: [], punctual_inverse_range: [] };
  for (const l of lights) {
    const axis = rotate(l.direction);
    out.punctual_vector.push(...(l.kind === 'directional' ? [...axis.map(v => -v), 0]
      : [...rotate(l.position).map((v, r) => v + view[r * 4 + 3]), 1]));
    out.punctual_axis.push(...axis);
    out.punctual_radiance.push(...l.radiance);
    out.punctual_cone.push(...l.cone);
    out.punctual_inverse_range.push(l.range === null || l.kind === 'directional' ? 0 : 1 / l.range);
  }
  return out;
}
