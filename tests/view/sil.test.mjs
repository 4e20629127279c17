// `wmaze sim-run --view` in the browser and in Foxglove: what the links report (frame counters, the sonar ring,
// the IR detector) is on the page, drawn as rays, and on the Foxglove channel /wmaze/links; the robot moves.
import puppeteer from "puppeteer-core";
import wsProtocol from "@foxglove/ws-protocol";
import WebSocket from "ws";
import { Checks, exited, outFile, parseArgs, sleep, startWmaze, until } from "./harness.mjs";

const { FoxgloveClient } = wsProtocol;
const args = parseArgs();
const t = new Checks("view SIL test");
const errors = [];
const browser = await puppeteer.launch({ executablePath: args.chromium, headless: true,
                                         args: ["--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage"] });
try {
  const page = await browser.newPage();
  await page.setViewport({ width: 1200, height: 860 });
  page.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
  page.on("pageerror", (e) => errors.push(String(e)));
  const live = await startWmaze(args.wmaze, [
    "sim-run", "--training", "4", "--evaluation", "1", "--view", "127.0.0.1:0", "--view-wait", "--view-speed", "25",
    "--out", outFile(args.out, "run"),
  ], outFile(args.out, "sim-run.log"));
  await page.goto(live.url, { waitUntil: "load" });
  const fox = new FoxgloveClient({ ws: new WebSocket(live.url.replace("http://", "ws://"), [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
  const foxLinks = [];
  let linkChannel = null;
  const subs = new Map();
  fox.on("advertise", (list) => {
    for (const c of list) {
      if (c.topic === "/wmaze/links") linkChannel = c;
      subs.set(fox.subscribe(c.id), c);
    }
  });
  fox.on("message", ({ subscriptionId, data }) => {
    if (subs.get(subscriptionId).topic === "/wmaze/links") foxLinks.push(JSON.parse(new TextDecoder().decode(data)));
  });
  const get = () => page.evaluate(() => {
    const v = window.wmazeView;
    return { robot: v.robot, moves: v.robotMoves, rays: v.sonarRays || 0, links: v.state && v.state.links, drawn: v.linksDrawn,
             text: document.getElementById("links").textContent, finished: v.state && v.state.finished };
  });
  const a = await until("link counters on the page", async () => {
    const s = await get();
    return s.links && s.links.frames > 0 && s.robot ? s : null;
  }, 60000);
  const b = await until("more frames and the robot moving", async () => {
    const s = await get();
    return s.links.frames > a.links.frames && s.moves > a.moves ? s : null;
  }, 30000);
  t.ok(b.links.frames > a.links.frames && b.links.pioneer_frames > 0 && b.links.ir_frames > 0,
       `the frame counters go up: ${a.links.frames} -> ${b.links.frames} (pioneer ${b.links.pioneer_frames}, IR ${b.links.ir_frames}), ${b.links.rejected} bytes rejected, ${b.links.reconnects} reconnects`);
  t.ok(b.moves > a.moves && (a.robot.x !== b.robot.x || a.robot.y !== b.robot.y),
       `the robot marker moves (${a.robot.x.toFixed(2)},${a.robot.y.toFixed(2)} -> ${b.robot.x.toFixed(2)},${b.robot.y.toFixed(2)})`);
  // The page draws after it has taken a message (at most 20 frames a second): look once it has drawn links.
  const c = await until("the links drawn", async () => {
    const s = await get();
    return s.drawn && s.text ? s : null;
  }, 10000).catch(() => b);
  const finite = c.drawn ? c.drawn.sonar_m.filter((r) => r !== null && r > 0 && r < 5) : [];
  t.ok(b.links.sonar_m.length === 16 && c.drawn && finite.length >= 4 && c.rays === finite.length,
       `sonar: 16 discs reported, ${finite.length} echoes under 5 m drawn as ${c.rays} rays`);
  t.ok(b.links.ir === 0 || b.links.ir === 1, `the IR detector's level is known (${b.links.ir}; ${b.links.ir_events} detections)`);
  t.ok(/frames \(pioneer \d+, IR \d+\).*IR detector: (nothing|PLATFORM)/.test(c.text), `the link line: "${c.text}"`);
  await page.screenshot({ path: outFile(args.out, "sil.png") });
  await until("a Foxglove links message", async () => foxLinks.length > 0, 20000).catch(() => null);
  const f = foxLinks.at(-1);
  t.ok(linkChannel && linkChannel.schemaName === "wmaze.LinkState" && f && f.frames > 0 && f.sonar_m.length === 16 &&
       typeof f.ir_platform === "boolean",
       `Foxglove /wmaze/links (${linkChannel && linkChannel.schemaName}): ${foxLinks.length} messages, last ${f ? `${f.frames} frames, ${f.sonar_m.length} sonar ranges` : "none"}`);
  const schema = linkChannel ? JSON.parse(linkChannel.schema) : { properties: {} };
  const missing = f ? Object.keys(schema.properties).filter((k) => !(k in f)) : ["(no message)"];
  t.ok(missing.length === 0, `its messages have every field of the schema${missing.length ? ` (missing ${missing.join(",")})` : ""}`);
  const code = await exited(live.child, 120000);
  t.ok(code === 0, `wmaze sim-run --view exits 0 (${code})`);
  await sleep(200);
  t.ok((await get()).finished, "the page shows the run finished");
  fox.close();
  t.ok(errors.length === 0, `no console errors (${errors.length}${errors.length ? ": " + errors.join(" | ") : ""})`);
} finally {
  await browser.close();
}
t.finish();
