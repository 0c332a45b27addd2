// Small DOM helpers shared by the panels: element lookup, the toast, number formatting.
export const $ = (sel, root = document) => root.querySelector(sel);
export const $$ = (sel, root = document) => [...root.querySelectorAll(sel)];

let toastTimer = null;
// A short message over the map: kind 'error' (red), 'ok' (green) or 'info'.
export function toast(text, kind = 'info', ms) {
  const el = $('#toast');
  el.textContent = text;
  el.className = 'toast ' + kind;
  el.hidden = false;
  clearTimeout(toastTimer);
  toastTimer = setTimeout(() => { el.hidden = true; }, ms || (kind === 'error' ? 7000 : 3500));
}

// DOM writes that touch the element only when the value changes: the run box is updated
// on every event batch, and an unchanged write still costs a style and layout pass.
export function setText(el, text) { if (el.textContent !== text) el.textContent = text; }
export function setHtml(el, html) { if (el.dataset.html !== html) { el.innerHTML = html; el.dataset.html = html; } }
export function setDisabled(el, d) { d = !!d; if (el.disabled !== d) el.disabled = d; }

export const fmt = (v, d = 3) => (v === null || v === undefined || !Number.isFinite(Number(v)) ? '—' : Number(v).toFixed(d));
export function fmtCount(n) {
  if (n === null || n === undefined) return '—';
  return n >= 1e6 ? (n / 1e6).toFixed(2) + 'M' : n >= 1e4 ? (n / 1e3).toFixed(1) + 'k' : String(n);
}
export function download(name, text) {
  downloadBlob(name, new Blob([text], { type: 'application/json' }));
}
export function downloadBlob(name, blob) {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(blob);
  a.download = name;
  document.body.appendChild(a);
  a.click();
  setTimeout(() => { URL.revokeObjectURL(a.href); a.remove(); }, 0);
}
