// replay_check.js: drives Debian's chromium through playwright-core over one page written by
// tools/replay, and prints one JSON object of observations on stdout for
// tests/ttest_replay.py, which makes the assertions.
//
//   node replay_check.js PAGE.html SCREENSHOT.png USER_DATA_DIR
//
// Steps: open the page; wait for window.replay; record the vehicles drawn on the canvas at
// frame 0; move the time slider (a real input on the range element); record them again;
// click the centre of one drawn vehicle rectangle (one with a leader) with the mouse;
// read the info panel; press Play and check that time advances; take a screenshot. Exit 0
// when the browser ran (whatever it observed), 1 when it could not be started or the page
// failed.
"use strict";
const { openReplay } = require("./replay_page");

async function main() {
  const [page_file, shot, profile] = process.argv.slice(2);
  const out = { console_errors: [], page_errors: [], requests: [] };
  const { context, page } = await openReplay(page_file, profile, 700, page => {
    page.on("console", m => { if (m.type() === "error") out.console_errors.push(m.text()); });
    page.on("pageerror", e => out.page_errors.push(String(e)));
    // Any request other than the file itself means the page is not self-contained.
    page.on("request", r => out.requests.push(r.url()));
  });
  try {
    out.frame_count = await page.evaluate(() => window.replay.frameCount);
    out.visible0 = await page.evaluate(() => window.replay.visibleVehicles());
    out.drawn0 = await page.evaluate(() => window.replay.drawn());
    out.time0 = await page.evaluate(() => window.replay.time());
    const target = Math.floor(out.frame_count / 2);
    await page.locator("#slider").fill(String(target));
    out.frame1 = await page.evaluate(() => window.replay.frame());
    out.time1 = await page.evaluate(() => window.replay.time());
    out.visible1 = await page.evaluate(() => window.replay.visibleVehicles());
    out.drawn1 = await page.evaluate(() => window.replay.drawn());
    // Click the centre of the rearmost drawn vehicle that has another drawn vehicle ahead
    // in its lane (so it has a leader and the gap is shown), else of any vehicle wholly inside
    // the canvas.
    const box = await page.locator("#main").boundingBox();
    const inside = out.drawn1.filter(d => d.x >= 0 && d.x + d.w <= box.width);
    const led = inside.filter(d => out.drawn1.some(e => e.lane === d.lane &&
                                                        e.pos_m > d.pos_m));
    led.sort((a, b) => a.pos_m - b.pos_m);
    const cand = led.length ? led[0] : inside[0];
    out.clicked = cand ? cand.id : null;
    if (cand) {
      await page.mouse.click(box.x + cand.x + cand.w / 2, box.y + cand.y + cand.h / 2);
    }
    out.selected = await page.evaluate(() => window.replay.selected());
    out.info = await page.locator("#info").innerText();
    // Canvas pixels: count non-background pixels where vehicles were drawn, as a check
    // that is independent of the hook's own bookkeeping.
    out.pixel_hits = await page.evaluate(() => {
      const c = document.getElementById("main"), ctx = c.getContext("2d");
      const dpr = window.devicePixelRatio || 1;
      let hits = 0;
      for (const d of window.replay.drawn()) {
        const px = ctx.getImageData(Math.round((d.x + d.w / 2) * dpr),
                                    Math.round((d.y + d.h / 2) * dpr), 1, 1).data;
        // The road is #5f6368; a vehicle pixel differs from it.
        if (!(px[0] === 0x5f && px[1] === 0x63 && px[2] === 0x68)) hits++;
      }
      return hits;
    });
    await page.screenshot({ path: shot, fullPage: true });
    await page.locator("#play").click();
    await page.waitForTimeout(1500);
    out.playing = await page.evaluate(() => window.replay.playing());
    out.frame_after_play = await page.evaluate(() => window.replay.frame());
    await page.evaluate(() => window.replay.pause());
    process.stdout.write(JSON.stringify(out) + "\n");
  } finally {
    await context.close();
  }
}

main().catch(e => {
  process.stderr.write("replay_check: " + (e && e.stack ? e.stack : e) + "\n");
  process.exit(1);
});
