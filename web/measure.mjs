// Loads replay pages in headless Chromium (software WebGL) and prints, per page,
// its size and the time from navigation to the first frame drawn, as JSON lines.
//   node web/measure.mjs PAGE.html [PAGE.html ...]
import { statSync } from 'node:fs';
import { resolve } from 'node:path';
import { pathToFileURL } from 'node:url';
import { launchChromium } from './chromium.mjs';

const pages = process.argv.slice(2);
if (pages.length === 0) {
  console.error('measure.mjs: expected one or more replay.html paths');
  process.exit(2);
}
const browser = await launchChromium();
for (const file of pages) {
  const runs = [];
  for (let i = 0; i < 5; ++i) {
    const page = await browser.newPage({ viewport: { width: 1400, height: 900 } });
    await page.route('**/*', (r) => (r.request().url().startsWith('file://') ? r.continue() : r.abort()));
    await page.goto(pathToFileURL(resolve(file)).href);
    await page.waitForFunction(() => document.documentElement.dataset.replayReady === '1', null, { timeout: 60000 });
    runs.push(await page.evaluate(() => window.replay.firstFrameMs));
    await page.close();
  }
  runs.sort((a, b) => a - b);
  console.log(JSON.stringify({ page: file, bytes: statSync(file).size, first_frame_ms_median: Math.round(runs[2]),
    first_frame_ms_min: Math.round(runs[0]), first_frame_ms_max: Math.round(runs[4]) }));
}
await browser.close();
