// Drives headless Chromium against a running `shadetree preview` the way a user meets it:
// edit the graph on disk, break it, move a slider, pick a node. Run by tests/it/preview_browser.rs
// as: node preview.mjs URL LOOK.shade [SCREENSHOT.png]. Prints one line per step; exits 1 on
// the first failed check.
import { chromium } from "playwright-core";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";

const [url, look, shot] = process.argv.slice(2);
const PATIENCE = 60000; // waits, not time limits: nothing here is timed but the printed latency
const profile = fs.mkdtempSync(path.join(os.tmpdir(), "shadetree-chromium-"));
const context = await chromium.launchPersistentContext(profile, {
  executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
  headless: true,
  viewport: { width: 900, height: 560 },
  args: ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync"],
});

function check(ok, what) {
  if (!ok) throw new Error("check failed: " + what);
  console.log("ok: " + what);
}

function save(text) {
  fs.writeFileSync(look + ".saving", text);
  fs.renameSync(look + ".saving", look);
}

try {
  const page = context.pages()[0] || await context.newPage();
  await page.goto(url);
  const state = () => page.evaluate(() => ({ ...window.preview }));
  const finalAfter = (gen, view) => page.waitForFunction(
    ([g, v]) => window.preview.gen > g && window.preview.pass === window.preview.passes &&
                (v === undefined || window.preview.view === v),
    [gen, view], { timeout: PATIENCE });
  // The image as the page shows it, read back through a canvas.
  const pixels = () => page.evaluate(async () => {
    const img = document.getElementById("image");
    await img.decode();
    const c = document.createElement("canvas");
    c.width = img.naturalWidth; c.height = img.naturalHeight;
    const g = c.getContext("2d");
    g.drawImage(img, 0, 0);
    return { src: img.src, data: Array.from(g.getImageData(0, 0, c.width, c.height).data) };
  });
  const differ = (a, b) => a.data.length !== b.data.length || a.data.some((x, i) => x !== b.data[i]);
  // The share of an image's pixels for which `pred([r, g, b])` holds.
  const share = (img, pred) => {
    let n = 0;
    for (let i = 0; i < img.data.length; i += 4) if (pred(img.data.slice(i, i + 3))) n++;
    return n / (img.data.length / 4);
  };
  // Mean Rec. 709 luma of the 8-bit codes, in [0, 1].
  const luma = (img) => {
    let sum = 0;
    for (let i = 0; i < img.data.length; i += 4) {
      sum += 0.2126 * img.data[i] + 0.7152 * img.data[i + 1] + 0.0722 * img.data[i + 2];
    }
    return sum / (img.data.length / 4) / 255;
  };
  // The look lerps from a dark blue (equal red and green) to `lit`, so a pixel's hue says
  // which `lit` it was mixed from: the original orange #e0a040 has red over green, the edited
  // #40e0a0 green over red.
  const greenish = ([r, g, b]) => g > r + 40 && g > b;
  const orangish = ([r, g, b]) => r > g + 40 && r > b;
  // Past the tone boundary (tone above 0.5) of the edited look: green 0.05 -> 0.745 (linear)
  // is 0.40 at the middle of the ramp, 8-bit sRGB 170.
  const isLit = ([r, g, b]) => g > 170;
  const pct = (x) => (100 * x).toFixed(1) + "%";

  await finalAfter(0);
  const first = await pixels();
  check(first.data.length === 48 * 32 * 4, "the page shows the 48x32 render");
  const original = fs.readFileSync(look, "utf8");

  // 1. An edit on disk shows up in place.
  let s = await state();
  const t0 = Date.now();
  save(original.replace("#e0a040", "#40e0a0"));
  await page.waitForFunction((g) => window.preview.gen > g, s.gen, { timeout: PATIENCE });
  console.log(`latency: the first pass of the edit arrived after ${Date.now() - t0} ms`);
  await finalAfter(s.gen);
  const edited = await pixels();
  check(differ(first, edited), "saving the .shade file changes the image");
  const [g0, o0, g1, o1] = [share(first, greenish), share(first, orangish),
                            share(edited, greenish), share(edited, orangish)];
  check(o0 > 0.3 && g0 < 0.01, `before the edit the lit share is orange (orange ${pct(o0)}, green ${pct(g0)})`);
  check(g1 > 0.3 && o1 < 0.01, `after it the edited colour shows and the old one is gone (green ${pct(g1)}, orange ${pct(o1)})`);

  // 2. A syntax error: the diagnostic shows, the old image stays (dimmed).
  s = await state();
  save(original.replace("#e0a040", "#40e0a0").replace("gain * 2.0)", "gain * 2.0"));
  await page.waitForFunction((n) => window.preview.failures > n, s.failures, { timeout: PATIENCE });
  const diag = await page.locator("#diag").innerText();
  check(/look\.shade:3:\d+/.test(diag), "the diagnostic names look.shade:3 (" + diag.split("\n")[0] + ")");
  check(await page.locator("#diag").isVisible(), "the diagnostic is shown");
  check(await page.locator("#image.stale").count() === 1, "the image is dimmed");
  const kept = await pixels();
  check(!differ(edited, kept), "the last good image is kept");
  if (shot) await page.screenshot({ path: shot.replace(/\.png$/, "-error.png") });

  // Fixed again: it recovers.
  s = await state();
  save(original.replace("#e0a040", "#40e0a0"));
  await finalAfter(s.gen);
  check(!(await page.locator("#diag").isVisible()), "fixing the file clears the diagnostic");

  // 3. A slider re-renders.
  s = await state();
  const slider = page.locator('input[data-param="gain"]');
  check(await slider.getAttribute("type") === "range", "gain is a slider");
  await slider.evaluate((el) => { el.value = "0.1"; el.dispatchEvent(new Event("input", { bubbles: true })); });
  await finalAfter(s.gen);
  const slid = await pixels();
  check(differ(edited, slid), "moving the slider changes the image");
  // gain 0.5 -> 0.1 scales the tone by a fifth: darker, and the lit area shrinks.
  const [l0, l1, b0, b1] = [luma(edited), luma(slid), share(edited, isLit), share(slid, isLit)];
  check(l1 < 0.85 * l0, `lowering gain darkens the image (mean luma ${l0.toFixed(3)} -> ${l1.toFixed(3)})`);
  check(b1 < 0.5 * b0, `lowering gain moves the tone boundary: fewer pixels lit (${pct(b0)} -> ${pct(b1)})`);

  // 4. The node picker shows a let binding: a float as grey.
  s = await state();
  await page.selectOption("#view", "tone");
  await finalAfter(s.gen, "tone");
  const tone = await pixels();
  let grey = true, lit = false;
  for (let i = 0; i < tone.data.length; i += 4) {
    const [r, g, b] = tone.data.slice(i, i + 3);
    if (r !== g || g !== b) grey = false;
    if (r > 0) lit = true;
  }
  check(grey && lit && differ(slid, tone), "picking `tone` shows its value in grey");
  check((await page.locator("#status").innerText()).includes("showing tone"), "the status says what is shown");
  if (shot) await page.screenshot({ path: shot });
  console.log("browser: all checks passed");
} finally {
  await context.close();
  fs.rmSync(profile, { recursive: true, force: true });
}
