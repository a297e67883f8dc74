// ggsample09's matrices in float32, as bumpkit.render.camera makes them (its docstrings
// carry the formulas): every product, sum and quotient rounded to float32 with
// Math.fround, in gg's order, so that the page's mw, mc and mg are the native renderer's
// (the trigonometry is the browser's Math.cos/sin/tan rounded, which may differ from the
// C library's cosf/sinf/tanf in the last bit). Matrices are 16 numbers row by row
// (M[row][column], column vectors); glMatrix() turns one into GL's column-major order.
const f = Math.fround;

// a · b as gg's GgMatrix::multiply: ((a[r,0] b[0,c] + a[r,1] b[1,c]) + a[r,2] b[2,c]) + a[r,3] b[3,c]
export function multiply(a, b) {
  const c = new Array(16);
  for (let r = 0; r < 4; r++) {
    for (let k = 0; k < 4; k++) {
      let sum = f(a[r * 4] * b[k]);
      for (let i = 1; i < 4; i++) sum = f(sum + f(a[r * 4 + i] * b[i * 4 + k]));
      c[r * 4 + k] = sum;
    }
  }
  return c;
}

// gluPerspective as gg's loadPerspective: f = 1 / tan(fovy / 2), f / aspect,
// -(far + near) / dz, -2 far near / dz with dz = far - near
export function perspective(fovy, aspect, near, far) {
  [fovy, aspect, near, far] = [f(fovy), f(aspect), f(near), f(far)];
  const dz = f(far - near);
  const focal = f(1 / f(Math.tan(f(fovy * 0.5))));
  const m = new Array(16).fill(0);
  m[0] = f(focal / aspect);
  m[5] = focal;
  m[10] = f(f(-f(far + near)) / dz);
  m[11] = f(f(f(-2 * far) * near) / dz);
  m[14] = -1;
  return m;
}

// rotation about +y by the float32 angle (gg's loadRotateY)
export function rotateY(angle) {
  const c = f(Math.cos(angle)), s = f(Math.sin(angle));
  return [c, 0, s, 0, 0, 1, 0, 0, f(-s), 0, c, 0, 0, 0, 0, 1];
}

// gg's loadNormal: the cofactors of the upper 3x3 (negated for a mirroring matrix)
export function normalMatrix(m) {
  const a = glMatrix(m);  // gg's column-major array
  const d = (p, q, r, s) => f(f(a[p] * a[q]) - f(a[r] * a[s]));
  const n = [  // column-major, as camera.py lists it
    d(5, 10, 6, 9), d(6, 8, 4, 10), d(4, 9, 5, 8), 0,
    d(9, 2, 10, 1), d(10, 0, 8, 2), d(8, 1, 9, 0), 0,
    d(1, 6, 2, 5), d(2, 4, 0, 6), d(0, 5, 1, 4), 0,
    0, 0, 0, 1,
  ];
  const det = m[0] * (m[5] * m[10] - m[6] * m[9]) - m[1] * (m[4] * m[10] - m[6] * m[8]) + m[2] * (m[4] * m[9] - m[5] * m[8]);
  if (det < 0) for (const i of [0, 1, 2, 4, 5, 6, 8, 9, 10]) n[i] = -n[i];
  return glMatrix(n);  // back to row by row (the transpose of a transpose)
}

export function glMatrix(m) {
  const out = new Array(16);
  for (let r = 0; r < 4; r++) for (let c = 0; c < 4; c++) out[c * 4 + r] = m[r * 4 + c];
  return out;
}

// the window's aspect as GgApp computes it: float(width) / float(height)
export const aspectRatio = (width, height) => f(f(width) / f(height));

// Scene.model: the turn spin_rate · fmod(t, 1) (float32) about +y, after the base model
export function modelMatrix(frame, phase) {
  const spin = rotateY(f(f(frame.spin_rate) * f(phase % 1)));
  return frame.base_model ? multiply(spin, frame.base_model) : spin;
}

// mw = view · model, mc = projection · mw, mg = normal matrix of mw (Renderer._issue)
export function frameMatrices(frame, phase, width, height, view = frame.view) {
  return objectMatrices(frame, modelMatrix(frame, phase), width, height, view);
}

export function objectMatrices(frame, model, width, height, view = frame.view) {
  const mw = multiply(view, model);
  const cam = frame.camera;
  const mc = multiply(perspective(cam.fovy, aspectRatio(width, height), cam.near, cam.far), mw);
  return { mw, mc, mg: normalMatrix(mw) };
}

// the view of a camera at eye looking at target (gg's loadLookat, camera.look_at):
// z = e - t, x = u × z, y = z × x, each row divided by its length, translation -(e · row)
export function lookAt(eye, target, up) {
  const [ex, ey, ez] = eye.map(f), [tx, ty, tz] = target.map(f), [ux, uy, uz] = up.map(f);
  const zx = f(ex - tx), zy = f(ey - ty), zz = f(ez - tz);
  const len = (a, b, c) => f(Math.sqrt(f(f(f(a * a) + f(b * b)) + f(c * c))));
  const z = len(zx, zy, zz);
  const xx = f(f(uy * zz) - f(uz * zy)), xy = f(f(uz * zx) - f(ux * zz)), xz = f(f(ux * zy) - f(uy * zx));
  const x = len(xx, xy, xz);
  const yx = f(f(zy * xz) - f(zz * xy)), yy = f(f(zz * xx) - f(zx * xz)), yz = f(f(zx * xy) - f(zy * xx));
  const y = len(yx, yy, yz);
  const m = new Array(16).fill(0);
  [m[0], m[1], m[2]] = [f(xx / x), f(xy / x), f(xz / x)];
  [m[4], m[5], m[6]] = [f(yx / y), f(yy / y), f(yz / y)];
  [m[8], m[9], m[10]] = [f(zx / z), f(zy / z), f(zz / z)];
  for (let r = 0; r < 3; r++) m[r * 4 + 3] = f(-f(f(f(ex * m[r * 4]) + f(ey * m[r * 4 + 1])) + f(ez * m[r * 4 + 2])));
  m[15] = 1;
  return m;
}
