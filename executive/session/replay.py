"""Replay a recorded demonstration or execution step by step, and correct it after the fact.

Seed 4.2.2: when nobody watched, the instructor steps through the robot's log, sees each step
simulated, and inserts the right instruction where it went wrong. A record holds its start (scenario,
initial placement, seed, goal in `meta`; the perceived initial State) and every Step; the simulation is
deterministic, so re-running the executed steps in a fresh world restores the world of any step. The
replay checks, frame by frame, that the restored world is the recorded one: the perceived State equals
the recorded State, and the object poses equal the recorded `pose` events (session/poses.py) to 1e-6.

Frames are numbered as `executive log` numbers steps: frame K (1-based) is the world *before* step K,
and frame n+1 is the world after the last step (the end). A record that continues another one (a run
started by `correct-at` from a restored step) says so in `meta["continues"]` and replays from there.
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from executive.hw.perception import perceive, true_placement
from executive.hw.world import World
from executive.vocabulary import CALL_RE
from executive.language import LanguageError, parse, parse_option
from executive.memory import Library
from executive.memory.models import Record
from executive.scenario import Scenario, ScenarioError, load_scenario
from executive.session.poses import POSE_EVENT
from executive.skills.run import SkillRun
from executive.vocabulary import State, Step

#: how far a restored pose may be from the recorded one (metres and quaternion components)
POSE_TOLERANCE = 1e-6
#: step results that moved the world (re-run on replay); refusals and undone steps changed nothing
EXECUTED = ("success", "failed")


class ReplayError(ValueError):
    """A record that cannot be replayed (unknown id, no scenario, a step number out of range, a step that
    no longer runs as recorded); the message says what and what would be valid."""


@dataclass
class ReplayFrame:
    """The world at one moment of the record: before step `number` (or after the last, `step` None)."""

    number: int
    step: Step | None
    recorded: dict[str, Any]
    restored: dict[str, Any]
    pose_error: float | None = None  # largest |restored − recorded| over object poses; None: none recorded
    events: list[dict] = field(default_factory=list)  # help requests / corrections given at this moment
    pictures: dict[str, str] = field(default_factory=dict)  # "camera" / "top" → file name

    @property
    def differences(self) -> dict[str, tuple]:
        return State(self.restored).diff(self.recorded)

    @property
    def matches(self) -> bool:
        return bool(not self.differences and (self.pose_error is None or self.pose_error <= POSE_TOLERANCE))

    def to_json(self) -> dict[str, Any]:
        s = self.step
        return {"frame": self.number, "end": s is None,
                "step": None if s is None else {"instruction": s.instruction, "chosen_by": s.chosen_by,
                                                "result": s.result, "reason": s.reason, "parent": s.parent,
                                                "instructor": s.instructor},
                "state": self.recorded, "restored_matches": self.matches,
                "differences": {k: list(v) for k, v in self.differences.items()},
                "pose_error": self.pose_error, "events": self.events, "pictures": self.pictures}


def load_record(library: Library, rid: str) -> Record:
    try:
        record = library.record(rid)
    except ValueError as exc:
        raise ReplayError(str(exc)) from exc
    if record.kind not in ("demonstration", "execution"):
        raise ReplayError(f"{rid} is a {record.kind}; only demonstrations and executions have steps to replay")
    return record


def scenario_of(record: Record) -> Scenario:
    name = record.scenario or record.task
    try:
        return load_scenario(name)
    except ScenarioError as exc:
        raise ReplayError(f"record {record.id} names scenario {name!r}, which cannot be loaded: {exc}") from exc


def start_settings(record: Record, scenario: Scenario) -> dict[str, Any]:
    """How the record's world was built: initial placement, seed, goal (older records: from the State)."""
    meta = record.meta
    if "initial" in meta:
        initial = meta["initial"]
    else:  # records without it: the placement the initial State shows (objects resting on fixtures)
        fixtures = set(scenario.fixture_names)
        initial = {o: v for o, v in record.initial_state.items() if o in scenario.object_names and v in fixtures}
    return {"initial": initial or None, "seed": int(meta.get("seed", 0) or 0), "goal": meta.get("goal")}


def frame_count(record: Record) -> int:
    return len(record.steps) + 1


def check_frame(record: Record, number: int) -> None:
    n = frame_count(record)
    if not isinstance(number, int) or not 1 <= number <= n:
        raise ReplayError(f"step {number!r} is out of range for {record.id}: valid are 1..{n - 1} (before that step,"
                          f" as `executive log {record.id}` numbers them) and {n} (after the last step)")


def _poses_by_step(record: Record) -> dict[int | None, dict]:
    """The newest pose event for each step index whose instruction matches the stored step."""
    wanted = {s.index: s.instruction for s in record.steps}
    out: dict[int | None, dict] = {}
    for e in record.events:
        if e["kind"] != POSE_EVENT:
            continue
        after = e["data"].get("after_step")
        if after is None or wanted.get(after) == e["data"].get("instruction"):
            out[after] = e["data"]
    return out


def _pose_error(world: World, recorded: dict | None) -> float | None:
    if not recorded:
        return None
    worst = 0.0
    for name, values in recorded.get("objects", {}).items():
        if name not in world.objects:
            return math.inf
        pos, orn = world.object_pose(name)
        here = [*pos, *orn]
        # q and −q are the same rotation
        d_pos = max(abs(a - b) for a, b in zip(here[:3], values[:3]))
        d_q = min(max(abs(a - b) for a, b in zip(here[3:], values[3:])),
                  max(abs(a + b) for a, b in zip(here[3:], values[3:])))
        worst = max(worst, d_pos, d_q)
    base = recorded.get("base")
    if base:
        bx, by, byaw = world.robot.base()
        dyaw = abs((byaw - base[2] + math.pi) % (2 * math.pi) - math.pi)
        worst = max(worst, abs(bx - base[0]), abs(by - base[1]), dyaw)
    return float(worst)


def _events_at(record: Record) -> dict[int, list[dict]]:
    """Help requests and corrections, keyed by the frame they happened at (1-based)."""
    out: dict[int, list[dict]] = {}
    for e in record.events:
        if e["kind"] in ("help", "correction", "interrupt"):
            data = {k: v for k, v in e["data"].items() if k not in ("state", "stack", "choices")}
            out.setdefault(e["step_count"] + 1, []).append({"kind": e["kind"], **data})
    return out


def apply_step(world: World, step: Step, number: int, rid: str, *, withdrawn: bool = False) -> None:
    """Re-run one recorded step in `world`; its result must be the recorded one (a step withdrawn by
    undo or replaced by a correction is stored as `undone`: it ran, its result is not kept)."""
    if (step.result not in EXECUTED and not withdrawn) or step.instruction == "done":
        return
    try:
        instruction = parse(step.instruction, world.scenario.lexicon())
    except LanguageError as exc:
        raise ReplayError(f"{rid} step {number} ('{step.instruction}') no longer parses: {exc}") from exc
    run = SkillRun(world, instruction)
    status = run.run()
    if not withdrawn and status != step.result:
        raise ReplayError(f"{rid} step {number} ('{step.instruction}') was {step.result} when recorded but is {status}"
                          f" on replay ({run.reason}); the scenario or the skills changed since")


def _fresh_world(record: Record, scenario: Scenario, settings: dict, gui: bool = False) -> World:
    try:
        return World(scenario, initial=settings["initial"], seed=settings["seed"], goal=settings["goal"], gui=gui)
    except ScenarioError as exc:
        raise ReplayError(f"cannot rebuild the world of {record.id}: {exc}") from exc


def open_world(library: Library, record: Record, *, gui: bool = False, _depth: int = 0) -> World:
    """The world at the record's start: fresh, or restored from the record it continues."""
    scenario = scenario_of(record)
    cont = record.meta.get("continues")
    if cont:
        if _depth > 16:
            raise ReplayError(f"{record.id} continues a chain of more than 16 records")
        return restore(library, cont["record"], int(cont["step"]), gui=gui, _depth=_depth + 1)
    world = _fresh_world(record, scenario, start_settings(record, scenario), gui)
    initial = _poses_by_step(record).get(None)
    if initial and (_pose_error(world, initial) or 0.0) > 1e-9:
        # the run began from a world not fresh from the scenario (the daemon's "from the world as it is"):
        # put the resting objects and the base where the record says they were
        for name, v in initial["objects"].items():
            if name in world.objects and world.holder_of(name) is None:
                world.set_object_pose(name, v[:3], v[3:])
        world.robot.set_base(*initial["base"])
    return world


def walk(library: Library, record: Record, world: World, last: int | None = None) -> Iterator[int]:
    """Take `world` (at the record's start) through the record as it happened, yielding each frame
    number with the world restored to it (1 … n+1), up to `last`.

    Steps withdrawn while the record was made (undo in a demonstration, a step replaced by a
    correction) ran and were then taken back by restoring the snapshot from before them; doing the
    same here puts the simulation through the very operations it went through, so the poses match the
    record exactly and not only to the physics' tolerance. A step's `index` is the number of steps the
    record held when it began, which says how many withdrawn steps had been taken back by then.
    """
    dropped = library.dropped_steps(record.id) if record.undo else []
    stored = [(s, False) for s in record.steps]
    timeline = sorted(stored + [(s, True) for s in dropped], key=lambda x: x[0].started_at) if dropped else stored
    current: list[tuple[Step, bool, object]] = []  # the record's step list as it was then, with snapshots
    number = 1

    def take_back(down_to: int) -> None:
        while len(current) > down_to:
            j = max((k for k, (_s, w, _snap) in enumerate(current) if w), default=None)
            if j is None:
                return
            world.restore(current[j][2])
            del current[j]

    for step, withdrawn in timeline:
        take_back(step.index)
        if not withdrawn:
            yield number
            if last is not None and number >= last:
                return
        snap = world.snapshot() if dropped and step.result != "refused" else None
        apply_step(world, step, number, record.id, withdrawn=withdrawn)
        current.append((step, withdrawn, snap))
        if not withdrawn:
            number += 1
    take_back(0)
    yield number


def restore(library: Library, rid: str, number: int, *, gui: bool = False, _depth: int = 0) -> World:
    """The world before step `number` of record `rid` (the caller closes it)."""
    record = load_record(library, rid)
    check_frame(record, number)
    world = open_world(library, record, gui=gui, _depth=_depth)
    try:
        for _ in walk(library, record, world, number):
            pass
    except BaseException:
        world.close()
        raise
    return world


def recorded_state(record: Record, number: int) -> dict[str, Any]:
    if number <= len(record.steps):
        return dict(record.steps[number - 1].state_before)
    return dict(record.steps[-1].state_after) if record.steps else dict(record.initial_state)


def frames(library: Library, record: Record, world: World, *, only: int | None = None) -> Iterator[ReplayFrame]:
    """Walk `world` (at the record's start) through the record, yielding each frame with the world
    restored to it (render it before asking for the next). `only` yields just that frame."""
    poses = _poses_by_step(record)
    events = _events_at(record)
    for number in walk(library, record, world, only):
        if only is not None and number != only:
            continue
        step = record.steps[number - 1] if number <= len(record.steps) else None
        prev = record.steps[number - 2].index if number > 1 else None
        yield ReplayFrame(number, step, recorded_state(record, number), perceive(world).to_dict(),
                          _pose_error(world, poses.get(prev)), events.get(number, []))


# -- the replay page -------------------------------------------------------------------------------------

def write_html(path: Path, record: Record, shown: list[ReplayFrame]) -> Path:
    """One self-contained page (no network): step forward and back, the State beside the pictures."""
    data = {"id": record.id, "kind": record.kind, "task": record.task, "instructor": record.instructor,
            "scenario": record.scenario, "steps": len(record.steps), "frames": [f.to_json() for f in shown]}
    blob = json.dumps(data, sort_keys=True).replace("</", "<\\/")
    path.write_text(_PAGE.replace("__DATA__", blob).replace("__TITLE__", f"replay {record.id}"), encoding="utf-8")
    return path


_PAGE = """<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>__TITLE__</title>
<meta name="viewport" content="width=device-width, initial-scale=1">
<style>
body{font-family:system-ui,sans-serif;margin:1rem;color:#222;background:#fafafa}
h1{font-size:1.2rem;margin:0 0 .5rem}
#bar{display:flex;gap:.5rem;align-items:center;flex-wrap:wrap;margin:.5rem 0}
button{font-size:1rem;padding:.3rem .8rem}
#main{display:flex;gap:1rem;flex-wrap:wrap;align-items:flex-start}
figure{margin:0}figure img{border:1px solid #bbb;max-width:100%;image-rendering:auto}
figcaption{font-size:.8rem;color:#555}
table{border-collapse:collapse;font-size:.85rem}td,th{border-bottom:1px solid #ddd;padding:.15rem .5rem;text-align:left}
tr.changed td{background:#fff3b0}
#step{font-size:1.05rem;margin:.3rem 0}.bad{color:#a00}.ok{color:#060}
#events li{font-size:.9rem}
code{background:#eee;padding:0 .2rem}
</style></head><body>
<h1 id="title"></h1>
<div id="bar">
<button id="first" title="first step (Home)">|&#x25C0; first</button>
<button id="prev" title="previous step (←)">&#x25C0; back</button>
<input id="slider" type="range" min="0" value="0" aria-label="step">
<button id="next" title="next step (→)">forward &#x25B6;</button>
<button id="last" title="the end (End)">end &#x25B6;|</button>
<span id="where"></span>
</div>
<div id="step"></div>
<div id="main">
<figure><img id="camera" alt="head camera"><figcaption>head camera</figcaption></figure>
<figure><img id="top" alt="top view"><figcaption>from above</figcaption></figure>
<div><table id="state"><thead><tr><th>feature</th><th>value</th></tr></thead><tbody></tbody></table>
<p id="check"></p><ul id="events"></ul>
<p>Correct this step: <code id="cmd"></code></p></div>
</div>
<script id="data" type="application/json">__DATA__</script>
<script>
const D = JSON.parse(document.getElementById('data').textContent);
const F = D.frames; let i = 0;
const $ = id => document.getElementById(id);
$('title').textContent = `${D.kind} ${D.id} of ${D.task}` + (D.instructor ? ` by ${D.instructor}` : '') + ` (${D.steps} steps)`;
$('slider').max = F.length - 1;
function show(k) {
  i = Math.max(0, Math.min(F.length - 1, k));
  const f = F[i], prev = i > 0 ? F[i - 1].state : null;
  $('slider').value = i;
  $('where').textContent = f.end ? `end (after step ${f.frame - 1})` : `step ${f.frame} of ${D.steps}`;
  $('step').innerHTML = '';
  const s = document.createElement('span');
  s.textContent = f.end ? 'the end' : `next: [${f.step.chosen_by}] ${f.step.instruction}` +
     (f.step.parent ? ` (in ${f.step.parent})` : '') + ` → ${f.step.result}` + (f.step.reason ? ` — ${f.step.reason}` : '');
  if (!f.end && f.step.result !== 'success') s.className = 'bad';
  $('step').appendChild(s);
  for (const v of ['camera', 'top']) { const img = $(v); if (f.pictures[v]) { img.src = f.pictures[v]; img.hidden = false; } else img.hidden = true; }
  const tb = $('state').tBodies[0]; tb.innerHTML = '';
  for (const k of Object.keys(f.state).sort()) {
    const tr = document.createElement('tr');
    if (prev && JSON.stringify(prev[k]) !== JSON.stringify(f.state[k])) tr.className = 'changed';
    for (const t of [k, String(f.state[k])]) { const td = document.createElement('td'); td.textContent = t; tr.appendChild(td); }
    tb.appendChild(tr);
  }
  const c = $('check');
  c.textContent = f.restored_matches ? 'restored world = recorded State' + (f.pose_error !== null ? ` (poses within ${f.pose_error.toExponential(1)})` : '')
                                     : 'restored world differs: ' + JSON.stringify(f.differences);
  c.className = f.restored_matches ? 'ok' : 'bad';
  const ev = $('events'); ev.innerHTML = '';
  for (const e of f.events) { const li = document.createElement('li');
    li.textContent = e.kind === 'help' ? `help: ${e.reason} ${(e.options || []).join(', ')}` :
                     e.kind === 'correction' ? `correction by ${e.instructor || '-'}: ${e.text}` + (e.replaces ? ` (replaces '${e.replaces}')` : '') :
                     `${e.kind} ${e.action || ''}`;
    ev.appendChild(li); }
  $('cmd').textContent = f.end ? '' : `executive correct-at ${D.id} ${f.frame} "INSTRUCTION"`;
  if (location.hash !== '#' + f.frame) history.replaceState(null, '', '#' + f.frame);
}
$('first').onclick = () => show(0); $('last').onclick = () => show(F.length - 1);
$('prev').onclick = () => show(i - 1); $('next').onclick = () => show(i + 1);
$('slider').oninput = e => show(+e.target.value);
document.addEventListener('keydown', e => { if (e.key === 'ArrowLeft') show(i - 1); else if (e.key === 'ArrowRight') show(i + 1);
  else if (e.key === 'Home') show(0); else if (e.key === 'End') show(F.length - 1); });
const fromHash = () => { const k = F.findIndex(f => '#' + f.frame === location.hash); return k >= 0 ? k : null; };
window.addEventListener('hashchange', () => { const k = fromHash(); if (k !== null && k !== i) show(k); });
show(fromHash() ?? 0);
</script></body></html>
"""


# -- correct at step K -------------------------------------------------------------------------------------

@dataclass
class CorrectAtResult:
    record: str
    step: int
    text: str
    replaces: str
    changed: list[str]
    versions: dict[str, int]
    run: dict | None = None  # the new execution from that state (execute --json object + its record id)
    diagram: str = ""  # the id `executive library` lists for the version stored (diag-hanoi@p01-v2)


def _stack_at(policy, record: Record, number: int):
    """The decision stack at step `number`: the task's frame, plus the subtask frame when the step is
    inside a subtask call that began earlier (its first step was decided by the task's diagram)."""
    root = policy.root()
    step = record.steps[number - 1]
    if not step.parent:
        return [root], step.instruction
    before = record.steps[number - 2] if number > 1 else None
    if before is None or before.parent != step.parent:
        return [root], step.parent
    try:
        return [root, policy.frame_for_call(step.parent, [root])], step.instruction
    except (KeyError, ValueError):
        return [root], step.parent


def correct_at(library: Library, rid: str, number: int, text: str, *, instructor: str | None = None,
               run: bool = True, max_steps: int = 200) -> CorrectAtResult:
    """Insert a correction at step `number` of execution `rid` after the fact (seed 4.2.2).

    Checked against the restored world first (the instruction parses, its preconditions hold there, it
    differs from what the robot did); refused with the reason otherwise, and then nothing is stored.
    Stored as a `correction` event of the execution (the same record a live correction makes, with
    `at_step`), the policy updated with Algorithm 4.1 and saved as a new version, and — with `run` — a
    new execution started from that step's world shows the effect.
    """
    from executive.session.execution import ExecutionSession
    from executive.session.learning import NothingToLearn, frames_to_json, load_policy, saver

    record = load_record(library, rid)
    if record.kind != "execution":
        raise ReplayError(f"{rid} is a demonstration; corrections after the fact go to executions (to change a"
                          " demonstration, demonstrate again)")
    if not record.steps:
        raise ReplayError(f"{rid} has no steps to correct")
    if not isinstance(number, int) or not 1 <= number <= len(record.steps):
        raise ReplayError(f"step {number!r} is out of range for {rid}: valid are 1..{len(record.steps)}"
                          f" (as `executive log {rid}` numbers them)")
    try:
        policy = load_policy(library, record.task, instructor=record.instructor)
    except NothingToLearn as exc:
        raise ReplayError(str(exc)) from exc
    world = restore(library, rid, number)
    try:
        state = perceive(world).to_dict()
        step = record.steps[number - 1]
        if state != step.state_before:
            raise ReplayError(f"the restored world of {rid} step {number} differs from the recorded State:"
                              f" {State(state).diff(step.state_before)}")
        lexicon = world.scenario.lexicon(frozenset(getattr(policy, "subtasks", {}) or ()))
        try:
            option = parse_option(text, lexicon)
        except LanguageError as exc:
            raise ReplayError(str(exc)) from exc
        canonical = option.text
        stack, wrong = _stack_at(policy, record, number)
        if CALL_RE.match(canonical):
            try:
                policy.frame_for_call(canonical, stack)
            except (KeyError, ValueError) as exc:
                raise ReplayError(str(exc).strip("'\"")) from exc
        elif canonical != "done":
            reasons = SkillRun(world, option).check()  # type: ignore[arg-type]
            if reasons:
                raise ReplayError(f"'{canonical}' cannot run at step {number}: {reasons[0]}")
        if canonical in (step.instruction, step.parent):
            raise ReplayError(f"step {number} already did '{canonical}'; a correction names what it should have done")
        changed = policy.correct(state, stack, canonical, wrong)
        library.add_event(rid, "correction", {"text": canonical, "instructor": instructor, "replaces": wrong,
                                              "state": state, "stack": frames_to_json(stack), "at_step": number,
                                              "source": "replay"})
        save = saver(library, record.task, policy, record.instructor, source=f"correct-at {rid} {number}")
        save(record.task, None)
        saved = [v for v in library.diagram_versions(record.task) if v["instructor"] == record.instructor][-1]
        result = CorrectAtResult(rid, number, canonical, wrong, list(changed), {record.task: saved["version"]},
                                 diagram=saved["id"])
        if run:
            session = ExecutionSession(world, policy, library, task=record.task, scenario=record.scenario or record.task,
                                       instructor=record.instructor, max_steps=max_steps,
                                       on_diagram_update=saver(library, record.task, policy, record.instructor),
                                       meta={"continues": {"record": rid, "step": number},
                                             "seed": start_settings(record, scenario_of(record))["seed"],
                                             "initial": {k: v for k, v in true_placement(world).items()
                                                         if not v.endswith("gripper")}})
            session.start()
            session.run()
            result.run = {"record": session.record_id, **session.to_json()}
        return result
    finally:
        world.close()
