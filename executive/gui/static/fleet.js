// The fleet panel and the Finished keywords (issue 16), kept apart from app.js: other robots' skills, read
// from their l3d/<robot>/library/index through the page server (GET /fleet), each with a Pull button that
// asks THIS robot's daemon to fetch it and store it with its origin (POST /fleet/pull → the daemon's
// `library` query, action `pull`). app.js calls finishKeywords() when Finished is pressed and fleetOrigin()
// for a pulled skill in its library panel.
"use strict";

const FLEET_REFRESH_MS = 10000;

/** The Keywords field as the `finish` request's optional `keywords` (comma-separated; blanks dropped). */
function finishKeywords() {
  const box = document.getElementById("keywords");
  const words = box ? box.value.split(",").map((w) => w.trim()).filter((w) => w.length > 0) : [];
  return words.length ? { keywords: words } : {};
}

/** "from pr2a, learned in risotto, v3, taught by cook1, cook2" — a skill's provenance in words. */
function fleetOrigin(o) {
  if (!o) return "";
  const all = (o.instructors && o.instructors.length) ? o.instructors : (o.instructor ? [o.instructor] : []);
  const who = all.length > 4 ? `${all.slice(0, 3).join(", ")} and ${all.length - 3} more` : all.join(", ");
  return [`from ${o.robot}`, o.learned_in ? `learned in ${o.learned_in}` : "", o.version ? `v${o.version}` : "",
    who ? `taught by ${who}` : "", (o.via && o.via.length) ? `via ${o.via.join(", ")}` : ""].filter(Boolean).join(", ");
}

function fleetResult(text, failed) {
  const p = document.getElementById("fleet-result");
  p.textContent = text;
  p.className = `status${failed ? " error" : " on"}`;
}

async function pullSkill(robot, entry) {
  fleetResult(`Pulling ${entry.name} from ${robot}…`, false);
  let answer;
  try {
    const r = await fetch("/fleet/pull", { method: "POST", headers: { "Content-Type": "application/json" },
      body: JSON.stringify({ from: robot, name: entry.name }) });
    answer = await r.json();
  } catch (err) {
    answer = { ok: false, error: `the page server did not answer (${err})` };
  }
  if (!answer.ok) {
    fleetResult(`Pull of ${entry.name} from ${robot} failed: ${answer.error}`, true);
    return answer;
  }
  const p = answer.pulled;
  fleetResult(p.stored
    ? `Pulled ${p.kind} ${p.name} (${fleetOrigin(p.origin)}) into this robot's library as ${p.kind} ${p.name} v${p.version}`
    : `Already in this robot's library: ${p.kind} ${p.name} v${p.version} is ${fleetOrigin(p.origin)}; nothing stored`, false);
  if (typeof refreshLibrary === "function") refreshLibrary();
  return answer;
}

function fleetRow(robot, entry) {
  const li = document.createElement("li");
  const head = document.createElement("div");
  const name = document.createElement("strong");
  name.textContent = entry.kind === "subtask" ? `${entry.name}(${(entry.parameters || []).join(", ")})` : `${entry.name} (task)`;
  head.append(name, ` — ${fleetOrigin(entry.origin)}`);
  const what = document.createElement("div");
  what.className = "steps";
  what.textContent = entry.kind === "subtask" ? (entry.steps || []).join(" → ") : `uses ${(entry.subtasks || []).join(", ") || "no subtask"}`;
  if (entry.keywords && entry.keywords.length) what.textContent += `  · keywords: ${entry.keywords.join(", ")}`;
  const row = document.createElement("div");
  row.className = "row";
  const pull = document.createElement("button");
  pull.type = "button";
  pull.textContent = `Pull ${entry.name} from ${robot}`;
  pull.addEventListener("click", () => pullSkill(robot, entry));
  row.append(pull);
  li.append(head, what, row);
  return li;
}

async function refreshFleet() {
  let answer;
  try {
    answer = await (await fetch("/fleet")).json();
  } catch (err) {
    return;
  }
  const ul = document.getElementById("fleet");
  ul.textContent = "";
  let n = 0;
  for (const r of answer.robots || []) {
    for (const entry of [...(r.subtasks || []), ...(r.tasks || [])]) { ul.append(fleetRow(r.robot, entry)); n += 1; }
  }
  document.getElementById("fleet-empty").hidden = n > 0;
}

document.getElementById("fleet-refresh").addEventListener("click", refreshFleet);
document.getElementById("start").addEventListener("click", () => { document.getElementById("keywords").value = ""; });
refreshFleet();
setInterval(refreshFleet, FLEET_REFRESH_MS);
