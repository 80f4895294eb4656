// The replay page (`replay.html` of `shoal run`, `comparison.html` of `shoal compare`) in a real browser: Debian's headless
// Chromium, driven by playwright-core. It loads from disk with no network and no console error;
// it draws a scene; a later frame differs from the first where the vehicles moved; the selected
// vehicle's sonar fan is drawn ahead of it; the slider, the vehicle selector and play change what
// is drawn. Screenshots of each state are kept.
//
//   node replay.test.mjs PATH/TO/replay.html [SCREENSHOT_DIR]
//
// CHROMIUM names the browser (default /usr/bin/chromium).
import { chromium } from "playwright-core";
import { mkdirSync } from "node:fs";
import { join, resolve } from "node:path";
import { pathToFileURL } from "node:url";

const [pagePath, shotDir = "target/browser"] = process.argv.slice(2);
if (!pagePath) {
  console.error("usage: node replay.test.mjs PATH/TO/replay.html [SCREENSHOT_DIR]");
  process.exit(2);
}
mkdirSync(shotDir, { recursive: true });

const failures = [];
const check = (ok, what) => {
  console.log((ok ? "ok   " : "FAIL ") + what);
  if (!ok) failures.push(what);
};

// The flags that work on a machine without a network (see the project's notes on Chromium).
const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
  args: [
    "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
  ],
});
try {
  const context = await browser.newContext({ viewport: { width: 1200, height: 900 } });
  const page = await context.newPage();
  const errors = [];
  const requests = [];
  page.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
  page.on("pageerror", (e) => errors.push(String(e)));
  page.on("request", (r) => { if (!r.url().startsWith("file:")) requests.push(r.url()); });

  await page.goto(pathToFileURL(resolve(pagePath)).href);
  const started = await page
    .waitForFunction(() => window.replay && window.replay.frames > 1, null, { timeout: 10000 })
    .then(() => true, () => false);
  if (!started) {
    check(false, "the page starts" + (errors.length ? ": " + errors.join("; ") : " (no replay after 10 s)"));
    throw new Error("the replay did not start");
  }
  const frames = await page.evaluate(() => window.replay.frames);
  check(frames > 1, `the page holds the run's frames (${frames})`);

  // The scene canvas's pixels, kept in the page under a name, and how many differ between two.
  const keep = (name) => page.evaluate((name) => {
    const c = document.getElementById("scene");
    window[name] = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
  }, name);
  const differing = (a, b) => page.evaluate(([a, b]) => {
    const x = window[a], y = window[b];
    let n = 0;
    for (let i = 0; i < x.length; i += 4) {
      if (x[i] !== y[i] || x[i + 1] !== y[i + 1] || x[i + 2] !== y[i + 2]) n++;
    }
    return n;
  }, [a, b]);
  // Whether the pixels around canvas point `p` differ between two kept images.
  const differsNear = (a, b, p) => page.evaluate(([a, b, p]) => {
    const c = document.getElementById("scene"), x = window[a], y = window[b];
    let n = 0;
    for (let dy = -4; dy <= 4; dy++) for (let dx = -4; dx <= 4; dx++) {
      const X = Math.round(p[0]) + dx, Y = Math.round(p[1]) + dy;
      if (X < 0 || Y < 0 || X >= c.width || Y >= c.height) continue;
      const i = 4 * (Y * c.width + X);
      if (x[i] !== y[i] || x[i + 1] !== y[i + 1] || x[i + 2] !== y[i + 2]) n++;
    }
    return n > 0;
  }, [a, b, p]);
  const drawn = (name) => page.evaluate((name) => {
    const x = window[name];
    let n = 0;
    for (let i = 0; i < x.length; i += 4) if (x[i] < 250 || x[i + 1] < 250 || x[i + 2] < 250) n++;
    return n;
  }, name);

  await keep("first");
  const first = await page.evaluate(() => ({ frame: window.replay.frame(), at: window.replay.canvasPoint(0) }));
  check(first.frame === 0, "it opens at the first frame");
  check((await drawn("first")) > 1000, "the first frame is drawn (obstacles, vehicles, goal)");
  await page.screenshot({ path: join(shotDir, "replay-first.png") });

  // A later frame through the slider.
  const later = Math.floor((frames - 1) * 0.6);
  await page.locator("#slider").fill(String(later));
  const moved = await page.evaluate(() => ({ frame: window.replay.frame(), at: window.replay.canvasPoint(0) }));
  await keep("later");
  check(moved.frame === later, `the slider shows frame ${later} (shows ${moved.frame})`);
  const travelled = Math.hypot(moved.at[0] - first.at[0], moved.at[1] - first.at[1]);
  check(travelled > 20, `the leader is drawn elsewhere at the later frame (${travelled.toFixed(0)} px away)`);
  check(await differsNear("first", "later", moved.at), "the later frame differs from the first where the leader now is");
  check(await differsNear("first", "later", first.at) || travelled <= 20, "and where it was");
  await page.screenshot({ path: join(shotDir, "replay-later.png") });

  // What the selected vehicle knew: its sonar fan, planner's sectors, command and perceived
  // hulls, drawn for it alone, and gone when the box is cleared.
  const hasMinds = await page.locator("#minds").isVisible();
  if (hasMinds) {
    const mind = await page.evaluate(() => window.replay.mind());
    check(mind !== null && mind.v === 0 && mind.sectors > 0, `the fan of vehicle 0 is drawn at the later frame (${JSON.stringify(mind)})`);
    const ahead = await page.evaluate(() => window.replay.mindPoint(20));
    await page.locator("#mind").uncheck();
    await keep("no-mind");
    check((await differing("later", "no-mind")) > 500, "clearing \"what it knew\" takes the fan away");
    check(await differsNear("later", "no-mind", ahead), "the fan lies ahead of the vehicle's sonar");
    await page.locator("#mind").check();
    // Zoomed in on the vehicle for the screenshot (the wheel zooms about the pointer), then back.
    const box = await page.locator("#scene").boundingBox();
    const dpr = await page.evaluate(() => window.devicePixelRatio || 1);
    await page.mouse.move(box.x + moved.at[0] / dpr, box.y + moved.at[1] / dpr);
    await page.mouse.wheel(0, -1200);
    await page.waitForTimeout(100);
    await page.screenshot({ path: join(shotDir, "replay-sonar.png") });
    await page.locator("#fit").click();
  } else {
    console.log("note the page keeps no decisions (a sweep's): no fan to check");
  }

  // Another vehicle selected: its outline and trail are drawn differently.
  const vehicles = await page.locator("#vehicle option").count();
  if (vehicles > 1) {
    await page.selectOption("#vehicle", "1");
    await keep("selected");
    check((await page.evaluate(() => window.replay.selected())) === 1, "the selector selects vehicle 1");
    check((await differing("later", "selected")) > 0, "selecting vehicle 1 changes what is drawn");
    if (hasMinds) {
      const mind = await page.evaluate(() => window.replay.mind());
      check(mind !== null && mind.v === 1, "the fan drawn is vehicle 1's once it is selected");
    }
    await page.screenshot({ path: join(shotDir, "replay-vehicle-1.png") });
  }

  // A comparison: another algorithm's run shown through the run selector.
  const algorithms = await page.locator("#run option").allTextContents();
  if (algorithms.length > 1) {
    await keep("before-run");
    await page.selectOption("#run", algorithms[1]);
    await keep("other-run");
    check((await page.evaluate(() => window.replay.run())) === algorithms[1], `the run selector shows ${algorithms[1]}`);
    check((await differing("before-run", "other-run")) > 0, "showing another algorithm's run changes what is drawn");
    await page.screenshot({ path: join(shotDir, "replay-other-run.png") });
    await page.locator("#overlay").uncheck();
    await keep("alone");
    check((await differing("other-run", "alone")) > 0, "the overlay of the other runs can be turned off");
    await page.selectOption("#run", algorithms[0]);
  } else {
    check(await page.locator("#runs").isHidden(), "a single run has no run selector");
  }

  // Play moves the frame on; pause stops it.
  await page.locator("#slider").fill("0");
  await page.locator("#play").click();
  await page.waitForFunction(() => window.replay.frame() > 0, null, { timeout: 5000 }).catch(() => {});
  await page.locator("#play").click();
  const played = await page.evaluate(() => ({ frame: window.replay.frame(), playing: window.replay.playing() }));
  check(played.frame > 0 && !played.playing, `play moves on and pause stops (frame ${played.frame})`);

  // The address says where to open, and where to go when it changes.
  const fresh = await context.newPage();
  fresh.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
  fresh.on("pageerror", (e) => errors.push(String(e)));
  await fresh.goto(pathToFileURL(resolve(pagePath)).href + `#t=1e9&v=${vehicles > 1 ? 1 : 0}`);
  await fresh.waitForFunction(() => window.replay && window.replay.frames > 1);
  const opened = await fresh.evaluate(() => ({ frame: window.replay.frame(), selected: window.replay.selected() }));
  check(opened.frame === frames - 1, "#t= opens at that time (past the end: the last frame)");
  check(opened.selected === (vehicles > 1 ? 1 : 0), "#v= selects that vehicle");
  await fresh.screenshot({ path: join(shotDir, "replay-last.png") });
  await fresh.evaluate(() => { window.location.hash = "t=0"; });
  await fresh.waitForFunction(() => window.replay.frame() === 0, null, { timeout: 5000 }).catch(() => {});
  check((await fresh.evaluate(() => window.replay.frame())) === 0, "a changed address moves to its time");

  check(errors.length === 0, "no console error" + (errors.length ? ": " + errors.join("; ") : ""));
  check(requests.length === 0, "no request beyond the file" + (requests.length ? ": " + requests.join(", ") : ""));
} finally {
  await browser.close();
}
if (failures.length) {
  console.error(`${failures.length} check(s) failed`);
  process.exit(1);
}
console.log(`replay: every check passed; screenshots in ${shotDir}`);
