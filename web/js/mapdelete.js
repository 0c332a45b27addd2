// The map picker's Delete button: deletes the selected saved map on the server
// (DELETE /api/maps/{name}, docs/api.md) after a confirmation, then drops it from the
// picker. Built-in maps cannot be deleted: the button is disabled for them. Self-contained:
// it watches the picker (the map panel rebuilds its options and sets its value; a change
// of either updates the button at once, without polling) and tells the page with a
// `hexplan:map-deleted` event (detail: the name), on which the map panel marks the open
// map unsaved, rewrites the address and says what happened.
import { api } from './api.js';

const select = document.getElementById('map-select');
const button = document.getElementById('delete-map');

function selectedSaved() {
  const o = select && select.selectedOptions[0];
  const group = o && o.parentElement;
  return o && o.value && group && group.tagName === 'OPTGROUP' && group.label === 'Saved' ? o : null;
}

function update() {
  const o = selectedSaved();
  button.disabled = !o || select.disabled;
  button.title = o ? `Delete the saved map "${o.value}" from the server` : 'Select a saved map to delete it (built-in maps stay)';
}

async function onDelete() {
  const o = selectedSaved();
  if (!o) return;
  if (!window.confirm(`Delete the saved map "${o.value}" from the server? This cannot be undone.`)) return;
  button.disabled = true;
  try {
    await api.deleteMap(o.value);
    const group = o.parentElement;
    o.remove();
    if (group && !group.children.length) group.remove();
    select.value = '';  // the map stays open in the editor, now unsaved
    document.dispatchEvent(new CustomEvent('hexplan:map-deleted', { detail: o.value }));
  } catch (e) {
    window.alert(`Could not delete "${o.value}": ${e.message}`);
  }
  update();
}

if (select && button) {
  button.addEventListener('click', onDelete);
  select.addEventListener('change', update);
  new MutationObserver(update).observe(select, { childList: true, subtree: true, attributes: true, attributeFilter: ['disabled'] });
  // the map panel and the address also set the picker's value from code, which fires no
  // event: this picker's own `value` setter tells the button at once (no polling)
  const own = Object.getOwnPropertyDescriptor(HTMLSelectElement.prototype, 'value');
  Object.defineProperty(select, 'value', {
    configurable: true,
    get() { return own.get.call(this); },
    set(v) { own.set.call(this, v); update(); },
  });
  update();
}
