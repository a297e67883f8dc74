// The page's words in its language: site.json carries them for every language the
// catalogues have (bumpkit/web/playground_labels.py, the status line's texts from
// bumpkit/web/playground_status.py); ?lang=ja picks one, else the browser's language
// where the site has it, else the first (English).
let chosen = {};  // the words pageWords chose: what say() says
let reasons = {};  // site.json's reasons in the chosen language, by their English: what reason() says

// the page's language among the site's (the first is English): ?lang=, else the browser's
// where the site has it, else English; an unknown lang= is refused in the site's words
// where there are words yet, else with the language's English one
export function chooseLanguage(languages) {
  const asked = new URLSearchParams(location.search).get('lang');
  const browser = (navigator.language || '').slice(0, 2).toLowerCase();
  if (asked !== null && !languages.includes(asked)) throw new Error(say('unknown_language', { asked, languages: languages.join(', ') }));
  const lang = asked ?? (languages.includes(browser) ? browser : languages[0]);
  document.documentElement.lang = lang || 'en';
  return lang;
}

export function pageWords(site) {
  const languages = Object.keys(site.texts || {});
  chosen = (site.texts || {})[languages[0]] || {};  // a refused lang= is said in English
  const lang = chooseLanguage(languages);
  chosen = (site.texts || {})[lang] || {};
  reasons = (site.reasons || {})[lang] || {};
  return chosen;
}

// the words a page that has no site.json brought (the homework and bake pages' own data)
export function useWords(words) {
  chosen = words || {};
}

// why the site does not draw something (site.json and the frames hold it in English:
// bumpkit.web.page_texts.translations) in the page's language
export function reason(text) {
  return reasons[text] ?? text;
}

// a text's slots (\u0001name\u0001) filled with the page's values
export function filled(text, values) {
  return text.replace(/\u0001(\w+)\u0001/g, (_, name) => String(values[name]));
}

// the status line's text of key in the page's language, its slots filled with values
// (a key the site lacks says itself: tests/web/test_playground_status.py holds every key
// the scripts say to the site's texts)
export function say(key, values = {}) {
  return key in chosen ? filled(chosen[key], values) : `${key} ${JSON.stringify(values)}`;
}
