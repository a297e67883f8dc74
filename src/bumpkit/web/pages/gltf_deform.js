// Morph targets and skins, at rest or posed by the animation, as bumpkit's importer applies them (bumpkit/mesh/
// gltf_deform.py, ported; its docstring has the formulas): a vertex p + Σ w_i Δp_i with the
// node's weights (else the mesh's, else none), its normal and tangent renormalised; a
// skinned vertex placed by M = Σ w_i J_{j_i}, J = joint world matrix · inverse bind matrix.
import { say } from './words.js';

const unit = v => { const l = Math.max(Math.hypot(...v), 1e-30); return v.map(x => x / l); };

// the weights a node draws its mesh with: the animation's, the node's, the mesh's, else zeros
export function morphWeights(doc, nodeIndex, mesh, animated, count) {
  const node = doc.json.nodes[nodeIndex];
  for (const [source, what] of [[animated, say('the_animation')], [node.weights, say('node_weights', { node: nodeIndex })],
                                  [mesh.weights, say('mesh_weights', { mesh: node.mesh })]]) {
    if (source === undefined) continue;
    if (source.length !== count || !source.every(Number.isFinite)) throw doc.error(say('morph_weights', { what, count: source.length, targets: count }));
    return source;
  }
  return new Array(count).fill(0);
}

export function morphed(doc, primitive, where, weights, attributes) {
  const targets = primitive.targets || [];
  if (!targets.length || !weights || weights.every(w => w === 0)) return attributes;
  const out = {};
  for (const [name, array] of Object.entries(attributes)) out[name] = array && Float64Array.from(array);
  targets.forEach((target, k) => {
    if (weights[k] === 0) return;
    for (const [semantic, name, width] of [['POSITION', 'positions', 3], ['NORMAL', 'normals', 3], ['TANGENT', 'tangents', 4]]) {
      if (target[semantic] === undefined || !out[name]) continue;
      const delta = doc.accessor(target[semantic]);
      if (delta.width !== 3 || delta.count !== out[name].length / width) {
        throw doc.error(say('morph_target', { where, target: k, semantic, accessor: target[semantic], count: delta.count }));
      }
      for (let i = 0; i < delta.count; i++) for (let c = 0; c < 3; c++) out[name][i * width + c] += weights[k] * delta.values[i * 3 + c];
    }
  });
  for (const [name, width] of [['normals', 3], ['tangents', 4]]) {
    if (!out[name]) continue;
    for (let i = 0; i < out[name].length / width; i++) out[name].set(unit(Array.from(out[name].subarray(i * width, i * width + 3))), i * width);
  }
  for (const name of ['positions', 'normals', 'tangents']) if (out[name]) out[name] = Float32Array.from(out[name]);
  return out;
}

// (J, 16) joint matrices, row by row: each joint's world matrix times its inverse bind matrix
export function jointMatrices(doc, skinIndex, worlds, mul) {
  const skin = doc.item('skins', skinIndex, `skin ${skinIndex}`);
  const joints = skin.joints || [];
  if (!joints.length) throw doc.error(say('skin_no_joints', { skin: skinIndex }));
  const binds = skin.inverseBindMatrices !== undefined ? doc.accessor(skin.inverseBindMatrices) : null;
  if (binds && binds.count !== joints.length) throw doc.error(say('skin_binds', { skin: skinIndex, count: binds.count, joints: joints.length }));
  return joints.map((node, j) => {
    if (!worlds.has(node)) throw doc.error(say('skin_joint', { skin: skinIndex, node }));
    const bind = binds ? [0, 1, 2, 3].flatMap(r => [0, 1, 2, 3].map(c => binds.values[j * 16 + c * 4 + r])) : [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1];
    return mul(worlds.get(node), bind);
  });
}

export function skinned(doc, primitive, where, joints, attributes) {
  const a = primitive.attributes;
  if (a.JOINTS_0 === undefined || a.WEIGHTS_0 === undefined) throw doc.error(say('skin_no_attributes', { where }));
  const which = doc.accessor(a.JOINTS_0, false), weights = doc.accessor(a.WEIGHTS_0);
  const count = attributes.positions.length / 3;
  if (which.width !== 4 || weights.width !== 4 || which.count !== count || weights.count !== count) throw doc.error(say('skin_attribute_width', { where }));
  const out = { ...attributes, positions: new Float32Array(count * 3) };
  if (attributes.normals) out.normals = new Float32Array(count * 3);
  if (attributes.tangents) out.tangents = Float32Array.from(attributes.tangents);
  for (let v = 0; v < count; v++) {
    let w = Array.from(weights.values.subarray(4 * v, 4 * v + 4)), total = w.reduce((s, x) => s + x, 0);
    w = total > 0 ? w.map(x => x / total) : [1, 0, 0, 0];
    const m = new Array(16).fill(0);
    for (let i = 0; i < 4; i++) {
      const j = which.values[4 * v + i];
      if (j >= joints.length) throw doc.error(say('skin_joint_range', { where, joint: j, count: joints.length }));
      for (let k = 0; k < 16; k++) m[k] += w[i] * joints[j][k];
    }
    const apply = (x, t) => [0, 1, 2].map(r => m[r * 4] * x[0] + m[r * 4 + 1] * x[1] + m[r * 4 + 2] * x[2] + (t ? m[r * 4 + 3] : 0));
    out.positions.set(apply(Array.from(attributes.positions.subarray(3 * v, 3 * v + 3)), true), 3 * v);
    if (out.normals) {  // cof(M3) = det(M3) M3^-T: the columns' cross products
      const col = k => [m[k], m[4 + k], m[8 + k]];
      const cross = (p, q) => [p[1] * q[2] - p[2] * q[1], p[2] * q[0] - p[0] * q[2], p[0] * q[1] - p[1] * q[0]];
      const [c0, c1, c2] = [col(0), col(1), col(2)], cof = [cross(c1, c2), cross(c2, c0), cross(c0, c1)];  // its columns
      const det = c0[0] * cof[0][0] + c0[1] * cof[0][1] + c0[2] * cof[0][2], sign = Math.sign(det);
      const n = Array.from(attributes.normals.subarray(3 * v, 3 * v + 3));
      out.normals.set(unit([0, 1, 2].map(r => sign * (cof[0][r] * n[0] + cof[1][r] * n[1] + cof[2][r] * n[2]))), 3 * v);
    }
    if (out.tangents) out.tangents.set(unit(apply(Array.from(attributes.tangents.subarray(4 * v, 4 * v + 3)), false)), 4 * v);
  }
  return out;
}
