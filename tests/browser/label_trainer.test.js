// Browser test of a person labelling for a running trainer (issue 20), in Debian's chromium,
// headless, driven by playwright-core (never a downloaded browser):
//   1. `seer train ... pref.teacher=human` (a small chain task, 3 sessions of 10 pairs, no gold
//      pairs) waits for its first session; `seer label serve` serves the run's store, with the
//      run's own instruction (pref.human_instruction from its config.yaml, no --instruction);
//   2. the page answers as a person would, with the keyboard and a scripted rule (every third
//      pair right, the others left, every seventh "about the same"), alternating the two keys
//      of each answer; it undoes one answer and gives the opposite one;
//   3. the trainer reads each session as it closes and goes on to the end;
//   4. the store then holds exactly the 30 answers given (one retraction), and the trainer holds
//      exactly those labels: feedback.csv's per-session and cumulative counts of first, second
//      and equal equal the store's preferences (the page's sides with the swap undone).
//
// node label_trainer.test.js --seer BIN --fixture BIN
'use strict';

const { spawn, execFileSync } = require('child_process');
const fs = require('fs');
const os = require('os');
const path = require('path');
const common = require('./common');
const { arg, check, launchChromium } = common;
// A session comes only after the trainer's reward update: wait up to 30 s.
const waitFor = (page, fn, a, what) => common.waitFor(page, fn, a, what, 30000);

const SEER = arg('seer');
const FIXTURE = arg('fixture');
const PAIRS_PER_SESSION = 10;
const SESSIONS = 3;


async function until(fn, what, ms = 30000) {
  const end = Date.now() + ms;
  while (Date.now() < end) {
    if (fn()) return;
    await new Promise((r) => setTimeout(r, 50));
  }
  throw new Error('timed out waiting for ' + what);
}


function readCsv(file) {
  const [head, ...rows] = fs.readFileSync(file, 'utf8').trim().split('\n');
  const cols = head.split(',');
  return rows.map((r) => Object.fromEntries(r.split(',').map((v, i) => [cols[i], v])));
}

async function main() {
  check(SEER && FIXTURE, 'usage: --seer BIN --fixture BIN');
  const work = fs.mkdtempSync(path.join(os.tmpdir(), 'seer-browser-trainer-'));
  const run = path.join(work, 'debug-chain-8', 'seer', 'run');
  const store = path.join(run, 'labels.sqlite');
  const trainer = spawn(SEER, [
    'train', 'task=debug-chain-8', 'method=seer', 'seed=3', 'train.steps=1500',
    'train.seed_steps=200', 'train.unsup_steps=0', 'train.eval_every=500',
    'train.eval_episodes=2', 'train.value_states=0', 'pref.feedback_every=300',
    `pref.budget=${PAIRS_PER_SESSION * SESSIONS}`, `pref.sessions=${SESSIONS}`,
    'pref.segment=8', 'pref.reward_epochs=5', 'pref.heldout_pairs=0', 'agent.batch=32',
    'pref.teacher=human', 'pref.human_timeout=0', 'pref.human_gold_rate=0',
    'pref.human_instruction=a scripted rule stands in for taste', `runs_dir=${work}`, 'name=run'], { stdio: ['ignore', 'pipe', 'pipe'] });
  let trainerLog = '', trainerExit = null;
  trainer.stdout.on('data', (d) => { trainerLog += d; });
  trainer.stderr.on('data', (d) => { trainerLog += d; });
  trainer.on('exit', (code) => { trainerExit = code; });
  let server = null, browser = null;
  try {
    await until(() => fs.existsSync(store) || trainerExit !== null, 'the run\'s store');
    check(trainerExit === null, 'the trainer exited early: ' + trainerLog);
    // No --instruction: the server reads the run's own (pref.human_instruction, config.yaml).
    server = spawn(SEER, ['label', 'serve', run, '--port', '0', '--rate', '1000'],
                   { stdio: ['ignore', 'pipe', 'inherit'] });
    let out = '';
    server.stdout.on('data', (d) => { out += d; });
    await until(() => /token=[0-9a-f]{32}/.test(out), 'the login URL');
    const url = out.match(/http:\/\/127\.0\.0\.1:\d+\/login\?token=[0-9a-f]{32}/)[0];

    browser = await launchChromium();
    const page = await browser.newPage({ viewport: { width: 800, height: 720 } });
    const errors = [];
    page.on('pageerror', (e) => errors.push(String(e)));
    await page.goto(url);
    await waitFor(page, () => document.getElementById('instruction').textContent ===
                              'a scripted rule stands in for taste', null,
                  "the run's instruction from its config.yaml");

    const given = new Map();  // pair id → screen choice
    const keys = { left: ['ArrowLeft', '1'], right: ['ArrowRight', '2'], equal: ['Space', '='] };
    let presses = 0, count = 0, last = null, undone = null;
    const press = async (choice) => {
      const before = await page.evaluate(() => Number(document.body.dataset.given || 0));
      await page.keyboard.press(keys[choice][presses++ % 2]);
      await waitFor(page, (n) => Number(document.body.dataset.given || 0) !== n, before,
                    'the answer to be acknowledged');
    };
    const current = async (notId) => {
      await waitFor(page, (not) => document.body.dataset.ready === '1' &&
                                   document.body.dataset.pair &&
                                   document.body.dataset.pair !== not,
                    notId === null ? null : String(notId), 'a pair to answer');
      return Number(await page.evaluate(() => document.body.dataset.pair));
    };
    while (given.size < PAIRS_PER_SESSION * SESSIONS) {
      const id = await current(last);
      const choice = count % 7 === 6 ? 'equal' : count % 3 === 0 ? 'right' : 'left';
      ++count;
      await press(choice);
      given.set(id, choice);
      last = id;
      if (given.size === 5 && undone === null) {
        // Undo the fifth answer: the pair comes back and gets the opposite side.
        await page.keyboard.press('u');
        await waitFor(page, (p) => document.body.dataset.pair === String(p), id,
                      'the undone pair to come back');
        undone = id;
        const again = choice === 'left' ? 'right' : 'left';
        await press(again);
        given.set(id, again);
      }
    }
    await until(() => trainerExit !== null, 'the trainer to finish', 120000);
    check(trainerExit === 0, 'the trainer failed: ' + trainerLog);
    check(errors.length === 0, 'no page errors: ' + errors.join('; '));

    // The store: exactly the answers given, one retraction.
    const dump = JSON.parse(execFileSync(FIXTURE, ['dump', store]).toString());
    check(dump.labels.length === given.size, `the store holds ${dump.labels.length} labels`);
    check(dump.retractions === 1, 'retractions: ' + dump.retractions);
    check(dump.sessions === SESSIONS, 'sessions: ' + dump.sessions);
    const perSession = new Map();
    for (const l of dump.labels) {
      check(given.get(l.pair_id) === l.choice,
            `pair ${l.pair_id}: stored ${l.choice}, pressed ${given.get(l.pair_id)}`);
      const want = l.choice === 'equal' ? 'equal'
                 : (l.choice === 'left') !== l.swapped ? 'first' : 'second';
      check(l.preference === want, `pair ${l.pair_id}: ${l.preference}, screen meant ${want}`);
      const c = perSession.get(l.session_id) || { first: 0, second: 0, equal: 0 };
      c[l.preference] += 1;
      perSession.set(l.session_id, c);
    }
    // The trainer: feedback.csv's counts are cumulative over the sessions.
    const fb = readCsv(path.join(run, 'feedback.csv'));
    check(fb.length === SESSIONS, `feedback.csv has ${fb.length} sessions`);
    const total = { first: 0, second: 0, equal: 0 };
    [...perSession.keys()].sort((a, b) => a - b).forEach((sid, i) => {
      const c = perSession.get(sid);
      for (const k of Object.keys(total)) total[k] += c[k];
      check(Number(fb[i].labels) === PAIRS_PER_SESSION, `session ${i + 1}: ${fb[i].labels} labels`);
      for (const k of Object.keys(total)) {
        check(Number(fb[i][k]) === total[k],
              `session ${i + 1}: trainer's ${k} ${fb[i][k]}, store's ${total[k]}`);
      }
    });
    const evals = readCsv(path.join(run, 'eval.csv'));
    check(Number(evals[evals.length - 1].labeled_feedback) === given.size,
          'the trainer counts every label once');
    console.log(`label page with a trainer: ok (${given.size} labels in ${SESSIONS} sessions, ` +
                `1 undo; trainer first/second/equal ${total.first}/${total.second}/${total.equal})`);
  } finally {
    if (browser) await browser.close();
    if (server) server.kill('SIGTERM');
    if (trainerExit === null) trainer.kill('SIGKILL');
    fs.rmSync(work, { recursive: true, force: true });
  }
}

main().catch((e) => {
  console.error(e.stack || String(e));
  process.exit(1);
});
