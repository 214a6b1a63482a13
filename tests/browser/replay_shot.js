// replay_shot.js: a screenshot of one page of tools/replay at a chosen time, following a
// chosen vehicle, with another one selected (its info panel shown): the figure
// docs/figures/replay_example_merge.png of README "Looking at a run".
//
//   node replay_shot.js PAGE.html SHOT.png USER_DATA_DIR T_S FOLLOW_ID [SELECT_ID] [WINDOW_M]
//
// Drives Debian's chromium through playwright-core (as replay_check.js) and prints the
// drawn vehicles as JSON. Exit 1 when the browser or the page failed or an id is unknown.
"use strict";
const path = require("path");
const { chromium } = require("playwright-core");

async function main() {
  const [pageFile, shot, profile, t, follow, select, win] = process.argv.slice(2);
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: "/usr/bin/chromium",
    headless: true,
    args: ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
           "--disable-background-networking", "--disable-component-update", "--disable-sync"],
    viewport: { width: 1400, height: 560 },
    offline: true,
  });
  try {
    const page = context.pages()[0] || (await context.newPage());
    const errors = [];
    page.on("pageerror", e => errors.push(String(e)));
    await page.goto("file://" + path.resolve(pageFile));
    await page.waitForFunction(() => window.replay !== undefined, null, { timeout: 20000 });
    if (win) await page.locator("#window").selectOption(String(win));
    const ok = await page.evaluate(([t, follow, select]) => {
      const r = window.replay;
      let k = 0;
      for (; k < r.frameCount - 1; k++) { r.setFrame(k); if (r.time() >= +t - 1e-6) break; }
      r.setFrame(k);
      return r.follow(follow) && (!select || r.select(select));
    }, [t, follow, select || ""]);
    if (!ok || errors.length) throw new Error("unknown id or page error: " + errors.join("; "));
    await page.screenshot({ path: shot, fullPage: true });
    process.stdout.write(JSON.stringify(await page.evaluate(() => window.replay.drawn())) + "\n");
  } finally {
    await context.close();
  }
}

main().catch(e => {
  process.stderr.write("replay_shot: " + (e && e.stack ? e.stack : e) + "\n");
  process.exit(1);
});
