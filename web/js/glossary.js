// The glossary (issue 23 item 10): the terms the page uses (SM, KM, MS, J and its four
// terms, UCB, depth, support strings such as "110111", held up versus broken, the master
// branch), one short entry each in the dialog #glossary-dialog (index.html). Wherever a term
// appears, term(key, text) makes it a link that opens the glossary at its entry; `?` and the
// help dialog open it too.
import { $, $$ } from './ui.js';

export const TERMS = ['sm', 'km', 'ms', 'bm', 'j', 'ucb', 'depth', 'support', 'held', 'broken', 'master'];

// A term as a link to its entry (HTML). `text` is already escaped.
export function term(key, text) {
  return `<button type="button" class="term" data-term="${key}" title="What is this? (glossary)">${text}</button>`;
}

export function openGlossary(key) {
  const dlg = $('#glossary-dialog');
  const help = $('#help-dialog');
  if (help.open) help.close();
  if (!dlg.open) dlg.showModal();
  for (const el of $$('#glossary-dialog .current')) el.classList.remove('current');
  const entry = key ? document.getElementById(`gl-${key}`) : null;
  if (entry) {
    entry.classList.add('current');
    const text = entry.nextElementSibling;
    if (text) text.classList.add('current');
    // the whole entry in view: its text, then its term (which wins when both do not fit)
    if (text) text.scrollIntoView({ block: 'nearest' });
    entry.scrollIntoView({ block: 'nearest' });
  } else dlg.querySelector('dl').scrollTop = 0;
}

export function installGlossary() {
  // one listener for every term link, present and future (the panels redraw their HTML)
  document.addEventListener('click', (e) => {
    const t = e.target.closest && e.target.closest('[data-term]');
    if (!t) return;
    e.preventDefault();
    e.stopPropagation();
    openGlossary(t.dataset.term);
  }, true);
}
