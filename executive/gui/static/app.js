// The teaching page. Talks only to its server (WebSocket /ws), which passes every request on as one
// public Zenoh query and every publication back. No framework, no build step.
"use strict";

const $ = (id) => document.getElementById(id);
const LS = { mute: "executive.mute", tutorial: "executive.tutorial.done", instructor: "executive.instructor" };

const page = {
  ws: null, rid: 0, pending: new Map(), greeted: false, greetWaiters: new Set(), vocab: null, state: null, mode: "idle",
  builder: { verb: null, words: [], answer: null }, refs: new Map(), help: null,
  refusals: [], progressRows: new Map(), maxText: 1000,
  frames: [],  // camera frames shown: their age when shown (tests and bench/gui.py read it)
};
window.executivePage = page;

// ---------------------------------------------------------------- connection
function connect() {
  const ws = new WebSocket(`${location.protocol === "https:" ? "wss" : "ws"}://${location.host}/ws`);
  ws.binaryType = "arraybuffer";
  page.ws = ws;
  ws.onopen = () => setConn("connected to the page server", "");
  ws.onclose = () => {
    page.greeted = page.alive = false;
    setConn("disconnected — reconnecting…", "down");
    unreachable("not connected to the page server");
    for (const [, resolve] of page.pending) resolve({ ok: false, error: "the page lost its server connection before the robot answered, so it may or may not have been done; the log and the robot panel show what the robot did once the page is connected again" });
    page.pending.clear();
    setTimeout(connect, 1000);
  };
  ws.onmessage = (ev) => {
    if (typeof ev.data !== "string") return showFrame(ev.data);
    const msg = JSON.parse(ev.data);
    switch (msg.type) {
      case "hello": return onHello(msg);
      case "feedback": return onFeedback(msg.msg, true);
      case "state": return onState(msg.msg);
      case "alive": return onAlive(msg);
      case "vocabulary": return setVocabulary(msg.vocabulary);
      case "reply": {
        const resolve = page.pending.get(msg.rid);
        page.pending.delete(msg.rid);
        if (resolve) resolve(msg.reply);
      }
    }
  };
}

/** Resolves once the server's hello has been shown (true), or after `ms` without one (false). A button
 * pressed while the page is still connecting waits for it instead of failing: the hello redraws the log,
 * so a command sent before it would lose its own entries (a phone on a busy network clicks that fast). */
function greeted(ms) {
  if (page.greeted && page.ws && page.ws.readyState === WebSocket.OPEN) return Promise.resolve(true);
  return new Promise((resolve) => {
    const timer = setTimeout(() => { page.greetWaiters.delete(done); resolve(false); }, ms);
    const done = () => { clearTimeout(timer); resolve(true); };
    page.greetWaiters.add(done);
  });
}

async function request(op, field, name, body) {
  // still connecting after loading: wait for the hello (10 s); connection lost after it worked: a new
  // connection comes within a second or two if the server is there at all, so do not keep the person
  // waiting 10 s to learn that nothing was sent
  if (!(page.greeted && page.ws && page.ws.readyState === WebSocket.OPEN)
      && !(await greeted(page.everGreeted ? 2500 : 10000))) {
    return { ok: false, error: "the page is not connected to its server (`executive gui`, or `executive run … --gui`),"
      + " so nothing was sent; it keeps trying to reconnect, and the header says 'robot … connected' when it is back" };
  }
  return new Promise((resolve) => {
    const rid = ++page.rid;
    page.pending.set(rid, resolve);
    page.ws.send(JSON.stringify({ op, [field]: name, body, rid }));
  });
}
const ask = (name, body = {}) => request("ask", "name", name, body);

/** Send one command; a refusal is logged once, in the page's words, with the daemon's reason. Resolves
 * to the verdict. The daemon also publishes some refusals as `error` feedback (for every page), which
 * may arrive before or after this page's verdict: the sender's page shows one REFUSED entry either way. */
async function command(kind, body, what) {
  const verdict = await request("send", "kind", kind, body);
  if (!verdict.ok) {
    const error = String(verdict.error || "refused");
    const text = `${clip(what)}: ${plainly(error)}`;
    const shown = [...$("log").querySelectorAll("li[data-reason]")].slice(-8).reverse()
      .find((li) => li.dataset.reason === error && Date.now() - Number(li.dataset.at) < 5000);
    if (shown) {  // the daemon's feedback came first: that entry becomes this page's refusal
      delete shown.dataset.reason;
      shown.querySelector(".cue").textContent = "refused";
      shown.querySelector(".text").textContent = text;
    } else {
      page.refusals.push({ error, at: Date.now() });
      addEntry("error", "refused", text);
    }
    cue("error");
  }
  return verdict;
}

/** A text the person typed, shortened for the log (the whole of a pasted page is no help there). */
function clip(text, n = 120) {
  const chars = [...String(text)];
  return chars.length > n ? `${chars.slice(0, n).join("")}… (${chars.length} characters)` : String(text);
}

/** The daemon's reasons speak its protocol (JSON requests, command lines, key names) to every client;
 * on this page the same advice is a button to press. The reason itself is kept. */
const PLAIN = [
  [/send \{"action": "start"[^}]*\} first(?: \(got '[^']*'\))?/g, "press Start demonstration first"],
  [/run `executive learn ([^`]+)` first/g, "teach it first: press Start demonstration, instruct the robot until the task is done, then press Finished (the robot learns from it), then Run task"],
  [/send interrupt resume \(or stop\) first/g, "press Resume (or Stop) first"],
  [/finish or abort it first \(\{"action": "finish"\} or \{"action": "abort"\}\)/g, "finish or abort it first (press Finished or Abort demonstration)"],
  [/; it is one key chunk \(use /g, " (use "],
  [/send a correction \(l3d\/[^)]*\) or an interrupt instead/g, "answer its question with one of its options, or press Stop first"],
];
function plainly(error) {
  let out = error;
  for (const [re, words] of PLAIN) out = out.replace(re, words);
  return clip(out, 400);
}

function setConn(text, cls) { const c = $("conn"); c.textContent = text; c.className = `conn ${cls}`; }
function setAlive(alive) {
  page.alive = alive;
  setConn(alive ? `robot ${page.robot || ""} connected` : `robot ${page.robot || ""} not reachable`, alive ? "up" : "down");
}

function onHello(msg) {
  page.robot = msg.robot;
  page.maxText = msg.max_text || page.maxText;
  setAlive(msg.alive);
  if (page.server && msg.server !== page.server && $("log").children.length) {
    // a new page server (`run --gui` restarts it with the daemon): its history starts afresh, so what
    // this page already shows is kept rather than wiped, marked as from before
    for (const row of page.progressRows.values()) row.remove();
    addEntry("note", "note", "the robot's page server restarted: the entries above are from before");
  } else {
    $("log").textContent = "";
  }
  page.server = msg.server;
  page.progressRows.clear();
  for (const fb of msg.history || []) onFeedback(fb, false);
  if (msg.vocabulary) setVocabulary(msg.vocabulary);
  const wasTeaching = page.teaching && page.robotSeen;
  if (msg.alive) {
    page.robotSeen = true; underPause(msg.activity); showStatus(msg.state, msg.status);
    // a question the robot still waits on (the page was opened or reloaded after it was asked): its options
    // as buttons again, not only a line in the log
    const asked = pendingHelp(msg.history || []);
    if (asked && page.autonomous) showHelp(asked);
  }
  else { unreachable("robot not reachable"); page.teaching = wasTeaching; }
  if (msg.alive && wasTeaching && !page.teaching) lostDemonstration();
  page.greeted = page.everGreeted = true;
  for (const done of page.greetWaiters) done();
  page.greetWaiters.clear();
}

// ---------------------------------------------------------------- vocabulary, builder
function setVocabulary(v) {
  page.vocab = v;
  page.placesKey = null;  // the places panel sorts by the vocabulary's objects: draw it again
  $("title").textContent = `Teach the robot: ${v.scenario}`;
  // what the task is: a newcomer opening the page has nowhere else to read it
  setText($("task-about"), v.description ? `The task: ${v.description}.` : "");
  const verbs = $("verbs");
  verbs.textContent = "";
  for (const verb of v.verbs) {
    const b = button(verb, () => chooseVerb(verb));
    b.dataset.verb = verb;
    verbs.append(b);
  }
  const task = $("task"), keep = task.value;
  task.textContent = "";
  for (const name of [v.scenario, ...v.tasks.filter((t) => t !== v.scenario)]) {
    const o = document.createElement("option"); o.value = name; o.textContent = name; task.append(o);
  }
  if ([...task.options].some((o) => o.value === keep)) task.value = keep;
  refreshLibrary();
  renderBuilder();
}

function chooseVerb(verb) {
  page.builder = { verb, words: [], answer: null };
  $("instruction").value = "";
  updateChoices();
}

async function updateChoices() {
  const b = page.builder;
  if (!b.verb) { b.answer = null; return renderBuilder(); }
  const answer = await ask("choices", { verb: b.verb, words: b.words });
  if (page.builder !== b) return; // superseded by a newer click
  if (!answer.ok) { b.answer = null; $("choice-note").textContent = answer.error; return renderBuilder(); }
  b.answer = answer;
  renderBuilder();
}

/** Of the words refused for a slot, the one whose reason says most: a reason shared by many words
 * ("olive oil cannot be turned on or off") is the rule, the odd one out ("the robot must be at stove
 * first") is what to do. Reasons are compared with the word itself blanked out. */
function tellingRefusal(refused) {
  const entries = Object.entries(refused || {});
  if (!entries.length) return [];
  const shape = ([w, why]) => String(why).split(w).join("…");
  const count = new Map();
  for (const e of entries) count.set(shape(e), (count.get(shape(e)) || 0) + 1);
  return entries.reduce((best, e) => (count.get(shape(e)) < count.get(shape(best)) ? e : best));
}

function builtText() {
  const a = page.builder.answer;
  return a ? a.text : "";
}

/** Set an element's text only when it differs: Send redraws the (usually already empty) builder in the
 * click's own frame, and an unchanged text written again still costs that frame a layout. */
function setText(el, text) { if (el.textContent !== text) el.textContent = text; }

function renderBuilder() {
  const b = page.builder, a = b.answer;
  for (const el of $("verbs").children) el.classList.toggle("chosen", el.dataset.verb === b.verb);
  const choices = $("choices");
  if (choices.firstChild) choices.textContent = "";
  const note = $("choice-note");
  if (!b.verb) {
    setText($("built"), "");
    setText(note, "Choose a verb to build an instruction, or type one below.");
    return;
  }
  if (!a) { $("built").textContent = b.verb; return; }
  $("built").textContent = a.text + (a.slot && !a.complete ? ` ${a.before ? a.before + " " : ""}…` : "");
  const choose = (word) => () => { b.words.push(word); b.refocus = true; updateChoices(); };
  for (const item of groupedWords(a.choices)) {
    if (typeof item === "string") { choices.append(button(item, choose(item))); continue; }
    // numbered things of one kind (plate 1 … plate 6): one line, the kind said once, each button its
    // number; its accessible name (and tooltip) stays the whole word
    const line = document.createElement("div"); line.className = "kind";
    const label = document.createElement("span"); label.className = "kind-label"; label.textContent = item.kind;
    label.setAttribute("aria-hidden", "true");
    line.append(label);
    for (const [word, number] of item.words) {
      const nb = button(number, choose(word));
      nb.setAttribute("aria-label", word); nb.title = word;
      line.append(nb);
    }
    choices.append(line);
  }
  if (b.refocus) {
    // the chosen button is gone with the old choices: a keyboard user's focus goes on to the next word, or
    // to Send once nothing more is needed, instead of falling back to the top of the page
    b.refocus = false;
    const lost = document.activeElement === document.body || !document.activeElement;
    if (lost) (choices.querySelector("button") || $("send")).focus();
  }
  if (a.complete) {
    note.textContent = a.slot ? `Ready: press Send, or choose ${a.before ? "'" + a.before + " …'" : "more"} (optional).`
      : "Ready: press Send.";
    if (b.verb === "done" && page.teaching) note.textContent += " (This finishes the demonstration, as Finished does.)";
  } else if (!a.choices.length) {
    const [word, why] = tellingRefusal(a.refused);
    note.textContent = `Nothing can follow '${a.text}' now${why ? ` (${word}: ${why})` : "."}`;
  } else {
    const duration = a.slot === "amount" && page.vocab && a.choices.every((c) => page.vocab.durations.includes(c));
    note.textContent = `Choose the ${duration ? "duration" : ({ object: "object", ref: "place or reference",
      relation: "preposition", amount: "amount", gripper: "gripper" })[a.slot] || a.slot}.`;
  }
}

/** The words offered, in their order, with three or more "KIND N" of one kind put together as
 * {kind, words: [[word, N], …]} at the first one's place: table_setting's `move to` offers 37 words,
 * two screens of buttons on a phone, and six numbered kinds of them. */
function groupedWords(words) {
  const kindOf = (w) => { const m = /^(.*\S) (\d+)$/.exec(w); return m ? [m[1], m[2]] : null; };
  const count = new Map();
  for (const w of words) { const k = kindOf(w); if (k) count.set(k[0], (count.get(k[0]) || 0) + 1); }
  const out = [], groups = new Map();
  for (const w of words) {
    const k = kindOf(w);
    if (!k || count.get(k[0]) < 3) { out.push(w); continue; }
    if (!groups.has(k[0])) { const g = { kind: k[0], words: [] }; groups.set(k[0], g); out.push(g); }
    groups.get(k[0]).words.push([w, k[1]]);
  }
  return out;
}

async function sendInstruction() {
  const typed = $("instruction").value.trim();
  const a = page.builder.answer;
  const text = typed || (a && a.complete ? a.text : "");
  if (!text) {
    addEntry("error", "error", page.builder.verb ? `'${builtText() || page.builder.verb}' is not complete yet: ${$("choice-note").textContent}`
      : "nothing to send: choose a verb and its words, or type an instruction");
    cue("error");
    return;
  }
  const length = [...text].length;  // as the daemon counts: characters, not UTF-16 units
  if (length > page.maxText) {
    addEntry("error", "error", `nothing sent: that text is ${length} characters long; an instruction is one short`
      + ` sentence (at most ${page.maxText} characters), e.g. '${(page.vocab && page.vocab.verbs[0]) || "move to"} …'`);
    cue("error");
    return;
  }
  const kind = page.autonomous ? "correction" : "instruction";
  // send first, tidy up once answered: the instruction leaves in the click's own task, and the builder
  // and the box are cleared with the verdict (just after the ack), so the click itself changes nothing
  // to draw and the page's main thread is idle when the ack arrives (clearing them at once cost a
  // forced style and layout in the click's task and a frame that the ack then waited behind, measured)
  const verdict = command(kind, { text, instructor: instructor() }, text);
  verdict.then(() => requestAnimationFrame(() => $("reply").scrollIntoView({ block: "nearest" })));
  clearTimeout(completeTimer);  // a completion pending for the sent text would only ask the daemon in vain
  const builder = page.builder;
  await verdict;
  // what the person did meanwhile stays: a builder they started again, or a box they typed into anew
  if (page.builder === builder) page.builder = { verb: null, words: [], answer: null };
  if ($("instruction").value.trim() === typed) $("instruction").value = "";
  renderBuilder();
}

function instructor() {
  const name = $("instructor").value.trim();
  return name || "guest";
}

// completion for the typed box: the verb, then what the daemon says can follow now
let completeTimer = null;
function onTyping() {
  clearTimeout(completeTimer);
  completeTimer = setTimeout(complete, 120);
}

function splitTyped(text, v) {
  const t = text.toLowerCase().replace(/\s+/g, " ").replace(/^ /, "");
  const verb = [...v.verbs].sort((x, y) => y.length - x.length).find((vb) => t === vb || t.startsWith(vb + " "));
  if (!verb) return { verb: null, words: [], rest: t, prefix: "" };
  let rest = t.slice(verb.length).replace(/^ /, "");
  const words = [], names = [...v.objects, ...v.fixtures, ...v.relations, ...v.amounts, ...v.durations,
    ...v.grippers].sort((x, y) => y.length - x.length);
  const shape = v.shapes[verb] || [];
  let prefix = verb;
  for (const slot of shape) {
    let r = rest;
    if (slot.before) {
      if (!r.startsWith(slot.before + " ")) break;
      r = r.slice(slot.before.length + 1);
    }
    const hit = names.find((n) => r.startsWith(n.toLowerCase() + " "));
    if (!hit) break;
    words.push(hit);
    prefix += (slot.before ? " " + slot.before : "") + " " + hit;
    rest = r.slice(hit.length + 1);
  }
  return { verb, words, rest, prefix };
}

async function complete() {
  const v = page.vocab, list = $("completions");
  if (!v) return;
  const text = $("instruction").value;
  const parts = splitTyped(text, v);
  list.textContent = "";
  let options = [];
  if (!parts.verb) {
    options = v.verbs.filter((vb) => vb.startsWith(parts.rest)).map((vb) => vb);
    options.push(...(v.subtasks || []).filter((s) => s.startsWith(parts.rest)).map((s) => s + "("));
  } else {
    const a = await ask("choices", { verb: parts.verb, words: parts.words });
    if (a.ok && a.slot) {
      const before = a.before ? a.before + " " : "";
      options = a.choices.filter((c) => (before + c).toLowerCase().startsWith(parts.rest) || c.toLowerCase().startsWith(parts.rest))
        .map((c) => `${parts.prefix} ${before}${c}`);
    }
  }
  for (const o of options.slice(0, 40)) { const el = document.createElement("option"); el.value = o; list.append(el); }
}

// ---------------------------------------------------------------- feedback and the log
const CUE_LABEL = { ack: "ack", progress: "running", success: "success", error: "error", help: "help",
  done: "done", suggestions: "skills", learned: "learned" };

/** The daemon's texts begin with their cue ('ack: pick up red box', 'running: …') for clients that print
 * only the text; the log already shows the cue beside it ('ACK ack: …' said it twice). ('pick up red box:
 * success' is kept whole: bench/gui.py waits for that text.) */
function withoutCue(text, kind) {
  let out = text;
  for (const w of new Set([kind, CUE_LABEL[kind]].filter(Boolean))) {
    if (out.toLowerCase().startsWith(w.toLowerCase() + ": ")) out = out.slice(w.length + 2);
  }
  return out;
}

function onFeedback(msg, live) {
  const data = msg.data || {};
  const instr = data.instruction || data.correction || data.call || page.refs.get(msg.ref);
  if (msg.kind === "ack" && instr && msg.ref) page.refs.set(msg.ref, instr);
  if (live && msg.kind === "error" && msg.ref === null && data.reason) {
    page.refusals = page.refusals.filter((r) => Date.now() - r.at < 5000);
    const i = page.refusals.findIndex((r) => r.error === data.reason);
    if (i >= 0) { page.refusals.splice(i, 1); return; }  // this page's own refusal, already logged
  }
  let text = withoutCue(msg.text || "", msg.kind);
  // a refusal the daemon published ("refused: …", no ref): shown as the sender's page shows its own
  // (REFUSED, in the page's words), so it reads the same after a reload and on every page
  // ("refused: TEXT: why", "undo refused: why": the same as the sender's "TEXT: why", "undo: why")
  const refused = /^(?:(\w+) )?refused: /;
  const refusal = msg.kind === "error" && msg.ref === null && data.reason && refused.test(text);
  if (refusal) text = plainly(text.replace(refused, (_, what) => (what ? `${what}: ` : "")));
  if (instr && !text.includes(instr)) text = `${instr} — ${text}`;
  if (msg.kind === "success" && data.record && /started$/.test(msg.text)) {
    text += " — the world was reset to the task's starting arrangement";
  }
  if (msg.kind === "done") text += data.goal_reached ? " — goal reached" : " — goal not reached";
  if (msg.kind === "help") text += data.options && data.options.length ? ` — options: ${data.options.join(" | ")}` : "";
  if (msg.kind === "progress" && page.progressRows.has(msg.ref)) {
    page.progressRows.get(msg.ref).querySelector(".text").textContent = text;
    showReply(msg.kind, CUE_LABEL[msg.kind], text);
  } else {
    const row = addEntry(msg.kind, refusal ? "refused" : CUE_LABEL[msg.kind] || msg.kind, clip(text, 600));
    if (msg.kind === "progress") page.progressRows.set(msg.ref, row);
    if (live && msg.kind === "error" && msg.ref === null && data.reason) {  // perhaps this page's refusal
      row.dataset.reason = data.reason; row.dataset.at = String(Date.now());
    }
  }
  if (["success", "error", "done"].includes(msg.kind) && page.progressRows.has(msg.ref)) {
    page.progressRows.get(msg.ref).remove();  // the running line was transient: ack, then the outcome
    page.progressRows.delete(msg.ref);
  }
  if (!live) return;
  if (msg.kind !== "progress") cue(msg.kind);
  if (msg.kind === "help") showHelp(msg);
  if (msg.kind === "suggestions") showSuggestions(data.suggestions || []);
  if (msg.kind === "ack" && (data.correction || data.action === "stop")) hideHelp();
  if (msg.kind === "done") hideHelp();
  if (msg.kind === "ack" && data.instruction) hideSuggestions();
  if (msg.kind === "success" && data.record) {
    if (/started$/.test(msg.text)) setDemoStatus(`Demonstration of ${data.task} in progress (world reset).`, true);
    else { setDemoStatus(msg.text, false); hideSuggestions(); refreshLibrary(); }
  }
  if (msg.kind === "learned" || (msg.kind === "success" && data.renamed)) refreshLibrary();
}

function addEntry(kind, label, text) {
  const log = $("log");
  const li = document.createElement("li");
  li.className = kind;
  const c = document.createElement("span"); c.className = "cue"; c.textContent = label;
  const t = document.createElement("span"); t.className = "text"; t.textContent = text;
  li.append(c, " ", t);
  log.append(li);
  while (log.children.length > 500) log.firstChild.remove();
  showReply(kind, label, text);
  // follow the newest entry unless the reader scrolled up; scrolling waits for the next frame, so an
  // entry never forces a synchronous layout of the whole page (measured: ~15 ms on a loaded machine)
  if (page.followLog && !page.scrollPending) {
    page.scrollPending = true;
    requestAnimationFrame(() => { page.scrollPending = false; log.scrollTop = log.scrollHeight; });
  }
  return li;
}

/** The newest log entry, said again under Send: on a phone the log is a screen and more below it. */
function showReply(kind, label, text) {
  const r = $("reply");
  r.className = `status reply ${kind}`;
  r.textContent = "";
  const c = document.createElement("span"); c.className = "cue"; c.textContent = label;
  r.append(c, " ", text);
}

function watchLogScroll() {
  const log = $("log");
  page.followLog = true;
  log.addEventListener("scroll", () => { page.followLog = log.scrollHeight - log.scrollTop - log.clientHeight < 40; });
}

function setDemoStatus(text, on) { const s = $("demo-status"); s.textContent = text; s.className = `status${on ? " on" : ""}`; }

// ---------------------------------------------------------------- help, suggestions
function showHelp(msg) {
  const data = msg.data || {};
  page.help = msg;
  const wasHidden = $("help-box").hidden;
  $("help-box").hidden = false;
  // the robot waits for an answer: on a phone the question may be below the fold, so bring it into view
  if (wasHidden) requestAnimationFrame(() => $("help-box").scrollIntoView({ block: "nearest" }));
  const why = { ambiguous: "two or more next steps look equally good", unknown_state: "it has never seen this situation" }[data.reason] || data.reason;
  $("help-text").textContent = `It is not sure what to do next (${why}). Choose what it should do:`;
  const opts = $("help-options"), more = $("help-more");
  opts.textContent = ""; more.textContent = "";
  const options = data.options || [];
  for (const o of options) opts.append(button(o, () => answerHelp(o)));
  const rest = (data.choices || []).filter((c) => !options.includes(c));
  for (const o of rest) more.append(button(o, () => answerHelp(o)));
  $("help-more-box").hidden = !rest.length;
}
function hideHelp() { page.help = null; $("help-box").hidden = true; }
async function answerHelp(text) {
  const v = await command("correction", { text, instructor: instructor() }, text);
  if (v.ok) hideHelp();
}

function showSuggestions(list) {
  const box = $("suggestions");
  box.textContent = "";
  for (const s of list) {
    const open = (s.unbound || []).length > 0;  // `fetch_put(plate 1, ?)`: the instructor fills in each ?
    const b = button(s.call, open ? () => { $("instruction").value = s.call; $("instruction").focus(); } : async () => {
      const v = await command("demonstration", { action: "select", name: s.call, instructor: instructor() }, s.call);
      if (v.ok) hideSuggestions();
    });
    b.title = open ? `choose ${s.unbound.join(", ")}, then Send` : `likelihood ${Number(s.likelihood).toFixed(2)}`;
    box.append(b);
  }
  $("suggest-box").hidden = !list.length;
}
function hideSuggestions() {  // on every ack: touch the DOM only when there is something to hide
  if ($("suggest-box").hidden && !$("suggestions").firstChild) return;
  $("suggest-box").hidden = true; $("suggestions").textContent = "";
}

// ---------------------------------------------------------------- state: the robot panel
function onState(msg) {
  page.state = msg;
  const s = msg.state || {};
  setMode(msg.mode, msg.running);
  $("robot-at").textContent = s.robot ?? "–";
  // a world where the robot does not go from place to place (box_sorting) has no `robot` feature: no row
  // that would say "–" for ever
  $("robot-at").hidden = $("robot-at-label").hidden = !("robot" in s) && Object.keys(s).length > 0;
  $("left-gripper").textContent = s["left gripper"] ?? "–";
  $("right-gripper").textContent = s["right gripper"] ?? "–";
  const key = JSON.stringify(s);  // most states only change what is running: the lists stay as they are
  if (key !== page.placesKey) { page.placesKey = key; renderPlaces(s); }
  if (!msg.running && page.builder.verb) scheduleRefresh(); // the world changed: what fits may have too
}

const MODE_TEXT = { teach: "teaching (demonstration)", autonomous: "autonomous", paused: "paused", idle: "idle" };

/** The mode, from a state or (when no state has come since the daemon appeared) its `status` reply; and
 * the buttons that only make sense in it. `page.teaching` survives a pause: a paused demonstration can
 * still be undone or finished, however many states come while it is paused. */
function setMode(mode, running, task) {
  const was = page.teaching;
  page.mode = mode;
  if (mode === "teach") page.teaching = true;
  else if (mode !== "paused") page.teaching = false;
  if (mode === "autonomous") page.autonomous = true;  // a paused run is still a run: Send corrects it
  else if (mode !== "paused") page.autonomous = false;
  $("mode").textContent = mode ? (MODE_TEXT[mode] || mode) : "–";
  $("running").textContent = running || "nothing";
  $("undo").disabled = $("finish").disabled = $("abort").disabled = !page.teaching;
  $("pause").disabled = mode === "paused" || !mode;
  $("resume").disabled = mode !== "paused";
  if (page.teaching && !$("demo-status").textContent) {
    setDemoStatus(`A demonstration${task ? ` of ${task}` : ""} is in progress.`, true);
  } else if (!page.teaching && was && mode === "idle" && /in progress/.test($("demo-status").textContent)) {
    setDemoStatus("", false);
  }
  if (mode !== "teach" && mode !== "paused") hideSuggestions();
}

/** The last help request in the shared log that nothing after it answered (a correction's ack, a stop,
 * the run's end, or the run moving on), or null. */
function pendingHelp(history) {
  let asked = null;
  for (const fb of history) {
    const data = fb.data || {};
    if (fb.kind === "help") asked = fb;
    else if (asked && (fb.kind === "done" || (fb.kind === "ack" && (data.correction != null || data.action === "stop"))
      || (fb.ref === asked.ref && ["progress", "success", "error"].includes(fb.kind)))) asked = null;
  }
  return asked;
}

/** What goes on under a pause, as the server knows it (the last unpaused mode, or the daemon's `view`
 * answer): a page opened while a run is paused must send a correction, while a demonstration is paused
 * offer Undo and Finished (the state's mode says only `paused`). */
function underPause(activity) {
  if (!activity) return;
  page.teaching = activity === "teach";
  page.autonomous = activity === "autonomous";
}

/** The daemon came back (or the page server started after it): what the page showed may be stale. */
function onAlive(msg) {
  const wasTeaching = page.teaching && page.robotSeen;
  if (msg.vocabulary) setVocabulary(msg.vocabulary);
  setAlive(msg.alive);
  if (!msg.alive) {
    unreachable("robot not reachable");
    page.teaching = wasTeaching;  // remembered to tell the person, when it is back, what became of it
    return;
  }
  page.robotSeen = true;
  underPause(msg.activity);
  showStatus(msg.state, msg.status);
  if (wasTeaching && !page.teaching) lostDemonstration();
}

/** What the page knew of the robot is void while it cannot be reached: say so, offer nothing that needs it. */
function unreachable(why) {
  const teaching = page.teaching;
  page.state = null; page.placesKey = null;
  setMode(null, null);
  page.teaching = teaching;
  $("mode").textContent = why;
  renderPlaces(null);
  // the last picture stays, greyed and labelled: it is not what the robot sees now
  const frame = document.querySelector(".camera-frame");
  if ($("camera").getAttribute("src")) {
    frame.classList.add("stale");
    $("camera-wait").textContent = "No live picture (the robot is not reachable): the last one is shown";
    $("camera-wait").hidden = false;
  }
}

function lostDemonstration() {
  addEntry("error", "note", "the robot restarted, so the demonstration in progress was not finished (its steps are"
    + " kept, marked incomplete, and not learned from); press Start demonstration to begin again");
  cue("error");
  setDemoStatus("", false);
}

/** A state when the server has one, else the daemon's `status` (mode only; where things are comes with
 * the robot's next state, which every command brings). */
function showStatus(state, status) {
  if (state) return onState(state);
  page.state = null; page.placesKey = null;
  if (status) setMode(status.mode, status.running, status.task);
  else setMode(null, null);
  renderPlaces(null);
}

let refreshTimer = null;
function scheduleRefresh() { clearTimeout(refreshTimer); refreshTimer = setTimeout(updateChoices, 60); }

function renderPlaces(s) {
  if (!s || !Object.keys(s).length) {
    for (const id of ["places", "containers", "others"]) $(id).textContent = "";
    $("containers-box").hidden = true;
    for (const id of ["robot-at", "left-gripper", "right-gripper"]) $(id).textContent = "–";
    $("robot-at").hidden = $("robot-at-label").hidden = false;
    const li = document.createElement("li"); li.className = "unknown";
    li.textContent = page.robotSeen && page.mode ? "not reported yet: shown after the robot's next step"
      : "not known while the robot cannot be reached";
    $("places").append(li);
    return;
  }
  const v = page.vocab;
  const objects = v ? v.objects : [];
  const byPlace = new Map();
  const containers = new Map(), others = [];
  for (const [k, val] of Object.entries(s)) {
    if (objects.includes(k)) {
      if (!byPlace.has(val)) byPlace.set(val, []);
      byPlace.get(val).push(k);
      continue;
    }
    if (["robot", "left gripper", "right gripper"].includes(k)) continue;
    const owner = v && [...v.objects, ...v.fixtures].find((n) => k.startsWith(n + " ") && objects.includes(k.slice(n.length + 1)));
    if (owner) {
      if (val !== "none" && val !== 0 && val !== false) {
        if (!containers.has(owner)) containers.set(owner, []);
        containers.get(owner).push(`${k.slice(owner.length + 1)} ${val}`);
      }
      continue;
    }
    if (/ layout$/.test(k) && val === "none") continue;
    others.push([k, val]);
  }
  const places = $("places");
  places.textContent = "";
  for (const [place, objs] of [...byPlace.entries()].sort()) {
    const li = document.createElement("li");
    const b = document.createElement("b"); b.textContent = `${place}: `;
    li.append(b, objs.join(", "));
    places.append(li);
  }
  const cont = $("containers");
  cont.textContent = "";
  for (const [owner, items] of containers) {
    const li = document.createElement("li");
    const b = document.createElement("b"); b.textContent = `${owner}: `;
    li.append(b, items.join(", "));
    cont.append(li);
  }
  $("containers-box").hidden = !containers.size;
  const oth = $("others");
  oth.textContent = "";
  for (const [k, val] of others) {
    const li = document.createElement("li");
    const b = document.createElement("b"); b.textContent = `${k}: `;
    li.append(b, String(val));
    oth.append(li);
  }
}

// ---------------------------------------------------------------- camera
let frameUrl = null;
function showFrame(buf) {
  const taken = new DataView(buf).getFloat64(0);
  const blob = new Blob([buf.slice(8)], { type: "image/png" });
  const url = URL.createObjectURL(blob);
  const img = $("camera");
  img.onload = () => {
    // a frame decoded after the connection went is still an old one: it keeps the label
    if (page.greeted && page.alive) {
      $("camera-wait").hidden = true;
      document.querySelector(".camera-frame").classList.remove("stale");
    }
    page.frames.push({ age: Date.now() / 1000 - taken, at: performance.now() });
    if (page.frames.length > 1000) page.frames.shift();
    if (frameUrl && frameUrl !== url) URL.revokeObjectURL(frameUrl);
    frameUrl = url;
  };
  img.src = url;
}

// ---------------------------------------------------------------- library panel
async function refreshLibrary() {
  const answer = await ask("library", {});
  const ul = $("library");
  if (!answer.ok) return;
  ul.textContent = "";
  for (const sub of answer.subtasks) ul.append(libraryRow(sub));
  $("library-empty").hidden = answer.subtasks.length > 0;
}

function libraryRow(sub) {
  const li = document.createElement("li");
  const head = document.createElement("div");
  const name = document.createElement("strong"); name.textContent = `${sub.name}(${sub.parameters.join(", ")})`;
  head.append(name, sub.origin ? ` — ${fleetOrigin(sub.origin)}` : ` — used by ${sub.tasks.join(", ")}`);
  const steps = document.createElement("div"); steps.className = "steps"; steps.textContent = sub.steps.join(" → ");
  const row = document.createElement("div"); row.className = "row";
  const rename = button(`Rename ${sub.name}`, () => {
    row.textContent = "";
    const label = document.createElement("label"); label.className = "sr-only";
    const input = document.createElement("input"); input.type = "text"; input.value = sub.name;
    input.id = `rename-${sub.name}`; label.htmlFor = input.id; label.textContent = `New name for ${sub.name}`;
    const save = button("Save name", async () => {
      const answer = await ask("library", { action: "rename", old: sub.name, new: input.value.trim() });
      if (!answer.ok) { addEntry("error", "refused", `rename ${sub.name}: ${answer.error}`); cue("error"); }
      refreshLibrary();
    });
    row.append(label, input, save, button("Cancel", refreshLibrary));
    input.focus();
  });
  row.append(rename);
  li.append(head, steps, row);
  return li;
}

// ---------------------------------------------------------------- sound cues (seed 5.4.1.2), Web Audio
let audio = null;  // the AudioContext; false when the browser has none
function muted() { return localStorage.getItem(LS.mute) === "1"; }
/** The AudioContext, made ahead of the first cue: making one takes ~100 ms of the main thread the first
 * time (measured in headless Chromium; the audio service starts), which would otherwise delay the first
 * ack's entry in the log. Browsers may start it suspended until a gesture; `resume` then unlocks it. */
function audioContext() {
  if (audio === null) {
    try { audio = new (window.AudioContext || window.webkitAudioContext)(); } catch (e) { audio = false; }
  }
  return audio;
}
function prepareAudio() {
  if (muted()) return;
  (window.requestIdleCallback || ((f) => setTimeout(f, 200)))(() => audioContext());
  const unlock = () => { const a = audioContext(); if (a && a.state === "suspended") a.resume(); };
  document.addEventListener("pointerdown", unlock, { capture: true, once: true });
  document.addEventListener("keydown", unlock, { capture: true, once: true });
}
function cue(kind) {
  if (muted()) return;
  const tones = { ack: [[660, 0.07]], success: [[523, 0.09], [784, 0.14]], done: [[523, 0.09], [659, 0.09], [784, 0.18]],
    error: [[196, 0.3, "sawtooth"]], help: [[880, 0.1], [660, 0.1], [880, 0.16]], suggestions: [[740, 0.08], [988, 0.1]],
    learned: [[600, 0.06], [900, 0.08]] }[kind];
  if (!tones) return;
  const ctx = audioContext();
  if (!ctx) return;  // no audio device: the log still shows every cue
  try {
    if (ctx.state === "suspended") ctx.resume();
    let t = ctx.currentTime + 0.01;
    for (const [freq, dur, type] of tones) {
      const osc = ctx.createOscillator(), gain = ctx.createGain();
      osc.type = type || "sine"; osc.frequency.value = freq;
      gain.gain.setValueAtTime(0.0001, t);
      gain.gain.exponentialRampToValueAtTime(0.18, t + 0.01);
      gain.gain.exponentialRampToValueAtTime(0.0001, t + dur);
      osc.connect(gain).connect(ctx.destination);
      osc.start(t); osc.stop(t + dur + 0.02);
      t += dur + 0.03;
    }
  } catch (e) { /* no audio device: the log still shows every cue */ }
}
function renderSound() { const b = $("sound"); b.setAttribute("aria-checked", muted() ? "false" : "true"); b.textContent = muted() ? "Sound off" : "Sound on"; }

// ---------------------------------------------------------------- tutorial (seed 6.3.1), first visit only
const TUTORIAL = [
  ["Welcome", "This page lets you teach the robot a task by telling it what to do, one instruction at a time. It takes a minute to learn; you can skip this and reopen it with the Tutorial button.", null],
  ["The camera", "This is what the robot's head camera sees, live. Look left and Look right turn its head; Look ahead brings it back.", "camera"],
  ["The robot", "Here you see what it holds in each gripper, where things are, what containers hold, what it is doing and its mode (teaching, autonomous, paused).", "robot"],
  ["Who you are", "Type your name in Instructor. The robot keeps what you teach under your name.", "teach"],
  ["Start a demonstration", "Choose the task and press Start demonstration. The world is reset to the task's start, so every demonstration begins the same way.", "demo"],
  ["Choose a verb", "An instruction starts with a verb: move to, pick up, put, … Press one.", "verbs"],
  ["Then its words", "Only the objects, places, prepositions and amounts that make sense right now are offered. Press them in order.", "choices"],
  ["Or type it", "You can also type an instruction (suggestions appear as you type) and press Enter or Send.", "typed"],
  ["Listen and read", "Each instruction is acknowledged, then succeeds or fails with a reason. You hear a short sound for each, and the log shows them; Sound turns the sounds off.", "log"],
  ["Mistakes", "Undo takes back the last instruction (the world goes back too). When the task is done, press Finished: the robot learns from it. Abort demonstration ends it without learning.", "demo"],
  ["Skills it knows", "When your instructions start a skill the robot has learned before, it offers that skill as a button. Press it and the robot completes the skill for you.", "suggest"],
  ["Learned skills", "All skills it has learned are listed here. Give a skill a better name with Rename.", "library"],
  ["Let it work", "Run task lets the robot do the chosen task on its own. If it is unsure, it asks: press one of its options to answer.", "demo"],
  ["Stop at any time", "Pause, Resume and Stop are always at the bottom of the screen.", "interrupts"],
  ["Ready", "That is all. Enter your name, press Start demonstration and teach your first task.", null],
];
let tutStep = 0;
function showTutorial(step) {
  tutStep = Math.max(0, Math.min(TUTORIAL.length - 1, step));
  const [title, text, target] = TUTORIAL[tutStep];
  $("tutorial").hidden = false;
  $("tut-count").textContent = `Tutorial, step ${tutStep + 1} of ${TUTORIAL.length}`;
  $("tut-title").textContent = title;
  $("tut-text").textContent = text;
  $("tut-back").disabled = tutStep === 0;
  $("tut-next").textContent = tutStep === TUTORIAL.length - 1 ? "Close tutorial" : "Next";
  document.querySelectorAll(".tut-focus").forEach((el) => el.classList.remove("tut-focus"));
  const el = target && document.querySelector(`[data-tut="${target}"]`);
  if (el && !el.hidden) el.classList.add("tut-focus");
}
function closeTutorial() {
  localStorage.setItem(LS.tutorial, "1");
  $("tutorial").hidden = true;
  document.querySelectorAll(".tut-focus").forEach((el) => el.classList.remove("tut-focus"));
}

/** Where each object rests now (object → fixture), as `execute` takes it; null (and a log entry) if one is held. */
function currentPlacement() {
  const s = (page.state && page.state.state) || {}, v = page.vocab;
  const held = v.objects.filter((o) => v.grippers.includes(s[o]));
  if (held.length) {
    addEntry("error", "error", `run from the world as it is now: the robot holds ${held.join(" and ")}; put it down first`);
    cue("error");
    return null;
  }
  const out = {};
  for (const o of v.objects) if (v.fixtures.includes(s[o])) out[o] = s[o];
  return out;
}

// ---------------------------------------------------------------- wiring
function button(text, onClick) {
  const b = document.createElement("button");
  b.type = "button"; b.textContent = text;
  b.addEventListener("click", onClick);
  return b;
}

function wire() {
  $("instructor").value = localStorage.getItem(LS.instructor) || "";
  $("instructor").addEventListener("change", () => localStorage.setItem(LS.instructor, $("instructor").value.trim()));
  $("start").addEventListener("click", () => {
    const task = $("task").value || (page.vocab && page.vocab.scenario);
    localStorage.setItem(LS.instructor, $("instructor").value.trim());
    command("demonstration", { action: "start", task, instructor: instructor() }, `start a demonstration of ${task}`);
  });
  $("undo").addEventListener("click", () => command("demonstration", { action: "undo", instructor: instructor() }, "undo"));
  $("finish").addEventListener("click", () => command("demonstration", { action: "finish", instructor: instructor(), ...finishKeywords() }, "finish the demonstration"));
  // the daemon's refusals say "finish or abort it first": both are buttons here
  $("abort").addEventListener("click", () => command("demonstration", { action: "abort", instructor: instructor() }, "abort the demonstration"));
  $("run-task").addEventListener("click", () => {
    const task = $("task").value || (page.vocab && page.vocab.scenario);
    let initial = null;
    if ($("from").value === "now") {
      initial = currentPlacement();
      if (!initial) return;
    }
    // no instructor: the run decides with the task's shared diagram, and anyone may answer its questions
    command("execute", { task, initial }, `run ${task}` + (initial ? " from the world as it is now" : ""));
  });
  for (const action of ["pause", "resume", "stop"]) {
    $(action).addEventListener("click", async () => {
      const idle = page.mode === "idle";
      const verdict = await command("interrupt", { action, instructor: instructor() }, action);
      // the daemon pauses even an idle robot (nothing moves until Resume): say what that pause means
      if (action === "pause" && idle && verdict.ok) {
        addEntry("note", "note", "paused with nothing running: the robot takes no instruction, demonstration or run until you press Resume");
      }
    });
  }
  for (const dir of ["left", "ahead", "right"]) {
    $(`look-${dir}`).addEventListener("click", async () => {
      const a = await ask("view", { look: dir });
      if (!a.ok) addEntry("error", "error", `look ${dir}: ${a.error}`);
    });
  }
  // Send (and Enter in the box, whose implicit submission clicks Send) sends from the click itself:
  // letting the form submit first runs the browser's form-submission work (a forced style and layout,
  // ~0.2 ms, measured) before the instruction leaves
  $("send").addEventListener("click", (ev) => { ev.preventDefault(); sendInstruction(); });
  $("typed").addEventListener("submit", (ev) => { ev.preventDefault(); sendInstruction(); });
  $("instruction").addEventListener("input", onTyping);
  $("clear").addEventListener("click", () => { page.builder = { verb: null, words: [], answer: null }; $("instruction").value = ""; renderBuilder(); });
  $("sound").addEventListener("click", () => { localStorage.setItem(LS.mute, muted() ? "0" : "1"); renderSound(); if (!muted()) cue("ack"); });
  $("tutorial-open").addEventListener("click", () => showTutorial(0));
  $("tut-back").addEventListener("click", () => showTutorial(tutStep - 1));
  $("tut-next").addEventListener("click", () => (tutStep === TUTORIAL.length - 1 ? closeTutorial() : showTutorial(tutStep + 1)));
  $("tut-skip").addEventListener("click", closeTutorial);
  renderSound();
  prepareAudio();
  renderBuilder();
  watchLogScroll();
  if (localStorage.getItem(LS.tutorial) !== "1") showTutorial(0);
  connect();
}

wire();
