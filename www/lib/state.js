// What the views share (the dip typed in Profile is the Accuracy view's dip, the last
// profile feeds the optimizer): named values with subscribers, nothing else.

/** A store: get(key), set(key, value, from) notifies every subscriber but `from`'s, subscribe(key, fn). */
export function createState(initial = {}) {
  const values = new Map(Object.entries(initial));
  const subscribers = new Map(); // key → Set of { fn, who }
  return {
    get: (key) => values.get(key),
    set(key, value, from) {
      if (Object.is(values.get(key), value)) return;
      values.set(key, value);
      for (const s of subscribers.get(key) ?? []) if (s.who === undefined || s.who !== from) s.fn(value, from);
    },
    /** `who` names the subscriber, so that its own set() does not call it back. */
    subscribe(key, fn, who) {
      if (!subscribers.has(key)) subscribers.set(key, new Set());
      const s = { fn, who };
      subscribers.get(key).add(s);
      return () => subscribers.get(key).delete(s);
    },
  };
}
