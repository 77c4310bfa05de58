// Drives headless Chromium over a `shadetree gallery` page the way a user browses it: count
// the cards, type in the search box, pick a node in the filter, fold a card's docs out, click
// a copy button. Run by tests/it/preview_browser.rs as: node gallery.mjs INDEX.html
// [SCREENSHOT.png]. Prints one line per step; exits 1 on the first failed check.
import { chromium } from "playwright-core";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import { pathToFileURL } from "node:url";

const [index, shot] = process.argv.slice(2);
const profile = fs.mkdtempSync(path.join(os.tmpdir(), "shadetree-chromium-"));
const context = await chromium.launchPersistentContext(profile, {
  executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
  headless: true,
  viewport: { width: 1000, height: 700 },
  args: ["--no-sandbox", "--disable-gpu", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync"],
});

function check(ok, what) {
  if (!ok) throw new Error("check failed: " + what);
  console.log("ok: " + what);
}

try {
  const page = context.pages()[0] || await context.newPage();
  await page.goto(pathToFileURL(index).href);
  const visible = () => page.locator("main article:not([hidden])").count();
  const all = await page.locator("main article").count();
  check(all === 4 && await visible() === 4, `every card shows before a search (${await visible()} of ${all})`);
  check(await page.locator("#count").innerText() === "4 of 4", "the count says 4 of 4");

  // Typing narrows the grid to the names that match.
  await page.fill("#search", "cool");
  check(await visible() === 1, `"cool" leaves one card (${await visible()})`);
  check(await page.locator("main article:not([hidden]) h2").innerText() === "cool", "it is the cool preset");
  check(await page.locator("#count").innerText() === "1 of 4", "the count follows");
  await page.fill("#search", "");
  check(await visible() === 4, "clearing the search shows every card again");

  // The node filter: only `rim` calls `facing` (the node `facingRatio`).
  await page.selectOption("#node", "facingRatio");
  check(await visible() === 1 && await page.locator("main article:not([hidden]) h2").innerText() === "rim",
        "the node filter `facingRatio` leaves the rim shader");
  await page.selectOption("#node", "");
  // A tag: the preset folder.
  await page.selectOption("#tag", "preset");
  check(await visible() === 2, `the tag filter \`preset\` leaves the two presets (${await visible()})`);
  await page.selectOption("#tag", "");

  // Docs fold out, the maths laid out.
  const card = page.locator("main article", { has: page.locator("h2", { hasText: /^look$/ }) });
  const details = card.locator("details");
  check(!(await details.evaluate((d) => d.open)), "the docs start folded");
  await card.locator("summary").click();
  check(await details.evaluate((d) => d.open), "clicking the summary opens them");
  check(await card.locator("pre.math").count() === 1, "the indented formula is laid out as a block");
  check(await card.locator(".chips .chip").count() === 1, "the colour parameter has a chip");

  // A copy button says it copied.
  // (held by its element: once it says `copied` the text no longer finds it)
  const button = await card.locator("button", { hasText: "copy command" }).elementHandle();
  await button.click();
  await page.waitForFunction((b) => b.textContent === "copied", button);
  check(true, "copy command answers `copied`");
  if (shot) await page.screenshot({ path: shot, fullPage: true });
  console.log("gallery: all checks passed");
} finally {
  await context.close();
  fs.rmSync(profile, { recursive: true, force: true });
}
