// The page's words in its language: site.json carries them for every language the
// catalogues have (bumpkit/web/playground_labels.py, the status line's texts from
// bumpkit/web/playground_status.py); ?lang=ja picks one, else the browser's language
// where the site has it, else the first (English).
let chosen = {};  // the words pageWords chose: what say() says

export function pageWords(site) {
  const languages = Object.keys(site.texts || {});
  const asked = new URLSearchParams(location.search).get('lang');
  const browser = (navigator.language || '').slice(0, 2).toLowerCase();
  if (asked !== null && !languages.includes(asked)) throw new Error(`lang=${asked}: choose from ${languages.join(', ')}`);
  const lang = asked ?? (languages.includes(browser) ? browser : languages[0]);
  document.documentElement.lang = lang || 'en';
  chosen = (site.texts || {})[lang] || {};
  return chosen;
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
