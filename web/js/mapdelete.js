// The map picker's Delete button: deletes the selected saved map on the server
// (DELETE /api/maps/{name}, docs/api.md) after a confirmation, then drops it from the
// picker. Built-in maps cannot be deleted: the button is disabled for them. Self-contained:
// it watches the picker (the map panel rebuilds its options) and tells the page with a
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
  setInterval(update, 500);  // the map panel also sets the picker's value without an event
  update();
}
