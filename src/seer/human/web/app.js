// The label page: shows the pair the server hands out, both clips drawn from one timer (one
// frame per environment step at label.fps), and sends the person's answer. No outside network;
// the server's CSP allows only this origin.
'use strict';

(() => {
  const $ = (id) => document.getElementById(id);
  const canvases = { left: $('left'), right: $('right') };
  const HOLD_FRAMES = 10;  // the last frame stays this many steps before the clips loop

  const state = {
    fps: 30,
    speed: 1,
    playing: true,
    frame: 0,          // the environment step both canvases show
    played: 0,         // steps the timer has advanced in all (the page's test reads the rate)
    queue: [],         // [current pair, prefetched pair]
    images: new Map(), // clip url → HTMLImageElement (loaded or loading)
    given: [],         // pair ids answered from this page, newest last (for undo)
    busy: false,       // an answer or undo is in flight: keys wait
    sessionId: 0,
    sessionOpen: false,
  };

  // --- Server calls -------------------------------------------------------------------------
  async function getJson(url) {
    const r = await fetch(url, { credentials: 'same-origin', cache: 'no-store' });
    if (!r.ok) throw new Error(url + ': HTTP ' + r.status);
    return r.json();
  }
  async function post(url, body) {
    const r = await fetch(url, {
      method: 'POST',
      credentials: 'same-origin',
      headers: { 'Content-Type': 'application/json' },
      body: JSON.stringify(body),
    });
    let data = {};
    try { data = await r.json(); } catch (e) { /* empty body */ }
    return { status: r.status, data };
  }

  // --- Clips --------------------------------------------------------------------------------
  function image(url) {
    let im = state.images.get(url);
    if (!im) {
      im = new Image();
      im.decoding = 'async';
      im.src = url;
      state.images.set(url, im);
    }
    return im;
  }
  // Keeps only the images of queued pairs (old ones are dropped).
  function prefetch() {
    const keep = new Set();
    for (const p of state.queue) {
      for (const side of ['left', 'right']) {
        keep.add(p[side].url);
        image(p[side].url);
      }
    }
    for (const url of [...state.images.keys()]) if (!keep.has(url)) state.images.delete(url);
  }
  function current() { return state.queue.length ? state.queue[0] : null; }
  function clipSteps(p) {
    return Math.max(p.left.frames, p.right.frames, 1);
  }

  // Both canvases, the same step index; a clip shorter than the other holds its last frame.
  function draw() {
    const p = current();
    document.body.dataset.frame = String(state.frame);
    document.body.dataset.played = String(state.played);
    $('frame').textContent = p ? 'step ' + (Math.min(state.frame, clipSteps(p) - 1) + 1) + ' / ' +
                                     clipSteps(p) : '';
    let ready = !!p;
    for (const side of ['left', 'right']) {
      const c = canvases[side];
      const ctx = c.getContext('2d');
      ctx.imageSmoothingEnabled = false;
      if (!p) { ctx.clearRect(0, 0, c.width, c.height); continue; }
      const clip = p[side];
      const im = image(clip.url);
      if (!im.complete || !im.naturalWidth) { ready = false; continue; }
      const k = Math.min(state.frame, clip.frames - 1);
      ctx.drawImage(im, 0, k * clip.height, clip.width, clip.height, 0, 0, c.width, c.height);
    }
    document.body.dataset.ready = ready ? '1' : '0';
    document.body.dataset.pair = p ? String(p.pair_id) : '';
  }

  // Canvas size: the clip scaled up by a whole factor to about 320 pixels (no smoothing).
  function sizeCanvases() {
    const p = current();
    if (!p) return;
    for (const side of ['left', 'right']) {
      const clip = p[side];
      const scale = Math.max(1, Math.floor(320 / Math.max(clip.width, clip.height)));
      const c = canvases[side];
      if (c.width !== clip.width * scale) c.width = clip.width * scale;
      if (c.height !== clip.height * scale) c.height = clip.height * scale;
      c.style.width = c.width + 'px';
      c.style.height = c.height + 'px';
    }
  }

  // The one timer: advances the step at fps × speed while playing and redraws both canvases.
  let last = performance.now(), carry = 0;
  function tick(now) {
    const dt = now - last;
    last = now;
    const p = current();
    if (state.playing && p) {
      carry += dt * state.fps * state.speed / 1000;
      const steps = Math.floor(carry);
      carry -= steps;
      if (steps > 0) state.frame = (state.frame + steps) % (clipSteps(p) + HOLD_FRAMES);
      state.played += steps;
    }
    draw();
    requestAnimationFrame(tick);
  }

  // --- Pairs and progress -------------------------------------------------------------------
  function showProgress(pr) {
    if (!pr) return;
    state.fps = pr.fps || 30;
    $('instruction').textContent = pr.instruction || '';
    const s = pr.session || {};
    state.sessionOpen = !!s.open;
    if (s.id !== state.sessionId) state.sessionId = s.id;
    document.body.dataset.session = String(s.id || 0);
    document.body.dataset.answered = String(s.answered || 0);
    if (!s.id) {
      $('progress').textContent = 'No feedback session yet.';
    } else {
      $('progress').textContent =
          'Session ' + s.k + ' of ' + s.n + ' · ' + s.answered + ' of ' + s.asked + ' answered' +
          (s.skips ? ' (' + s.skips + ' skipped)' : '') + (s.open ? '' : ' · closed');
    }
    const q = [];
    if (pr.gold && pr.gold.compared) {
      q.push('Consistency on repeated pairs: ' + pr.gold.agreed + ' of ' + pr.gold.compared);
    }
    if (pr.model && pr.model.compared) {
      q.push('Reward model agrees with ' + pr.model.agreed + ' of ' + pr.model.compared +
             ' labels');
    }
    $('quality').textContent = q.join(' · ');
  }

  async function refill() {
    const r = await getJson('/api/next');
    const before = current() ? current().pair_id : 0;
    state.queue = r.pairs;
    showProgress(r.progress);
    prefetch();
    if (!current() || current().pair_id !== before) { state.frame = 0; carry = 0; }
    sizeCanvases();
    $('waiting').hidden = !!current();
  }

  function say(text, error) {
    $('status').textContent = text;
    $('status').className = error ? 'status error' : 'status';
  }

  function flash(id) {
    const b = $(id);
    b.classList.add('flash');
    setTimeout(() => b.classList.remove('flash'), 150);
  }

  // An answer: shown as given only once the server acknowledged it (2xx: stored).
  async function answer(choice) {
    const p = current();
    if (!p || state.busy) return;
    state.busy = true;
    flash('btn-' + choice);
    try {
      const r = await post('/api/label', { pair_id: p.pair_id, choice });
      if (r.status === 200) {
        state.given.push(p.pair_id);
        // The prefetched pair shows at once; the queue refills behind it.
        state.queue.shift();
        state.frame = 0;
        carry = 0;
        sizeCanvases();
        draw();
        showProgress(r.data.progress);
        say('Saved: ' + (choice === 'equal' ? 'about the same' : choice === 'skip' ? 'skipped'
                                                                : choice + ' is better'));
      } else {
        say('Not saved (' + r.status + '): ' + (r.data.error || ''), true);
      }
      await refill();
    } catch (e) {
      say('Connection problem: ' + e.message, true);
    } finally {
      state.busy = false;
      document.body.dataset.given = String(state.given.length);
    }
  }

  async function undo() {
    if (state.busy || !state.given.length) return;
    state.busy = true;
    flash('btn-undo');
    try {
      const id = state.given[state.given.length - 1];
      const r = await post('/api/undo', { pair_id: id });
      if (r.status === 200) {
        state.given.pop();
        say('Undone: that pair comes back.');
      } else {
        say('Cannot undo (' + r.status + '): ' + (r.data.error || ''), true);
      }
      await refill();
    } catch (e) {
      say('Connection problem: ' + e.message, true);
    } finally {
      state.busy = false;
      document.body.dataset.given = String(state.given.length);
    }
  }

  function togglePause() {
    state.playing = !state.playing;
    $('btn-pause').firstChild.textContent = state.playing ? 'Pause ' : 'Play ';
  }
  function stepOnce() {
    const p = current();
    state.playing = false;
    $('btn-pause').firstChild.textContent = 'Play ';
    if (p) state.frame = (state.frame + 1) % (clipSteps(p) + HOLD_FRAMES);
  }

  // --- Input --------------------------------------------------------------------------------
  document.addEventListener('keydown', (e) => {
    if (e.altKey || e.ctrlKey || e.metaKey) return;
    const k = e.key;
    let handled = true;
    if (k === 'ArrowLeft' || k === '1') answer('left');
    else if (k === 'ArrowRight' || k === '2') answer('right');
    else if (k === ' ' || k === '=') answer('equal');
    else if (k === 's' || k === 'S') answer('skip');
    else if (k === 'u' || k === 'U') undo();
    else if (k === 'p' || k === 'P') togglePause();
    else if (k === '.') stepOnce();
    else handled = false;
    if (handled) e.preventDefault();
  });
  $('btn-left').addEventListener('click', () => answer('left'));
  $('btn-right').addEventListener('click', () => answer('right'));
  $('btn-equal').addEventListener('click', () => answer('equal'));
  $('btn-skip').addEventListener('click', () => answer('skip'));
  $('btn-undo').addEventListener('click', () => undo());
  $('btn-pause').addEventListener('click', togglePause);
  $('btn-step').addEventListener('click', stepOnce);
  $('speed').addEventListener('change', (e) => { state.speed = Number(e.target.value) || 1; });

  // New sessions: poll progress; an empty queue refills as soon as the trainer publishes.
  async function poll() {
    try {
      const pr = await getJson('/api/progress');
      showProgress(pr);
      const sid = pr.session ? pr.session.id : 0;
      const stale = current() && current().session_id !== sid;
      if (!state.busy && (stale || (!current() && pr.session && pr.session.open))) await refill();
    } catch (e) {
      say('Connection problem: ' + e.message, true);
    }
    setTimeout(poll, 1000);
  }

  refill().catch((e) => say('Connection problem: ' + e.message, true)).finally(poll);
  requestAnimationFrame(tick);
})();
