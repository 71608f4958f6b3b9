// The few DOM helpers every view uses.

export const $ = (sel, root = document) => root.querySelector(sel);
export const $$ = (sel, root = document) => [...root.querySelectorAll(sel)];

export function showAlert(el, message) {
  el.textContent = message ?? '';
}

export function debounce(fn, ms) {
  let t;
  return (...a) => {
    clearTimeout(t);
    t = setTimeout(() => fn(...a), ms);
  };
}

// an input's number, NaN when empty (the core names the field in its message)
export const numberIn = (sel) => ($(sel).value.trim() === '' ? NaN : Number($(sel).value));
