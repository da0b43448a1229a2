"""Scripted instructors who use the skills the robot already knows (seed sections 5.6, 6.4).

An instructor here has a plan: the primitive instructions they would send a robot that knows
nothing. When the robot knows subtasks (learned in another task, e.g. risotto's `fetch`), the
instructor uses them the way the seed's table-setting instructors did: where the next planned
instructions are exactly what a known subtask does under some binding, they call it by name
(`fetch(plate 1, placemat 1)`), and when the robot offers a suggestion whose remaining steps are
what they were about to send, they select it. Anything else is sent as planned. A known subtask
is recognised from its `flat` pattern (its primitive steps), never from its name, so an operator's
rename or a relearn that renames it does not change what the instructor does.

The measure the seed compares (21 vs 29.4 minutes) is what the instructor had to do; here that is
`TeachingSession.measures.instructions` (a call or a selection counts as one).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

from executive.decision.abstraction import substitute, tokenize, unify
from executive.hw.perception import perceive
from executive.hw.world import World
from executive.memory import Library
from executive.scenario import load_scenario
from executive.session.learning import LearnReport, learn_task, subtask_library
from executive.session.teaching import TeachingSession
from studies import risotto
from studies import table_setting as ts


@dataclass
class Taught:
    """What one scripted demonstration cost and left behind."""

    instructor: str
    style: str
    with_library: bool
    instructions: int
    valid: int
    bad: int
    calls: list[str] = field(default_factory=list)  # subtask calls sent by name
    selected: list[str] = field(default_factory=list)  # offered suggestions the instructor took
    failures: list[tuple[str, str]] = field(default_factory=list)  # (text, reason) of anything not a success
    goal_reached: bool = False
    layout_ok: bool = False
    sim_time: float = 0.0
    wall_time: float = 0.0
    record_id: str | None = None
    plan: str = ""  # which of `plans(style)` the instructor followed

    def to_json(self) -> dict:
        return {k: getattr(self, k) for k in self.__dataclass_fields__}


def _window_call(subtasks: dict, plan: list[str], pos: int) -> tuple[str, int] | None:
    """The longest known subtask that does exactly plan[pos:pos+n] under one full binding."""
    best = None
    for name in sorted(subtasks):
        st = subtasks[name]
        n = len(st.flat)
        window = plan[pos:pos + n]
        if len(window) != n:
            continue
        binding = unify([tokenize(t) for t in st.flat], [tokenize(t) for t in window], st.params)
        if binding is None or set(binding) != set(st.params):
            continue
        if best is None or n > best[1]:
            best = (st.call([binding[p] for p in st.params]), n)
    return best


def _offered_call(session: TeachingSession, plan: list[str], pos: int) -> tuple[str, int] | None:
    """An offered suggestion whose remaining steps are the next planned ones (most likely first)."""
    subtasks = session.matcher.subtasks if session.matcher is not None else {}
    for s in session.suggestions():
        st = subtasks.get(s["name"])
        if st is None:
            continue
        rest = [substitute(t, s["parameters"]) for t in st.flat[s["matched"]:]]
        if rest and plan[pos:pos + len(rest)] == rest:
            return s["call"], len(rest)
    return None


class SkillfulInstructor:
    """Follows a plan, using known subtasks where they do what the plan says (see module docstring)."""

    def __init__(self, name: str, style: str, plan: list[str], *, call_by_name: bool = True,
                 select_offers: bool = True) -> None:
        self.name, self.style, self.plan = name, style, list(plan)
        self.call_by_name, self.select_offers = call_by_name, select_offers

    def teach(self, session: TeachingSession) -> Taught:
        plan = self.plan
        subtasks = session.matcher.subtasks if session.matcher is not None else {}
        out = Taught(self.name, self.style, bool(subtasks), 0, 0, 0)
        pos, no_call = 0, set()
        while pos < len(plan):
            choice, how = None, None
            if self.select_offers and subtasks:
                choice, how = _offered_call(session, plan, pos), "selected"
            if choice is None and self.call_by_name and subtasks and pos not in no_call:
                choice, how = _window_call(subtasks, plan, pos), "called"
            if choice is None:
                result = session.command(plan[pos])
                if result.status != "success":
                    out.failures.append((result.text, result.reason or result.status))
                pos += 1
                continue
            call, n = choice
            result = session.run_selected(call) if how == "selected" else session.command(call)
            if result.status == "success":
                (out.selected if how == "selected" else out.calls).append(call)
                pos += n
            else:
                # the instructor sees the subtask fail and sends the planned steps themselves
                out.failures.append((call, result.reason or result.status))
                no_call.add(pos)
        summary = session.finish()
        m = session.measures
        layout = {k: v for k, v in perceive(session.world).items() if k.endswith(" layout")}
        out.instructions, out.valid, out.bad = m.instructions, m.valid, m.bad
        out.goal_reached = bool(summary["goal_reached"])
        out.layout_ok = layout == ts.expected_layout(self.style)
        out.sim_time, out.wall_time, out.record_id = m.sim_time, m.wall_time, session.record_id
        return out


def plans(style: str) -> dict[str, list[str]]:
    """The ways an instructor of `style` can set the table: same order and layout, one or two items per trip."""
    return {"one at a time": ts.one_at_a_time(style), "two at a time": ts.SCRIPTS[style]()}


def cost(plan: list[str], subtasks: dict) -> int:
    """Instructions the plan takes when every window a known subtask does is sent as one call."""
    pos, n = 0, 0
    while pos < len(plan):
        found = _window_call(subtasks, plan, pos) if subtasks else None
        pos += found[1] if found else 1
        n += 1
    return n


def best_plan(style: str, subtasks: dict) -> tuple[str, list[str]]:
    """The plan that asks least of the instructor with these known subtasks (ties: two at a time,
    the style's own script, so the baseline without a library is exactly `ts.SCRIPTS[style]`)."""
    options = plans(style)
    name = min(options, key=lambda k: (cost(options[k], subtasks), k != "two at a time"))
    return name, options[name]


def demonstrate_risotto(library: Library, scripts=risotto.ALLOWED) -> LearnReport:
    """The library the table setting draws on: risotto demonstrated by a few scripted instructors, learned."""
    scenario = load_scenario("risotto")
    for i, name in enumerate(scripts):
        with World(scenario) as world:
            session = TeachingSession(world, library, task="risotto", instructor=f"cook{i + 1}", scenario="risotto")
            session.start()
            for text in risotto.SCRIPTS[name]():
                session.command(text)
            session.finish()
    return learn_task(library, "risotto")


def teach_table(library: Library | None, style: str, *, use_library: bool, instructor: str | None = None,
                plan: list[str] | None = None, select_offers: bool = True) -> Taught:
    """One table-setting demonstration by a scripted instructor of `style`, recorded in `library`.

    Without a `plan` the instructor takes the one of `plans(style)` that needs fewest instructions
    with what the robot knows (without the library both need the same, 4 per item).

    `use_library`: the session offers and runs the library's subtasks (what the daemon does); the
    instructor uses them. Without it the same instructor sends the same plan as primitives.
    """
    who = instructor or style.replace(" ", "_")
    t0 = time.time()
    with World(load_scenario("table_setting")) as world:
        session = TeachingSession(world, library, task="table_setting", instructor=who, scenario="table_setting")
        if use_library and library is not None:
            session.matcher, session.library_policy = subtask_library(library)
        known = session.matcher.subtasks if session.matcher is not None else {}
        how, plan = ("given", plan) if plan is not None else best_plan(style, known)
        session.start()
        out = SkillfulInstructor(who, style, plan, select_offers=select_offers).teach(session)
    out.wall_time = time.time() - t0
    out.plan = how
    return out


def demonstrate_styles(library: Library, *, times: int = 1, scripts=ts.MARKOV_SCRIPTS) -> dict[str, str]:
    """Each table-setting style demonstrated `times` by its own instructor; instructor name per style."""
    names = {}
    scenario = load_scenario("table_setting")
    for style, script in scripts.items():
        who = style.replace(" ", "_")
        names[style] = who
        for _ in range(times):
            with World(scenario) as world:
                session = TeachingSession(world, library, task="table_setting", instructor=who,
                                          scenario="table_setting")
                session.start()
                for text in script():
                    session.command(text)
                session.finish()
    return names
