// Opens the monitor's live view in headless Chromium (Debian's chromium, driven by
// puppeteer-core) and prints, as JSON, what the page received and drew (window.ilmLive) and
// what it shows, so that a test compares it with what the pipeline published:
//   node tools/web-check/check_live_view.mjs http://127.0.0.1:8090/ [--seconds S] [--screenshot FILE]
// Exit status 1 (with the reason on stderr) when the page cannot be opened or never connects.
import { launchChromium } from "./browser.mjs";

const args = process.argv.slice(2);
const url = args[0];
const option = (name, fallback) => {
  const i = args.indexOf(name);
  return i >= 0 && i + 1 < args.length ? args[i + 1] : fallback;
};
const seconds = Number(option("--seconds", "3"));
const screenshot = option("--screenshot", "");
if (!url) {
  console.error("usage: check_live_view.mjs URL [--seconds S] [--screenshot FILE]");
  process.exit(2);
}

const browser = await launchChromium();
try {
  const page = await browser.newPage();
  const errors = [];
  page.on("pageerror", (e) => errors.push(String(e)));
  page.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
  const requests = [];
  page.on("request", (r) => requests.push(r.url()));
  await page.setViewport({ width: 1600, height: 900 });
  await page.goto(url, { waitUntil: "load", timeout: 10000 });
  await page.waitForFunction(() => window.ilmLive && window.ilmLive.connected && window.ilmLive.field, { timeout: 10000 });
  const start = await page.evaluate(() => ({ states: window.ilmLive.states, draws: window.ilmLive.draws, at: performance.now() }));
  await new Promise((resolve) => setTimeout(resolve, seconds * 1000));
  const seen = await page.evaluate((start) => {
    const live = window.ilmLive;
    const elapsed = (performance.now() - start.at) / 1000;
    const canvas = document.getElementById("field");
    const pixels = canvas.getContext("2d").getImageData(0, 0, canvas.width, canvas.height).data;
    let blue = 0;  // the fused pose's colour, #40c4ff
    for (let i = 0; i < pixels.length; i += 4)
      if (Math.abs(pixels[i] - 0x40) < 8 && Math.abs(pixels[i + 1] - 0xc4) < 8 && Math.abs(pixels[i + 2] - 0xff) < 8) ++blue;
    return {
      connected: live.connected,
      landmarks: live.field.landmarks.length,
      field: live.field.dimensions,
      messages: live.messages,
      states_per_second: (live.states - start.states) / elapsed,
      draws_per_second: (live.draws - start.draws) / elapsed,
      state: live.state,
      drawn_time: live.drawnTime,
      trail_points: live.trail.length,
      fused_pixels: blue,
      robots_text: [...document.querySelectorAll("#robots .robot")].map((e) => e.textContent),
      processes_text: [...document.querySelectorAll("#processes tr")].map((e) => e.textContent),
      events_text: [...document.querySelectorAll("#events li")].map((e) => e.textContent),
    };
  }, start);
  seen.errors = errors;
  seen.requests = requests;
  if (screenshot) await page.screenshot({ path: screenshot });
  console.log(JSON.stringify(seen));
} catch (e) {
  console.error(`${url}: ${e.message}`);
  process.exitCode = 1;
} finally {
  await browser.close();
}
