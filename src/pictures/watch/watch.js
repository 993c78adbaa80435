// The watch page's replay: robots moved from their recorded actions on the testbed grid,
// the team's state applied from the recorded events, drawn on the map, the charts and
// the panels. Everything comes from the JSON in #mission-data; nothing is fetched.
//
// No rule of the model is worked out here: goal lists, peer counters and the counts of
// answers come as the mission recorded them (a goal added or found redundant, a counter's
// new value, an rRGC marked as an answer's first), and the page applies and counts them.
"use strict";

// Errors are written into the page, so a headless browser's DOM dump shows them.
const pageErrors = [];
function reportError(message) {
  pageErrors.push(String(message));
  const box = document.getElementById("errors");
  box.textContent = pageErrors.join("\n");
  box.hidden = false;
  document.body.dataset.errors = String(pageErrors.length);
}
window.addEventListener("error", (e) => reportError("error: " + e.message + " (line " + e.lineno + ")"));
window.addEventListener("unhandledrejection", (e) => reportError("unhandled rejection: " + e.reason));

(function () {
  const D = JSON.parse(document.getElementById("mission-data").textContent);
  const N = D.robots;
  const T = D.steps;
  const W = D.testbed.width;
  const H = D.testbed.height;
  const HEADINGS = ["north", "east", "south", "west"];
  const DX = [0, 1, 0, -1];
  const DY = [-1, 0, 1, 0];
  const CUES = D.testbed.cues.map(([letter, colour, x, y]) => ({ letter, colour, x, y }));
  const KEYFRAME = 256;
  const TRAIL = 40;

  // ---------------------------------------------------------------- motion (§3.3.1)
  // The grid: true where a robot may stand. A move into an obstacle, a cue or off the
  // world leaves the robot where it is; turns never move it.
  // A changing world (§5.1) has a grid for each of its stages: `free` is the one in force.
  const grid = (cells) => Uint8Array.from(cells, (c) => (c === "." ? 1 : 0));
  const grids = [grid(D.testbed.free), ...D.stages.map(grid)];
  let free = grids[0];
  const isFree = (x, y) => x >= 0 && y >= 0 && x < W && y < H && free[y * W + x] === 1;

  // Actions: forward 0, right 1, left 2, back 3, four to a byte, lowest bits first.
  const bytes = Uint8Array.from(atob(D.actions), (c) => c.charCodeAt(0));
  const actionAt = (bit) => (bytes[bit >> 2] >> ((bit & 3) * 2)) & 3;

  function move(pose, r, action) {
    const h = pose[3 * r + 2];
    if (action === 1) pose[3 * r + 2] = (h + 1) & 3;
    else if (action === 2) pose[3 * r + 2] = (h + 3) & 3;
    else {
      const d = action === 0 ? h : (h + 2) & 3;
      const x = pose[3 * r] + DX[d];
      const y = pose[3 * r + 1] + DY[d];
      if (isFree(x, y)) {
        pose[3 * r] = x;
        pose[3 * r + 1] = y;
      }
    }
  }

  // ---------------------------------------------------------------- events
  const FIELDS = D.fields;
  const REAL_FIELDS = D.real_fields;
  // Zigzag LEB128 varints: per event the steps since the last one, the kind, the robot
  // and the kind's fields; a real field is an index into D.reals. An rRGC answers the
  // RGC just before it, whose requester and goal it takes.
  const events = [];
  {
    const b = Uint8Array.from(atob(D.events), (c) => c.charCodeAt(0));
    let at = 0;
    const next = () => {
      let z = 0;
      let scale = 1;
      for (;;) {
        const byte = b[at++];
        z += (byte & 0x7f) * scale;
        if (byte < 0x80) break;
        scale *= 128;
      }
      return z % 2 ? -(z + 1) / 2 : z / 2;
    };
    let step = 0;
    let rgc = null;
    while (at < b.length) {
      step += next();
      const kind = D.kinds[next()];
      const e = { step, kind, robot: next(), i: events.length };
      for (const f of FIELDS[kind]) e[f] = next();
      for (const f of REAL_FIELDS[kind] || []) e[f] = D.reals[e[f]];
      if (kind === "fault") e.fault = D.fault_kinds[e.fault];
      if (kind === "rgc") rgc = e;
      if (kind === "rrgc") {
        e.to = rgc.robot;
        e.goal = rgc.goal;
      }
      events.push(e);
    }
    if (events.length !== D.events_count) reportError("read " + events.length + " events of " + D.events_count);
  }
  const eventSteps = Float64Array.from(events, (e) => e.step);
  // Index of the first event after step t.
  function eventsUpTo(t) {
    let lo = 0;
    let hi = events.length;
    while (lo < hi) {
      const mid = (lo + hi) >> 1;
      if (eventSteps[mid] <= t) lo = mid + 1;
      else hi = mid;
    }
    return lo;
  }
  // A robot acts in every step up to the one in which it achieved its last goal.
  const finishedAt = new Array(N).fill(Infinity);
  for (const e of events) if (e.kind === "finish") finishedAt[e.robot] = e.step;
  // §5.2: the steps in which a faulty motor left a robot as it was, as the mission told
  // them (a "stall" event, written as a run of `run` steps in a row): its action in each
  // has no effect.
  const stalls = new Set();
  for (const e of events) if (e.kind === "stall") for (let k = 0; k < e.run; k++) stalls.add((e.step + k) * N + e.robot);
  // §5.2's directed search: by robot, the runs of steps in which it walked towards a goal
  // in view, as the mission told them ("seek" events), each [first step, last, goal].
  const seeks = Array.from({ length: N }, () => []);
  for (const e of events) if (e.kind === "seek") seeks[e.robot].push([e.step, e.step + e.run - 1, e.goal]);
  // The goal robot r walked towards in step t, or -1.
  function seekingAt(r, t) {
    const list = seeks[r];
    let lo = 0;
    let hi = list.length;
    while (lo < hi) {
      const mid = (lo + hi) >> 1;
      if (list[mid][0] <= t) lo = mid + 1;
      else hi = mid;
    }
    return lo > 0 && list[lo - 1][1] >= t ? list[lo - 1][2] : -1;
  }
  // The world's changes as the mission told them: at the recorded step t (after step t's
  // actions, before step t + 1's) the grid becomes the change's stage, and each robot a
  // new obstacle buried moves where the mission moved it.
  const changes = new Map();
  for (const e of events) {
    if (e.kind !== "change" && e.kind !== "displace") continue;
    if (!changes.has(e.step)) changes.set(e.step, { stage: 0, moved: [] });
    if (e.kind === "change") changes.get(e.step).stage = e.stage;
    else changes.get(e.step).moved.push(e);
  }
  let stageNow = 0;
  function changeAfter(pose, t) {
    const c = changes.size ? changes.get(t) : undefined;
    if (!c) return;
    stageNow = c.stage;
    free = grids[stageNow];
    for (const m of c.moved) {
      pose[3 * m.robot] = m.x;
      pose[3 * m.robot + 1] = m.y;
    }
  }
  // Robot r takes its recorded action `action` in step `step` (1 for the first).
  function act(pose, r, action, step) {
    if (stalls.size === 0 || !stalls.has(step * N + r)) move(pose, r, action);
  }

  // Poses at every KEYFRAME-th step, with where the next step's actions start.
  const keyPoses = [];
  const keyBits = [];
  const keyStages = [];
  const startPose = new Int32Array(3 * N);
  D.starts.forEach(([x, y, h], r) => {
    startPose[3 * r] = x;
    startPose[3 * r + 1] = y;
    startPose[3 * r + 2] = h;
  });
  const actionsTaken = new Array(N).fill(0);
  {
    const pose = startPose.slice();
    let bit = 0;
    for (let t = 0; t <= T; t++) {
      if (t % KEYFRAME === 0) {
        keyPoses.push(pose.slice());
        keyBits.push(bit);
        keyStages.push(stageNow);
      }
      if (t === T) break;
      changeAfter(pose, t);
      for (let r = 0; r < N; r++) {
        if (t + 1 <= finishedAt[r]) {
          act(pose, r, actionAt(bit++), t + 1);
          actionsTaken[r]++;
        }
      }
    }
    if (bit !== D.actions_count) {
      reportError("the recorded actions do not fit the schedule: " + bit + " read of " + D.actions_count);
    }
    // The mission recorded where each robot ended: the replay must agree.
    for (const e of events) {
      if (e.kind !== "end") continue;
      const r = e.robot;
      if (pose[3 * r] !== e.x || pose[3 * r + 1] !== e.y || pose[3 * r + 2] !== e.heading) {
        reportError("robot " + r + " replays to (" + pose[3 * r] + ", " + pose[3 * r + 1] + ") but the mission ended it at (" + e.x + ", " + e.y + ")");
      }
    }
  }

  // Poses at step t, and (when asked) each robot's cells over the last `trail` steps.
  function posesAt(t, trail) {
    const from = Math.max(0, t - (trail || 0));
    const k = Math.floor(from / KEYFRAME);
    const pose = keyPoses[k].slice();
    let bit = keyBits[k];
    stageNow = keyStages[k];
    free = grids[stageNow];
    const trails = trail ? Array.from({ length: N }, () => []) : null;
    for (let s = k * KEYFRAME; s < t; s++) {
      if (trails && s >= from) for (let r = 0; r < N; r++) trails[r].push([pose[3 * r], pose[3 * r + 1]]);
      changeAfter(pose, s);
      for (let r = 0; r < N; r++) if (s + 1 <= finishedAt[r]) act(pose, r, actionAt(bit++), s + 1);
    }
    if (trails) for (let r = 0; r < N; r++) trails[r].push([pose[3 * r], pose[3 * r + 1]]);
    return { pose, trails };
  }

  // ---------------------------------------------------------------- the team's state
  // Applied from the events: goal lists (§3.3.3), peer counters (§3.3.5), routes and
  // counts. Moving forward applies the new events; moving back starts again from 0.
  function freshState() {
    return {
      next: 0,
      goals: Array.from({ length: N }, () => []),
      found: Array.from({ length: N }, () => new Set()),
      achieved: Array.from({ length: N }, () => new Set()),
      routes: Array.from({ length: N }, () => []),
      // c[j][i] at j * N + i: its value as the rule compares it, and its credits.
      counters: new Float64Array(N * N),
      credits: new Uint32Array(N * N),
      // §5.2: each robot's faults, and its relative utility at the last check (NaN
      // before the first).
      faults: Array.from({ length: N }, () => []),
      utility: new Float64Array(N).fill(NaN),
      robot: Array.from({ length: N }, () => ({
        goals_achieved: 0, subgoals_achieved: 0, cues_found: 0, routes_by_experience: 0,
        map_contribution: 0, routes_to_mission_goals: 0, subgoal_routes_by_experience: 0,
        routes_received: 0, rgc_answered: 0, refusals_at_zero: 0, refusals_above_zero: 0,
        refusals_when_finished: 0, rgc_auto_rooted: 0, rgc_subgoal: 0, subgoals_added: 0,
        abstentions: 0, finished_at: null, first_refusal: null, alarms: 0, last_alarm: null, stalls: 0, seek_steps: 0,
        messages_sent: { rgc: 0, rrgc: 0, cm: 0, sas: 0, count: 0 },
      })),
      messages: { rgc: 0, rrgc: 0, cm: 0, sas: 0, count: 0 },
      // Task co-operation (§5.2's RTC), from its events only; leader -1: none yet.
      rtc: { sent: 0, accepted: 0, transferred: 0, leader: -1 },
    };
  }
  let state = freshState();
  let initialGoals = 0;

  // Takes goal `cue` off robot r's list, as an achievement or a redundant-goal event says.
  function removeGoal(s, r, cue) {
    const list = s.goals[r];
    const at = list.findIndex((g) => g.cue === cue);
    if (at < 0) throw new Error("robot " + r + " has no goal (cue " + cue + ") to remove");
    list.splice(at, 1);
  }

  function apply(s, e) {
    const me = s.robot[e.robot];
    // Messages, counted by kind for the team and for their sender; RTC's (§5.2) as the
    // engine counts them, each count appearing with its first message (a mission
    // without RTC reports none).
    if (e.kind === "rtc" || e.kind === "rrtc") {
      s.messages[e.kind] = (s.messages[e.kind] || 0) + 1;
      me.messages_sent[e.kind] = (me.messages_sent[e.kind] || 0) + 1;
    } else if (e.kind in s.messages) {
      s.messages[e.kind]++;
      me.messages_sent[e.kind]++;
    }
    switch (e.kind) {
      case "arrive":
        me.cues_found++;
        s.found[e.robot].add(e.cue);
        break;
      case "achieve":
        // The goals the removal takes with it follow as "redundant" events.
        removeGoal(s, e.robot, e.cue);
        if (e.subgoal) me.subgoals_achieved++;
        else {
          me.goals_achieved++;
          s.achieved[e.robot].add(e.cue);
        }
        break;
      case "redundant":
        removeGoal(s, e.robot, e.cue);
        break;
      // Task co-operation (§5.2's RTC): counted apart from the thesis's messages; a
      // transfer takes the goal off the sender's list (the receiver's "goal" events
      // follow); the leader is whom the last "leader" event names.
      case "rtc":
        s.rtc.sent++;
        break;
      case "rrtc":
        s.rtc.accepted++;
        break;
      case "transfer":
        removeGoal(s, e.robot, e.goal);
        s.rtc.transferred++;
        break;
      case "leader":
        s.rtc.leader = e.robot;
        break;
      case "finish":
        me.finished_at = e.step;
        break;
      case "goal":
        s.goals[e.robot].push({ cue: e.cue, root: e.root, by: e.offered_by });
        if (e.subgoal) me.subgoals_added++;
        break;
      case "learn":
        me.routes_by_experience++;
        if (e.flags & 1) me.map_contribution++;
        if (e.flags & 2) me.subgoal_routes_by_experience++;
        if (e.flags & 4) me.routes_to_mission_goals++;
        s.routes[e.robot].push({ step: e.step, head: e.head, tail: e.tail, len: e.len, from: -1 });
        break;
      case "rgc":
        if (e.subgoal) me.rgc_subgoal++;
        else me.rgc_auto_rooted++;
        break;
      case "rrgc":
        if (e.first) me.rgc_answered++;
        break;
      case "counter":
        s.counters[e.robot * N + e.peer] = e.value;
        s.credits[e.robot * N + e.peer] = e.credits;
        break;
      case "refuse":
        if (me.first_refusal === null) me.first_refusal = e.step;
        if (e.flags & 1) me.refusals_at_zero++;
        else me.refusals_above_zero++;
        if (e.flags & 2) me.refusals_when_finished++;
        break;
      case "sas":
        s.robot[e.to].routes_received++;
        s.routes[e.to].push({ step: e.step, head: e.head, tail: e.goal, len: e.len, from: e.robot });
        break;
      case "abstain":
        me.abstentions++;
        break;
      case "fault":
        s.faults[e.robot].push({ kind: e.fault, severity: e.severity, from: e.from });
        break;
      case "stall":
        me.stalls += e.run;
        break;
      case "change":
      case "displace":
        break;
      case "seek":
        me.seek_steps += e.run;
        break;
      case "utility":
        s.utility[e.robot] = e.relative;
        break;
      case "alarm":
        me.alarms++;
        me.last_alarm = e.step;
        break;
      case "cm":
      case "count":
      case "end":
        break;
      default:
        throw new Error("unknown event kind " + e.kind);
    }
  }

  function stateAt(t) {
    const end = eventsUpTo(t);
    if (end < state.next) state = freshState();
    while (state.next < end) apply(state, events[state.next++]);
    return state;
  }
  initialGoals = stateAt(0).goals.map((g) => g.length);

  // ---------------------------------------------------------------- drawing helpers
  const MAP = D.map;
  const robotColour = (r) => "hsl(" + ((r * 137.508) % 360).toFixed(1) + ", 72%, " + (r % 2 ? 38 : 48) + "%)";
  const KIND_COLOUR = {
    rgc: "#0072b2", rrgc: "#009e73", cm: "#cc79a7", sas: "#e69f00", refuse: "#d55e00",
    achieve: "#1d1d1f", finish: "#1d1d1f", learn: "#6a4c93", arrive: "#8a8a8a",
    goal: "#8a8a8a", redundant: "#8a8a8a", abstain: "#999999", count: "#56b4e9", counter: "#009e73",
    fault: "#b00020", alarm: "#b00020", stall: "#999999", utility: "#999999", seek: "#6a4c93",
    change: "#1d1d1f", displace: "#8a8a8a",
    rtc: "#b8860b", rrtc: "#8b4513", transfer: "#8b0000", leader: "#8b0000",
  };
  // §5.2's malfunction, if the mission had one: its faults (from the set-up's events),
  // the alarm's threshold (from the configuration) and whether utilities were told.
  const FAULTS = events.filter((e) => e.kind === "fault");
  const THETA = D.config.alarm > 0 ? D.config.alarm : null;
  const faultyAt = (r, step) => FAULTS.some((f) => f.robot === r && step >= f.from);
  const cueName = (c) => "[" + CUES[c].letter + "," + CUES[c].colour + "]";
  const cueHtml = (c) => '<span class="cue ' + CUES[c].colour + '">' + cueName(c) + "</span>";
  const fmt = (n) => Number(n).toLocaleString("en-GB");
  const cx = (x) => MAP.x0 + (x + 0.5) * MAP.cell;
  const cy = (y) => MAP.y0 + (y + 0.5) * MAP.cell;

  const overlay = document.getElementById("overlay");
  const ctx = overlay.getContext("2d");
  function sizeOverlay() {
    const scale = Math.min(3, Math.max(1, window.devicePixelRatio || 1));
    overlay.width = Math.round(MAP.width * scale);
    overlay.height = Math.round(MAP.height * scale);
    ctx.setTransform(scale, 0, 0, scale, 0, 0);
  }

  // ---------------------------------------------------------------- player
  const SPEEDS = [1, 2, 5, 10, 20, 50, 100, 200, 500, 1000, 2000, 5000, 10000, 20000, 50000];
  let t = 0;
  let playing = false;
  let speed = SPEEDS.find((s) => s >= T / 120) || SPEEDS[SPEEDS.length - 1];
  let selected = -1;
  let carry = 0;
  let lastFrame = 0;

  const el = (id) => document.getElementById(id);
  const speedBox = el("speed");
  for (const s of SPEEDS) speedBox.add(new Option(fmt(s) + " steps/s", String(s)));
  speedBox.value = String(speed);
  const timeline = el("timeline");
  timeline.max = String(T);

  const JUMPS = [
    ["achieve", "goal achieved", (e) => !e.subgoal],
    ["finish", "robot finished", () => true],
    ["rgc", "RGC", () => true],
    ["rrgc", "rRGC", () => true],
    ["cm", "CM", () => true],
    ["sas", "SAS (route sent)", () => true],
    ["refuse", "refusal", () => true],
    ["refuse0", "refusal at counter 0", (e) => e.flags & 1],
    ["learn", "route learned", () => true],
    ["alarm", "alarm raised (§5.2)", () => true],
    ["change", "world change (§5.1)", () => true],
  ];
  const jumpBox = el("jump-kind");
  for (const [key, label] of JUMPS) jumpBox.add(new Option(label, key));
  jumpBox.value = "sas";

  function matchesJump(e) {
    const [key, , pred] = JUMPS.find((j) => j[0] === jumpBox.value);
    const kind = key === "refuse0" ? "refuse" : key;
    if (e.kind !== kind || !pred(e)) return false;
    return selected < 0 || e.robot === selected || e.to === selected;
  }
  function jump(dir) {
    if (dir > 0) {
      for (let i = eventsUpTo(t); i < events.length; i++) if (matchesJump(events[i])) return seek(events[i].step);
    } else {
      for (let i = eventsUpTo(t - 1) - 1; i >= 0; i--) if (matchesJump(events[i])) return seek(events[i].step);
    }
  }

  function seek(to) {
    t = Math.max(0, Math.min(T, Math.round(to)));
    if (t === T) setPlaying(false);
    render();
  }
  function setPlaying(on) {
    playing = on && t < T;
    el("play").innerHTML = playing ? "&#x2016; Pause" : "&#x25B6; Play";
    if (playing) {
      lastFrame = performance.now();
      carry = 0;
      requestAnimationFrame(frame);
    }
  }
  function frame(now) {
    if (!playing) return;
    carry += ((now - lastFrame) / 1000) * speed;
    lastFrame = now;
    const steps = Math.floor(carry);
    if (steps > 0) {
      carry -= steps;
      seek(t + steps);
    }
    if (playing) requestAnimationFrame(frame);
  }
  function setSpeed(dir) {
    const i = SPEEDS.indexOf(speed) + dir;
    if (i >= 0 && i < SPEEDS.length) speed = SPEEDS[i];
    speedBox.value = String(speed);
  }

  el("play").onclick = () => setPlaying(!playing);
  el("to-start").onclick = () => seek(0);
  el("to-end").onclick = () => seek(T);
  el("back").onclick = () => seek(t - 1);
  el("forward").onclick = () => seek(t + 1);
  el("prev-event").onclick = () => jump(-1);
  el("next-event").onclick = () => jump(1);
  speedBox.onchange = () => (speed = Number(speedBox.value));
  timeline.oninput = () => seek(Number(timeline.value));
  document.addEventListener("keydown", (e) => {
    if (e.target instanceof HTMLSelectElement || e.ctrlKey || e.metaKey || e.altKey) return;
    const big = e.shiftKey ? 100 : 1;
    const keys = {
      " ": () => setPlaying(!playing),
      ArrowLeft: () => seek(t - big),
      ArrowRight: () => seek(t + big),
      PageUp: () => seek(t - 1000),
      PageDown: () => seek(t + 1000),
      Home: () => seek(0),
      End: () => seek(T),
      "+": () => setSpeed(1),
      "=": () => setSpeed(1),
      "-": () => setSpeed(-1),
      n: () => jump(1),
      N: () => jump(1),
      p: () => jump(-1),
      P: () => jump(-1),
      "]": () => select((selected + 1) % N),
      "[": () => select((selected + N - 1) % N),
      Escape: () => select(-1),
    };
    const act = keys[e.key];
    if (act) {
      e.preventDefault();
      act();
    }
  });
  overlay.addEventListener("click", (e) => {
    const box = overlay.getBoundingClientRect();
    const x = ((e.clientX - box.left) / box.width) * MAP.width;
    const y = ((e.clientY - box.top) / box.height) * MAP.height;
    const { pose } = posesAt(t, 0);
    let best = -1;
    let bestD = (1.6 * MAP.cell) ** 2;
    for (let r = 0; r < N; r++) {
      const d = (cx(pose[3 * r]) - x) ** 2 + (cy(pose[3 * r + 1]) - y) ** 2;
      if (d < bestD) {
        bestD = d;
        best = r;
      }
    }
    select(best);
  });
  function select(r) {
    selected = r;
    render();
  }

  // ---------------------------------------------------------------- the map
  function line(x1, y1, x2, y2, colour, width, dashed, alpha) {
    ctx.globalAlpha = alpha;
    ctx.strokeStyle = colour;
    ctx.lineWidth = width;
    ctx.setLineDash(dashed ? [5, 4] : []);
    ctx.beginPath();
    ctx.moveTo(x1, y1);
    ctx.lineTo(x2, y2);
    ctx.stroke();
    ctx.setLineDash([]);
  }
  function ring(x, y, radius, colour, width, alpha, dashed) {
    ctx.globalAlpha = alpha;
    ctx.strokeStyle = colour;
    ctx.lineWidth = width;
    ctx.setLineDash(dashed ? [3, 3] : []);
    ctx.beginPath();
    ctx.arc(x, y, radius, 0, 2 * Math.PI);
    ctx.stroke();
    ctx.setLineDash([]);
  }

  function drawMap(s, pose, trails) {
    const c = MAP.cell;
    ctx.clearRect(0, 0, MAP.width, MAP.height);
    // A changed world: the cells of the stage in force that differ from the testbed's,
    // a new obstacle dark with a red edge, a cell made free pale.
    if (stageNow > 0) {
      for (let i = 0; i < W * H; i++) {
        if (free[i] === grids[0][i]) continue;
        const x = MAP.x0 + (i % W) * c;
        const y = MAP.y0 + Math.floor(i / W) * c;
        ctx.globalAlpha = 1;
        ctx.fillStyle = free[i] ? "#f6f1e7" : "#3a3a3c";
        ctx.fillRect(x, y, c, c);
        if (!free[i]) {
          ctx.strokeStyle = KIND_COLOUR.fault;
          ctx.lineWidth = 1;
          ctx.strokeRect(x + 0.5, y + 0.5, c - 1, c - 1);
        }
      }
    }
    // The selected robot's cues: found (grey ring), mission goals achieved (black tick),
    // and its first goal now (dashed ring in its colour), as the legend says.
    if (selected >= 0) {
      for (const q of s.found[selected]) ring(cx(CUES[q].x), cy(CUES[q].y), c * 0.85, "#555", 1.5, 0.9);
      for (const q of s.achieved[selected]) {
        ctx.globalAlpha = 1;
        ctx.strokeStyle = "#111";
        ctx.lineWidth = 2.5;
        const x = cx(CUES[q].x);
        const y = cy(CUES[q].y);
        ctx.beginPath();
        ctx.moveTo(x - c * 0.55, y + c * 0.05);
        ctx.lineTo(x - c * 0.15, y + c * 0.5);
        ctx.lineTo(x + c * 0.65, y - c * 0.6);
        ctx.stroke();
      }
      const first = s.goals[selected][0];
      if (first) ring(cx(CUES[first.cue].x), cy(CUES[first.cue].y), c * 1.1, robotColour(selected), 2.5, 1, true);
    }
    // Trails.
    for (let r = 0; r < N; r++) {
      const tr = trails[r];
      ctx.globalAlpha = selected < 0 || selected === r ? 0.55 : 0.18;
      ctx.strokeStyle = robotColour(r);
      ctx.lineWidth = Math.max(1.5, c * 0.22);
      ctx.beginPath();
      tr.forEach(([x, y], i) => (i ? ctx.lineTo(cx(x), cy(y)) : ctx.moveTo(cx(x), cy(y))));
      ctx.stroke();
    }
    // Messages of the last moments: a window that grows with the speed.
    const window = Math.max(1, Math.round(speed * 0.25));
    const from = eventsUpTo(t - window);
    const to = eventsUpTo(t);
    const px = (r) => cx(pose[3 * r]);
    const py = (r) => cy(pose[3 * r + 1]);
    let drawn = 0;
    for (let i = to - 1; i >= from && drawn < 50; i--) {
      const e = events[i];
      const age = (t - e.step) / window;
      const alpha = Math.max(0.15, 1 - age);
      const a = e.robot;
      switch (e.kind) {
        case "rgc":
          ring(px(a), py(a), c * (1.4 + 1.2 * age), KIND_COLOUR.rgc, 2, alpha);
          break;
        case "rrgc":
          line(px(a), py(a), px(e.to), py(e.to), KIND_COLOUR.rrgc, 1.5, false, alpha * 0.8);
          break;
        case "cm":
          line(px(a), py(a), px(e.to), py(e.to), KIND_COLOUR.cm, 2.5, false, alpha);
          break;
        case "sas":
          line(px(a), py(a), px(e.to), py(e.to), KIND_COLOUR.sas, 4, false, alpha);
          break;
        case "refuse":
          line(px(a), py(a), px(e.to), py(e.to), KIND_COLOUR.refuse, 2, e.flags & 1, alpha);
          break;
        case "achieve":
          if (!e.subgoal) ring(cx(CUES[e.cue].x), cy(CUES[e.cue].y), c * 1.3, "#111", 3, alpha);
          break;
        case "alarm":
          ring(px(a), py(a), c * (1.6 + 1.6 * age), KIND_COLOUR.alarm, 3, alpha);
          break;
        case "rtc":
          line(px(a), py(a), px(e.to), py(e.to), KIND_COLOUR.rtc, 2, true, alpha);
          break;
        case "transfer":
          line(px(a), py(a), px(e.to), py(e.to), KIND_COLOUR.transfer, 4, false, alpha);
          ring(cx(CUES[e.goal].x), cy(CUES[e.goal].y), c * 1.3, KIND_COLOUR.transfer, 3, alpha, true);
          break;
        default:
          continue;
      }
      drawn++;
    }
    // Directed search: a dotted line from a robot to the goal in view it walks towards.
    for (let r = 0; r < N; r++) {
      const g = seekingAt(r, t);
      if (g >= 0) line(px(r), py(r), cx(CUES[g].x), cy(CUES[g].y), robotColour(r), selected === r ? 2.5 : 1.5, true, selected < 0 || selected === r ? 0.9 : 0.35);
    }
    // Robots: a disc with a pointer for the heading, its number beside it; a robot
    // that has finished its goals is drawn hollow.
    for (let r = 0; r < N; r++) {
      const x = px(r);
      const y = py(r);
      const h = pose[3 * r + 2];
      const rad = Math.max(3, c * 0.42);
      const done = t >= finishedAt[r];
      ctx.globalAlpha = selected < 0 || selected === r ? 1 : 0.55;
      ctx.fillStyle = done ? "#ffffff" : robotColour(r);
      ctx.strokeStyle = done ? "#666" : "#111";
      ctx.lineWidth = 1.2;
      ctx.beginPath();
      ctx.arc(x, y, rad, 0, 2 * Math.PI);
      ctx.fill();
      ctx.stroke();
      ctx.fillStyle = done ? "#666" : "#111";
      ctx.beginPath();
      ctx.moveTo(x + DX[h] * rad * 1.7, y + DY[h] * rad * 1.7);
      ctx.lineTo(x + DY[h] * rad * 0.8, y - DX[h] * rad * 0.8);
      ctx.lineTo(x - DY[h] * rad * 0.8, y + DX[h] * rad * 0.8);
      ctx.closePath();
      ctx.fill();
      if (c >= 10) {
        ctx.font = "bold " + Math.round(c * 0.62) + "px DejaVu Sans, sans-serif";
        ctx.fillStyle = "#111";
        ctx.textBaseline = "bottom";
        ctx.fillText(String(r), x + rad * 0.7, y - rad * 0.5);
      }
      if (r === selected) ring(x, y, rad * 2.1, "#111", 2, 1);
      // A robot with a fault in force: a dashed red ring.
      if (FAULTS.length && faultyAt(r, t)) ring(x, y, rad * 1.55, KIND_COLOUR.fault, 2, 1, true);
      // The current leader (§5.2's RTC), as the last "leader" event named it.
      if (r === s.rtc.leader) ring(x, y, rad * 2.6, KIND_COLOUR.leader, 3, 1);
    }
    ctx.globalAlpha = 1;
  }

  // ---------------------------------------------------------------- charts
  // Running totals in buckets of the mission, from all the events once.
  const BUCKETS = Math.max(1, Math.min(T, 400));
  const bucketOf = (step) => Math.min(BUCKETS - 1, Math.floor((step / Math.max(1, T)) * BUCKETS));
  const series = {
    goals: Array.from({ length: N }, () => new Float64Array(BUCKETS + 1)),
    messages: { rgc: new Float64Array(BUCKETS + 1), rrgc: new Float64Array(BUCKETS + 1), cm: new Float64Array(BUCKETS + 1), sas: new Float64Array(BUCKETS + 1), count: new Float64Array(BUCKETS + 1) },
    refusals: { at_zero: new Float64Array(BUCKETS + 1), above_zero: new Float64Array(BUCKETS + 1) },
  };
  for (const e of events) {
    const b = bucketOf(e.step) + 1;
    if (e.kind === "achieve" && !e.subgoal) series.goals[e.robot][b]++;
    else if (e.kind in series.messages) series.messages[e.kind][b]++;
    else if (e.kind === "refuse") series.refusals[e.flags & 1 ? "at_zero" : "above_zero"][b]++;
  }
  // §5.2: each robot's relative utility as last told by the end of each bucket (a level,
  // not a running total), and the alarms as (step, robot).
  const utilities = Array.from({ length: N }, () => new Float64Array(BUCKETS + 1).fill(NaN));
  let utilityTold = false;
  const alarmsTold = [];
  for (const e of events) {
    if (e.kind === "utility") {
      utilities[e.robot][bucketOf(e.step) + 1] = e.relative;
      utilityTold = true;
    } else if (e.kind === "alarm") alarmsTold.push(e);
  }
  for (const u of utilities) for (let i = 1; i <= BUCKETS; i++) if (Number.isNaN(u[i])) u[i] = u[i - 1];
  const cumulate = (a) => {
    for (let i = 1; i < a.length; i++) a[i] += a[i - 1];
  };
  series.goals.forEach(cumulate);
  Object.values(series.messages).forEach(cumulate);
  Object.values(series.refusals).forEach(cumulate);
  const MESSAGE_LINES = [["rgc", "RGC"], ["rrgc", "rRGC"], ["cm", "CM"], ["sas", "SAS"], ["count", "count"]].filter(
    ([k]) => k !== "count" || series.messages.count[BUCKETS] > 0,
  );

  // The smallest round step between ticks, 1, 2 or 5 times a power of ten, that splits
  // 0 to `top` into at most n + 1 parts (so n or so ticks, never just two).
  function roundStep(top, n) {
    const raw = Math.max(1, top) / (n + 1);
    const p10 = Math.pow(10, Math.floor(Math.log10(raw)));
    return Math.max(1, [1, 2, 5, 10].map((m) => m * p10).find((v) => v >= raw));
  }
  // Each chart's left margin, as wide as its widest y label (the clicks read it too).
  const chartLeft = {};

  // `marks`, if given, draws over the lines: it is called with the context, the x of a
  // step, the y of a value, and the plot's top and bottom.
  function drawChart(id, lines, yMax, marks) {
    const canvas = el(id);
    const g = canvas.getContext("2d");
    const w = canvas.width;
    const h = canvas.height;
    const R = 8;
    const TOP = 8;
    const B = 34;
    g.clearRect(0, 0, w, h);
    g.font = "11px DejaVu Sans, sans-serif";
    g.fillStyle = "#5a5a60";
    g.strokeStyle = "#e4e1da";
    g.lineWidth = 1;
    const tick = roundStep(yMax, 4);
    const max = Math.max(1, Math.ceil(Math.max(1, yMax) / tick) * tick);
    const yTicks = [];
    for (let v = 0; v <= max; v += tick) yTicks.push(v);
    // The margin fits the widest label ("1,000,000" is not clipped to "000,000").
    const widest = Math.max(...yTicks.map((v) => g.measureText(fmt(v)).width));
    const L = Math.max(30, Math.ceil(widest) + 8);
    chartLeft[id] = L;
    for (const v of yTicks) {
      const y = TOP + (h - TOP - B) * (1 - v / max);
      g.beginPath();
      g.moveTo(L, y);
      g.lineTo(w - R, y);
      g.stroke();
      g.textAlign = "right";
      g.textBaseline = "middle";
      g.fillText(fmt(v), L - 4, y);
    }
    g.textBaseline = "top";
    g.textAlign = "left";
    const xStep = roundStep(T, 4);
    const xTicks = [];
    for (let v = 0; v <= T; v += xStep) {
      xTicks.push(v);
      // Centred under its step, but kept inside the canvas at either end.
      const tw = g.measureText(fmt(v)).width;
      const x = L + ((w - L - R) * v) / Math.max(1, T);
      g.fillText(fmt(v), Math.min(w - tw, Math.max(0, x - tw / 2)), h - B + 5);
    }
    g.textAlign = "center";
    g.textBaseline = "bottom";
    g.fillText("step", L + (w - L - R) / 2, h - 2);
    // What a test reads back: the labels drawn and whether each fits its margin.
    canvas.setAttribute(
      "data-axes",
      JSON.stringify({ left: L, widest_y: widest, y_ticks: yTicks, x_ticks: xTicks, x_label: "step", width: w }),
    );
    const X = (i) => L + ((w - L - R) * i) / BUCKETS;
    const Y = (v) => TOP + (h - TOP - B) * (1 - v / max);
    const xt = L + ((w - L - R) * t) / Math.max(1, T);
    // What is still to come is drawn faint, what has happened in full.
    for (const [part, alpha] of [[[xt, w], 0.22], [[0, xt], 1]]) {
      g.save();
      g.beginPath();
      g.rect(part[0], 0, part[1] - part[0], h);
      g.clip();
      g.globalAlpha = alpha;
      for (const [values, colour, width] of lines) {
        g.strokeStyle = colour;
        g.lineWidth = width;
        g.beginPath();
        for (let i = 0; i <= BUCKETS; i++) (i ? g.lineTo : g.moveTo).call(g, X(i), Y(values[i]));
        g.stroke();
      }
      g.restore();
    }
    if (marks) marks(g, (step) => L + ((w - L - R) * step) / Math.max(1, T), Y, TOP, h - B);
    g.strokeStyle = "#111";
    g.lineWidth = 1.5;
    g.beginPath();
    g.moveTo(xt, TOP);
    g.lineTo(xt, h - B);
    g.stroke();
  }
  for (const id of ["chart-goals", "chart-messages", "chart-refusals", "chart-utility"]) {
    el(id).addEventListener("click", (e) => {
      const box = e.target.getBoundingClientRect();
      const L = (chartLeft[id] / e.target.width) * box.width;
      const R = (8 / e.target.width) * box.width;
      seek(((e.clientX - box.left - L) / (box.width - L - R)) * T);
    });
  }
  const keyItem = (colour, text) => '<b style="--c:' + colour + '">&#x25A0;</b> ' + text;

  function drawCharts(s) {
    const goalLines = series.goals.map((v, r) => [v, robotColour(r), r === selected ? 3 : 1.2]);
    if (selected >= 0) goalLines.push(goalLines.splice(selected, 1)[0]);
    drawChart("chart-goals", goalLines, Math.max(1, ...initialGoals, D.config.goals));
    const done = s.robot.filter((x) => x.finished_at !== null).length;
    const total = s.robot.reduce((a, x) => a + x.goals_achieved, 0);
    el("key-goals").innerHTML =
      fmt(total) + " of " + fmt(N * D.config.goals) + " goals achieved, " + done + " of " + N + " robots finished" +
      (selected >= 0 ? "; robot " + selected + " in bold: " + s.robot[selected].goals_achieved : "");
    drawChart(
      "chart-messages",
      MESSAGE_LINES.map(([k]) => [series.messages[k], KIND_COLOUR[k === "count" ? "count" : k], 2]),
      Math.max(...MESSAGE_LINES.map(([k]) => series.messages[k][BUCKETS])),
    );
    el("key-messages").innerHTML = MESSAGE_LINES.map(([k, label]) => keyItem(KIND_COLOUR[k], label + " " + fmt(s.messages[k]))).join(" &#xB7; ");
    const z = s.robot.reduce((a, x) => a + x.refusals_at_zero, 0);
    const p = s.robot.reduce((a, x) => a + x.refusals_above_zero, 0);
    drawChart(
      "chart-refusals",
      [[series.refusals.at_zero, KIND_COLOUR.refuse, 2], [series.refusals.above_zero, "#7f3c8d", 2]],
      Math.max(series.refusals.at_zero[BUCKETS], series.refusals.above_zero[BUCKETS]),
    );
    el("key-refusals").innerHTML =
      keyItem(KIND_COLOUR.refuse, "at counter 0: " + fmt(z)) + " &#xB7; " + keyItem("#7f3c8d", "at counter &gt; 0: " + fmt(p));
    if (utilityTold) drawUtility(s);
  }
  el("figure-utility").hidden = !utilityTold;

  // §5.2's relative utility over time: a faulty robot's line bold, the fault's step a
  // dashed red line, θ a dashed grey line, each alarm a red dot.
  function drawUtility(s) {
    const faulty = (r) => FAULTS.some((f) => f.robot === r);
    const lines = utilities.map((v, r) => [v, robotColour(r), faulty(r) || r === selected ? 3 : 1]);
    const order = lines.map((_, r) => r).sort((a, b) => (faulty(a) || a === selected) - (faulty(b) || b === selected));
    let top = THETA || 0;
    for (const u of utilities) for (const v of u) if (v > top) top = v;
    drawChart("chart-utility", order.map((r) => lines[r]), top, (g, X, Y, y0, y1) => {
      g.setLineDash([5, 4]);
      g.lineWidth = 1.5;
      g.strokeStyle = KIND_COLOUR.fault;
      for (const f of FAULTS) {
        g.beginPath();
        g.moveTo(X(f.from), y0);
        g.lineTo(X(f.from), y1);
        g.stroke();
      }
      if (THETA !== null) {
        g.strokeStyle = "#5a5a60";
        g.beginPath();
        g.moveTo(X(0), Y(THETA));
        g.lineTo(X(T), Y(THETA));
        g.stroke();
      }
      g.setLineDash([]);
      g.fillStyle = KIND_COLOUR.alarm;
      for (const a of alarmsTold) {
        if (a.step > t) break;
        const u = utilities[a.robot][bucketOf(a.step) + 1];
        g.beginPath();
        g.arc(X(a.step), Y(Number.isNaN(u) ? 0 : u), 3.5, 0, 2 * Math.PI);
        g.fill();
      }
    });
    const raised = s.robot.reduce((a, x) => a + x.alarms, 0);
    const now = selected >= 0 && !Number.isNaN(s.utility[selected]) ? "; robot " + selected + " now " + s.utility[selected].toFixed(2) : "";
    el("key-utility").innerHTML =
      keyItem(KIND_COLOUR.fault, FAULTS.map((f) => "R" + f.robot + " " + f.kind + " from step " + fmt(f.from)).join(", ") || "no fault") +
      " &#xB7; " + (THETA !== null ? "&#x3B8; = " + THETA + ", " + fmt(raised) + " alarms raised" : "no alarm set") + now;
  }

  // ---------------------------------------------------------------- panels
  function describe(e) {
    const R = (r) => "R" + r;
    switch (e.kind) {
      case "arrive": return R(e.robot) + " finds " + cueHtml(e.cue);
      case "achieve":
        return e.subgoal
          ? R(e.robot) + " reaches subgoal " + cueHtml(e.cue) + " (root " + cueHtml(e.root) + ")"
          : R(e.robot) + " achieves goal " + cueHtml(e.cue);
      case "finish": return R(e.robot) + " has achieved all its goals and stops";
      case "goal":
        return R(e.robot) + " adds goal " + cueHtml(e.cue) + (e.root !== e.cue ? " &#x2190; " + cueHtml(e.root) : "") +
          (e.offered_by >= 0 ? " (offered by R" + e.offered_by + ")" : "");
      case "redundant":
        return R(e.robot) + " drops goal " + cueHtml(e.cue) + ": its root " + cueHtml(e.root) + " is no longer a goal";
      case "learn":
        return R(e.robot) + " learns route " + cueHtml(e.head) + "&#x2192;" + cueHtml(e.tail) + " (" + e.len + " SAPs" +
          (e.flags & 1 ? ", map contribution" : "") + ")";
      case "rgc": return R(e.robot) + " RGC: who has a route to " + cueHtml(e.goal) + "?";
      case "rrgc": return R(e.robot) + " &#x2192; " + R(e.to) + " rRGC: route " + cueHtml(e.head) + "&#x2192;" + cueHtml(e.goal) + ", " + e.len + " SAPs";
      case "refuse":
        return R(e.robot) + " refuses " + R(e.to) + (e.flags & 1 ? " (counter 0)" : " (counter &gt; 0)") + (e.flags & 2 ? ", finished itself" : "");
      case "cm": return R(e.robot) + " &#x2192; " + R(e.to) + " CM: I am at " + cueHtml(e.head) + ", send the route to " + cueHtml(e.goal);
      case "sas": return R(e.robot) + " &#x2192; " + R(e.to) + " SAS: route " + cueHtml(e.head) + "&#x2192;" + cueHtml(e.goal) + " (" + e.len + " SAPs)";
      case "abstain": return R(e.robot) + " holds back its RGC (global rule)";
      case "count": return R(e.robot) + " announces its count " + e.value;
      case "fault":
        return R(e.robot) + " has a fault: " + e.fault + (e.severity < 1 ? " (severity " + e.severity + ")" : "") + " from step " + fmt(e.from);
      case "change": return "The world changes: its stage " + e.stage + " holds from the next step on (&#xA7;5.1)";
      case "displace": return R(e.robot) + " stood in a new obstacle and is moved to (" + e.x + ", " + e.y + ")";
      case "seek": return R(e.robot) + " sees its goal " + cueHtml(e.goal) + " and walks towards it" + (e.run > 1 ? " (" + fmt(e.run) + " steps)" : "");
      case "stall": return R(e.robot) + "'s motor fails: its action has no effect" + (e.run > 1 ? ", and in the " + fmt(e.run - 1) + " steps after" : "");
      case "utility": return R(e.robot) + "'s relative utility is " + e.relative.toFixed(3);
      case "alarm": return "Alarm: R" + e.robot + "'s relative utility has stayed below &#x3B8; (a possible malfunction, &#xA7;5.2)";
      case "rtc": return R(e.robot) + " &#x2192; " + R(e.to) + " RTC: will you take on " + cueHtml(e.goal) + "?";
      case "rrtc": return R(e.robot) + " &#x2192; " + R(e.to) + " rRTC: I take on " + cueHtml(e.goal);
      case "transfer": return R(e.robot) + " hands goal " + cueHtml(e.goal) + " to " + R(e.to);
      case "leader": return R(e.robot) + " now leads (took on the most goals lately)";
      case "counter":
        return R(e.robot) + "'s counter of R" + e.peer + ": c[" + e.robot + "][" + e.peer + "] = " + fmt(e.value) +
          " (" + e.credits + (e.credits === 1 ? " credit)" : " credits)");
      default: return e.kind;
    }
  }
  const LOG_KINDS = [
    ["rgc", "RGC", true], ["rrgc", "rRGC", true], ["cm", "CM", true], ["sas", "SAS", true],
    ["refuse", "refusal", true], ["achieve", "goal", true], ["finish", "finish", true],
    ["learn", "route learned", false], ["arrive", "cue found", false], ["goal", "goal added", false],
    ["redundant", "goal dropped", false], ["counter", "credit", false],
    ["abstain", "abstention", true], ["count", "count", true],
    ["fault", "fault", true], ["alarm", "alarm", true], ["stall", "motor stall", false], ["utility", "utility", false],
    ["seek", "goal in view", false], ["change", "world change", true], ["displace", "moved by a change", true],
    ["rtc", "RTC", true], ["rrtc", "rRTC", true], ["transfer", "transfer", true], ["leader", "leader", true],
  ];
  const logOn = {};
  const filter = el("log-filter");
  // Chapter 5's kinds are offered only in a mission that told them.
  const told = new Set(events.map((e) => e.kind));
  for (const [k, label, on] of LOG_KINDS) {
    const beyond = ["fault", "alarm", "stall", "utility", "seek", "change", "displace", "rtc", "rrtc", "transfer", "leader"];
    if (beyond.includes(k) && !told.has(k)) continue;
    logOn[k] = on;
    const box = document.createElement("label");
    box.innerHTML = '<input type="checkbox"' + (on ? " checked" : "") + "> " + label;
    box.style.setProperty("color", KIND_COLOUR[k]);
    box.firstChild.onchange = (ev) => {
      logOn[k] = ev.target.checked;
      render();
    };
    filter.appendChild(box);
  }
  el("log-only-robot").onchange = () => render();
  el("log").addEventListener("click", (ev) => {
    const li = ev.target.closest("li");
    if (li) seek(Number(li.dataset.step));
  });

  function drawLog() {
    const only = el("log-only-robot").checked && selected >= 0;
    const rows = [];
    for (let i = eventsUpTo(t) - 1; i >= 0 && rows.length < 150; i--) {
      const e = events[i];
      if (!logOn[e.kind] || e.step === 0) continue;
      if (only && e.robot !== selected && e.to !== selected) continue;
      rows.push(
        '<li data-step="' + e.step + '" style="--c:' + KIND_COLOUR[e.kind] + '"><span class="t">' + fmt(e.step) + "</span>" + describe(e) + "</li>",
      );
    }
    el("log").innerHTML = rows.join("") || "<li>nothing yet</li>";
  }

  function drawRobot(s, pose) {
    const body = el("robot-body");
    if (selected < 0) {
      el("robot-title").textContent = "No robot selected";
      el("robot-hint").hidden = false;
      body.hidden = true;
      return;
    }
    const r = selected;
    const me = s.robot[r];
    el("robot-hint").hidden = true;
    body.hidden = false;
    el("robot-title").innerHTML = '<span style="color:' + robotColour(r) + '">&#x25CF;</span> Robot ' + r;
    el("robot-status").textContent =
      "at (" + pose[3 * r] + ", " + pose[3 * r + 1] + ") facing " + HEADINGS[pose[3 * r + 2]] + " · " +
      me.goals_achieved + " goals achieved, " + s.goals[r].length + " in the list · " +
      (me.finished_at !== null ? "finished at step " + fmt(me.finished_at) : "searching") + " · " +
      me.cues_found + " cues found · answered " + me.rgc_answered + " RGCs, refused " +
      (me.refusals_at_zero + me.refusals_above_zero) + " (" + me.refusals_at_zero + " at counter 0)" +
      s.faults[r].map((f) => " · fault: " + f.kind + (f.severity < 1 ? " " + f.severity : "") + " from step " + fmt(f.from) + (t >= f.from ? " (in force)" : "")).join("") +
      (Number.isNaN(s.utility[r]) ? "" : " · relative utility " + s.utility[r].toFixed(2)) +
      (D.config.search === "directed"
        ? " · directed search, sense radius " + D.config.sense_radius + ": " + fmt(me.seek_steps) + " steps towards a goal in view" +
          (seekingAt(r, t) >= 0 ? ", now towards " + cueName(seekingAt(r, t)) : "")
        : "") +
      (me.alarms ? " · " + me.alarms + (me.alarms === 1 ? " alarm" : " alarms") + ", the last at step " + fmt(me.last_alarm) : "");
    el("robot-goals").innerHTML = s.goals[r]
      .map((g, i) =>
        "<li" + (i === 0 ? ' class="first"' : "") + ">" + cueHtml(g.cue) +
        (g.root !== g.cue ? " &#x2190; " + cueHtml(g.root) + (g.by >= 0 ? " <span class=note>offered by R" + g.by + "</span>" : "") : "") +
        "</li>")
      .join("") || "<li>none: all achieved</li>";
    document.querySelector(".me").textContent = String(r);
    const routes = s.routes[r];
    const received = routes.filter((x) => x.from >= 0).length;
    el("routes-count").innerHTML =
      '<span class="note">' + (routes.length - received) + " learned by experience (" + me.map_contribution +
      " map contribution), " + received + " received</span>";
    el("robot-routes").innerHTML = routes
      .slice(-60)
      .reverse()
      .map((x) =>
        "<li>" + fmt(x.step) + ": " + cueHtml(x.head) + "&#x2192;" + cueHtml(x.tail) + " " + x.len + " SAPs" +
        (x.from >= 0 ? ' <span class="note">from R' + x.from + "</span>" : "") + "</li>")
      .join("");
    drawCounters(s, r);
  }

  function drawCounters(s, r) {
    const canvas = el("robot-counters");
    const g = canvas.getContext("2d");
    const w = canvas.width;
    const h = canvas.height;
    g.clearRect(0, 0, w, h);
    let max = 1;
    for (let j = 0; j < N; j++) if (j !== r) max = Math.max(max, s.counters[r * N + j]);
    const slot = (w - 30) / N;
    g.font = "10px DejaVu Sans, sans-serif";
    g.textAlign = "center";
    g.fillStyle = "#5a5a60";
    g.textAlign = "right";
    g.fillText(fmt(max), 26, 10);
    g.fillText("0", 26, h - 16);
    if (s.credits.slice(r * N, r * N + N).every((v) => v === 0)) {
      g.textAlign = "left";
      const start = N > 1 ? s.counters[r * N + (r === 0 ? 1 : 0)] : 0;
      g.fillText("no credits: no peer has helped robot " + r + " yet" + (start ? " (every counter at " + fmt(start) + ")" : ""), 40, h / 2);
    }
    for (let j = 0; j < N; j++) {
      const v = j === r ? 0 : s.counters[r * N + j];
      const bh = ((h - 30) * v) / max;
      g.fillStyle = j === r ? "#ddd" : robotColour(j);
      g.fillRect(30 + j * slot + 1, h - 16 - bh, Math.max(1, slot - 2), bh);
      if (slot >= 9 || j % 5 === 0) {
        g.fillStyle = "#5a5a60";
        g.textAlign = "center";
        g.fillText(String(j), 30 + (j + 0.5) * slot, h - 3);
      }
    }
  }

  // The summary a test reads back: every robot's pose, counts, goal list and counters
  // c[r][·] of its peers (its own entry null), once at the end.
  function writeFinal(s, pose) {
    const row = (a, r) => Array.from({ length: N }, (_, j) => (j === r ? null : a[r * N + j]));
    const robots = s.robot.map((me, r) => ({
      robot: r,
      x: pose[3 * r],
      y: pose[3 * r + 1],
      heading: HEADINGS[pose[3 * r + 2]],
      goals_left: s.goals[r].length,
      goal_list: s.goals[r].map((g) => [cueName(g.cue), cueName(g.root), g.by >= 0 ? g.by : null]),
      counters: row(s.counters, r),
      credits: row(s.credits, r),
      steps: actionsTaken[r],
      faults: s.faults[r],
      utility: Number.isNaN(s.utility[r]) ? null : s.utility[r],
      ...me,
    }));
    const final = { step: t, steps: T, robots, messages: s.messages, errors: pageErrors.length };
    // Only an RTC mission's final state names RTC, so a mission without it is what it was.
    if (s.rtc.sent > 0) final.rtc = s.rtc;
    el("final").setAttribute("data-final", JSON.stringify(final));
  }

  // ---------------------------------------------------------------- render
  function render() {
    const s = stateAt(t);
    const { pose, trails } = posesAt(t, TRAIL);
    timeline.value = String(t);
    el("clock").textContent =
      "step " + fmt(t) + " of " + fmt(T) +
      (s.rtc.sent > 0
        ? " · RTC " + fmt(s.rtc.sent) + ", transferred " + fmt(s.rtc.transferred) +
          (s.rtc.leader >= 0 ? ", leader R" + s.rtc.leader : "")
        : "");
    drawMap(s, pose, trails);
    drawCharts(s);
    drawLog();
    drawRobot(s, pose);
    if (t === T) writeFinal(s, pose);
  }

  // The legend under the map, in the colours the map uses.
  el("legend").innerHTML = [
    ["ring", KIND_COLOUR.rgc, "RGC (request, broadcast)"],
    ["", KIND_COLOUR.rrgc, "rRGC (offer of a route)"],
    ["", KIND_COLOUR.cm, "CM (cue match: send it)"],
    ["", KIND_COLOUR.sas, "SAS (route sent)"],
    ["dashed", KIND_COLOUR.refuse, "refusal, counter 0"],
    ["", KIND_COLOUR.refuse, "refusal, counter > 0"],
    ["ring", "#111", "goal achieved"],
    ...(D.config.search === "directed" ? [["dashed", "#555", "directed search (§5.2): dashed in a robot's colour, to the goal in view it walks to"]] : []),
    ...(D.stages.length ? [["", KIND_COLOUR.fault, "a cell the world's change made an obstacle (§5.1)"]] : []),
    ...(FAULTS.length ? [["dashed ring", KIND_COLOUR.fault, "a robot with a fault in force (§5.2)"]] : []),
    ...(alarmsTold.length || THETA !== null ? [["ring", KIND_COLOUR.alarm, "alarm raised on a robot"]] : []),
  ]
    .map(([cls, c, text]) => '<span class="' + cls + '" style="--c:' + c + '">' + text + "</span>")
    .join("") + "<span>disc: a robot (pointer: its heading; tail: its last " + TRAIL + " steps; hollow: finished)</span>" +
    '<span id="legend-selection">selected robot: grey ring, a cue it has found; black tick, a goal it has achieved; ' +
    "dashed ring in its colour, its first goal now</span>";

  // #t=STEP, #t=mid or #t=end opens the page at that step (paused); #robot=R selects a
  // robot. Without a step the replay starts playing at once.
  const params = new URLSearchParams(location.hash.slice(1));
  const at = params.get("t");
  if (params.has("robot")) selected = Math.max(-1, Math.min(N - 1, Number(params.get("robot"))));
  sizeOverlay();
  window.addEventListener("resize", () => {
    sizeOverlay();
    render();
  });
  if (at === null) {
    seek(0);
    setPlaying(true);
  } else {
    seek(at === "end" ? T : at === "mid" ? Math.floor(T / 2) : Number(at) || 0);
  }
})();
