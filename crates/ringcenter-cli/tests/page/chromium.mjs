// The operator page's walk (scenario.mjs) in headless Chromium: Playwright's core package
// driving Debian's `chromium` (never a browser of Playwright's own).
//
//   RINGCENTER_BIN=target/release/ringcenter SCREENSHOTS=target/page-screenshots/chromium node chromium.mjs
import { chromium } from "playwright-core";
import { walk, driven } from "./scenario.mjs";

const CHROMIUM = process.env.CHROMIUM || "/usr/bin/chromium";

async function open(sink) {
  const browser = await chromium.launch({ executablePath: CHROMIUM, headless: true, args: ["--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage"] });
  const page = await browser.newPage({ viewport: { width: 1920, height: 1080 } });
  return {
    name: "chromium " + browser.version(),
    close: () => browser.close(),
    page: driven(page, sink, (s, value) => page.locator(s).selectOption(value)),
  };
}

// Chromium's own report of the refused WebSocket while the service is down on purpose.
await walk(open, /WebSocket connection|ERR_CONNECTION_REFUSED|Failed to load resource/);
