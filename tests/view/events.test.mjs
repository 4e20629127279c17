// The learner's events on the page: `wmaze reproduce forgetting-two-moves --view` (the WMtk critic with forgetting,
// the platform moved twice): forgetting switches on after each move and off again, as it happens, and the page
// says so.
import puppeteer from "puppeteer-core";
import { Checks, exited, outFile, parseArgs, startWmaze, until } from "./harness.mjs";

const args = parseArgs();
const t = new Checks("view events test");
const errors = [];
const browser = await puppeteer.launch({ executablePath: args.chromium, headless: true,
                                         args: ["--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage"] });
try {
  const page = await browser.newPage();
  await page.setViewport({ width: 1200, height: 900 });
  page.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
  page.on("pageerror", (e) => errors.push(String(e)));
  const live = await startWmaze(args.wmaze, [
    "reproduce", "forgetting-two-moves", "--trials", "1", "--view", "127.0.0.1:0", "--view-wait",
    "--out", outFile(args.out, "run"),
  ], outFile(args.out, "reproduce.log"));
  await page.goto(live.url, { waitUntil: "load" });
  // Keep every event the page is sent (it shows the last 20).
  await page.evaluate(() => {
    window.seenEvents = new Map();
    // And the learner line of a run with forgetting: the run takes a second or two and each stage starts the page
    // again, so the line is kept when seen rather than read once.
    window.learnerSeen = "";
    setInterval(() => {
      const s = window.wmazeView.state;
      if (s && s.events) for (const e of s.events) window.seenEvents.set(`${window.wmazeView.stages}/${e.serial}`, { ...e, command: window.wmazeView.hello.command });
      const line = document.querySelector("#learner")?.textContent ?? "";
      if (/forgetting f_p/.test(line)) window.learnerSeen = line;
    }, 5);
  });
  const shown = await until("a forgetting event on the page", async () => {
    const n = await page.evaluate(() => [...document.querySelectorAll("#events li.forgetting")].map((li) => li.textContent));
    return n.length ? n : null;
  }, 90000).catch(() => []);
  t.ok(shown.length > 0, `the page lists forgetting events (${shown.length}; first: "${shown[0]}")`);
  const learnerLine = await until("the learner line of a run with forgetting",
                                  async () => (await page.evaluate(() => window.learnerSeen)) || null, 30000).catch(() => "");
  t.ok(/eligibility trace: \d+ inputs; TD error -?[0-9.]+; forgetting f_p [0-9.]+/.test(learnerLine), `the learner line: "${learnerLine}"`);
  await page.screenshot({ path: outFile(args.out, "events.png") });
  const code = await exited(live.child, 120000);
  t.ok(code === 0, `wmaze reproduce forgetting-two-moves --view exits 0 (${code})`);
  const events = await page.evaluate(() => [...window.seenEvents.values()]);
  const on = events.filter((e) => e.kind === "forgetting" && /forgetting on: f_p = 0\.\d+/.test(e.text));
  // Forgetting acts on the short-term reward falling below the long-term one: after a move (episodes 400, 800).
  // Forgetting acts when the short-term reward falls below the long-term one: soon after each move (episodes
  // 400 and 800), if not only then.
  t.ok([400, 800].every((move) => on.some((e) => e.episode >= move && e.episode < move + 100)),
       `forgetting switches on within 100 episodes of each platform move (400, 800): at episodes ${on.map((e) => e.episode).join(" ")}`);
  const off = events.filter((e) => e.kind === "forgetting" && /forgetting off \(f_p was 0\.\d+\)/.test(e.text));
  t.ok(events.every((e) => /forgetting (on|off)|reset|alarm/.test(e.text)) && off.length > 0,
       `and off again once the short-term reward has recovered (${off.length} times); no other events in this run`);
  t.ok(events.every((e) => e.phase === 1 && e.step >= 1), `every event names its training episode and step (${events.length} events seen)`);
  t.ok(errors.length === 0, `no console errors (${errors.length}${errors.length ? ": " + errors.join(" | ") : ""})`);
} finally {
  await browser.close();
}
t.finish();
