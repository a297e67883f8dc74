// The decoders a compressed glTF file needs, loaded from the site's own copies (vendor/,
// copied unmodified from the npm registry by scripts/vendor-web, pinned by its lockfile) the
// first time a dropped file needs one, never before: a page without such a file loads none.
// meshoptimizer's decoder is an ES module; Draco's glTF decoder and Basis Universal's
// transcoder (as three.js ships them) are Emscripten scripts defining a global factory,
// given their .wasm's bytes so that they fetch nothing themselves. A decoder that cannot be
// loaded is one line naming it (thrown as an Error).

import { say } from './words.js';

const VENDOR = new URL('vendor/', import.meta.url);
export const DECODER_FILES = {
  meshopt: ['meshoptimizer/meshopt_decoder.mjs'],
  draco: ['three/examples/jsm/libs/draco/gltf/draco_wasm_wrapper.js', 'three/examples/jsm/libs/draco/gltf/draco_decoder.wasm'],
  basis: ['three/examples/jsm/libs/basis/basis_transcoder.js', 'three/examples/jsm/libs/basis/basis_transcoder.wasm'],
};
const NAMES = { meshopt: 'meshopt_decoder (EXT_meshopt_compression)', draco: 'draco_decoder (KHR_draco_mesh_compression)',
                basis: 'basis_transcoder (KHR_texture_basisu)' };  // the status line's {decoder}: its file, its extension

const loading = {};

// the decoder of kind (a key of DECODER_FILES), loaded once, for the file name; one that fails
// to load stays failed until the page is loaded again (an ES module's failure is cached by
// the browser too)
export function decoder(kind, name) {
  loading[kind] = loading[kind] || LOADERS[kind]();
  return loading[kind].catch(err => {
    throw new Error(say('decoder_failed', { name, decoder: NAMES[kind], why: String(err?.message || err).split('\n')[0] }));
  });
}

const LOADERS = {
  async meshopt() {
    const { MeshoptDecoder } = await import(new URL(DECODER_FILES.meshopt[0], VENDOR).href);
    await MeshoptDecoder.ready;
    return MeshoptDecoder;
  },
  async draco() {
    const [factory, wasmBinary] = await Promise.all([script(DECODER_FILES.draco[0], 'DracoDecoderModule'), bytes(DECODER_FILES.draco[1])]);
    // this Emscripten build hands the module to onModuleLoaded (its return value is no promise)
    return new Promise((resolve, reject) => {
      factory({ wasmBinary, onModuleLoaded: resolve, onAbort: reject });
    });
  },
  async basis() {
    const [factory, wasmBinary] = await Promise.all([script(DECODER_FILES.basis[0], 'BASIS'), bytes(DECODER_FILES.basis[1])]);
    const module = await factory({ wasmBinary });
    module.initializeBasis();
    return module;
  },
};

async function bytes(path) {
  const response = await fetch(new URL(path, VENDOR));
  if (!response.ok) throw new Error(`${path}: HTTP ${response.status}`);
  return response.arrayBuffer();
}

// a classic script of the site run once; the global it defines
function script(path, global) {
  if (globalThis[global]) return Promise.resolve(globalThis[global]);
  return new Promise((resolve, reject) => {
    const element = document.createElement('script');
    element.src = new URL(path, VENDOR).href;
    element.onload = () => (globalThis[global] ? resolve(globalThis[global]) : reject(new Error(`${path}: ${global}`)));
    element.onerror = () => { element.remove(); reject(new Error(path)); };
    document.head.append(element);
  });
}
