// MikkTSpace tangents for a primitive that has a normal map and no TANGENT, as bumpkit's
// importer makes them (bumpkit/mesh/tangents.py and topology.py, ported one triangle at a
// time instead of vectorised; the module docstring there has the steps and the formulas):
// corners welded by exact position, normal and uv; per triangle dP/ds and its orientation
// (fed v = 1 - t); groups of same-orientation triangles joined across edges at each
// welded vertex; each group's tangent the angle-weighted sum of its members' projected
// dP/ds; degenerate corners copy the first good corner's frame; empty ones a fallback;
// vertices split where their corners' tangents differ.
const FLT_MIN = 1.1754943508222875e-38;
// float32 arithmetic, in numpy's order (the reference's precision: at a sphere's pole the
// edges are 1e-7 long and the angles between them depend on every rounding)
const f = Math.fround;
const dot = (a, b) => f(f(f(a[0] * b[0]) + f(a[1] * b[1])) + f(a[2] * b[2]));
const sub = (a, b) => [f(a[0] - b[0]), f(a[1] - b[1]), f(a[2] - b[2])];
const normalizeSafe = v => {
  const length = f(Math.sqrt(dot(v, v)));
  if (!(length > FLT_MIN)) return v;
  const inverse = f(1 / length);
  return v.map(x => f(x * inverse));
};

// a unit tangent orthogonal to n: x made orthogonal to n, or the axis least aligned with n
function fallback(normal) {
  const n = normalizeSafe(normal);
  let t = [f(1 - f(n[0] * n[0])), f(0 - f(n[1] * n[0])), f(0 - f(n[2] * n[0]))];
  if (dot(t, t) < 0.01) {
    const least = [0, 1, 2].reduce((best, k) => (Math.abs(n[k]) < Math.abs(n[best]) ? k : best), 0);
    const other = [0, 0, 0];
    other[least] = 1;
    t = sub(other, n.map(x => f(x * n[least])));
  }
  return normalizeSafe(t);
}

// union-find; find gives one representative per component
function unions(count) {
  const parent = Int32Array.from({ length: count }, (_, i) => i);
  const find = i => { while (parent[i] !== i) { parent[i] = parent[parent[i]]; i = parent[i]; } return i; };
  return { find, join: (a, b) => { const x = find(a), y = find(b); if (x !== y) parent[Math.max(x, y)] = Math.min(x, y); } };
}

export function generateTangents(mesh) {
  const { positions, uvs, indices } = mesh;
  const m = indices.length / 3, corners = 3 * m;
  const P = i => [positions[3 * i], positions[3 * i + 1], positions[3 * i + 2]];
  const N = i => normalizeSafe([mesh.normals[3 * i], mesh.normals[3 * i + 1], mesh.normals[3 * i + 2]]);
  const good = new Uint8Array(m), contributes = new Uint8Array(m), anyGroup = new Uint8Array(m), preserving = new Uint8Array(m);
  const faceOs = new Float64Array(3 * m);
  for (let tri = 0; tri < m; tri++) {
    const [a, b, c] = [0, 1, 2].map(k => indices[3 * tri + k]);
    const [p0, p1, p2] = [P(a), P(b), P(c)];
    const same = (x, y) => x[0] === y[0] && x[1] === y[1] && x[2] === y[2];
    good[tri] = !(same(p0, p1) || same(p0, p2) || same(p1, p2));
    const d1 = sub(p1, p0), d2 = sub(p2, p0);
    const ds1 = f(uvs[2 * b] - uvs[2 * a]), dt1 = f(uvs[2 * b + 1] - uvs[2 * a + 1]);
    const ds2 = f(uvs[2 * c] - uvs[2 * a]), dt2 = f(uvs[2 * c + 1] - uvs[2 * a + 1]);
    const area = -f(f(ds1 * dt2) - f(dt1 * ds2));
    const os = [0, 1, 2].map(k => f(f(dt1 * d2[k]) - f(dt2 * d1[k]))), ot = [0, 1, 2].map(k => f(f(ds1 * d2[k]) - f(ds2 * d1[k])));
    preserving[tri] = area > 0;
    const hasArea = Math.abs(area) > FLT_MIN, lenOs = f(Math.sqrt(dot(os, os))), lenOt = f(Math.sqrt(dot(ot, ot)));
    const scale = hasArea && lenOs > FLT_MIN ? f((area > 0 ? 1 : -1) / lenOs) : 0;
    const absArea = hasArea ? Math.abs(area) : 1;
    const usable = hasArea && f(lenOs / absArea) > FLT_MIN && f(lenOt / absArea) > FLT_MIN;
    for (let k = 0; k < 3; k++) faceOs[3 * tri + k] = f(os[k] * scale);
    contributes[tri] = good[tri] && usable;
    anyGroup[tri] = good[tri] && !usable;
  }
  // each corner's contribution: the face's dP/ds made orthogonal to n, times the corner's projected angle
  const weighted = new Float64Array(3 * corners);
  for (let tri = 0; tri < m; tri++) {
    if (!contributes[tri]) continue;
    const face = [faceOs[3 * tri], faceOs[3 * tri + 1], faceOs[3 * tri + 2]];
    const p = [0, 1, 2].map(k => P(indices[3 * tri + k]));
    for (let c = 0; c < 3; c++) {
      const n = N(indices[3 * tri + c]);
      const edge = sub(p[(c + 1) % 3], p[c]), back = sub(p[c], p[(c + 2) % 3]);
      const ne = dot(n, edge), nb = dot(n, back);
      const length2 = f(f(dot(edge, edge) - f(ne * ne)) * f(dot(back, back) - f(nb * nb)));
      const cosine = length2 > FLT_MIN ? f(f(f(nb * ne) - dot(back, edge)) / f(Math.sqrt(Math.max(length2, 0)))) : 0;
      const angle = f(Math.acos(Math.min(1, Math.max(-1, cosine))));
      const along = dot(n, face), projected2 = f(dot(face, face) - f(along * along));
      const scale = projected2 > FLT_MIN ? f(angle / f(Math.sqrt(Math.max(projected2, 0)))) : 0;
      for (let k = 0; k < 3; k++) weighted[3 * (3 * tri + c) + k] = f(f(face[k] * scale) - f(n[k] * f(scale * along)));
    }
  }
  // weld: equal position, normal and uv (-0 equals 0)
  const welded = new Map(), wid = new Int32Array(positions.length / 3);
  for (let i = 0; i < wid.length; i++) {
    const key = [...P(i), mesh.normals[3 * i], mesh.normals[3 * i + 1], mesh.normals[3 * i + 2], uvs[2 * i], uvs[2 * i + 1]].map(v => v + 0).join();
    if (!welded.has(key)) welded.set(key, welded.size);
    wid[i] = welded.get(key);
  }
  const wtri = Int32Array.from(indices, i => wid[i]);
  // the neighbour across each edge of the good triangles: the k-th of one direction with the k-th of the other
  const partner = new Int32Array(corners).fill(-1), runs = new Map();
  for (let e = 0; e < corners; e++) {
    if (!good[Math.floor(e / 3)]) continue;
    const start = wtri[e], end = wtri[e % 3 === 2 ? e - 2 : e + 1];
    const key = `${Math.min(start, end)},${Math.max(start, end)}`;
    if (!runs.has(key)) runs.set(key, [[], []]);
    runs.get(key)[start > end ? 1 : 0].push(e);
  }
  for (const [forward, backward] of runs.values()) {
    for (let k = 0; k < Math.min(forward.length, backward.length); k++) [partner[forward[k]], partner[backward[k]]] = [backward[k], forward[k]];
  }
  // "group with any" patches take the orientation of the lowest-numbered good triangle bordering them
  const orientation = Uint8Array.from(preserving);
  const patches = unions(m), best = new Map();
  for (let e = 0; e < corners; e++) {
    const tri = Math.floor(e / 3), g = Math.floor(partner[e] / 3);
    if (partner[e] >= 0 && anyGroup[tri] && anyGroup[g]) patches.join(tri, g);
  }
  for (let e = 0; e < corners; e++) {
    const tri = Math.floor(e / 3), g = Math.floor(partner[e] / 3);
    if (partner[e] < 0 || !anyGroup[tri] || !good[g] || anyGroup[g]) continue;
    const patch = patches.find(tri);
    best.set(patch, Math.min(best.get(patch) ?? m, g));
  }
  for (let tri = 0; tri < m; tri++) if (anyGroup[tri] && best.has(patches.find(tri))) orientation[tri] = preserving[best.get(patches.find(tri))];
  // groups: corners joined crosswise across edges between triangles of one orientation
  const next = c => (c % 3 === 2 ? c - 2 : c + 1), groups = unions(corners);
  for (let e = 0; e < corners; e++) {
    const o = partner[e];
    if (o > e && orientation[Math.floor(e / 3)] === orientation[Math.floor(o / 3)]) { groups.join(e, next(o)); groups.join(next(e), o); }
  }
  const total = new Map(), members = new Set();
  for (let c = 0; c < corners; c++) {
    const g = groups.find(c), sum = total.get(g) || [0, 0, 0];
    for (let k = 0; k < 3; k++) sum[k] += weighted[3 * c + k];
    total.set(g, sum);
    if (contributes[Math.floor(c / 3)]) members.add(g);
  }
  const out = new Float32Array(4 * corners);
  for (let c = 0; c < corners; c++) {
    const tri = Math.floor(c / 3), g = groups.find(c), inGroup = members.has(g) && good[tri];
    out.set(inGroup ? normalizeSafe(total.get(g).map(f)) : [0, 0, 0], 4 * c);
    out[4 * c + 3] = orientation[tri] || !inGroup ? 1 : -1;
  }
  // degenerate triangles' corners: the frame of the first good corner at their welded vertex
  const firstGood = new Map();
  for (let c = 0; c < corners; c++) if (good[Math.floor(c / 3)] && !firstGood.has(wtri[c])) firstGood.set(wtri[c], c);
  for (let c = 0; c < corners; c++) {
    const source = firstGood.get(wtri[c]);
    if (good[Math.floor(c / 3)] || source === undefined) continue;
    out.copyWithin(4 * c, 4 * source, 4 * source + 4);
  }
  for (let c = 0; c < corners; c++) {
    const t = [out[4 * c], out[4 * c + 1], out[4 * c + 2]];
    if (dot(t, t) <= FLT_MIN) out.set(fallback(N(indices[c])), 4 * c);
  }
  return split(mesh, out);
}

// one tangent per vertex: a vertex keeps its first corner's; a corner with another tangent
// gets a new vertex (in order of first use), corners with equal tangents share one
function split(mesh, cornerTangents) {
  const count = mesh.positions.length / 3, source = Array.from({ length: count }, (_, i) => i);
  const own = Array.from({ length: count }, () => null), tangents = [];
  for (let v = 0; v < count; v++) tangents.push([...fallback([mesh.normals[3 * v], mesh.normals[3 * v + 1], mesh.normals[3 * v + 2]]), 1]);
  const indices = new Uint32Array(mesh.indices.length);
  for (let c = 0; c < mesh.indices.length; c++) {
    const v = mesh.indices[c], t = Array.from(cornerTangents.subarray(4 * c, 4 * c + 4)), key = t.join();
    if (own[v] === null) { own[v] = new Map([[key, v]]); tangents[v] = t; }
    if (!own[v].has(key)) { own[v].set(key, source.length); source.push(v); tangents.push(t); }
    indices[c] = own[v].get(key);
  }
  const gather = (array, width) => array && Float32Array.from({ length: source.length * width }, (_, k) => array[source[Math.floor(k / width)] * width + k % width]);
  // every per-vertex array goes with its vertex, those that deform it in the vertex stage
  // too (gltf_pose.js's joints, weights, morph displacements: Deformation.rows natively)
  const deformation = mesh.deformation && { ...mesh.deformation,
                                            attributes: mesh.deformation.attributes.map(([name, array, width]) => [name, gather(array, width), width]) };
  return { ...mesh, positions: gather(mesh.positions, 3), normals: gather(mesh.normals, 3), uvs: gather(mesh.uvs, 2),
           uvs1: gather(mesh.uvs1, 2), colors: gather(mesh.colors, 4), tangents: Float32Array.from(tangents.flat()), indices,
           ...(deformation ? { deformation } : {}) };
}
