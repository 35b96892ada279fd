// The fitting page in a real browser (issue 15): headless Chromium driven by puppeteer-core opens
// the page served by `vfit serve`, waits for the first drape, moves the bust slider, waits for the
// new one, and checks that the canvas is not blank and that the recommended size and the table
// are there and updated; saves a screenshot. Usage: node browser_test.mjs URL SCREENSHOT.png
import puppeteer from "puppeteer-core";

const [url, shot] = process.argv.slice(2);
const fail = (m) => { console.error("FAIL: " + m); process.exit(1); };
const browser = await puppeteer.launch({
  executablePath: process.env.CHROMIUM || "/usr/bin/chromium", headless: "new",
  args: ["--no-sandbox", "--use-gl=swiftshader", "--enable-unsafe-swiftshader", "--ignore-gpu-blocklist"],
});
try {
  const page = await browser.newPage();
  await page.setViewport({ width: 1200, height: 760 });
  const errors = [];
  page.on("pageerror", (e) => errors.push(String(e)));
  await page.goto(url, { waitUntil: "load", timeout: 60000 });
  await page.waitForFunction(() => window.vfitState && window.vfitState.responses >= 1, { timeout: 60000 });
  const nonBlank = () => page.evaluate(() => {
    const c = document.getElementById("canvas");
    const t = document.createElement("canvas");
    t.width = 200; t.height = 200;
    const g = t.getContext("2d");
    g.drawImage(c, 0, 0, 200, 200);
    const d = g.getImageData(0, 0, 200, 200).data;
    let n = 0, coloured = 0;
    for (let i = 0; i < d.length; i += 4) {
      if (d[i] < 245 || d[i + 1] < 245 || d[i + 2] < 245) n++;
      if (Math.abs(d[i] - d[i + 2]) > 60) coloured++;  // the map's blues and reds
    }
    return { n, coloured };
  });
  const first = await nonBlank();
  if (first.n < 2000) fail("the canvas is blank (" + first.n + " drawn pixels of 40000)");
  if (first.coloured < 200) fail("no fit map colours on the garment (" + first.coloured + ")");
  const before = await page.evaluate(() => ({ rec: document.getElementById("recommended-size")?.textContent,
    table: document.getElementById("table").innerHTML, responses: window.vfitState.responses, full: window.vfitState.fullResponses }));
  if (!before.rec) fail("no recommended size");
  if ((before.table.match(/<tr>/g) || []).length < 4) fail("the region table has too few rows");
  // Move the bust slider to its largest value; the page must show the new drape.
  const t0 = Date.now();
  await page.evaluate(() => {
    const s = document.getElementById("bust");
    s.value = s.max;
    s.dispatchEvent(new Event("input"));
  });
  await page.waitForFunction((n) => window.vfitState.responses > n && !window.vfitState.inFlight, { timeout: 30000 }, before.responses);
  const wall = Date.now() - t0;
  // Then the table and the recommendation for every size.
  await page.waitForFunction((n) => window.vfitState.fullResponses > n && !window.vfitState.inFlight, { timeout: 30000 }, before.full);
  const after = await page.evaluate(() => ({ rec: document.getElementById("recommended-size").textContent,
    table: document.getElementById("table").innerHTML, roundTrip: window.vfitState.lastRoundTripMs,
    status: document.getElementById("status").textContent }));
  if (after.table === before.table) fail("the table did not change after the slider moved");
  if ((await nonBlank()).n < 2000) fail("the canvas went blank");
  if (errors.length) fail("page errors: " + errors.join("; "));
  // A few more slider moves for the end-to-end time.
  const times = [];
  for (const v of [80, 86, 92, 98, 104]) {
    const n = await page.evaluate(() => window.vfitState.responses);
    await page.evaluate((v) => { const s = document.getElementById("bust"); s.value = v; s.dispatchEvent(new Event("input")); }, v);
    await page.waitForFunction((n) => window.vfitState.responses > n, { timeout: 30000 }, n);
    times.push(await page.evaluate(() => window.vfitState.lastRoundTripMs));
    await new Promise((ok) => setTimeout(ok, 400));  // the full report after the move
  }
  times.sort((a, b) => a - b);
  await page.screenshot({ path: shot });
  console.log(`recommended ${before.rec} → ${after.rec} (bust at the slider's maximum); ${after.status}`);
  console.log(`slider move → new drape of the shown size on screen: median ${times[2].toFixed(0)} ms, max ${times[4].toFixed(0)} ms (first move ${wall} ms wall)`);
  console.log("browser: ok; screenshot " + shot);
} finally {
  await browser.close();
}
