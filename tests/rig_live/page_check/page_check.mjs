// Drives the live view's page (`rig run --live`, rig/live/web/) in headless
// Chromium for tests/rig_live: Debian's chromium through playwright-core (no
// browser download). Opens http://HOST:PORT/ of the rig's live.json URL, then
// samples window.hilrigView (what the page has drawn) every 0.5 s until the
// connection closes (the run ended) or 300 s passed, and saves a screenshot of
// the moment the page had seen the most. Prints one JSON summary on stdout:
//
//   node page_check.mjs URL SCREENSHOT.png [CHROMIUM]
//
// {"title", "samples": [{"t_wall_s", "messages", "events", "mav": {x, y, z, t_s}}],
//  "events": [...], "capabilities": [...], "console_errors": [...], "page_errors": [...]}
// Exit code 0 when the page loaded and connected, 1 otherwise.
import { chromium } from "playwright-core";

const [url, screenshot, executable = "/usr/bin/chromium"] = process.argv.slice(2);
if (!url || !screenshot) {
  console.error("usage: node page_check.mjs ws://HOST:PORT SCREENSHOT.png [CHROMIUM]");
  process.exit(2);
}
const pageUrl = url.replace(/^ws:/, "http:") + "/";
const summary = { title: "", connected: false, samples: [], events: [], capabilities: null,
                  console_errors: [], page_errors: [] };

const browser = await chromium.launch({
  executablePath: executable,
  headless: true,
  args: ["--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage"],
});
let code = 1;
try {
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  page.on("console", (m) => m.type() === "error" && summary.console_errors.push(m.text()));
  page.on("pageerror", (e) => summary.page_errors.push(String(e)));
  await page.goto(pageUrl, { waitUntil: "load", timeout: 20000 });
  summary.title = await page.title();
  await page.waitForFunction(() => window.hilrigView && window.hilrigView.connected,
                             null, { timeout: 20000 });
  summary.connected = true;
  summary.capabilities = await page.evaluate(() => window.hilrigView.capabilities ?? null);
  const started = Date.now();
  let mostEvents = -1;
  for (;;) {
    const s = await page.evaluate(() => {
      const v = window.hilrigView;
      return { connected: v.connected, messages: v.messages, events: v.events.length,
               mav: v.frames.mav1 ?? null };
    });
    summary.samples.push({ t_wall_s: (Date.now() - started) / 1000, messages: s.messages,
                           events: s.events, mav: s.mav });
    // The screenshot of the fullest moment: the page keeps what it drew after the close.
    if (s.events > mostEvents || !s.connected) {
      await page.screenshot({ path: screenshot });
      mostEvents = s.events;
    }
    if (!s.connected || Date.now() - started > 300000) break;
    await page.waitForTimeout(500);
  }
  summary.events = await page.evaluate(() => window.hilrigView.events);
  code = 0;
} catch (e) {
  summary.page_errors.push(`page_check: ${e.message ?? e}`);
} finally {
  await browser.close();
}
process.stdout.write(JSON.stringify(summary) + "\n");
process.exit(code);
