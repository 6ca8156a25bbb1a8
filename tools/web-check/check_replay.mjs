// Drives the live view of a replay (ilm-monitor --replay RUN_DIR --http ...) in headless
// Chromium through its own controls, and prints as JSON what the page showed at each step:
// playing at the start; paused with the play button (its time must stand still); sought with the
// slider to the middle of the run (the state must be the run's at that time); played again for a
// second (the time must advance by about that).
//   node tools/web-check/check_replay.mjs http://127.0.0.1:8090/ [--screenshot FILE (after the seek)]
import { launchChromium } from "./browser.mjs";

const url = process.argv[2];
const shotAt = process.argv.indexOf("--screenshot");
const screenshot = shotAt > 0 ? process.argv[shotAt + 1] : "";
if (!url) {
  console.error("usage: check_replay.mjs URL [--screenshot FILE]");
  process.exit(2);
}
const sleep = (ms) => new Promise((resolve) => setTimeout(resolve, ms));
const browser = await launchChromium();
const snapshot = (page) =>
  page.evaluate(() => ({
    replay: window.ilmLive.replay,
    robot: window.ilmLive.state && window.ilmLive.state.robots[0],
    button: document.getElementById("play").textContent,
    label: document.getElementById("replay-time").textContent,
    bar_visible: !document.getElementById("replay").hidden,
  }));
try {
  const page = await browser.newPage();
  const errors = [];
  page.on("pageerror", (e) => errors.push(String(e)));
  await page.goto(url, { waitUntil: "load", timeout: 10000 });
  await page.waitForFunction(() => window.ilmLive && window.ilmLive.replay && window.ilmLive.field, { timeout: 10000 });
  await sleep(500);
  const result = { started: await snapshot(page) };
  await page.click("#play");  // pause
  await sleep(300);
  result.paused = await snapshot(page);
  await sleep(1000);
  result.paused_later = await snapshot(page);
  const middle = (result.started.replay.start + result.started.replay.end) / 2;
  result.seek_target = middle;
  await page.$eval("#slider", (slider, t) => {
    slider.value = t;
    slider.dispatchEvent(new Event("input"));
  }, middle);
  await sleep(500);
  result.sought = await snapshot(page);
  if (screenshot) await page.screenshot({ path: screenshot });
  await page.click("#play");  // play again
  await sleep(1000);
  result.played = await snapshot(page);
  result.errors = errors;
  console.log(JSON.stringify(result));
} catch (e) {
  console.error(`${url}: ${e.message}`);
  process.exitCode = 1;
} finally {
  await browser.close();
}
