// live_view.js URL MONITOR_PID OUT_DIR: drives Debian's chromium (headless,
// DevTools protocol through puppeteer-core) on the monitor's live view during
// the demo fleet (test_live_view.sh starts the processes). It writes
// OUT_DIR/ready once the page is live (the driver then starts the plant),
// waits for the fleet's three vehicles, notes the wall time (ms) at which a
// TIP_IMMINENT tile first appears, stops the monitor (SIGSTOP) until the page
// says "stale", resumes it, opens the tipping vehicle's page, and saves
// screenshots; chromium's pid goes to OUT_DIR/chromium.pid. One JSON line of results on stdout; exit 1 on a failure or on
// any error in the browser's console.
'use strict';
const fs = require('fs');
const path = require('path');
const puppeteer = require('puppeteer-core');

const [url, monPid, out] = process.argv.slice(2);
const result = { vehicles: 0, tip_seen_ms: null, tip_vehicle: null, stale_after_ms: null, errors: [] };

function fail(why) {
  result.failure = why;
  console.log(JSON.stringify(result));
  process.exit(1);
}

async function statusIs(page, s, timeout) {
  await page.waitForFunction((want) => document.getElementById('status').dataset.state === want,
    { timeout, polling: 50 }, s);
}

async function main() {
  const browser = await puppeteer.launch({
    executablePath: '/usr/bin/chromium',
    headless: true,
    args: ['--no-sandbox', '--disable-gpu', '--disable-dev-shm-usage', '--no-first-run'],
  });
  // The driver stops the browser by this pid too, should this script be killed.
  fs.writeFileSync(path.join(out, 'chromium.pid'), String(browser.process().pid));
  try {
    const page = await browser.newPage();
    await page.setViewport({ width: 1200, height: 900 });
    page.on('console', (m) => { if (m.type() === 'error') result.errors.push('console: ' + m.text()); });
    page.on('pageerror', (e) => result.errors.push('page: ' + e.message));
    await page.goto(url, { waitUntil: 'load', timeout: 10000 });
    await statusIs(page, 'live', 5000).catch(() => fail('the page never went live'));
    fs.writeFileSync(path.join(out, 'ready'), '');

    await page.waitForFunction(() => document.querySelectorAll('.tile').length >= 3, { timeout: 30000, polling: 50 })
      .catch(() => fail('the page never listed the three vehicles'));
    result.vehicles = await page.$$eval('.tile', (t) => t.length);
    // The predicate runs on every DOM change and notes the wall time it first holds.
    const tip = await page.waitForFunction(() => {
      const t = document.querySelector('.tile.TIP_IMMINENT');
      return t ? { ms: Date.now(), vehicle: t.dataset.vehicle } : null;
    }, { timeout: 30000, polling: 'mutation' }).catch(() => fail('no TIP_IMMINENT tile appeared'));
    const seen = await tip.jsonValue();
    result.tip_seen_ms = seen.ms;
    result.tip_vehicle = Number(seen.vehicle);
    const first = await page.$eval('.tile', (t) => t.dataset.vehicle);
    if (Number(first) !== result.tip_vehicle) fail('the tipping vehicle is not the first tile (worst first)');
    await page.screenshot({ path: path.join(out, 'live_view.png') });

    const t0 = Date.now();
    process.kill(Number(monPid), 'SIGSTOP');
    try {
      await statusIs(page, 'stale', 3000);
      result.stale_after_ms = Date.now() - t0;
      await page.screenshot({ path: path.join(out, 'stale.png') });
    } catch (e) {
      fail('the page did not show "stale" within 3 s of the monitor stopping');
    } finally {
      process.kill(Number(monPid), 'SIGCONT');
    }
    await statusIs(page, 'live', 5000).catch(() => fail('the page did not go live again'));

    await page.goto(url + '#/vehicle/' + result.tip_vehicle, { waitUntil: 'load' });
    await page.waitForFunction((id) => document.getElementById('vehicle-title').textContent.startsWith('vehicle ' + id),
      { timeout: 5000, polling: 100 }, result.tip_vehicle).catch(() => fail('the vehicle page shows nothing'));
    await page.screenshot({ path: path.join(out, 'vehicle.png') });
  } finally {
    await browser.close();
  }
  if (result.errors.length > 0) fail('errors in the browser console');
  console.log(JSON.stringify(result));
}

main().catch((e) => fail(String(e && e.message ? e.message : e)));
