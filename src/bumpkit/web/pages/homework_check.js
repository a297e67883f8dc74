// `bumpkit homework check`'s judgement of a student's frames, in the browser, on the
// numbers homework.json.gz carries (bumpkit/web/homework_page.py writes it): the same
// comparison (bumpkit/homework/compare.py), the same order of hints (check.judge_frames:
// too slow, a value read and never written, nothing drawn, the closest mistake of the
// gallery, else unrecognised), the
// same thresholds. Every frame compared is the browser's own (homework_page.py says why).

// compare.compare_frames on RGB: PSNR = 10 log10(255² / MSE); the largest channel
// difference; the share of pixels with some channel off by more than `tolerance`
export function compareFrames(frame, reference, tolerance) {
  let sum = 0, max = 0, differing = 0;
  for (let i = 0; i < frame.length; i += 4) {
    let largest = 0;
    for (let c = 0; c < 3; c++) {
      const d = Math.abs(frame[i + c] - reference[i + c]);
      sum += d * d;
      if (d > largest) largest = d;
    }
    if (largest > max) max = largest;
    if (largest > tolerance) differing++;
  }
  const pixels = frame.length / 4, mse = sum / (pixels * 3);
  const psnr = mse === 0 ? Infinity : 10 * Math.log10((255 * 255) / mse);
  return { psnr, max_error: max, differing_share: differing / pixels };
}

export function passes(c, thresholds) {
  return c.psnr >= thresholds.min_psnr && c.differing_share <= thresholds.max_differing_share;
}

// scene.is_blank: every pixel is the clear colour (rounded to 8 bits)
export function isBlank(frame, clear) {
  const c = clear.map(v => Math.round(v * 255));
  for (let i = 0; i < frame.length; i += 4) {
    for (let k = 0; k < 4; k++) if (frame[i + k] !== c[k]) return false;
  }
  return true;
}

// hints.closest_mistake: the gallery's mistake whose frames match at every phase, the
// highest mean PSNR (each capped at 1000) first; a mistake that fails a phase is left there
export function closestMistake(student, gallery, thresholds, tolerance) {
  let best = null, bestPsnr = -Infinity;
  for (const mistake of gallery) {
    const comparisons = [];
    let all = true;
    for (let p = 0; p < mistake.frames.length; p++) {
      const c = compareFrames(student[p], mistake.frames[p], tolerance);
      comparisons.push(c);
      if (!passes(c, thresholds)) { all = false; break; }
    }
    if (!all) continue;
    const psnr = comparisons.reduce((s, c) => s + Math.min(c.psnr, 1000), 0) / comparisons.length;
    if (psnr > bestPsnr) { best = mistake; bestPsnr = psnr; }
  }
  return best;
}

// loops of speed.loops: (line, text) of each while / for in the file, comments left out
export function loops(source) {
  const code = source.replace(/\/\/[^\n]*|\/\*[\s\S]*?\*\//g, m => m.replace(/[^\n]/g, ' ')).split('\n');
  const lines = source.split('\n');
  return code.flatMap((line, i) => (/\b(while|for)\s*\(/.test(line) ? [[i + 1, lines[i].trim()]] : []));
}

// check.judge_frames's order; `speed` is {ratio} (null: not timed). Returns {verdict,
// mistake, hint: [level 1, 2, 3] in the page's language, comparisons}
export function judge(data, lang, student, answer, gallery, { speed = null, fragment = '', unwritten = null } = {}) {
  const th = data.thresholds, tolerance = th.pixel_tolerance;
  const comparisons = student.map((frame, p) => compareFrames(frame, answer[p], tolerance));
  const framesMatch = comparisons.every(c => passes(c, th));
  const slow = speed !== null && speed.ratio > th.max_time_ratio;
  const texts = data.texts;
  if (slow) {
    const found = loops(fragment);
    const levels = found.length ? texts.too_slow_loop[lang] : texts.too_slow[lang];
    const fill = t => slots(t, { ratio: shownRatio(speed.ratio), line: found[0]?.[0], code: found[0]?.[1] });
    return { verdict: 'fail', mistake: 'too-slow', hint: levels.map(fill), comparisons,
             lines: texts.verdicts[lang].slow.map(t => slots(t, { ratio: shownRatio(speed.ratio) })) };
  }
  if (unwritten) {  // (homework_unwritten.js) a value read and never written fails whatever the frames
    const lines = [...(framesMatch ? [] : texts.verdicts[lang].differ), ...texts.verdicts[lang].unwritten];
    return { verdict: 'fail', mistake: unwritten.mistake, hint: unwritten.hint, comparisons, lines };
  }
  if (framesMatch) return { verdict: 'pass', mistake: null, hint: null, comparisons, lines: texts.verdicts[lang].pass };
  const lines = texts.verdicts[lang].differ;
  if (student.every(frame => isBlank(frame, data.scene.clear_color))) {
    return { verdict: 'fail', mistake: data.nothing_drawn.name, hint: data.nothing_drawn.hint[lang], comparisons, lines };
  }
  const mistake = closestMistake(student, gallery, th, tolerance);
  if (mistake) return { verdict: 'fail', mistake: mistake.name, hint: mistake.hint[lang], comparisons, lines };
  const u = texts.unrecognised;
  const key = whereKey(student, answer, tolerance, u.bands, data.size[0]);
  return { verdict: 'fail', mistake: null, hint: [u.first[key][lang], ...u.later[lang]], comparisons, lines };
}

// The page's time ratio of the student's frame to the answer's, the least of each side's
// times over the check's phases (speed.FrameSpeed.ratio's least, for its reason). Where the
// page draws on the check's own renderer (Mesa's llvmpipe: Firefox and WebKitGTK here), the
// check's ratio of whole frames, speed.FrameSpeed.ratio:
//     ratio = min student / min answer
// Elsewhere (SwiftShader in Chromium; a GPU), each side less the base's (a constant colour
// on the same sphere, in the same target: the clear, the vertices, the draw and the wait,
// none of it the fragment shader's work):
//     ratio = (min student - b) / (min answer - b),   b = min(min base, min answer / 2)
// SwiftShader's answer costs 1.5 to 3 times llvmpipe's while a loop's round costs about as
// much or less, so whole frames there put a slow loop two to three times nearer the limit
// than the check does; less the base, the page's ratio comes near the check's where the
// verdict is decided (docs/reference/web.md has the table). On llvmpipe the same correction
// overshoots (the check keeps the base in), hence whole frames there. `b` is at most half
// the answer's frame: the answer draws what the base draws and reads two textures and lights
// each fragment besides (the base measures a third to a half of it), so a larger base is a
// busy machine's noise, which must not make the ratio's divisor vanish.
export const CHECK_RENDERER = /llvmpipe/i;
export function frameRatio(seconds, answerSeconds, baseSeconds, renderer = '') {
  const answer = Math.min(...answerSeconds);
  if (CHECK_RENDERER.test(renderer)) return Math.min(...seconds) / Math.max(answer, 1e-9);
  const base = Math.min(Math.min(...baseSeconds), answer / 2);
  return Math.max(Math.min(...seconds) - base, 0) / Math.max(answer - base, 1e-9);
}

// speed.FrameSpeed.shown: 402x, 8.1x
export function shownRatio(ratio) {
  return ratio >= 10 ? `${ratio.toFixed(0)}x` : `${ratio.toFixed(1)}x`;
}

// a text made by homework_page.py with slots \u0001name\u0001 filled in
export function slots(text, values) {
  return text.replace(/\u0001(\w+)\u0001/g, (m, name) => (values[name] ?? m));
}

// hints.differing_cells + where_text: which clause says where the frames differ, as the
// key of homework_page.unrecognised_texts (the ninth of the drawn box with 60 % of the
// differing pixels, else the row or column with 60 %, else all over; darker or brighter
// when their mean shift is past 2/255)
export const MOSTLY = 0.6;
export function whereKey(student, reference, tolerance, bandNames, width) {
  const counts = [[0, 0, 0], [0, 0, 0], [0, 0, 0]];
  let total = 0, differing = 0;
  for (let f = 0; f < student.length; f++) {
    const frame = student[f], ref = reference[f], pixels = frame.length / 4;
    let top = Infinity, bottom = -1, left = Infinity, right = -1, any = false;
    for (let i = 0; i < pixels; i++) {
      if (ref[i * 4 + 3] > 0 || frame[i * 4 + 3] > 0) {
        const y = Math.floor(i / width), x = i % width;
        top = Math.min(top, y); bottom = Math.max(bottom, y); left = Math.min(left, x); right = Math.max(right, x);
      }
    }
    const marked = [];
    for (let i = 0; i < pixels; i++) {
      let largest = 0;
      for (let c = 0; c < 3; c++) largest = Math.max(largest, Math.abs(frame[i * 4 + c] - ref[i * 4 + c]));
      if (largest > tolerance) { marked.push(i); any = true; }
    }
    if (!any || bottom < 0) continue;
    const height = bottom + 1 - top, wide = right + 1 - left;
    for (const i of marked) {
      const y = Math.floor(i / width), x = i % width;
      const r = Math.min(Math.max(Math.floor(((y - top) * 3) / height), 0), 2);
      const c = Math.min(Math.max(Math.floor(((x - left) * 3) / wide), 0), 2);
      counts[r][c] += 1;
      total += ((frame[i * 4] - ref[i * 4]) + (frame[i * 4 + 1] - ref[i * 4 + 1]) + (frame[i * 4 + 2] - ref[i * 4 + 2])) / 3;
      differing++;
    }
  }
  if (differing === 0) return 'few';
  const shift = total / differing, shade = shift < -2 ? 0 : shift > 2 ? 1 : 2;
  const share = counts.map(row => row.map(v => v / differing));
  let best = [0, 0];
  for (let r = 0; r < 3; r++) for (let c = 0; c < 3; c++) if (share[r][c] > share[best[0]][best[1]]) best = [r, c];
  if (share[best[0]][best[1]] >= MOSTLY) return `cell-${shade}-${best[0]}-${best[1]}`;
  const bands = [0, 1, 2].map(i => share[i][0] + share[i][1] + share[i][2])
    .concat([0, 1, 2].map(j => share[0][j] + share[1][j] + share[2][j]));
  let band = 0;  // max((value, msgid)): the larger msgid wins a tie, as Python's tuples compare
  for (let i = 1; i < 6; i++) {
    if (bands[i] > bands[band] || (bands[i] === bands[band] && bandNames[i] > bandNames[band])) band = i;
  }
  return bands[band] >= MOSTLY ? `band-${shade}-${band}` : `all-${shade}`;
}
