// The preview under the hand, timed: a slider, a light and the camera each dragged at 60 Hz
// for a few seconds in headless Chromium, and what the page saw meanwhile: images per second
// (all, and full-size), the longest wait between two images, and the latency from a change
// sent to its first image. Run by tests/it/preview_browser.rs as:
//   node rates.mjs URL SLIDER [SECONDS] [SCREENSHOT.png]
// Prints one `rate:` line per control and exits 1 when a drag shows no image at all.
import { chromium } from "playwright-core";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";

const [url, slider, seconds = "4", shot] = process.argv.slice(2);
const PATIENCE = 120000;
const profile = fs.mkdtempSync(path.join(os.tmpdir(), "shadetree-chromium-"));
const context = await chromium.launchPersistentContext(profile, {
  executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
  headless: true,
  viewport: { width: 900, height: 600 },
  args: ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync"],
});

try {
  const page = context.pages()[0] || await context.newPage();
  await page.goto(url);
  const settled = () => page.waitForFunction(
    () => window.preview.pass > 0 && window.preview.pass === window.preview.passes,
    null, { timeout: PATIENCE });
  await settled();

  // Drives `act(i)` every 1/60 s for `ms` inside the page, then reads what the page logged.
  const measure = async (what, act) => {
    await settled();
    const r = await page.evaluate(async ([src, ms]) => {
      const act = eval(src);
      const log = window.preview.log;
      const from = log.length, t0 = performance.now();
      let i = 0;
      await new Promise((done) => {
        const id = setInterval(() => {
          act(i++);
          if (performance.now() - t0 >= ms) { clearInterval(id); done(); }
        }, 1000 / 60);
      });
      const t1 = performance.now();
      const seen = log.slice(from).filter((e) => e.t <= t1);
      let gap = 0, last = t0;
      for (const e of seen) { gap = Math.max(gap, e.t - last); last = e.t; }
      gap = Math.max(gap, t1 - last);
      const lat = seen.map((e) => e.latency).filter((x) => x !== null);
      return {
        sent: i, span: (t1 - t0) / 1000, images: seen.length,
        full: seen.filter((e) => e.full).length, gap,
        latMean: lat.reduce((a, b) => a + b, 0) / Math.max(1, lat.length),
        latMax: Math.max(0, ...lat),
      };
    }, [act.toString(), Number(seconds) * 1000]);
    console.log(`rate: ${what}: ${r.sent} changes sent in ${r.span.toFixed(2)} s; ` +
      `${(r.images / r.span).toFixed(1)} images/s, ${(r.full / r.span).toFixed(1)} full-size/s; ` +
      `max gap ${r.gap.toFixed(0)} ms; latency to first image mean ${r.latMean.toFixed(0)} ms, ` +
      `max ${r.latMax.toFixed(0)} ms`);
    if (r.images === 0) throw new Error(`${what}: no image during the drag`);
    return r;
  };

  // 1. A slider swept back and forth.
  await measure(`slider ${slider}`, (i) => {
    const el = document.querySelector(`input[data-param="${slider}"]`);
    const lo = Number(el.min), hi = Number(el.max), k = (Math.sin(i / 20) + 1) / 2;
    el.value = String(lo + (hi - lo) * (0.2 + 0.6 * k));
    el.dispatchEvent(new Event("input", { bubbles: true }));
  });

  // 2. The first light dragged round the scene on its disk.
  await measure("light", (i) => {
    const c = document.querySelector("canvas.light");
    const r = c.getBoundingClientRect(), a = i / 15;
    const ev = (type) => new PointerEvent(type, {
      bubbles: true, pointerId: 1, clientX: r.left + 60 + 35 * Math.cos(a),
      clientY: r.top + 60 + 35 * Math.sin(a),
    });
    if (i === 0) c.dispatchEvent(ev("pointerdown"));
    c.dispatchEvent(ev("pointermove"));
  });
  await page.evaluate(() => document.querySelector("canvas.light")
    .dispatchEvent(new PointerEvent("pointerup", { bubbles: true, pointerId: 1 })));

  // 3. The camera orbited: a drag on the image, left and right.
  await measure("camera", (i) => {
    const o = document.getElementById("overlay");
    const r = o.getBoundingClientRect();
    const ev = (type) => new PointerEvent(type, {
      bubbles: true, pointerId: 2, button: 0, clientX: r.left + r.width / 2 + 80 * Math.sin(i / 25),
      clientY: r.top + r.height / 2 + 10 * Math.sin(i / 40),
    });
    if (i === 0) o.dispatchEvent(ev("pointerdown"));
    o.dispatchEvent(ev("pointermove"));
  });
  await page.evaluate(() => document.getElementById("overlay")
    .dispatchEvent(new PointerEvent("pointerup", { bubbles: true, pointerId: 2 })));
  await settled();
  if (shot) await page.screenshot({ path: shot });
  console.log("rates: all drags measured");
} finally {
  await context.close();
  fs.rmSync(profile, { recursive: true, force: true });
}
