// The wmaze view page: one WebSocket to the server it came from; draws the arena, the cameras, the SOM and the
// learning curve from the server's JSON messages (docs/view.md). Nothing is fetched from anywhere else.
"use strict";

const PHASES = ["untrained", "training", "evaluation"];
const PHASE_COLOURS = ["#888888", "#2a6ad0", "#d07a1a"];
const PANEL_COLOURS = { blue: "#1e46aa", green: "#288c3c", yellow: "#e1c828", red: "#b42323" };
const ACTION_ARROWS = ["\u21b6", "\u2196", "\u2191", "\u2197", "\u21b7"];  // hard left .. hard right

// What the tests (and a curious user in the console) can read.
const view = (window.wmazeView = {
  mode: null, connected: false, hello: null, state: null, episodes: [], episodesDone: 0, curvePoints: 0,
  somCells: 0, robot: null, robotMoves: 0, latencies: [], receiveLatencies: [], messages: 0, selected: 0,
});

const $ = (id) => document.getElementById(id);
let socket = null;
let drawPending = false;
let trails = [];        // recent finished trails of the trial shown (live)
let lastRobot = null;
let playTimer = null;

function connect() {
  socket = new WebSocket(`ws://${location.host}/ws`);
  socket.onopen = () => { view.connected = true; status(); };
  socket.onclose = () => { view.connected = false; status(); };
  socket.onmessage = (event) => {
    const m = JSON.parse(event.data);
    view.messages += 1;
    if (m.type === "hello") onHello(m);
    else if (m.type === "state") onState(m);
  };
}

function send(message) {
  if (socket && socket.readyState === WebSocket.OPEN) socket.send(JSON.stringify(message));
}

function onHello(m) {
  // A later hello is a new stage of the run (reproduce: the next experiment): start again from it.
  if (view.hello) {
    view.episodes = [];
    byTrial.clear();
    trails = [];
    lastRobot = null;
    view.state = null;
    view.stages = (view.stages || 1) + 1;
  }
  view.hello = m;
  $("frames").replaceChildren();
  staticKey = null;
  camerasDrawnFor = null;
  eventsShown = -1;
  lastSomDraw = -Infinity;  // the SOM table and the learner line of the new stage at the next frame
  view.mode = m.mode;
  document.body.className = m.mode + (m.simulator ? " simulator" : "");
  $("mode").textContent = m.mode === "replay" ? "replay" : m.simulator ? "simulator, live" : "live";
  $("command").textContent = m.mode === "replay" ? m.folder : (m.command || "");
  buildSom();
  if (m.mode === "replay") {
    view.episodes = [];
    for (const row of m.episodes) addEpisode(row);
    view.episodesDone = view.episodes.length;
    const slider = $("slider");
    slider.max = Math.max(0, view.episodes.length - 1);
    slider.value = slider.max;
    selectEpisode(Number(slider.value));
  }
  requestDraw();
}

// Every episode, and per trial in the order of the curve (untrained, training, evaluation).
// Rows are [trial, phase, episode, start, moves, found, goal segment, cell]; the cell tells apart the trials of
// a many-cell run (reproduce).
const byTrial = new Map();
const trialKey = (cell, trial) => `${cell || 0}/${trial}`;
function addEpisode(row) {
  view.episodes.push(row);
  const key = trialKey(row[7], row[0]);
  if (!byTrial.has(key)) byTrial.set(key, []);
  const rows = byTrial.get(key);
  rows.push(row);
  const last = rows.length - 1;
  if (last > 0 && (rows[last - 1][1] > row[1] || (rows[last - 1][1] === row[1] && rows[last - 1][2] > row[2]))) {
    rows.sort((a, b) => a[1] - b[1] || a[2] - b[2]);
  }
}

let shownPaused = null;
let shownSpeed = null;
function onState(m) {
  view.state = m;
  // Only a new sample counts for the latency (the same one comes again with new episodes or a pause).
  const fresh = m.published_unix_ms && m.version !== view.lastVersion;
  if (fresh) {
    view.lastVersion = m.version;
    view.receiveLatencies.push(Date.now() - m.published_unix_ms);
    if (view.receiveLatencies.length > 1000) view.receiveLatencies.shift();
  }
  if (m.episodes && m.episodes.length) {
    if (m.episodes_from !== view.episodes.length) console.warn(`episodes from ${m.episodes_from}, have ${view.episodes.length}`);
    for (const row of m.episodes) addEpisode(row);
  }
  view.episodesDone = view.episodes.length;
  if (m.recent_trails) { trails = m.recent_trails; trailsVersion += 1; }
  if (m.frames_jpeg) showFrames(m.frames_jpeg);
  if (m.pose) {
    if (lastRobot && (Math.abs(lastRobot[0] - m.pose[0]) > 1e-6 || Math.abs(lastRobot[1] - m.pose[1]) > 1e-6)) view.robotMoves += 1;
    lastRobot = m.pose;
    view.robot = { x: m.pose[0], y: m.pose[1], heading: m.pose[2] };
  }
  // The controls only when they change: a DOM write per message would have the page restyled and repainted at
  // the rate of the messages, drawn or not.
  if (m.paused !== shownPaused) {
    shownPaused = m.paused;
    $("pause").textContent = m.paused ? "Resume" : "Pause";
    $("step").disabled = !m.paused;
  }
  const speed = m.speed || 0;
  if (speed !== shownSpeed && document.activeElement !== $("speed")) {
    shownSpeed = speed;
    $("speed").value = speed;
  }
  requestDraw(fresh ? m.published_unix_ms : null);
}

let lastStatus = "";
let lastStatusAt = -Infinity;
let lastStatusFlags = "";
function status() {
  // The line at most 4 times a second (its text changes at every step, and each change is a layout), at once
  // when the connection, a pause or the end changes.
  const s0 = view.state;
  const flags = `${view.connected}/${s0 && s0.paused}/${s0 && s0.finished}/${view.mode}/${view.episodesDone === 0}`;
  const now = performance.now();
  if (flags === lastStatusFlags && now - lastStatusAt < 250) return;
  lastStatusFlags = flags;
  lastStatusAt = now;
  const s = view.state;
  let text = view.connected ? "connected" : "not connected";
  if (view.mode === "live" && s && view.hello && view.hello.simulator) {
    // wmaze-sim: its virtual time, and how often the robot was put somewhere (SIM_SET_POSE: an episode's start).
    text += ` | virtual time ${((s.clock_ms || 0) / 1000).toFixed(1)} s | placed ${s.episode ?? 0} times`;
    if (s.finished) text += " | simulator stopped";
  } else if (view.mode === "live" && s) {
    text += ` | trial ${s.trial ?? "-"} ${PHASES[s.phase] ?? ""} episode ${s.episode ?? "-"} step ${s.step ?? "-"}`;
    text += ` | episodes done <span id="episodes-done">${view.episodesDone}</span>`;
    if (s.paused) text += " | PAUSED";
    if (s.finished) text += " | run finished";
    if (view.latencies.length) {
      const recent = view.latencies.slice(-30).slice().sort((a, b) => a - b);
      text += ` | latency ${recent[Math.floor(recent.length / 2)]} ms`;
    }
    if (s.notice) text += ` | ${s.notice}`;
  } else if (view.mode === "replay") {
    text += ` | <span id="episodes-done">${view.episodesDone}</span> episodes in the folder`;
  }
  if (text !== lastStatus) $("status").innerHTML = lastStatus = text;  // no layout when nothing changed
}

// Drawing is what a page costs the machine the run is on (in software, on the same cores): one frame for any
// number of messages, and at most 20 a second while the run is paced (--view-speed, the speed box), 10 while it
// goes as fast as it can (nobody follows a robot at thousands of moves a second); a slow run (one move a second)
// is drawn as each message arrives. ?fps=N in the address sets the cap.
const FPS_PARAM = Number(new URLSearchParams(location.search).get("fps")) || 0;
const minDrawMs = () => 1000 / (FPS_PARAM > 0 ? Math.min(60, Math.max(0.5, FPS_PARAM)) : view.state && view.state.speed > 0 ? 20 : 10);
let lastDraw = -Infinity;
let pendingPublished = null;  // when the newest sample waiting to be drawn was published (wall clock, ms)
function requestDraw(publishedMs) {
  if (publishedMs) pendingPublished = publishedMs;
  if (drawPending) return;
  drawPending = true;
  const frame = () => requestAnimationFrame(() => {
    drawPending = false;
    lastDraw = performance.now();
    draw();
    view.draws = (view.draws || 0) + 1;
    if (pendingPublished) {
      view.latencies.push(Date.now() - pendingPublished);
      if (view.latencies.length > 1000) view.latencies.shift();
      pendingPublished = null;
    }
    status();
    if (!readySent && view.hello) {
      readySent = true;
      send({ op: "ready" });  // --view-wait starts the run now, not while the page is still being laid out
    }
  });
  const wait = lastDraw + minDrawMs() - performance.now();
  if (wait > 0) setTimeout(frame, wait);
  else frame();
}
let readySent = false;

// ---- arena ------------------------------------------------------------------------------------------------
function arenaTransform(canvas, scene) {
  const [x0, y0, x1, y1] = scene.bounds;
  const margin = 20;
  const scale = Math.min((canvas.width - 2 * margin) / (x1 - x0), (canvas.height - 2 * margin) / (y1 - y0));
  const ox = (canvas.width - scale * (x1 - x0)) / 2;
  const oy = (canvas.height - scale * (y1 - y0)) / 2;
  return { scale, px: (x) => ox + (x - x0) * scale, py: (y) => canvas.height - oy - (y - y0) * scale };
}

function nodeColour(node, alpha) {
  const som = view.hello && view.hello.som;
  if (!som || node < 0) return `rgba(220,220,220,${alpha})`;
  const col = node % som.width;
  const row = Math.floor(node / som.width);
  const hue = (360 * col) / Math.max(1, som.width);
  const light = 35 + (40 * row) / Math.max(1, som.height - 1 || 1);
  return `hsla(${hue.toFixed(0)},65%,${light.toFixed(0)}%,${alpha})`;
}

function drawPath(ctx, t, points, colour, width) {
  if (!points || points.length < 1) return;
  ctx.strokeStyle = colour;
  ctx.lineWidth = width;
  ctx.beginPath();
  points.forEach((p, i) => (i ? ctx.lineTo(t.px(p[0]), t.py(p[1])) : ctx.moveTo(t.px(p[0]), t.py(p[1]))));
  ctx.stroke();
}

// What changes at most once an episode (the node map, walls, panels, starts, platform, the fading trails) is drawn
// into a layer of its own and copied; each update then draws only the current trail and the robot.
let staticLayer = null;
let staticKey = null;
let trailsVersion = 0;
function drawStatic(canvas, t, scene, current) {
  const hello = view.hello;
  const platform = platformNow();
  const key = `${$("show-map").checked}/${current}/${$("show-platform").checked}/${platform}/${trailsVersion}/${view.selected}`;
  if (staticLayer && key === staticKey) return;
  staticKey = key;
  if (!staticLayer) staticLayer = document.createElement("canvas");
  staticLayer.width = canvas.width;
  staticLayer.height = canvas.height;
  const ctx = staticLayer.getContext("2d");
  ctx.clearRect(0, 0, canvas.width, canvas.height);
  view.staticDraws = (view.staticDraws || 0) + 1;
  // The winning-node map, when asked for.
  if ($("show-map").checked && hello.map) {
    const m = hello.map;
    for (let r = 0; r < m.rows; ++r) {
      for (let c = 0; c < m.columns; ++c) {
        const node = m.winner[r * m.columns + c];
        if (node < 0) continue;
        ctx.fillStyle = nodeColour(node, node === current ? 0.95 : 0.55);
        const x = t.px(m.x0_m + c * m.cell_m);
        const y = t.py(m.y0_m + (r + 1) * m.cell_m);
        ctx.fillRect(x, y, m.cell_m * t.scale + 0.5, m.cell_m * t.scale + 0.5);
      }
    }
  }
  // Walls and panels.
  ctx.strokeStyle = "#333";
  ctx.lineWidth = 3;
  ctx.beginPath();
  scene.walls.forEach((w, i) => {
    if (i === 0) ctx.moveTo(t.px(w.from[0]), t.py(w.from[1]));
    ctx.lineTo(t.px(w.to[0]), t.py(w.to[1]));
  });
  ctx.closePath();
  ctx.stroke();
  for (const p of scene.panels) {
    ctx.strokeStyle = PANEL_COLOURS[p.colour] || "#999";
    ctx.lineWidth = 9;
    ctx.beginPath();
    ctx.moveTo(t.px(p.a[0]), t.py(p.a[1]));
    ctx.lineTo(t.px(p.b[0]), t.py(p.b[1]));
    ctx.stroke();
  }
  // Starts.
  ctx.fillStyle = "#555";
  ctx.font = "11px sans-serif";
  scene.starts.forEach((st, i) => {
    ctx.beginPath();
    ctx.arc(t.px(st[0]), t.py(st[1]), 5, 0, 2 * Math.PI);
    ctx.fill();
    ctx.fillText(`S${i}`, t.px(st[0]) + 7, t.py(st[1]) - 5);
  });
  // Platform.
  if ($("show-platform").checked && platform) {
    ctx.fillStyle = "rgba(120,120,135,0.35)";
    ctx.strokeStyle = "#555";
    ctx.lineWidth = 1.5;
    ctx.setLineDash([4, 3]);
    ctx.beginPath();
    ctx.arc(t.px(platform[0]), t.py(platform[1]), scene.platform.radius_m * t.scale, 0, 2 * Math.PI);
    ctx.fill();
    ctx.stroke();
    ctx.setLineDash([]);
  }
  // Fading trails of the last episodes.
  if (view.mode === "live") {
    trails.forEach((tr, i) => drawPath(ctx, t, tr, `rgba(42,106,208,${0.15 + (0.45 * (i + 1)) / trails.length})`, 1.5));
  }
}

function drawArena() {
  const canvas = $("arena");
  const ctx = canvas.getContext("2d");
  const hello = view.hello;
  if (!hello) return;
  const scene = hello.scene;
  const t = arenaTransform(canvas, scene);
  const s = view.state;
  const current = view.mode === "live" ? s && s.node : selectedNode();
  drawStatic(canvas, t, scene, current);
  ctx.clearRect(0, 0, canvas.width, canvas.height);
  ctx.drawImage(staticLayer, 0, 0);
  if (view.mode === "live") {
    if (s && s.trail) drawPath(ctx, t, s.trail, "#d24a1a", 2.5);
    if (s && s.pose && s.links) drawLinks(ctx, t, s.pose, s.links, scene);
    if (s && s.pose) drawRobot(ctx, t, s.pose, scene.robot_radius_m);
  } else {
    const path = selectedPath();
    if (path) {
      drawPath(ctx, t, path.points, "#d24a1a", 2.5);
      const last = path.points[path.points.length - 1];
      drawRobot(ctx, t, last, scene.robot_radius_m);
    }
  }
}

// Over serial links: each sonar disc's latest range as a ray from its place on the ring (no echo: no ray), and a
// ring around the robot when the IR detector says it is on the platform.
const SONAR_MAX_M = 5.0;
function drawLinks(ctx, t, pose, links, scene) {
  const [x, y, h] = pose;
  const c = Math.cos(h);
  const sn = Math.sin(h);
  let rays = 0;
  if (scene.sonars && links.sonar_m) {
    ctx.strokeStyle = "rgba(40,150,80,0.55)";
    ctx.lineWidth = 1;
    ctx.beginPath();
    links.sonar_m.forEach((r, i) => {
      const m = scene.sonars[i];
      if (!m || r === null || !(r > 0) || r >= SONAR_MAX_M) return;
      const sx = x + c * m[0] - sn * m[1];
      const sy = y + sn * m[0] + c * m[1];
      const a = h + m[2];
      ctx.moveTo(t.px(sx), t.py(sy));
      ctx.lineTo(t.px(sx + r * Math.cos(a)), t.py(sy + r * Math.sin(a)));
      rays += 1;
    });
    ctx.stroke();
  }
  view.sonarRays = rays;
  view.linksDrawn = links;  // what the rays were drawn from (the state may be newer by the time one looks)
  if (links.ir === 1) {
    ctx.strokeStyle = "#1a9a3a";
    ctx.lineWidth = 4;
    ctx.beginPath();
    ctx.arc(t.px(x), t.py(y), Math.max(6, scene.robot_radius_m * t.scale) + 5, 0, 2 * Math.PI);
    ctx.stroke();
  }
}

function drawRobot(ctx, t, pose, radius) {
  const x = t.px(pose[0]);
  const y = t.py(pose[1]);
  const r = Math.max(4, radius * t.scale);
  ctx.fillStyle = "#f08030";
  ctx.strokeStyle = "#222";
  ctx.lineWidth = 1.5;
  ctx.beginPath();
  ctx.arc(x, y, r, 0, 2 * Math.PI);
  ctx.fill();
  ctx.stroke();
  ctx.beginPath();
  ctx.moveTo(x, y);
  ctx.lineTo(x + 1.6 * r * Math.cos(pose[2]), y - 1.6 * r * Math.sin(pose[2]));
  ctx.lineWidth = 3;
  ctx.stroke();
}

function platformNow() {
  const hello = view.hello;
  if (view.mode === "live" && view.state && view.state.platform) return view.state.platform;
  if (view.mode === "replay") {
    const path = selectedPath();
    if (path && path.goal) return path.goal;
  }
  return hello ? hello.scene.platform.centre : null;
}

// ---- cameras ----------------------------------------------------------------------------------------------
let camerasDrawnFor = null;
function drawCameras() {
  const canvas = $("cameras");
  const key = view.state ? view.state.version : null;
  if (key !== null && key === camerasDrawnFor) return;  // the same perception as last time
  camerasDrawnFor = key;
  const ctx = canvas.getContext("2d");
  ctx.clearRect(0, 0, canvas.width, canvas.height);
  const hello = view.hello;
  const s = view.state;
  if (!hello || !s || !s.perception) {
    ctx.fillStyle = "#888";
    ctx.fillText(view.mode === "replay" ? "(not recorded in a run folder)" : "(no perception yet)", 10, 20);
    return;
  }
  const bins = hello.scene.bins_per_camera;
  const cameras = Math.max(1, Math.round(s.perception.length / bins));
  const gap = 12;
  const width = (canvas.width - gap * (cameras + 1)) / cameras;
  const max = Math.max(1, ...s.perception);
  const names = cameras === 3 ? ["left", "front", "right"] : [];
  for (let c = 0; c < cameras; ++c) {
    const x0 = gap + c * (width + gap);
    ctx.strokeStyle = "#ccc";
    ctx.strokeRect(x0, 10, width, canvas.height - 30);
    ctx.fillStyle = "#444";
    ctx.fillText(names[c] || `camera ${c}`, x0, canvas.height - 6);
    for (let b = 0; b < bins; ++b) {
      const v = s.perception[c * bins + b];
      const h = ((canvas.height - 34) * v) / max;
      ctx.fillStyle = PANEL_COLOURS[hello.scene.bin_colours[b]] || "#777";
      ctx.fillRect(x0 + (b * width) / bins + 1, canvas.height - 22 - h, width / bins - 2, h);
    }
  }
}

// Rendered runs: each camera's last image with the panels the pipeline found (JPEG, twice a second at most).
function showFrames(jpegs) {
  const box = $("frames");
  while (box.children.length < jpegs.length) box.appendChild(document.createElement("img"));
  while (box.children.length > jpegs.length) box.lastChild.remove();
  jpegs.forEach((b64, i) => {
    box.children[i].src = `data:image/jpeg;base64,${b64}`;
    box.children[i].alt = `camera ${i}`;
  });
  view.framesShown = (view.framesShown || 0) + 1;
  view.frameCount = jpegs.length;
}

// ---- SOM --------------------------------------------------------------------------------------------------
function buildSom() {
  const box = $("som");
  box.innerHTML = "";
  const som = view.hello.som;
  if (!som) {
    $("som-info").textContent = "(no SOM in this run)";
    view.somCells = 0;
    return;
  }
  box.style.gridTemplateColumns = `repeat(${som.width}, 1fr)`;
  for (let n = 0; n < som.nodes; ++n) {
    const cell = document.createElement("div");
    cell.className = "som-cell";
    cell.dataset.node = String(n);
    cell.style.background = nodeColour(n, 0.35);
    box.appendChild(cell);
  }
  view.somCells = box.querySelectorAll(".som-cell").length;
  $("som-info").textContent = `${som.width} x ${som.height} nodes` + (view.hello.som_note ? `; ${view.hello.som_note}` : "");
}

function drawSom() {
  const som = view.hello && view.hello.som;
  if (!som) return;
  const s = view.state;
  const cells = $("som").children;
  const greedy = s && s.greedy && s.greedy.length ? s.greedy : null;
  let lo = Infinity;
  let hi = -Infinity;
  if (greedy) for (const v of s.value.slice(0, som.nodes)) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
  const current = view.mode === "live" ? s && s.node : selectedNode();
  for (let n = 0; n < cells.length; ++n) {
    const cell = cells[n];
    cell.classList.toggle("current", n === current);
    if (greedy && n < greedy.length) {
      const v = s.value[n];
      const f = hi > lo ? (v - lo) / (hi - lo) : 0.5;
      cell.style.background = `rgb(${Math.round(255 - 120 * f)},${Math.round(255 - 40 * f)},${Math.round(255 - 160 * f)})`;
      cell.textContent = `${ACTION_ARROWS[greedy[n]] || "?"} ${v.toPrecision(4)}`;
    } else {
      cell.style.background = nodeColour(n, 0.35);
      cell.textContent = String(n);
    }
  }
}

// The critic's trace and TD error, the forgetting factor, and the learner's events as they happened (newest last).
let eventsShown = -1;
function drawLearner() {
  const s = view.state;
  const l = s && s.learner;
  const text = l
    ? `eligibility trace: ${l.trace_length} inputs; TD error ${l.td_error === null ? "-" : l.td_error.toFixed(3)}` +
      (l.forgetting === null ? "" : `; forgetting f_p ${l.forgetting.toFixed(4)}`)
    : "";
  if ($("learner").textContent !== text) $("learner").textContent = text;
  const total = (s && s.events_total) || 0;
  if (total === eventsShown) return;
  eventsShown = total;
  const list = $("events");
  list.replaceChildren(...((s && s.events) || []).map((e) => {
    const li = document.createElement("li");
    li.className = e.kind;
    li.textContent = `#${e.serial} trial ${e.trial} ${PHASES[e.phase]} episode ${e.episode} step ${e.step}: ${e.text}`;
    return li;
  }));
  list.scrollTop = list.scrollHeight;
  view.eventsShown = list.children.length;
}

// ---- learning curve ---------------------------------------------------------------------------------------
function curveEpisodes() {
  // The trial shown: live, the trial the robot is in; replay, the trial of the selected episode.
  let trial = 0;
  let cell = 0;
  if (view.mode === "live" && view.state && view.state.trial >= 0) { trial = view.state.trial; cell = view.state.cell || 0; }
  if (view.mode === "replay" && view.episodes[view.selected]) [trial, cell] = [view.episodes[view.selected][0], view.episodes[view.selected][7] || 0];
  return { trial, cell, rows: byTrial.get(trialKey(cell, trial)) || [] };
}

function drawCurve() {
  const canvas = $("curve");
  const ctx = canvas.getContext("2d");
  ctx.clearRect(0, 0, canvas.width, canvas.height);
  const { trial, cell, rows } = curveEpisodes();
  view.curvePoints = rows.length;
  const maxMoves = (view.hello && view.hello.scene.max_moves) || 50;
  const total = Math.max(rows.length, (view.hello && view.hello.run && view.hello.run.episodes_per_trial) || rows.length, 10);
  const left = 34, right = 8, top = 16, bottom = 22;
  const w = canvas.width - left - right;
  const h = canvas.height - top - bottom;
  const px = (i) => left + (w * (i + 0.5)) / total;
  const py = (m) => top + h - (h * m) / maxMoves;
  ctx.strokeStyle = "#999";
  ctx.lineWidth = 1;
  ctx.strokeRect(left, top, w, h);
  ctx.fillStyle = "#444";
  ctx.font = "11px sans-serif";
  for (const m of [0, maxMoves / 2, maxMoves]) ctx.fillText(String(m), 4, py(m) + 4);
  ctx.fillText(`${cell ? `cell ${cell}, ` : ""}trial ${trial}: ${rows.length} episodes`, left + 4, top - 4);
  // Phase boundaries and goal moves.
  for (let i = 1; i < rows.length; ++i) {
    const phaseChange = rows[i][1] !== rows[i - 1][1];
    const goalMove = rows[i][1] === rows[i - 1][1] && rows[i][6] !== rows[i - 1][6];
    if (phaseChange || goalMove) {
      ctx.strokeStyle = phaseChange ? "#666" : "#c22";
      ctx.setLineDash(goalMove ? [4, 3] : []);
      ctx.beginPath();
      ctx.moveTo(px(i - 0.5), top);
      ctx.lineTo(px(i - 0.5), top + h);
      ctx.stroke();
      ctx.setLineDash([]);
    }
  }
  rows.forEach((r, i) => {
    ctx.fillStyle = PHASE_COLOURS[r[1]];
    ctx.globalAlpha = r[5] ? 1 : 0.45;
    ctx.fillRect(px(i) - 1.5, py(r[4]) - 1.5, 3, 3);
  });
  ctx.globalAlpha = 1;
  // Running mean over the last ten episodes of the same phase.
  ctx.strokeStyle = "#111";
  ctx.lineWidth = 1.5;
  ctx.beginPath();
  let first = true;
  rows.forEach((r, i) => {
    let sum = 0;
    let n = 0;
    for (let j = i; j >= 0 && n < 10 && rows[j][1] === r[1]; --j, ++n) sum += rows[j][4];
    const y = py(sum / n);
    if (first || (i > 0 && rows[i - 1][1] !== r[1])) ctx.moveTo(px(i), y);
    else ctx.lineTo(px(i), y);
    first = false;
  });
  ctx.stroke();
  if (view.mode === "replay" && view.episodes[view.selected]) {
    const sel = view.episodes[view.selected];
    const i = rows.indexOf(sel);
    if (i >= 0) {
      ctx.strokeStyle = "#d24a1a";
      ctx.beginPath();
      ctx.moveTo(px(i), top);
      ctx.lineTo(px(i), top + h);
      ctx.stroke();
    }
  }
}

// ---- replay -----------------------------------------------------------------------------------------------
function selectedPath() {
  const e = view.episodes[view.selected];
  if (!e || !view.hello || !view.hello.paths) return null;
  return view.hello.paths.find((p) => p.trial === e[0] && p.phase === e[1] && p.episode === e[2]) || null;
}

function selectedNode() {
  return -1;
}

function selectEpisode(i) {
  view.selected = i;
  const e = view.episodes[i];
  const label = e ? `trial ${e[0]} ${PHASES[e[1]]} episode ${e[2]}: start ${e[3]}, ${e[4]} moves, ${e[5] ? "found" : "not found"}` : "";
  $("slider-label").textContent = label;
  const path = selectedPath();
  $("episode-info").textContent = e ? (path ? `path of ${path.points.length} poses` : "no path recorded for this episode (paths.csv)") : "";
  requestDraw();
}

// The arena and the cameras at every update; the SOM table at most twice a second and the curve when an
// episode ends (or the selection moves): a page costs the machine the run is on as little as it can.
let lastSomDraw = -Infinity;
let curveDrawnFor = null;
let lastCurveDraw = -Infinity;
function draw() {
  drawArena();
  drawCameras();
  const now = performance.now();
  const paused = view.state && view.state.paused;
  if (now - lastSomDraw >= 500 || paused || view.mode === "replay") {
    drawSom();
    drawLearner();
    lastSomDraw = now;
  }
  // The curve when an episode ended, at most twice a second while a live run goes on (at full speed episodes
  // end at every frame); at once when the trial shown changes, on a pause, at the end and in a replay.
  const trialKey = `${view.stages || 1}/${view.selected}/${view.state ? `${view.state.cell}/${view.state.trial}/${view.state.paused}/${view.state.finished}` : ""}`;
  const curveKey = `${trialKey}/${view.episodes.length}`;
  const live = view.mode === "live" && !paused && !(view.state && view.state.finished);
  if (curveKey !== curveDrawnFor && (!live || !curveDrawnFor || !curveDrawnFor.startsWith(`${trialKey}/`) || now - lastCurveDraw >= 500)) {
    drawCurve();
    curveDrawnFor = curveKey;
    lastCurveDraw = now;
  }
  const links = view.state && view.state.links;
  const linksText = links
    ? `links: ${links.frames} frames (pioneer ${links.pioneer_frames}, IR ${links.ir_frames}), ${links.rejected} bytes rejected, ` +
      `${links.reconnects} reconnects; IR detector: ${links.ir === 1 ? "PLATFORM" : links.ir === 0 ? "nothing" : "?"} ` +
      `(${links.ir_events} detections)` +
      (links.sonar_m && links.sonar_m.length
        ? `; sonar ${links.sonar_m.slice(0, 8).map((v) => (v === null ? "-" : v.toFixed(2))).join(" ")} m (front ring)` : "")
    : "";
  if ($("links").textContent !== linksText) $("links").textContent = linksText;
}

// ---- controls ---------------------------------------------------------------------------------------------
$("pause").onclick = () => send({ op: view.state && view.state.paused ? "resume" : "pause" });
$("step").onclick = () => send({ op: "step" });
$("speed").onchange = () => send({ op: "speed", moves_per_s: Number($("speed").value) || 0 });
$("move-platform").onclick = () => {
  const p = platformNow();
  const [x0, y0, x1, y1] = view.hello.scene.bounds;
  if (p) send({ op: "move_platform", x_m: x0 + x1 - p[0], y_m: y0 + y1 - p[1] });
};
$("show-platform").onchange = () => requestDraw();
$("show-map").onchange = () => requestDraw();
$("slider").oninput = () => selectEpisode(Number($("slider").value));
$("play").onclick = () => {
  if (playTimer) {
    clearInterval(playTimer);
    playTimer = null;
    $("play").textContent = "Play";
    return;
  }
  $("play").textContent = "Stop";
  if (Number($("slider").value) >= Number($("slider").max)) $("slider").value = 0;
  playTimer = setInterval(() => {
    const slider = $("slider");
    const next = Number(slider.value) + 1;
    if (next > Number(slider.max)) return $("play").onclick();
    slider.value = next;
    selectEpisode(next);
  }, 150);
};

connect();
