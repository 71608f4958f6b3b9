// Offline copy of the page: precaches its files at install and serves them from that copy
// (a revisit starts without waiting for the server); what is not in it comes from the
// network. The file list and the cache name come from the build (sw-files.js), so a new
// build is a new worker: the browser installs it beside the page, it takes over and drops
// the old copy, and the page offers a reload (main.js).
importScripts('sw-files.js');
const VERSION = self.DRILLCAL_CACHE;
const FILES = ['./', ...self.DRILLCAL_FILES];

self.addEventListener('install', (e) => {
  e.waitUntil(
    caches
      .open(VERSION)
      .then((c) => c.addAll(FILES.map((f) => new Request(f, { cache: 'reload' }))))
      .then(() => self.skipWaiting()),
  );
});

self.addEventListener('activate', (e) => {
  e.waitUntil(
    caches
      .keys()
      .then((keys) =>
        Promise.all(keys.filter((k) => k.startsWith('drillcal-') && k !== VERSION).map((k) => caches.delete(k))),
      )
      .then(() => self.clients.claim()),
  );
});

const opened = caches.open(VERSION); // once per start of the worker, not per request
self.addEventListener('fetch', (e) => {
  const url = new URL(e.request.url);
  if (e.request.method !== 'GET' || url.origin !== self.location.origin) return; // nothing else is ours
  e.respondWith(
    (async () => {
      const cache = await opened;
      const hit = await cache.match(e.request, { ignoreSearch: true });
      if (hit) return hit;
      const fresh = await fetch(e.request);
      if (fresh.ok && fresh.type === 'basic') cache.put(e.request, fresh.clone());
      return fresh;
    })(),
  );
});
