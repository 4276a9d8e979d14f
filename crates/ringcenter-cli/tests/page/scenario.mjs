// The operator page end to end (issue 15), the same walk in every browser: it starts
// `ringcenter serve` on a loopback ephemeral port, runs a cycle to `ok`, E-stops a second one
// mid-push and resets, kills the service and sees the page reconnect to its successor, and
// checks that the page logged no error. Screenshots of each state go to $SCREENSHOTS.
//
// Each browser has a thin driver that is also the script to run (chromium.mjs: Playwright's
// core package; firefox.mjs: Puppeteer's core package over WebDriver BiDi); a driver gives
// `walk` a page with the few operations below, and everything else the walk reads from the
// page with `evaluate`, so both browsers are asked exactly the same questions.
//
//   RINGCENTER_BIN=target/release/ringcenter SCREENSHOTS=target/page-screenshots/chromium node chromium.mjs
//
// Run by crates/ringcenter-cli/tests/page.rs; every wait is bounded.
import { spawn } from "node:child_process";
import { mkdirSync } from "node:fs";
import { join } from "node:path";
import { setTimeout as sleep } from "node:timers/promises";

// The first service runs a cycle in about 4 s (station time at 4x); its successor, after the
// lost connection, runs at 1.5x so that a push (0.4 to 0.7 s of station time) spans several of
// the stream's 100 ms messages and the E-stop lands mid-push.
const FAST = "4";
const SLOW = "1.5";
export const STEP = 30_000; // the longest any one state may take to appear, ms
const POLL = 50; // ms between two reads of the page while waiting for a state

/// `ringcenter serve` on `bind`; resolves with the process and its URL from the startup line.
function serve(bin, bind, speed) {
  return new Promise((resolve, reject) => {
    const proc = spawn(bin, ["serve", "--bind", bind, "--speed", speed, "--no-record"], { stdio: ["ignore", "pipe", "pipe"] });
    let out = "";
    let err = "";
    const timer = setTimeout(() => reject(new Error("no startup line within 15 s; stderr: " + err)), 15_000);
    proc.stdout.on("data", (d) => {
      out += d;
      const m = out.match(/on (http:\/\/[0-9.]+:\d+\/)/);
      if (m) {
        clearTimeout(timer);
        resolve({ proc, url: m[1] });
      }
    });
    proc.stderr.on("data", (d) => (err += d));
    proc.on("exit", (code) => reject(new Error("ringcenter serve exited with " + code + " before its startup line; stderr: " + err)));
  });
}

function stopped(proc) {
  return new Promise((resolve) => {
    if (proc.exitCode !== null || proc.signalCode !== null) return resolve();
    proc.on("exit", () => resolve());
  });
}

/// An HTTP GET from the test itself (the report link, the cycle's record).
async function get(url) {
  const res = await fetch(url, { signal: AbortSignal.timeout(STEP) });
  return { status: res.status, body: await res.text() };
}

/// The walk's page for a Playwright or Puppeteer `page` (both have these calls alike): its
/// console errors routed to `sink.console(text)`, its uncaught exceptions to
/// `sink.pageError(message)`; `select` is the one call the two spell differently.
export function driven(page, sink, select) {
  page.setDefaultTimeout(STEP);
  page.on("pageerror", (e) => sink.pageError(e.message));
  page.on("console", (m) => {
    if (m.type() === "error") sink.console(m.text());
  });
  return {
    goto: (url) => page.goto(url),
    reload: () => page.reload(),
    evaluate: (fn, arg) => page.evaluate(fn, arg),
    click: (s) => page.locator(s).click(),
    fill: (s, text) => page.locator(s).fill(text),
    select,
    press: (key) => page.keyboard.press(key),
    screenshot: (path) => page.screenshot({ path }),
  };
}

/// The walk, in the browser that `open` launches. `open(sink)` resolves with
/// `{ name, page, close }`, having routed the page's console errors to `sink.console(text)` and
/// its uncaught exceptions to `sink.pageError(message)`; `page` has
///   goto(url), reload(), evaluate(fn, arg), click(selector), fill(selector, text),
///   select(selector, value), press(key), screenshot(path)
/// where a selector is CSS and each action waits (up to STEP) for its element to be actionable.
/// `refused` matches the browser's own console report of a refused WebSocket connection.
export async function walk(open, refused) {
  const BIN = process.env.RINGCENTER_BIN;
  const SHOTS = process.env.SCREENSHOTS || "page-screenshots";
  if (!BIN) throw new Error("RINGCENTER_BIN is not set (the ringcenter binary to serve)");
  mkdirSync(SHOTS, { recursive: true });

  const errors = [];
  let outage = false;
  let log = (...a) => console.log("[page]", ...a);
  let server = null;
  let browser = null;
  let page = null;
  let refusals = 0;
  // While the test has killed the service on purpose, the browser itself reports the refused
  // WebSocket connection (not the page's script): that is the outage, not a fault. Chromium
  // reports it as a console error, Firefox as an error event of the page.
  const isOutage = (text) => {
    if (!(outage && refused.test(text))) return false;
    refusals += 1;
    return true;
  };
  const sink = {
    pageError(message) {
      if (isOutage(message)) return;
      errors.push("page error: " + message);
      log("page error:", message);
    },
    console(text) {
      if (isOutage(text)) return;
      errors.push("console error: " + text);
      log("console error:", text);
    },
  };

  try {
    server = await serve(BIN, "127.0.0.1:0", FAST);
    browser = await open(sink);
    page = browser.page;
    log = (...a) => console.log(`[page ${browser.name}]`, ...a);
    log("service at", server.url);

    const sel = (id) => `[data-testid="${id}"]`;
    const text = (id) => page.evaluate((s) => document.querySelector(s)?.textContent ?? "", sel(id));
    const dataset = (id) => page.evaluate((s) => ({ ...(document.querySelector(s)?.dataset ?? {}) }), sel(id));
    const shot = async (name) => {
      await page.screenshot(join(SHOTS, name + ".png"));
      log("screenshot", name);
    };
    // Reads the page every POLL ms until `ok(value)`; a read that fails (the page between two
    // documents after a reload) is read again. On STEP without it: a screenshot and the last value.
    const until = async (what, read, ok, shotName) => {
      const end = Date.now() + STEP;
      let last;
      let failed = null;
      for (;;) {
        try {
          last = await read();
          failed = null;
          if (ok(last)) return last;
        } catch (e) {
          failed = e;
        }
        if (Date.now() > end) {
          await shot("failed-" + shotName).catch(() => {});
          const why = failed ? "last read failed: " + failed.message.split("\n")[0] : "last read " + JSON.stringify(last);
          throw new Error(`waiting ${STEP / 1000} s for ${what}: ${why}`);
        }
        await sleep(POLL);
      }
    };
    const waitText = (id, ok, what) => until(what, () => text(id), ok, id);
    const waitData = (id, ok, what) => until(what, () => dataset(id), ok, id);
    const waitSelector = (s, what) => until(what, () => page.evaluate((s) => document.querySelector(s) !== null, s), (v) => v, "selector");

    await page.goto(server.url);
    for (const id of ["phase", "verdict", "final-offset-um", "push-table", "polar-history", "revolution-plot", "start", "stop", "estop", "reset", "part-select", "connection"]) {
      const n = await page.evaluate((s) => document.querySelectorAll(s).length, sel(id));
      if (n !== 1) throw new Error(`the page has ${n} elements with data-testid="${id}", not one`);
    }
    await waitText("connection", (t) => t === "connected", "the stream");
    await waitText("station-state", (t) => t === "idle", "an idle station");
    const parts = await page.evaluate((s) => [...document.querySelectorAll(s + " option")].map((o) => o.value), sel("part-select"));
    if (!parts.includes("thesis-part-1")) throw new Error("the part select lacks thesis-part-1: " + parts.join(", "));
    await shot("01-idle");

    // A cycle to its verdict.
    await page.select(sel("part-select"), "thesis-part-1");
    await page.fill(sel("seed"), "1");
    await page.click(sel("start"));
    await waitText("station-state", (t) => t === "running", "the cycle to start");
    await waitData("polar-history", (d) => Number(d.points) >= 2, "two points in the polar history");
    await waitData("revolution-plot", (d) => Number(d.samples) >= 20, "20 samples in the revolution plot");
    await shot("02-running");
    // The first push waits for a full-turn model, which teaches the part's form: from then on
    // (so in the screenshot just taken) the model drawn is the circle plus the learnt form, 36
    // bins of 10 deg. Part 1's form is 0.6 um of 2 UPR and 0.8 um of 3 UPR; the map learns each
    // to within about 0.2 um (and takes in other orders besides), so its RMS is 0.56 um or more,
    // and a zero-mean curve's peak to peak is at least its RMS.
    const formDrawn = (d) => d.model === "circle+form" && d.formBins === "36" && Number(d.formPpUm) > 0.5;
    await waitData("revolution-plot", formDrawn, "the revolution plot to draw the model with the learnt form (36 bins, over 0.5 um peak to peak)");
    // After the first push the models are fitted with the form subtracted: the fit's residual
    // RMS is about the model drawn, and the page says so.
    await waitData("revolution-plot", (d) => d.residualAbout === "circle+form", "the fit's residual about the model with the form");
    await waitText("model-about", (t) => t.includes("about the model with the learnt form"), "the residual RMS stated about the model with the form");
    await waitText("verdict", (t) => t === "ok", "the verdict ok");
    const offset = Number(await text("final-offset-um"));
    const uncertainty = Number(await text("final-uncertainty-um"));
    if (!(Number.isFinite(offset) && offset >= 0 && offset < 2.5)) throw new Error("final offset shown: '" + (await text("final-offset-um")) + "' (want a number of µm under the 2.5 µm tolerance)");
    if (!(Number.isFinite(uncertainty) && uncertainty > 0)) throw new Error("uncertainty shown: '" + (await text("final-uncertainty-um")) + "'");
    const points = Number((await dataset("polar-history")).points);
    const rows = await page.evaluate((s) => document.querySelectorAll(s + " tbody tr").length, sel("push-table"));
    log(`verdict ok, final offset ${offset} ± ${uncertainty} µm, ${points} history points, ${rows} push rows`);
    if (rows < 1 || points !== rows + 1) throw new Error(`the history has ${points} points for ${rows} pushes (want pushes + 1)`);
    await waitSelector(sel("roundness-profile") + " svg", "the roundness profile");
    await waitSelector(sel("report-link") + ":not([hidden])", "the report link");
    const href = await page.evaluate((s) => document.querySelector(s).getAttribute("href"), sel("report-link"));
    const report = await get(new URL(href, server.url).href);
    if (report.status !== 200 || !report.body.includes("Centering cycle")) throw new Error("the report link does not give the report: " + report.status);
    await shot("03-verdict-ok");
    await page.evaluate((s) => document.querySelector(s).scrollIntoView({ block: "start" }), sel("roundness"));
    await shot("04-roundness");
    await page.evaluate(() => window.scrollTo(0, 0));
    // A page opened after the cycle draws it from the snapshot, the learnt form included.
    await page.reload();
    await waitText("connection", (t) => t === "connected", "the stream after a reload");
    await waitData("revolution-plot", formDrawn, "the snapshot's model with the learnt form");
    await waitText("model-about", (t) => t.includes("about the model with the learnt form"), "the snapshot's model and form stated");
    log("revolution plot:", JSON.stringify(await dataset("revolution-plot")));

    // Kill the service; the page says so at once, and finds its successor on the same port.
    const port = new URL(server.url).port;
    outage = true;
    server.proc.kill("SIGKILL");
    await stopped(server.proc);
    await waitText("connection", (t) => t !== "connected", "the lost connection shown");
    await shot("05-connection-lost");
    // The page tries again 0.5 s after the loss, then after another 1 s: staying down for 1.2 s
    // has it meet a refused connection and back off before its successor is there.
    await sleep(1200);
    server = await serve(BIN, "127.0.0.1:" + port, SLOW);
    await waitText("connection", (t) => t === "connected", "the reconnection");
    outage = false;
    log(`reconnected; the browser reported ${refusals} refused connection(s) during the outage`);
    await waitText("station-state", (t) => t === "idle", "the new service's state");
    await shot("06-reconnected");
    // A second cycle, E-stopped mid-push from the keyboard.
    await page.fill(sel("seed"), "3");
    await page.click(sel("start"));
    const during = await waitText("phase", (t) => ["jump_in", "pause", "controlled_move"].includes(t), "a push");
    await page.press("Escape");
    log("E-stop key pressed in phase", during);
    await waitText("station-state", (t) => t === "faulted", "the E-stop's fault");
    await waitText("faults", (t) => t.includes("estop"), "the estop fault shown");
    await waitText("verdict", (t) => t === "not_ok", "the E-stopped cycle's verdict");
    const cycle = JSON.parse((await get(new URL("/api/status", server.url).href)).body);
    const view = JSON.parse((await get(new URL("/api/cycles/" + cycle.cycle_id, server.url).href)).body);
    log(`E-stop reached the target at ${view.estop_at_s} s station time; cycle fault ${cycle.fault && cycle.fault.reason}`);
    if (view.estop_at_s == null) throw new Error("the cycle records no E-stop: " + JSON.stringify(view));
    await shot("07-estop-faulted");
    if (!(await page.evaluate((s) => document.querySelector(s).disabled, sel("start")))) throw new Error("start is enabled while the station is faulted");
    await page.click(sel("reset"));
    await waitText("station-state", (t) => t === "idle", "the reset");
    await shot("08-reset");

    // A controlled stop from the page.
    await page.fill(sel("seed"), "1");
    await page.click(sel("start"));
    await waitText("station-state", (t) => t === "running", "a cycle after the reset");
    await page.click(sel("stop"));
    await waitText("station-state", (t) => t === "idle", "the controlled stop");
    await waitText("verdict", (t) => t === "not_ok", "the stopped cycle's verdict");

    if (errors.length) throw new Error("the page logged errors:\n" + errors.join("\n"));
    log("all states seen; no console errors");
  } catch (e) {
    if (page) await page.screenshot(join(SHOTS, "failed.png")).catch(() => {});
    throw e;
  } finally {
    if (browser) await browser.close().catch(() => {});
    if (server) {
      server.proc.kill("SIGKILL");
      await stopped(server.proc);
    }
  }
}
