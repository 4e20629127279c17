// Rendered runs in the browser and in Foxglove: `wmaze reproduce lab-single-corner --trials 1 --view` shows each
// camera's image with the panels the pipeline found (JPEG), on the page and on /wmaze/camera (CompressedImage).
import puppeteer from "puppeteer-core";
import wsProtocol from "@foxglove/ws-protocol";
import WebSocket from "ws";
import { Checks, exited, outFile, parseArgs, startWmaze, until } from "./harness.mjs";

const { FoxgloveClient } = wsProtocol;
const args = parseArgs();
const t = new Checks("view camera test");
const errors = [];
const browser = await puppeteer.launch({ executablePath: args.chromium, headless: true,
                                         args: ["--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage"] });
try {
  const page = await browser.newPage();
  await page.setViewport({ width: 1200, height: 1000 });
  page.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
  page.on("pageerror", (e) => errors.push(String(e)));
  const live = await startWmaze(args.wmaze, [
    "reproduce", "lab-single-corner", "--trials", "1", "--view", "127.0.0.1:0", "--view-wait",
    "--out", outFile(args.out, "run"),
  ], outFile(args.out, "reproduce.log"));
  await page.goto(live.url, { waitUntil: "load" });
  const fox = new FoxgloveClient({ ws: new WebSocket(live.url.replace("http://", "ws://"), [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
  const images = [];
  const subs = new Map();
  let cameraChannel = null;
  fox.on("advertise", (list) => {
    for (const c of list) {
      if (c.topic === "/wmaze/camera") { cameraChannel = c; subs.set(fox.subscribe(c.id), c); }
    }
  });
  fox.on("message", ({ subscriptionId, data }) => {
    if (subs.get(subscriptionId)) images.push(JSON.parse(new TextDecoder().decode(data)));
  });
  const shown = await until("camera images on the page", async () => {
    const s = await page.evaluate(() => {
      const imgs = [...document.querySelectorAll("#frames img")];
      return { shown: window.wmazeView.framesShown || 0, sizes: imgs.map((i) => [i.naturalWidth, i.naturalHeight]),
               command: window.wmazeView.hello && window.wmazeView.hello.command };
    });
    return s.shown >= 2 && s.sizes.length === 2 && s.sizes.every(([w, h]) => w > 0 && h > 0) ? s : null;
  }, 90000);
  t.ok(/rendered cameras/.test(shown.command), `the rendered stage is shown ("${shown.command}")`);
  t.ok(shown.sizes.length === 2 && shown.sizes.every(([w, h]) => w >= 320 && h >= 240),
       `the page shows both cameras' images, refreshed (${shown.shown} updates; ${shown.sizes.map((s) => s.join("x")).join(", ")} px)`);
  await page.screenshot({ path: outFile(args.out, "camera.png") });
  await until("Foxglove camera images", async () => images.length >= 2, 30000).catch(() => null);
  const jpeg = images.length ? Buffer.from(images[0].data, "base64") : Buffer.alloc(0);
  t.ok(cameraChannel && cameraChannel.schemaName === "foxglove.CompressedImage" && images.length >= 2 &&
       images.every((m) => m.format === "jpeg" && /^camera[01]$/.test(m.frame_id)) && jpeg[0] === 0xff && jpeg[1] === 0xd8,
       `Foxglove /wmaze/camera (${cameraChannel && cameraChannel.schemaName}): ${images.length} images, frames ${[...new Set(images.map((m) => m.frame_id))].join(" ")}, the first a JPEG of ${jpeg.length} bytes`);
  const code = await exited(live.child, 150000);
  t.ok(code === 0, `wmaze reproduce lab-single-corner --view exits 0 (${code})`);
  const after = await page.evaluate(() => ({ command: window.wmazeView.hello.command, frames: document.querySelectorAll("#frames img").length }));
  t.ok(!/rendered cameras/.test(after.command) && after.frames === 0, `the next stages have no images ("${after.command}", ${after.frames} images)`);
  fox.close();
  t.ok(errors.length === 0, `no console errors (${errors.length}${errors.length ? ": " + errors.join(" | ") : ""})`);
} finally {
  await browser.close();
}
t.finish();
