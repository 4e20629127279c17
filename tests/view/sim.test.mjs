// `wmaze-sim --view` in the browser and in Foxglove, with `wmaze sim-run` driving the simulator: what the
// simulator knows (the true pose and its trail, the sonar ring, the IR detector, the link counters) is on the page
// and on the Foxglove channels /wmaze/robot_pose and /wmaze/links; the learner's parts are not there.
import puppeteer from "puppeteer-core";
import wsProtocol from "@foxglove/ws-protocol";
import WebSocket from "ws";
import { Checks, outFile, parseArgs, startWmaze, until } from "./harness.mjs";

const { FoxgloveClient } = wsProtocol;
const args = parseArgs();
const t = new Checks("view sim test");
const errors = [];
const browser = await puppeteer.launch({ executablePath: args.chromium, headless: true,
                                         args: ["--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage"] });
try {
  const page = await browser.newPage();
  await page.setViewport({ width: 1200, height: 860 });
  page.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
  page.on("pageerror", (e) => errors.push(String(e)));
  // The host drives the simulator at 4 x real time (no lockstep), the simulator serves the view; the URL is
  // wmaze-sim's (sim-run passes its stderr through and serves no view of its own here).
  const run = await startWmaze(args.wmaze, [
    "sim-run", "--training", "3", "--evaluation", "1", "--speed", "4", "--sim-arg=--view", "--sim-arg=127.0.0.1:0",
    "--out", outFile(args.out, "run"),
  ], outFile(args.out, "sim-run.log"));
  t.ok(/wmaze-sim: live view at http:\/\/127\.0\.0\.1:\d+\/ \(Foxglove: ws:\/\/127\.0\.0\.1:\d+\/\)/.test(run.output()),
       `wmaze-sim prints the URL: "${(run.output().match(/wmaze-sim: live view[^\n]*/) || ["none"])[0]}"`);
  await page.goto(run.url, { waitUntil: "load" });
  const fox = new FoxgloveClient({ ws: new WebSocket(run.url.replace("http://", "ws://"), [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
  const topics = [];
  const got = new Map();  // topic -> messages
  const channels = new Map();
  const subs = new Map();
  fox.on("advertise", (list) => {
    for (const c of list) {
      topics.push(c.topic);
      channels.set(c.topic, c);
      subs.set(fox.subscribe(c.id), c);
    }
  });
  fox.on("message", ({ subscriptionId, data }) => {
    const topic = subs.get(subscriptionId).topic;
    if (!got.has(topic)) got.set(topic, []);
    got.get(topic).push(JSON.parse(new TextDecoder().decode(data)));
  });
  const get = () => page.evaluate(() => {
    const v = window.wmazeView;
    const shown = (id) => getComputedStyle(document.getElementById(id)).display !== "none" && document.getElementById(id).offsetParent !== null;
    return { hello: v.hello && { simulator: v.hello.simulator, som: v.hello.som || null, map: v.hello.map || null },
             robot: v.robot, moves: v.robotMoves, rays: v.sonarRays || 0, links: v.state && v.state.links,
             drawn: v.linksDrawn, trail: v.state && v.state.trail ? v.state.trail.length : 0,
             clock: v.state && v.state.clock_ms, text: document.getElementById("links").textContent,
             status: document.getElementById("status").textContent, finished: v.state && v.state.finished,
             somShown: shown("som"), curveShown: shown("curve"), pauseShown: shown("pause") };
  });
  const a = await until("the simulator's links on the page", async () => {
    const s = await get();
    return s.links && s.links.frames > 0 && s.robot ? s : null;
  }, 60000);
  t.ok(a.hello.simulator === true && a.hello.som === null && a.hello.map === null,
       "the hello is the simulator's: no SOM, no node map");
  const b = await until("more frames and the robot moving", async () => {
    const s = await get();
    return s.links.frames > a.links.frames && s.links.ir_frames > a.links.ir_frames && s.moves >= a.moves + 5 &&
      (s.robot.x !== a.robot.x || s.robot.y !== a.robot.y) ? s : null;
  }, 30000);
  t.ok(b.links.pioneer_frames > a.links.pioneer_frames && b.links.ir_frames > a.links.ir_frames,
       `the link frame counters go up: ${a.links.frames} -> ${b.links.frames} (pioneer ${a.links.pioneer_frames} -> ${b.links.pioneer_frames}, IR ${a.links.ir_frames} -> ${b.links.ir_frames}), ${b.links.rejected} bytes rejected, ${b.links.reconnects} reconnects`);
  t.ok(b.moves > a.moves && (a.robot.x !== b.robot.x || a.robot.y !== b.robot.y),
       `the robot marker moves (${a.robot.x.toFixed(3)},${a.robot.y.toFixed(3)} -> ${b.robot.x.toFixed(3)},${b.robot.y.toFixed(3)}; ${b.moves} moves seen)`);
  t.ok(b.clock > a.clock, `the simulator's virtual time goes on (${a.clock} -> ${b.clock} ms): "${b.status}"`);
  const c = await until("the sonar rays drawn", async () => {
    const s = await get();
    return s.drawn && s.rays >= 4 && s.trail > 1 ? s : null;
  }, 10000).catch(() => b);
  const finite = c.drawn ? c.drawn.sonar_m.filter((r) => r !== null && r > 0 && r < 5) : [];
  t.ok(c.links.sonar_m.length === 16 && c.drawn && finite.length >= 4 && c.rays === finite.length,
       `sonar: 16 discs, ${finite.length} echoes under 5 m drawn as ${c.rays} rays`);
  t.ok(c.trail > 1, `the trail of now has ${c.trail} points`);
  t.ok(c.links.ir === 0 || c.links.ir === 1, `the IR detector's state is known (${c.links.ir}; ${c.links.ir_events} detections)`);
  // The IR state goes up: the detector's detections count (once the robot found the platform), else its frames.
  const d = await until("the IR board's reports go on", async () => {
    const s = await get();
    return s.links.ir_frames > c.links.ir_frames ? s : null;
  }, 10000);
  t.ok(d.links.ir_frames > c.links.ir_frames && d.links.ir_events >= c.links.ir_events,
       `the IR board's counters go up (frames ${c.links.ir_frames} -> ${d.links.ir_frames}, detections ${c.links.ir_events} -> ${d.links.ir_events})`);
  t.ok(/frames \(pioneer \d+, IR \d+\).*IR detector: (nothing|PLATFORM)/.test(d.text), `the link line: "${d.text}"`);
  t.ok(!d.somShown && !d.curveShown && !d.pauseShown, "no SOM, learning curve or pause button (nothing of a learner to show)");
  await until("a longer trail for the screenshot", async () => (await get()).trail >= 40, 10000).catch(() => null);
  await page.screenshot({ path: outFile(args.out, "sim.png") });
  await until("Foxglove messages of the pose and the links", async () =>
    (got.get("/wmaze/robot_pose") || []).length > 0 && (got.get("/wmaze/links") || []).length > 0, 20000).catch(() => null);
  t.ok(topics.includes("/wmaze/robot_pose") && topics.includes("/wmaze/links") && topics.includes("/wmaze/scene") &&
       !topics.includes("/wmaze/learning") && !topics.includes("/wmaze/learner"),
       `Foxglove channels: ${topics.join(", ")}`);
  const pose = (got.get("/wmaze/robot_pose") || []).at(-1);
  t.ok(pose && pose.frame_id === "arena" && typeof pose.pose.position.x === "number" &&
       Math.abs(Math.hypot(pose.pose.orientation.z, pose.pose.orientation.w) - 1) < 1e-6,
       `/wmaze/robot_pose (${channels.get("/wmaze/robot_pose") && channels.get("/wmaze/robot_pose").schemaName}): ${(got.get("/wmaze/robot_pose") || []).length} messages, last at ${pose ? `${pose.pose.position.x.toFixed(3)},${pose.pose.position.y.toFixed(3)}` : "none"}`);
  const links = (got.get("/wmaze/links") || []).at(-1);
  const schema = channels.has("/wmaze/links") ? JSON.parse(channels.get("/wmaze/links").schema) : { properties: {} };
  const missing = links ? Object.keys(schema.properties).filter((k) => !(k in links)) : ["(no message)"];
  t.ok(links && links.frames > 0 && links.sonar_m.length === 16 && typeof links.ir_platform === "boolean" && missing.length === 0,
       `/wmaze/links: ${(got.get("/wmaze/links") || []).length} messages, last ${links ? `${links.frames} frames` : "none"}, every field of its schema${missing.length ? ` (missing ${missing.join(",")})` : ""}`);
  fox.close();
  // Stop the run: sim-run ends its simulator, which shows the pages it stopped and says what it served.
  const ended = new Promise((resolve) => {
    const timer = setTimeout(() => resolve(null), 60000);
    run.child.on("exit", (code, signal) => { clearTimeout(timer); resolve({ code, signal }); });
  });
  run.child.kill("SIGTERM");
  const end0 = await ended;
  t.ok(end0 !== null, `wmaze sim-run ends on SIGTERM (${end0 ? `exit ${end0.code}, signal ${end0.signal}` : "still running after 60 s"})`);
  const stats = run.output().match(/wmaze-sim: view served (\d+) page\(s\), (\d+) Foxglove client\(s\)[^\n]*/);
  t.ok(stats && Number(stats[1]) >= 1 && Number(stats[2]) >= 1, `wmaze-sim: "${stats ? stats[0] : "no stats line"}"`);
  const end = await until("the page shows the simulator stopped", async () => {
    const s = await get();
    return s.finished ? s : null;
  }, 5000).catch(() => null);
  t.ok(end && /simulator stopped/.test(end.status), `the page shows the simulator stopped ("${end ? end.status : ""}")`);
  t.ok(errors.length === 0, `no console errors (${errors.length}${errors.length ? ": " + errors.join(" | ") : ""})`);
} finally {
  await browser.close();
}
t.finish();
