// The view's cost and latency, measured side by side (a benchmark, not a test; docs/view.md has the figures):
//   node tests/view/bench.mjs --wmaze build/bin/wmaze --out runs/view-bench [--rounds 7] [--trials 25]
//        [--before OTHER_WMAZE]   (also the page with another build, e.g. main's, in the same rounds)
// 1. `wmaze train --trials N` without --view, with --view and no client, with --view and one browser page,
//    interleaved round by round; the time of the run itself (run_seconds of --json: the trials alone).
// 2. The latency from a decision of the run to the page having drawn it, at --view-speed 1 (real time: one
//    action per simulated second) and at 30 moves/s.
import puppeteer from "puppeteer-core";
import { spawn } from "node:child_process";
import fs from "node:fs";
import { parseArgs, sleep, startWmaze, until } from "./harness.mjs";

const args = parseArgs();
const argv = process.argv.slice(2);
const option = (name, fallback) => (argv.includes(name) ? Number(argv[argv.indexOf(name) + 1]) : fallback);
const rounds = option("--rounds", 7);
const trials = option("--trials", 25);
const threads = option("--threads", 0);  // 0: all cores (the default of wmaze train)
const before = argv.includes("--before") ? argv[argv.indexOf("--before") + 1] : null;
const browser = await puppeteer.launch({ executablePath: args.chromium, headless: true, args: ["--no-sandbox", "--disable-gpu"] });
const page = await browser.newPage();

// CPU time (s) of the browser and every process under it, from /proc.
function browserCpu() {
  const root = browser.process().pid;
  const parent = new Map();
  const ticks = new Map();
  for (const d of fs.readdirSync("/proc")) {
    if (!/^\d+$/.test(d)) continue;
    try {
      const stat = fs.readFileSync(`/proc/${d}/stat`, "utf8");
      const f = stat.slice(stat.lastIndexOf(")") + 2).split(" ");
      parent.set(Number(d), Number(f[1]));
      ticks.set(Number(d), Number(f[11]) + Number(f[12]));
    } catch { /* gone */ }
  }
  let sum = 0;
  for (const [pid, t] of ticks) {
    for (let p = pid; p; p = parent.get(p)) if (p === root) { sum += t; break; }
  }
  return sum / 100;
}

// Runs wmaze train --json; resolves with its run_seconds (the trials alone, without set-up and the run folder), its
// CPU time and the browser's CPU time while the trials ran (from "the run starts" on stderr to the exit).
function timed(extra, onUrl, program = args.wmaze) {
  let started = null;
  return new Promise((resolve, reject) => {
    const out = `${args.out}/run-${Date.now()}-${Math.random().toString(36).slice(2)}`;
    // /usr/bin/time adds wmaze's own CPU time (user + system, all its threads) as the last line of stderr.
    const child = spawn("/usr/bin/time", ["-f", "cpu %U %S", program, "train", "--json", "--trials", String(trials),
                                          "--threads", String(threads), "--out", out, ...extra], { stdio: ["ignore", "pipe", "pipe"] });
    let text = "";
    let stdout = "";
    child.stdout.on("data", (d) => { stdout += d.toString(); });
    const take = (d) => {
      text += d.toString();
      const m = text.match(/(http:\/\/[0-9.]+:[0-9]+\/)/);
      if (m && onUrl) { const f = onUrl; onUrl = null; f(m[1]); }
      if (started === null && /the run starts/.test(text)) started = browserCpu();
    };
    child.stderr.on("data", take);
    child.on("exit", (code) => {
      fs.rmSync(out, { recursive: true, force: true });
      if (code !== 0) return reject(new Error(`exit ${code}:\n${text}`));
      const cpu = text.match(/cpu ([0-9.]+) ([0-9.]+)\s*$/);
      resolve({ run: JSON.parse(stdout).run_seconds, cpu: cpu ? Number(cpu[1]) + Number(cpu[2]) : NaN,
                during: started === null ? NaN : browserCpu() - started });
    });
  });
}

const times = { none: [], idle: [], page: [], before: [] };
const cpus = { none: [], idle: [], page: [], before: [] };
const browserCpus = { page: [], before: [] };
const duringRun = { page: [], before: [] };
await timed([]);  // warm the SOM cache
const variants = [["none", [], null], ["idle", ["--view", "127.0.0.1:0"], null],
                  ["page", ["--view", "127.0.0.1:0", "--view-wait"], (url) => page.goto(url)]];
if (before) variants.push(["before", ["--view", "127.0.0.1:0", "--view-wait"], (url) => page.goto(url), before]);
for (let r = 0; r < rounds; ++r) {
  for (const [key, extra, onUrl, program] of variants) {
    const b0 = browserCpu();
    const r = await timed(extra, onUrl, program);
    if (key in browserCpus) {
      browserCpus[key].push(browserCpu() - b0);
      duringRun[key].push(r.during);
    }
    times[key].push(r.run);
    cpus[key].push(r.cpu);
    await page.goto("about:blank");
  }
}
const median = (a) => a.slice().sort((x, y) => x - y)[Math.floor(a.length / 2)];
const fmt = (a) => `median ${median(a).toFixed(3)} s (${a.map((x) => x.toFixed(3)).join(" ")})`;
console.log(`wmaze train --trials ${trials} --threads ${threads}, ${rounds} rounds interleaved, time of the run ` +
            `(load average now ${fs.readFileSync("/proc/loadavg", "utf8").split(" ").slice(0, 3).join(" ")}):`);
console.log(`  without --view           ${fmt(times.none)}`);
console.log(`  --view, no client        ${fmt(times.idle)}`);
console.log(`  --view, one browser page ${fmt(times.page)}`);
if (before) console.log(`  the same, ${before}: ${fmt(times.before)}`);
console.log(`  speed with a page / without: ${(median(times.none) / median(times.page)).toFixed(3)}; ` +
            `with no client / without: ${(median(times.none) / median(times.idle)).toFixed(3)}`);
if (before) console.log(`  speed with a page / without, ${before}: ${(median(times.none) / median(times.before)).toFixed(3)}`);
console.log(`  wmaze's own CPU time (whole process, median): without ${median(cpus.none).toFixed(2)} s, ` +
            `no client ${median(cpus.idle).toFixed(2)} s, one page ${median(cpus.page).toFixed(2)} s`);
console.log(`  the browser's CPU time from the start of wmaze to its end (page load included), median: ` +
            `${median(browserCpus.page).toFixed(2)} s` + (before ? `; ${before}: ${median(browserCpus.before).toFixed(2)} s` : ""));
console.log(`  the browser's CPU time while the trials ran (from "the run starts" to the exit), median: ` +
            `${median(duringRun.page).toFixed(3)} s` + (before ? `; ${before}: ${median(duringRun.before).toFixed(3)} s` : ""));

for (const speed of argv.includes("--no-latency") ? [] : [1, 30]) {
  console.log(`load average before the latency runs: ${fs.readFileSync("/proc/loadavg", "utf8").split(" ").slice(0, 3).join(" ")}`);
  const live = await startWmaze(args.wmaze, ["train", "--view", "127.0.0.1:0", "--view-wait", "--view-speed", String(speed),
                                            "--out", `${args.out}/latency-${speed}`]);
  await page.goto(live.url);
  const seconds = speed === 1 ? 20 : 8;
  await sleep(seconds * 1000);
  const [drawn, received] = await page.evaluate(() => [window.wmazeView.latencies.slice(), window.wmazeView.receiveLatencies.slice()]);
  live.child.kill("SIGKILL");
  for (const [what, l] of [["received", received], ["drawn", drawn]]) {
    l.sort((x, y) => x - y);
    const q = (p) => l[Math.min(l.length - 1, Math.floor(p * l.length))];
    console.log(`latency decision -> page ${what} at --view-speed ${speed} over ${seconds} s: ${l.length} samples, ` +
                `median ${q(0.5)} ms, p95 ${q(0.95)} ms, p99 ${q(0.99)} ms, max ${l[l.length - 1]} ms`);
  }
}
await browser.close();
