// replay_page.js: what the browser drivers replay_check.js and replay_shot.js share: start
// Debian's chromium through playwright-core and open one page written by tools/replay.
"use strict";
const path = require("path");
const { chromium } = require("playwright-core");

// Starts headless /usr/bin/chromium, offline, with its profile in userDataDir and a
// viewport 1400 px wide and `height` px high; calls before(page) when given (listeners that
// must see the page load), opens pageFile and waits up to 20 s for window.replay. Resolves
// to { context, page }; the caller closes context (it is closed here when opening fails).
async function openReplay(pageFile, userDataDir, height, before) {
  const context = await chromium.launchPersistentContext(userDataDir, {
    executablePath: "/usr/bin/chromium",
    headless: true,
    args: ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
           "--disable-background-networking", "--disable-component-update", "--disable-sync"],
    viewport: { width: 1400, height: height },
    offline: true,
  });
  try {
    const page = context.pages()[0] || (await context.newPage());
    if (before) before(page);
    await page.goto("file://" + path.resolve(pageFile));
    await page.waitForFunction(() => window.replay !== undefined, null, { timeout: 20000 });
    return { context, page };
  } catch (e) {
    await context.close();
    throw e;
  }
}

module.exports = { openReplay };
