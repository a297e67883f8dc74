// What lies behind a transmissive surface, as bumpkit render draws it (bumpkit/render/scene_behind.py):
// the opaque objects that do not read it, drawn first in linear light (the site's linear_output
// defines) into a half-float texture of the frame's size cleared to nothing (alpha 0: the
// environment shows through there), its mip chain made; the transmissive objects read it on
// their scene_behind unit, a volume's exit point projected by eye_to_clip.
import { render } from './draw.js';
import { aspectRatio, glMatrix, perspective } from './matrices.js';
import { say } from './words.js';

// the texture the transmissive objects' units name, storage made by drawBehind
export function behindTexture(gl) {
  return { target: gl.TEXTURE_2D, tex: gl.createTexture() };
}

// the objects behind (linear-light states) drawn at this view into behind.texture
export function drawBehind(gl, frame, behind, size, values, view) {
  const [width, height] = size;
  if (!behind.target) {
    if (!gl.getExtension('EXT_color_buffer_float')) throw new Error(say('float_behind'));
    gl.bindTexture(gl.TEXTURE_2D, behind.texture.tex);
    gl.texStorage2D(gl.TEXTURE_2D, Math.floor(Math.log2(Math.max(width, height))) + 1, gl.RGBA16F, width, height);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.LINEAR_MIPMAP_LINEAR);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.LINEAR);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_S, gl.CLAMP_TO_EDGE);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_T, gl.CLAMP_TO_EDGE);
    const fbo = gl.createFramebuffer();
    gl.bindFramebuffer(gl.FRAMEBUFFER, fbo);
    gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, behind.texture.tex, 0);
    const depth = gl.createRenderbuffer();
    gl.bindRenderbuffer(gl.RENDERBUFFER, depth);
    gl.renderbufferStorage(gl.RENDERBUFFER, gl.DEPTH_COMPONENT24, width, height);
    gl.framebufferRenderbuffer(gl.FRAMEBUFFER, gl.DEPTH_ATTACHMENT, gl.RENDERBUFFER, depth);
    behind.target = { fbo, width, height };
  }
  if (behind.target.width !== width || behind.target.height !== height) throw new Error(say('frame_resized'));
  const cam = frame.camera;
  const eyeToClip = glMatrix(perspective(cam.fovy, aspectRatio(width, height), cam.near, cam.far));
  for (const s of behind.reading) s.item.uniforms.eye_to_clip = eyeToClip;
  render(gl, { ...frame, clear_color: [0, 0, 0, 0] }, behind.states, behind.target, 0, values, view);
  gl.bindTexture(gl.TEXTURE_2D, behind.texture.tex);
  gl.generateMipmap(gl.TEXTURE_2D);
}
