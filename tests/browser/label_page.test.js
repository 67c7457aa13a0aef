// Browser test of the label page (issue 20; ecosystem.md §3.4 W9), in Debian's chromium,
// headless, driven by playwright-core (never a downloaded browser):
//   1. a fixture store with a session of 20 synthetic pairs; `seer label serve` on a free port;
//   2. log in through the printed URL (token → cookie), sample both canvases at 3+ moments: the
//      pixels change, and left and right show the same frame (the frame number is in the red
//      channel of each frame's top-left block), scaled 10× without smoothing; pause, single
//      step; the timer plays 30 steps a second at 1× and about four times that at 4×;
//   3. answer as a person would, with the keyboard, from a rule that looks only at the screen
//      (the brighter clip is better; equal brightness: "about the same"); undo one answer and
//      answer it again; a second session is published meanwhile and the page picks it up; in
//      it (10 pairs and 3 gold repeats of session 1's answers) one pair is skipped with `s`,
//      and the last seven are answered with the buttons, one of them undone with the Undo
//      button and answered again;
//   4. the store then holds exactly the 33 answers given (the swap undone, checked against the
//      fixture's hidden qualities) and two retractions; the page shows the instruction, the
//      labeller's consistency on the gold pairs and the reward model's agreement with the
//      decisive labels (the fixture's model probabilities), never a return; a screenshot is
//      saved.
//
// node label_page.test.js --seer BIN --fixture BIN [--out PNG]
'use strict';

const { spawn, execFileSync } = require('child_process');
const fs = require('fs');
const os = require('os');
const path = require('path');
const { arg, check, waitFor, launchChromium } = require('./common');

const SEER = arg('seer');
const FIXTURE = arg('fixture');
const OUT = arg('out', '');


// Starts the server and resolves with the login URL it prints once.
function serve(runDir) {
  const child = spawn(SEER, ['label', 'serve', runDir, '--port', '0', '--rate', '1000',
                             '--instruction', 'pick the brighter clip'],
                      { stdio: ['ignore', 'pipe', 'inherit'] });
  return new Promise((resolve, reject) => {
    let out = '';
    const timer = setTimeout(() => reject(new Error('no URL from the server: ' + out)), 20000);
    child.stdout.on('data', (d) => {
      out += d;
      const m = out.match(/http:\/\/127\.0\.0\.1:\d+\/login\?token=[0-9a-f]{32}/);
      if (m) { clearTimeout(timer); resolve({ child, url: m[0] }); }
    });
    child.on('exit', (code) => reject(new Error('server exited with ' + code + ': ' + out)));
  });
}

// Both canvases in one synchronous read: the frame each shows, a checksum, the brightness.
async function sample(page) {
  return page.evaluate(() => {
    const one = (id) => {
      const c = document.getElementById(id);
      const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
      let sum = 0;
      const colours = new Set();
      for (let i = 0; i < d.length; i += 4) {
        sum = (sum * 31 + d[i] + 7 * d[i + 1] + 13 * d[i + 2]) % 1000000007;
        colours.add(d[i] * 65536 + d[i + 1] * 256 + d[i + 2]);
      }
      const br = ((c.height - 2) * c.width + (c.width - 2)) * 4;  // bottom-right: the field
      return { frame: Math.round(d[0] / 10), sum, bright: d[br + 1], colours: colours.size,
               scale: c.width / 32 };
    };
    return { left: one('left'), right: one('right'), pair: document.body.dataset.pair,
             step: Number(document.body.dataset.frame) };
  });
}


async function main() {
  check(SEER && FIXTURE, 'usage: --seer BIN --fixture BIN [--out PNG]');
  const runDir = fs.mkdtempSync(path.join(os.tmpdir(), 'seer-browser-'));
  const store = path.join(runDir, 'labels.sqlite');
  execFileSync(FIXTURE, ['publish', store, '--pairs', '20', '--seed', '1']);
  const { child, url } = await serve(runDir);
  const browser = await launchChromium();
  try {
    const page = await browser.newPage({ viewport: { width: 800, height: 720 } });
    const errors = [];
    page.on('pageerror', (e) => errors.push(String(e)));
    await page.goto(url);
    check(!page.url().includes('token='), 'the token leaves the address bar after login');
    await waitFor(page, () => document.body.dataset.ready === '1', null, 'the first pair');
    const instruction = await page.textContent('#instruction');
    check(instruction === 'pick the brighter clip', 'the instruction: ' + instruction);

    // Playback: ≥ 3 moments, pixels change, both sides always on the same frame.
    const seen = [];
    for (let i = 0; i < 4; ++i) {
      const s = await sample(page);
      check(s.left.frame === s.right.frame,
            `left and right show one frame (${s.left.frame} vs ${s.right.frame})`);
      seen.push(s);
      await page.waitForTimeout(170);
    }
    check(new Set(seen.map((s) => s.left.sum)).size >= 2, 'the left canvas changes');
    // Scaled up by a whole factor without smoothing: a synthetic frame's three colours (field,
    // square, frame-number block) and no blends between them.
    for (const s of seen) {
      check(s.left.scale === 10 && s.right.scale === 10, 'frames of 32 pixels drawn at 320');
      check(s.left.colours <= 3 && s.right.colours <= 3,
            `no smoothing (${s.left.colours} and ${s.right.colours} colours)`);
    }
    check(new Set(seen.map((s) => s.right.sum)).size >= 2, 'the right canvas changes');
    // Pause and single-step: the step advances by exactly one.
    await page.keyboard.press('p');
    const a = await sample(page);
    await page.keyboard.press('.');
    // The step is drawn on the next animation frame, which a loaded machine may delay.
    await waitFor(page, (s) => Number(document.body.dataset.frame) !== s, a.step, 'the single step');
    await page.waitForTimeout(100);  // a second step would show here if the key stepped twice
    const b = await sample(page);
    check(b.step === a.step + 1 || b.step === 0, `single step (${a.step} → ${b.step})`);
    await page.keyboard.press('p');
    // The timer plays label.fps (30) environment steps a second, times the speed chosen.
    const rate = async (ms) => {
      const p0 = await page.evaluate(() => [Number(document.body.dataset.played), performance.now()]);
      await page.waitForTimeout(ms);
      const p1 = await page.evaluate(() => [Number(document.body.dataset.played), performance.now()]);
      return (p1[0] - p0[0]) / ((p1[1] - p0[1]) / 1000);
    };
    const normal = await rate(1200);
    check(normal > 18 && normal < 42, `1× plays about 30 steps a second (${normal.toFixed(1)})`);
    await page.selectOption('#speed', '4');
    const fast = await rate(800);
    await page.selectOption('#speed', '1');
    check(fast / normal > 2.5 && fast / normal < 6,
          `4× plays about four times as fast (${fast.toFixed(1)} against ${normal.toFixed(1)})`);

    // Answers by the rule, from the screen only; alternate the two keys of each answer.
    const given = new Map();  // pair id → screen choice
    let presses = 0, undone = null, last = null;
    // Answers the pair on screen (never the one just answered, unless `again`): by the keys,
    // or (how = 'click') by the buttons, or (how = 'skip') skipped with `s`.
    const answerOne = async (again, how = 'key') => {
      await waitFor(page, (not) => document.body.dataset.ready === '1' &&
                                   document.body.dataset.pair &&
                                   document.body.dataset.pair !== not,
                    again ? null : String(last), 'a pair to answer');
      const s = await sample(page);
      const choice = how === 'skip' ? 'skip'
                   : s.left.bright > s.right.bright ? 'left'
                   : s.left.bright < s.right.bright ? 'right' : 'equal';
      const keys = { left: ['ArrowLeft', '1'], right: ['ArrowRight', '2'], equal: ['Space', '='],
                     skip: ['s', 's'] };
      const before = await page.evaluate(() => Number(document.body.dataset.given || 0));
      if (how === 'click') await page.click('#btn-' + choice);
      else await page.keyboard.press(keys[choice][presses++ % 2]);
      await waitFor(page, (n) => Number(document.body.dataset.given || 0) === n + 1, before,
                    'the answer to be acknowledged');
      given.set(Number(s.pair), choice);
      last = Number(s.pair);
      return last;
    };
    // Undoes the answer just given (`u`, or how = 'click': the Undo button): the same pair
    // comes back and is answered again the same way.
    const undoAndAnswerAgain = async (id, how) => {
      if (how === 'click') await page.click('#btn-undo');
      else await page.keyboard.press('u');
      await waitFor(page, (n) => Number(document.body.dataset.given) === n - 1, given.size,
                    `the undo (${how})`);
      await waitFor(page, (p) => document.body.dataset.pair === String(p), id,
                    `the pair undone (${how}) to come back`);
      given.delete(id);
      check((await answerOne(true, how)) === id, `the pair undone (${how}) is answered again`);
      return id;
    };
    for (let i = 0; i < 20; ++i) {
      const id = await answerOne();
      if (i === 9) undone = await undoAndAnswerAgain(id, 'key');  // the tenth, with `u`
    }
    // Session 1 is done: the page waits; a second session appears without a reload.
    await waitFor(page, () => !document.getElementById('waiting').hidden, null, 'the wait');
    execFileSync(FIXTURE, ['publish', store, '--pairs', '10', '--seed', '2', '--gold', '3']);
    await waitFor(page, () => document.getElementById('progress').textContent
                                  .includes('Session 2 of 2'), null, 'session 2 to show');
    let clickUndone = null;
    for (let i = 0; i < 13; ++i) {
      if (i === 5 && OUT) {
        await waitFor(page, () => document.body.dataset.ready === '1', null, 'the picture');
        await page.waitForTimeout(250);
        await page.screenshot({ path: OUT });
      }
      const how = i === 2 ? 'skip' : i >= 6 ? 'click' : 'key';
      const id = await answerOne(false, how);
      if (i === 7) clickUndone = await undoAndAnswerAgain(id, 'click');  // the Undo button
    }
    const progress = await page.textContent('#progress');
    check(progress.includes('13 of 13 answered'), 'progress: ' + progress);
    check(errors.length === 0, 'no page errors: ' + errors.join('; '));

    // The store holds exactly these labels, each meaning what the screen showed.
    const dump = JSON.parse(execFileSync(FIXTURE, ['dump', store]).toString());
    const truth = new Map(fs.readFileSync(store + '.truth.jsonl', 'utf8').trim().split('\n')
                            .map((l) => JSON.parse(l)).map((t) => [t.pair_id, t]));
    check(dump.labels.length === 33, 'the store holds 33 labels, not ' + dump.labels.length);
    check(dump.retractions === 2, 'retractions: ' + dump.retractions);
    check(dump.sessions === 2, 'two sessions');
    check(undone !== null && clickUndone !== null, 'one answer undone by `u`, one by the button');
    check(dump.labels.filter((l) => l.choice === 'skip').length === 1, 'one skip');
    for (const l of dump.labels) {
      check(given.get(l.pair_id) === l.choice, `pair ${l.pair_id}: stored ${l.choice}, ` +
                                               `pressed ${given.get(l.pair_id)}`);
      const t = truth.get(l.pair_id);
      const want = l.choice === 'skip' ? 'skip'
                 : t.q_first > t.q_second ? 'first' : t.q_first < t.q_second ? 'second' : 'equal';
      check(l.preference === want, `pair ${l.pair_id}: preference ${l.preference}, truth ${want}`);
    }
    check(new Set(dump.labels.map((l) => l.labeller)).size === 1, 'one labeller: the login');
    // Consistency: the rule answers a gold pair as it answered the original (skips left out).
    // The reward model's agreement: the fixture's model prefers the better segment, so it
    // agrees with every decisive (first / second) label. The page never shows a return.
    const byPair = new Map(dump.labels.map((l) => [l.pair_id, l]));
    const gold = dump.labels.filter((l) => l.gold_of && l.preference !== 'skip' &&
                                           byPair.get(l.gold_of).preference !== 'skip');
    check(dump.labels.filter((l) => l.gold_of).length === 3, 'three gold pairs answered');
    check(gold.length >= 2, 'gold pairs compared: ' + gold.length);
    const decisive = dump.labels.filter((l) => l.preference === 'first' ||
                                               l.preference === 'second').length;
    const want = `Consistency on repeated pairs: ${gold.length} of ${gold.length} · ` +
                 `Reward model agrees with ${decisive} of ${decisive} labels`;
    await waitFor(page, (w) => document.getElementById('quality').textContent === w, want,
                  `the quality line "${want}"`);
    const text = await page.textContent('body');
    check(!/return/i.test(text), 'no return on the page: ' + text);
    console.log(`label page: ok (33 answers, 3 gold, ${dump.labels.filter((l) => l.swapped).length} ` +
                `of them on swapped pairs, 1 skip, 2 undos, ${normal.toFixed(0)} steps/s at 1× and ` +
                `${fast.toFixed(0)} at 4×${OUT ? ', screenshot ' + OUT : ''})`);
  } finally {
    await browser.close();
    child.kill('SIGTERM');
    fs.rmSync(runDir, { recursive: true, force: true });
  }
}

main().catch((e) => {
  console.error(e.stack || String(e));
  process.exit(1);
});
