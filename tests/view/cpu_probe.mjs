// Where the browser's time goes while it shows a long run at full speed (a measurement, not a test):
//   node tests/view/cpu_probe.mjs --wmaze build/bin/wmaze --out runs/probe [--fps N]
// `wmaze train --trials 3000 --threads 1 --view`, the page loaded and drawing; then over 4 s: the CPU time of each
// of chromium's processes (/proc), the renderer's main-thread durations (puppeteer's page.metrics()), the page's
// draws and messages per second. --fps caps the page's drawing (its ?fps= parameter; default 20).
import puppeteer from "puppeteer-core";
import fs from "node:fs";
import { parseArgs, sleep, startWmaze, until } from "./harness.mjs";

const args = parseArgs();
const argv = process.argv.slice(2);
const fps = argv.includes("--fps") ? Number(argv[argv.indexOf("--fps") + 1]) : null;
const browser = await puppeteer.launch({ executablePath: args.chromium, headless: true, args: ["--no-sandbox", "--disable-gpu"] });
const page = await browser.newPage();

// CPU seconds of each kind of chromium process under the browser (browser, renderer, gpu-process, utility:...).
function perType() {
  const root = browser.process().pid;
  const parent = new Map();
  const ticks = new Map();
  const type = new Map();
  for (const d of fs.readdirSync("/proc")) {
    if (!/^\d+$/.test(d)) continue;
    try {
      const st = fs.readFileSync(`/proc/${d}/stat`, "utf8");
      const f = st.slice(st.lastIndexOf(")") + 2).split(" ");
      parent.set(Number(d), Number(f[1]));
      ticks.set(Number(d), Number(f[11]) + Number(f[12]));
      const cmd = fs.readFileSync(`/proc/${d}/cmdline`, "utf8");
      const m = cmd.match(/--type=([a-z-]+)/);
      const u = cmd.match(/--utility-sub-type=([a-zA-Z.]+)/);
      type.set(Number(d), m ? m[1] + (u ? `:${u[1]}` : "") : "browser");
    } catch { /* gone */ }
  }
  const out = {};
  for (const [pid, t] of ticks) {
    for (let p = pid; p; p = parent.get(p)) {
      if (p === root) { out[type.get(pid)] = (out[type.get(pid)] || 0) + t / 100; break; }
    }
  }
  return out;
}

const live = await startWmaze(args.wmaze, ["train", "--trials", "3000", "--threads", "1", "--view", "127.0.0.1:0",
                                          "--view-wait", "--out", `${args.out}/run`]);
await page.goto(live.url + (fps ? `?fps=${fps}` : ""));
await until("episodes", () => page.evaluate(() => window.wmazeView.episodesDone > 100), 30000);
await sleep(1000);
const seconds = 4;
const counts = () => page.evaluate(() => [window.wmazeView.draws || 0, window.wmazeView.messages]);
const [p0, t0, c0] = [await page.metrics(), perType(), await counts()];
await sleep(seconds * 1000);
const [p1, t1, c1] = [await page.metrics(), perType(), await counts()];
const total = Object.keys(t1).reduce((a, k) => a + t1[k] - (t0[k] || 0), 0);
console.log(`browser CPU ${(total / seconds).toFixed(3)} s/s: ` +
            Object.keys(t1).map((k) => `${k} ${((t1[k] - (t0[k] || 0)) / seconds).toFixed(3)}`).join(", "));
console.log(`renderer main thread: ` + ["TaskDuration", "ScriptDuration", "LayoutDuration", "RecalcStyleDuration"]
  .map((k) => `${k} ${((p1[k] - p0[k]) / seconds).toFixed(3)} s/s`).join(", "));
console.log(`${(c1[0] - c0[0]) / seconds} draws/s, ${(c1[1] - c0[1]) / seconds} messages/s`);
live.child.kill("SIGKILL");
await browser.close();
