// replay_shot.js: a screenshot of one page of tools/replay at a chosen time, following a
// chosen vehicle, with another one selected (its info panel shown): the figure
// docs/figures/replay_example_merge.png of README "Looking at a run".
//
//   node replay_shot.js PAGE.html SHOT.png USER_DATA_DIR T_S FOLLOW_ID [SELECT_ID] [WINDOW_M]
//
// Drives Debian's chromium through playwright-core (replay_page.js, as replay_check.js) and
// prints the drawn vehicles as JSON. Exit 1 when the browser or the page failed or an id is
// unknown.
"use strict";
const { openReplay } = require("./replay_page");

async function main() {
  const [pageFile, shot, profile, t, follow, select, win] = process.argv.slice(2);
  const errors = [];
  const { context, page } = await openReplay(pageFile, profile, 560, page => {
    page.on("pageerror", e => errors.push(String(e)));
  });
  try {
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
