// Headless Chromium for the checks of this folder: Debian's chromium (CHROMIUM overrides the
// path), never a downloaded browser; no sandbox (tests run as root in CI), no GPU, no extensions.
import puppeteer from "puppeteer-core";

export function launchChromium() {
  return puppeteer.launch({
    executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
    headless: true,
    args: ["--no-sandbox", "--disable-gpu", "--no-first-run", "--disable-extensions"],
  });
}
