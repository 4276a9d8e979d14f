// The operator page end to end in a real headless Chromium (issue 15): it starts
// `ringcenter serve` on a loopback ephemeral port, runs a cycle to `ok`, E-stops a second one
// mid-push and resets, kills the service and sees the page reconnect to its successor, and
// checks that the page logged no error. Screenshots of each state go to $SCREENSHOTS.
//
//   RINGCENTER_BIN=target/release/ringcenter SCREENSHOTS=target/page-screenshots node page.mjs
//
// Run by crates/ringcenter-cli/tests/page.rs; every wait is bounded.
import { spawn } from "node:child_process";
import { mkdirSync } from "node:fs";
import { join } from "node:path";
import { chromium } from "playwright-core";

const BIN = process.env.RINGCENTER_BIN;
const SHOTS = process.env.SCREENSHOTS || "page-screenshots";
const CHROMIUM = process.env.CHROMIUM || "/usr/bin/chromium";
// The first service runs a cycle in about 4 s (station time at 4x); its successor, after the
// lost connection, runs at 1.5x so that a push (0.4 to 0.7 s of station time) spans several of
// the stream's 100 ms messages and the E-stop lands mid-push.
const FAST = "4";
const SLOW = "1.5";
const STEP = 30_000; // the longest any one state may take to appear, ms

if (!BIN) throw new Error("RINGCENTER_BIN is not set (the ringcenter binary to serve)");
mkdirSync(SHOTS, { recursive: true });

/// `ringcenter serve` on `bind`; resolves with the process and its URL from the startup line.
function serve(bind, speed) {
  return new Promise((resolve, reject) => {
    const proc = spawn(BIN, ["serve", "--bind", bind, "--speed", speed, "--no-record"], { stdio: ["ignore", "pipe", "pipe"] });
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

const errors = [];
let outage = false;
const log = (...a) => console.log("[page]", ...a);
let server = null;
let browser = null;
let page = null;

try {
  server = await serve("127.0.0.1:0", FAST);
  log("service at", server.url);
  browser = await chromium.launch({ executablePath: CHROMIUM, headless: true, args: ["--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage"] });
  page = await browser.newPage({ viewport: { width: 1920, height: 1080 } });
  page.setDefaultTimeout(STEP);
  page.on("pageerror", (e) => {
    errors.push("page error: " + e.message);
    log("page error:", e.message);
  });
  page.on("console", (m) => {
    if (m.type() !== "error") return;
    // While the test has killed the service on purpose, the browser itself reports the
    // refused WebSocket connection (not the page's script): that is the outage, not a fault.
    if (outage && /WebSocket connection|ERR_CONNECTION_REFUSED|Failed to load resource/.test(m.text())) return;
    errors.push("console error: " + m.text());
  });
  const tid = (id) => page.locator(`[data-testid="${id}"]`);
  const text = (id) => tid(id).textContent();
  const shot = async (name) => {
    await page.screenshot({ path: join(SHOTS, name + ".png"), fullPage: false });
    log("screenshot", name);
  };
  const waitText = (id, pred, what) =>
    page.waitForFunction(
      ([id, src]) => new Function("t", "return " + src)(document.querySelector(`[data-testid="${id}"]`)?.textContent ?? ""),
      [id, pred],
      { timeout: STEP, polling: 50 },
    ).catch(async (e) => {
      await shot("failed-" + id);
      throw new Error(`waiting for ${what}: ${id} is '${await text(id)}' (${e.message.split("\n")[0]})`);
    });

  await page.goto(server.url);
  for (const id of ["phase", "verdict", "final-offset-um", "push-table", "polar-history", "revolution-plot", "start", "stop", "estop", "reset", "part-select", "connection"]) {
    if ((await tid(id).count()) !== 1) throw new Error(`the page has no single data-testid="${id}"`);
  }
  await waitText("connection", "t === 'connected'", "the stream");
  await waitText("station-state", "t === 'idle'", "an idle station");
  const parts = await tid("part-select").locator("option").allTextContents();
  if (!parts.includes("thesis-part-1")) throw new Error("the part select lacks thesis-part-1: " + parts.join(", "));
  await shot("01-idle");

  // A cycle to its verdict.
  await tid("part-select").selectOption("thesis-part-1");
  await tid("seed").fill("1");
  await tid("start").click();
  await waitText("station-state", "t === 'running'", "the cycle to start");
  await page.waitForFunction(() => Number(document.querySelector('[data-testid="polar-history"]').dataset.points) >= 2, null, { timeout: STEP });
  await page.waitForFunction(() => Number(document.querySelector('[data-testid="revolution-plot"]').dataset.samples) >= 20, null, { timeout: STEP });
  await shot("02-running");
  await waitText("verdict", "t === 'ok'", "the verdict ok");
  const offset = Number(await text("final-offset-um"));
  const uncertainty = Number(await text("final-uncertainty-um"));
  if (!(Number.isFinite(offset) && offset >= 0 && offset < 2.5)) throw new Error("final offset shown: '" + (await text("final-offset-um")) + "' (want a number of µm under the 2.5 µm tolerance)");
  if (!(Number.isFinite(uncertainty) && uncertainty > 0)) throw new Error("uncertainty shown: '" + (await text("final-uncertainty-um")) + "'");
  const points = Number(await tid("polar-history").getAttribute("data-points"));
  const rows = await tid("push-table").locator("tbody tr").count();
  log(`verdict ok, final offset ${offset} ± ${uncertainty} µm, ${points} history points, ${rows} push rows`);
  if (rows < 1 || points !== rows + 1) throw new Error(`the history has ${points} points for ${rows} pushes (want pushes + 1)`);
  await page.locator('[data-testid="roundness-profile"] svg').waitFor({ timeout: STEP });
  await page.locator('[data-testid="report-link"]:not([hidden])').waitFor({ timeout: STEP });
  const report = await page.request.get(new URL(await tid("report-link").getAttribute("href"), server.url).href);
  if (report.status() !== 200 || !(await report.text()).includes("Centering cycle")) throw new Error("the report link does not give the report: " + report.status());
  await shot("03-verdict-ok");
  await tid("roundness").scrollIntoViewIfNeeded();
  await shot("04-roundness");
  await page.evaluate(() => window.scrollTo(0, 0));

  // Kill the service; the page says so at once, and finds its successor on the same port.
  const port = new URL(server.url).port;
  outage = true;
  server.proc.kill("SIGKILL");
  await stopped(server.proc);
  await waitText("connection", "t !== 'connected'", "the lost connection shown");
  await shot("05-connection-lost");
  server = await serve("127.0.0.1:" + port, SLOW);
  await waitText("connection", "t === 'connected'", "the reconnection");
  outage = false;
  await waitText("station-state", "t === 'idle'", "the new service's state");
  await shot("06-reconnected");
  // A second cycle, E-stopped mid-push from the keyboard.
  await tid("seed").fill("3");
  await tid("start").click();
  await waitText("phase", "['jump_in', 'pause', 'controlled_move'].includes(t)", "a push");
  const during = await text("phase");
  await page.keyboard.press("Escape");
  log("E-stop key pressed in phase", during);
  await waitText("station-state", "t === 'faulted'", "the E-stop's fault");
  await waitText("faults", "t.includes('estop')", "the estop fault shown");
  await waitText("verdict", "t === 'not_ok'", "the E-stopped cycle's verdict");
  const cycle = await (await page.request.get(new URL("/api/status", server.url).href)).json();
  const view = await (await page.request.get(new URL("/api/cycles/" + cycle.cycle_id, server.url).href)).json();
  log(`E-stop reached the target at ${view.estop_at_s} s station time; cycle fault ${cycle.fault && cycle.fault.reason}`);
  if (view.estop_at_s == null) throw new Error("the cycle records no E-stop: " + JSON.stringify(view));
  await shot("07-estop-faulted");
  const startRefused = await tid("start").isDisabled();
  if (!startRefused) throw new Error("start is enabled while the station is faulted");
  await tid("reset").click();
  await waitText("station-state", "t === 'idle'", "the reset");
  await shot("08-reset");

  // A controlled stop from the page.
  await tid("seed").fill("1");
  await tid("start").click();
  await waitText("station-state", "t === 'running'", "a cycle after the reset");
  await tid("stop").click();
  await waitText("station-state", "t === 'idle'", "the controlled stop");
  await waitText("verdict", "t === 'not_ok'", "the stopped cycle's verdict");

  if (errors.length) throw new Error("the page logged errors:\n" + errors.join("\n"));
  log("all states seen; no console errors");
} catch (e) {
  if (page) await page.screenshot({ path: join(SHOTS, "failed.png") }).catch(() => {});
  throw e;
} finally {
  if (browser) await browser.close().catch(() => {});
  if (server) {
    server.proc.kill("SIGKILL");
    await stopped(server.proc);
  }
}
