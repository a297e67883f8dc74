// A glTF file posed in the vertex stage, as bumpkit render --animate poses it (bumpkit/mesh/
// gltf_vertex_pose.py and deformation.py's build_deformation, ported; their docstrings have
// the formulas): the meshes of the nodes a skin, morph targets or the animation moves are
// read once at rest, each with the arrays that deform it (joints and weights, the targets'
// displacements in slot order; a mesh without a skin is a skin of one joint, its node's
// world matrix), and per time only the joint matrices and morph weights change
// (shaders/common/deformation.glsl). A file the vertex stage cannot pose says why (whyNot).
import { pose } from './gltf_animation.js';
import { jointMatrices, morphWeights } from './gltf_deform.js';
import { sceneLights } from './gltf_lights.js';
import { det3, mul, targetCount } from './gltf_read.js';
import { say } from './words.js';

const MOVES = ['translation', 'rotation', 'scale'];

// nodes with a mesh that a skin, morph targets or the clip moves (it or an ancestor)
function deformedNodes(doc, clip) {
  const nodes = doc.json.nodes || [], parent = new Map();
  nodes.forEach((node, index) => (node.children || []).forEach(child => parent.set(child, index)));
  const moved = new Set((clip ? clip.tracks : []).filter(t => MOVES.includes(t.path)).map(t => t.node));
  const out = new Set();
  nodes.forEach((node, index) => {
    if (node.mesh === undefined) return;
    const chain = new Set();
    for (let at = index; at !== undefined && !chain.has(at); at = parent.get(at)) chain.add(at);
    if (node.skin !== undefined || targetCount(doc.item('meshes', node.mesh, 'a node')) || [...chain].some(n => moved.has(n))) out.add(index);
  });
  return out;
}

const rows = (array, width, pick) => Float32Array.from({ length: pick.length * width }, (_, i) => array[pick[Math.floor(i / width)] * width + i % width]);
// each corner's (e1, e2) of its triangle: p1 - p0 and p2 - p0, repeated per corner
function edgeRows(corners, values) {
  const e1 = new Float32Array(corners.length * 3), e2 = new Float32Array(corners.length * 3);
  for (let t = 0; t < corners.length; t += 3) {
    for (let c = 0; c < 3; c++) {
      const p0 = values[corners[t] * 3 + c];
      for (let k = 0; k < 3; k++) {
        e1[(t + k) * 3 + c] = values[corners[t + 1] * 3 + c] - p0;
        e2[(t + k) * 3 + c] = values[corners[t + 2] * 3 + c] - p0;
      }
    }
  }
  return [e1, e2];
}

// what deforms one drawn primitive: its attributes ([name, array, width]), the properties of
// gltf_programs.DEFORMATION_PROPERTIES it has and its numbers (DEFORMATION_COUNTS)
function deformation(doc, nodeIndex, k) {
  const node = doc.json.nodes[nodeIndex], mesh = doc.json.meshes[node.mesh], primitive = mesh.primitives[k];
  const where = `mesh '${mesh.name || `mesh ${node.mesh}`}' primitive ${k}`, a = primitive.attributes;
  const positions = doc.accessor(a.POSITION).values, count = positions.length / 3;
  const flat = a.NORMAL === undefined;
  const corners = flat ? doc.triangles(primitive, count, where) : null;
  const take = (array, width) => (corners ? rows(array, width, corners) : array);
  const attributes = [], props = [], numbers = { joint_count: 0, influences: 0, targets: 0, slots: 0 };
  if (node.skin !== undefined) {
    const joints = doc.accessor(a.JOINTS_0, false).values, raw = doc.accessor(a.WEIGHTS_0).values;
    const weights = new Float32Array(count * 4);
    for (let v = 0; v < count; v++) {  // as the CPU path: weights that sum to 0 leave the vertex to its first joint
      const w = Array.from(raw.subarray(4 * v, 4 * v + 4)), total = w.reduce((s, x) => s + x, 0);
      weights.set(total > 0 ? w.map(x => x / total) : [1, 0, 0, 0], 4 * v);
    }
    const used = [0, 1, 2, 3].filter(c => weights.some((w, i) => i % 4 === c && w !== 0));
    numbers.joint_count = (doc.item('skins', node.skin, `node ${nodeIndex}`).joints || []).length;
    numbers.influences = used.length ? used[used.length - 1] + 1 : 1;
    attributes.push(['joints0', take(Float32Array.from(joints), 4), 4], ['weights0', take(weights, 4), 4]);
    props.push('skin');
  } else {
    props.push('rigid');
  }
  const targets = primitive.targets || [];
  if (targets.length) {
    const normals = !flat && targets.some(t => t.NORMAL !== undefined);
    const tangents = !flat && a.TANGENT !== undefined && targets.some(t => t.TANGENT !== undefined);
    const semantics = ['POSITION', ...(normals ? ['NORMAL'] : []), ...(tangents ? ['TANGENT'] : [])];
    const slots = [];
    targets.forEach((target, n) => {
      for (const semantic of semantics) {
        let delta = new Float32Array(count * 3);
        if (target[semantic] !== undefined) {
          const read = doc.accessor(target[semantic]);
          if (read.width !== 3 || read.count !== count) throw doc.error(say('morph_target', { where, target: n, semantic, accessor: target[semantic], count }));
          delta = read.values;
        }
        slots.push(take(delta, 3));
        if (flat) slots.push(...edgeRows(corners, delta));
      }
    });
    if (flat) slots.push(...edgeRows(corners, positions));
    slots.forEach((array, slot) => attributes.push([`morph${slot}`, array, 3]));
    Object.assign(numbers, { targets: targets.length, slots: slots.length });
    props.push('morph_targets', ...(normals ? ['morph_normals'] : []), ...(tangents ? ['morph_tangents'] : []), ...(flat ? ['morph_flat'] : []));
  }
  return { attributes, props, numbers, flat };
}

// deformation.fits_the_gpu: why the vertex stage cannot pose it (null: it can)
function fits(d, limits) {
  if (d.numbers.joint_count > limits.joints) return say('pose_joints', { joints: d.numbers.joint_count, limit: limits.joints });
  if (d.numbers.slots > limits.morph_slots) return say('pose_slots', { targets: d.numbers.targets, slots: d.numbers.slots, limit: limits.morph_slots });
  if (d.flat && d.props.includes('skin')) return say('pose_flat');
  return null;
}

// the file's model at rest for the vertex stage ({ model, whyNot, poses(seconds), lights(seconds) }):
// each deformed mesh carries its deformation; poses(seconds) gives each mesh's joint matrices
// (row by row) and morph weights at seconds of the first clip (null: the nodes as stored),
// lights(seconds) the file's lights placed by the same node matrices (VertexStagePoser.lights)
export async function vertexStage(doc, limits) {
  const clip = doc.clips[0] || null, deformed = deformedNodes(doc, clip);
  const model = await doc.model(null, deformed);
  const drawn = doc.drawn.slice();
  let whyNot = null;
  const meshes = model.meshes.map((mesh, i) => {
    const [node] = drawn[i];
    if (!deformed.has(node)) return mesh;
    const d = deformation(doc, ...drawn[i]);
    if (d.attributes.some(([, array, width]) => array.length / width !== mesh.positions.length / 3)) {
      whyNot = whyNot || say('pose_tangents', { name: model.name });  // split for MikkTSpace
      return mesh;
    }
    const reason = fits(d, limits);
    whyNot = whyNot || (reason && `${model.name}: ${reason}`);
    return { ...mesh, deformation: d };
  });
  const worldsAt = seconds => {
    doc.pose = seconds === null || !clip ? new Map() : pose(clip, seconds);
    return new Map(doc.sceneNodes());
  };
  const poses = seconds => {
    const worlds = worldsAt(seconds);
    return drawn.map(([index], i) => {
      if (!meshes[i].deformation) return null;
      const node = doc.json.nodes[index], mesh = doc.json.meshes[node.mesh], count = targetCount(mesh);
      return { joint_matrices: node.skin !== undefined ? jointMatrices(doc, node.skin, worlds, mul) : [worlds.get(index)],
               morph_weights: count ? morphWeights(doc, index, mesh, doc.pose.get(index)?.weights, count) : null };
    });
  };
  const scaled = new Set((clip ? clip.tracks : []).filter(t => t.path === 'scale').map(t => t.node));
  const parent = new Map();
  (doc.json.nodes || []).forEach((node, index) => (node.children || []).forEach(child => parent.set(child, index)));
  drawn.forEach(([index], i) => {  // VertexStagePoser._scaled_volume: the thickness follows an animated scale
    const volume = (model.materials[model.meshes[i].material].extensions?.KHR_materials_volume?.thicknessFactor ?? 0) > 0;
    const chain = [];
    for (let at = index; at !== undefined && !chain.includes(at); at = parent.get(at)) chain.push(at);
    if (volume && doc.json.nodes[index].skin === undefined && chain.some(n => scaled.has(n))) {
      whyNot = whyNot || say('pose_volume_scale', { name: model.name });
    }
  });
  poses(null).forEach((p, i) => {
    if (p && meshes[i].deformation.props.includes('rigid') && det3(p.joint_matrices[0]) < 0) {
      whyNot = whyNot || say('pose_mirrors', { name: model.name });
    }
  });
  return { model: { ...model, meshes }, whyNot, poses, lights: seconds => sceneLights(doc, worldsAt(seconds)) };
}

// a pose as deformation.glsl's uniforms: the joint matrices column by column, the weights
export function poseUniforms(p) {
  const out = { joint_matrices: p.joint_matrices.flatMap(m => [0, 1, 2, 3].flatMap(c => [0, 1, 2, 3].map(r => m[r * 4 + c]))) };
  if (p.morph_weights) out.morph_weights = Array.from(p.morph_weights);
  return out;
}
