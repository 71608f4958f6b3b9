// The view tabs (ARIA tabs: arrow keys, Home / End), kept in the URL's #hash.
import { $$ } from './dom.js';

/** Sets up the tabs; onShow(name) runs whenever a view is shown (also the first, from the URL). */
export function setupTabs(onShow) {
  const tabs = $$('[role="tab"]');
  const names = tabs.map((t) => t.id.slice(4));
  function select(name, focus = false) {
    for (const tab of tabs) {
      const on = tab.id === `tab-${name}`;
      tab.setAttribute('aria-selected', String(on));
      tab.tabIndex = on ? 0 : -1;
      document.getElementById(tab.getAttribute('aria-controls')).hidden = !on;
      if (on && focus) tab.focus();
    }
    if (location.hash !== `#${name}`) history.replaceState(null, '', `#${name}`);
    onShow(name);
  }
  for (const tab of tabs) {
    tab.addEventListener('click', () => select(tab.id.slice(4)));
    tab.addEventListener('keydown', (e) => {
      const i = names.indexOf(tab.id.slice(4));
      const next = { ArrowRight: i + 1, ArrowLeft: i - 1, Home: 0, End: names.length - 1 }[e.key];
      if (next === undefined) return;
      e.preventDefault();
      select(names[(next + names.length) % names.length], true);
    });
  }
  const fromHash = () => select(names.includes(location.hash.slice(1)) ? location.hash.slice(1) : 'profile');
  window.addEventListener('hashchange', fromHash);
  fromHash();
}
