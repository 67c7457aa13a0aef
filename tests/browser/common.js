// What the browser tests share: command-line flags, checks, waiting on the page, and Debian's
// chromium launched headless by playwright-core (never a downloaded browser).
'use strict';

const { chromium } = require('playwright-core');

// The value after --NAME on the command line.
function arg(name, fallback) {
  const i = process.argv.indexOf('--' + name);
  return i > 0 ? process.argv[i + 1] : fallback;
}

function check(cond, msg) {
  if (!cond) throw new Error('check failed: ' + msg);
}

// Waits until fn(a) holds in the page, polling every 20 ms; names `what` when it times out.
async function waitFor(page, fn, a, what, timeout = 15000) {
  try {
    await page.waitForFunction(fn, a, { timeout, polling: 20 });
  } catch (e) {
    throw new Error('timed out waiting for ' + what);
  }
}

function launchChromium() {
  return chromium.launch({
    executablePath: process.env.SEER_CHROMIUM || '/usr/bin/chromium',
    headless: true,
    args: ['--no-sandbox', '--disable-dev-shm-usage'],  // root in a container; small /dev/shm
  });
}

module.exports = { arg, check, waitFor, launchChromium };
