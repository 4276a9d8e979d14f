// The operator page's walk (scenario.mjs) in headless Firefox: Puppeteer's core package
// driving Debian's `firefox-esr` over WebDriver BiDi, the protocol a stock Firefox speaks
// (Playwright would need a patched Firefox build of its own).
//
//   RINGCENTER_BIN=target/release/ringcenter SCREENSHOTS=target/page-screenshots/firefox node firefox.mjs
import puppeteer from "puppeteer-core";
import { walk, driven, STEP } from "./scenario.mjs";

const FIREFOX = process.env.FIREFOX || "/usr/bin/firefox-esr";

async function open(sink) {
  const browser = await puppeteer.launch({
    browser: "firefox",
    protocol: "webDriverBiDi",
    executablePath: FIREFOX,
    headless: true,
    defaultViewport: { width: 1920, height: 1080 },
    timeout: STEP,
  });
  const page = await browser.newPage();
  return {
    name: await browser.version(),
    close: () => browser.close(),
    page: driven(page, sink, async (s, value) => {
      const chosen = await page.select(s, value);
      if (!chosen.includes(value)) throw new Error(`${s} has no option ${value}`);
    }),
  };
}

// Firefox's own report of the refused WebSocket while the service is down on purpose.
await walk(open, /can.t establish a connection to the server at ws:\/\//);
