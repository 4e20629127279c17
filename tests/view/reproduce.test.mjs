// `wmaze reproduce --view`: a page (a plain WebSocket client speaking the page's protocol) sees each stage of the
// experiment as it runs: the stage's hello (its SOM), the robot moving, the episodes of both cells told apart.
import WebSocket from "ws";
import { Checks, exited, outFile, parseArgs, startWmaze, until } from "./harness.mjs";

const args = parseArgs();
const t = new Checks("view reproduce test");
const live = await startWmaze(args.wmaze, [
  "reproduce", "start-noise", "--trials", "2", "--view", "127.0.0.1:0", "--view-wait", "--view-speed", "4000",
  "--out", outFile(args.out, "run"),
], outFile(args.out, "reproduce.log"));
const hellos = [];
const states = [];
const rows = [];
const ws = new WebSocket(live.url.replace("http://", "ws://") + "ws");
ws.on("message", (data) => {
  const m = JSON.parse(data.toString());
  if (m.type === "hello") {
    hellos.push(m);
    ws.send(JSON.stringify({ op: "ready" }));  // as the page does once it has drawn: the run starts
  } else if (m.type === "state") {
    states.push(m);
    if (m.episodes) rows.push(...m.episodes);
  }
});
const code = await exited(live.child, 120000);
t.ok(code === 0, `wmaze reproduce start-noise --view exits 0 (${code})`);
await until("the last messages", async () => states.length > 0 && states.at(-1).finished, 3000).catch(() => null);
const stage = hellos.find((h) => /reproduce start-noise: 2 cell/.test(h.command || ""));
t.ok(hellos.length >= 2 && stage, `a hello for the stage after the first one (${hellos.length} hellos: ${hellos.map((h) => JSON.stringify(h.command)).join(", ")})`);
t.ok(stage && stage.som && stage.som.nodes === 64 && stage.map && stage.map.winner.length > 0,
     `the stage's hello has its 8 x 8 SOM and node map (${stage && stage.som && stage.som.nodes} nodes)`);
const poses = states.filter((s) => s.pose).map((s) => s.pose);
const moved = poses.some((p) => p[0] !== poses[0][0] || p[1] !== poses[0][1]);
t.ok(poses.length >= 3 && moved, `the robot moves (${poses.length} poses, first (${poses[0] && poses[0].slice(0, 2).map((v) => v.toFixed(2))}), last (${poses.at(-1) && poses.at(-1).slice(0, 2).map((v) => v.toFixed(2))}))`);
const cells = new Set(rows.map((r) => r[7]));
const perUnit = new Map();
for (const r of rows) perUnit.set(`${r[7]}/${r[0]}`, (perUnit.get(`${r[7]}/${r[0]}`) || 0) + 1);
t.ok(cells.has(0) && cells.has(1) && perUnit.size === 4 && [...perUnit.values()].every((n) => n === 300),
     `every episode of both cells (100 untrained + 100 training + 100 evaluation each), told apart: ${rows.length} rows, ${[...perUnit].map(([k, n]) => `cell/trial ${k}: ${n}`).join(", ")}`);
t.ok(states.at(-1) && states.at(-1).finished, "the page is told the run is finished");
t.ok(/view served 1 page/.test(live.output()), "wmaze counted the page");
ws.close();
t.finish();
