// A built-in stage, material and technique put together into one frame, as
// bumpkit/web/library_data.py wrote them apart: the technique's frame for the stage's
// scene features (its programs, uniforms, panel), the stage's objects, mesh and camera,
// each sampler's texture from the material. What bumpkit render --mesh S --material M
// --technique T draws (the default preset's settings).
import { fetchBytes, fetchJSON } from './data.js';
import { reason, say } from './words.js';

const STAGE_FIELDS = ['view', 'camera', 'base_model', 'spin_rate', 'cycle_seconds', 'clear_color'];

// the one-line refusal of a name the library does not draw (the option named, the reason)
export function checkLibraryName(library, option, value) {
  const names = Object.keys(option === 'stage' ? library.stages : option === 'material' ? library.materials : library.techniques);
  if (names.includes(value)) return;
  const why = library.not_drawn[`${option === 'compare' ? 'technique' : option}=${value}`];
  throw new Error(why ? say('not_in_browser_option', { option, value, why: reason(why) })
                      : say('unknown_name', { option, value, choices: names.join(', ') }));
}

// why the technique is not drawn on the material (null: it is)
export function pairWhy(library, technique, material) {
  return library.pairs_not_drawn[technique]?.[material] ?? null;
}

export async function libraryFrame(library, stageName, materialName, techniqueName, option = 'technique') {
  checkLibraryName(library, 'stage', stageName);
  checkLibraryName(library, 'material', materialName);
  checkLibraryName(library, option, techniqueName);
  const why = pairWhy(library, techniqueName, materialName);
  if (why) throw new Error(say('not_on_material', { option, technique: techniqueName, material: materialName, why: reason(why) }));
  const stage = await fetchJSON(library.stages[stageName]);
  const [material, technique] = await Promise.all([fetchJSON(library.materials[materialName]),
                                                   fetchJSON(library.techniques[techniqueName][stage.features])]);
  const own = await Promise.all(technique.draws.map(async d => ({
    ...d,
    program: JSON.parse(new TextDecoder().decode(await fetchBytes(d.program_blob))),
    mesh: stage.mesh,
    double_sided: technique.passes ? d.double_sided : stage.double_sided,
    samplers: Object.fromEntries(Object.entries(d.samplers).map(([name, s]) => [name, { unit: s.unit, ...material.textures[s.key] }])),
  })));
  const frame = { ...technique, draws: [...stage.extras, ...own] };
  for (const name of STAGE_FIELDS) frame[name] = stage[name];
  return frame;
}
