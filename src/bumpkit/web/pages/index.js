// The index page in its language: the site writer put one block per language in the page
// (bumpkit/web/index_page.py); the one words.js chooses is shown, the others stay hidden.
import { chooseLanguage } from './words.js';

const blocks = [...document.querySelectorAll('[data-language]')];
const lang = chooseLanguage(blocks.map(block => block.dataset.language));
for (const block of blocks) block.hidden = block.dataset.language !== lang;
const shown = blocks.find(block => !block.hidden);
if (shown) document.title = shown.querySelector('h1')?.textContent ?? document.title;
