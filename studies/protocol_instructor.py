"""A table-setting instructor who knows only what the protocol shows (issue 11, acceptance 5).

Unlike studies/transfer.py's SkillfulInstructor, this one never looks inside the product: no
subtask patterns, no matcher, no policy. It has its own plan (the primitive instructions it would
send a robot that knows nothing) and a Zenoh client. What it learns about the robot's skills it
learns the way a person at the teaching page would:

- **Offers.** After each instruction the daemon may publish `suggestions`. An offer is taken when
  its bound parameters are objects of the plan's next steps; each `?` is filled with the next object
  the plan mentions that the call does not name yet. Taking it is one instruction (a `select`).
- **Watching.** While a selected subtask runs, the `progress` feedback names each instruction the
  robot runs. The instructions the instructor had typed that the offer matched (`matched`), plus
  those, are what the subtask does; the instructor writes that down with the call's arguments as
  placeholders. An offer the robot refuses (its first step impossible here) is not tried again in
  that demonstration for the same kind of objects (refused for `placemat 1`: not for any placemat); one that did something other than the plan says ends the run with an error
  (the instructor would have to undo: this scripted one reports it instead).
- **Calling by name.** From then on, where the plan's next steps are what a watched subtask does
  under some arguments, the instructor sends the call text as one instruction.

The measure is the daemon's own count in the demonstration's `finish` feedback (`instructions`:
each instruction, call or selection counts one).
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field


@dataclass
class Watched:
    """A subtask as the instructor saw it run: its instructions with parameter placeholders."""

    name: str
    arity: int
    template: list[str]  # e.g. ["move to {0}", "pick up {0}", "move to {1}", "pick up {1}"]

    def match(self, window: list[str]) -> list[str] | None:
        """Arguments under which this subtask does exactly `window`, or None."""
        if len(window) != len(self.template):
            return None
        args: dict[int, str] = {}
        for tmpl, text in zip(self.template, window):
            parts = re.split(r"\{(\d+)\}", tmpl)
            pattern = "".join(re.escape(p) if i % 2 == 0 else f"(?P<a{p}_{i}>.+?)" for i, p in enumerate(parts))
            m = re.fullmatch(pattern, text)
            if m is None:
                return None
            for key, value in m.groupdict().items():
                k = int(key[1:].split("_")[0])
                if args.setdefault(k, value) != value:
                    return None
        if set(args) != set(range(self.arity)):
            return None
        return [args[i] for i in range(self.arity)]


@dataclass
class Outcome:
    instructions: int  # the daemon's count
    goal_reached: bool
    selected: list[str] = field(default_factory=list)
    called: list[str] = field(default_factory=list)
    declined: list[str] = field(default_factory=list)


def _kind_key(offer: dict) -> tuple:
    """What a refusal teaches: this subtask does not work on this kind of thing (`placemat 3` → placemat)."""
    return (offer["name"], tuple(re.sub(r"\s+\d+$", "", a) for a in _args(offer["call"])))


def _args(call: str) -> list[str]:
    return [a.strip() for a in call[call.index("(") + 1:call.rindex(")")].split(",")]


def _objects(text: str, names: set[str]) -> list[str]:
    """The object names an instruction mentions, in order (longest names first, so `plate 1` ≠ `plate 10`)."""
    found = []
    for name in sorted(names, key=len, reverse=True):
        for m in re.finditer(rf"(?<![\w]){re.escape(name)}(?![\w])", text):
            found.append((m.start(), name))
    return [n for _, n in sorted(found)]


_FORMS = (r"move to (.+)", r"pick up (.+?)(?: with (?:left|right) gripper)?", r"put (.+?) (?:on|in|left of|right of) (.+)",
          r"put (.+) down", r"(?:open|close|turn on|turn off|stir|chop) (.+)")


def plan_objects(plan: list[str]) -> set[str]:
    """The objects and places the instructor's own plan names (from its own sentences)."""
    names = set()
    for text in plan:
        for form in _FORMS:
            m = re.fullmatch(form, text)
            if m:
                names.update(m.groups())
                break
    return names


class ProtocolInstructor:
    def __init__(self, client, name: str, plan: list[str], *, take_offers: bool = True) -> None:
        self.client, self.name, self.plan = client, name, list(plan)
        self.objects = plan_objects(self.plan)
        self.take_offers = take_offers
        self.fb = client.feedback()
        self.watched: dict[str, Watched] = {}
        self.distrusted: set[str] = set()

    # -- talking to the daemon -------------------------------------------------------------------
    def _until(self, ref: str, kinds: tuple[str, ...], timeout: float = 120.0) -> list[dict]:
        return self.fb.collect(lambda m: m.get("ref") == ref and m["kind"] in kinds, timeout)

    def _send(self, text: str) -> list[dict]:
        v = self.client.instruction(text, self.name, timeout=30)
        if not v["ok"]:
            raise RuntimeError(f"'{text}' refused: {v['error']}")
        seen = self._until(v["id"], ("success", "error"))
        if seen[-1]["kind"] != "success":
            raise RuntimeError(f"'{text}' failed: {seen[-1]['text']}")
        return seen

    def _offers(self, wait: float = 0.3) -> list[dict]:
        """The suggestions published right after the last instruction's success, if any (they follow
        the success at once; `wait` only covers delivery)."""
        try:
            msg = self.fb.get(wait)
        except TimeoutError:
            return []
        out = msg["data"]["suggestions"] if msg["kind"] == "suggestions" else []
        for later in self.fb.drain():
            if later["kind"] == "suggestions":
                out = later["data"]["suggestions"]
        return out

    # -- deciding ------------------------------------------------------------------------------
    def _by_name(self, pos: int) -> tuple[str, int] | None:
        best = None
        for w in self.watched.values():
            n = len(w.template)
            args = w.match(self.plan[pos:pos + n])
            if args is not None and (best is None or n > best[1]):
                best = (f"{w.name}({', '.join(args)})", n)
        return best

    def _fill(self, offer: dict, pos: int) -> str | None:
        """The offer's call with each ? filled from the plan, if its objects are the plan's next ones."""
        args = _args(offer["call"])
        ahead = [o for text in self.plan[pos:pos + 2 * len(args) + 2] for o in _objects(text, self.objects)]
        upcoming = [o for o in ahead if o not in args]
        filled = []
        for a in args:
            if a == "?":
                if not upcoming:
                    return None
                a = upcoming.pop(0)
            filled.append(a)
        return f"{offer['name']}({', '.join(filled)})"

    def teach(self, task: str) -> Outcome:
        v = self.client.demonstration("start", task, self.name, timeout=60)
        if not v["ok"]:
            raise RuntimeError(f"start refused: {v['error']}")
        self.fb.collect(lambda m: m.get("ref") == v["id"] and m["kind"] == "success", 60)
        out = Outcome(0, False)
        typed: list[str] = []  # what the instructor sent by hand since the last subtask
        pos = 0
        while pos < len(self.plan):
            named = self._by_name(pos)
            if named is not None:
                call, n = named
                self._send(call)
                out.called.append(call)
                pos += n
                typed.clear()
                continue
            self._send(self.plan[pos])
            typed.append(self.plan[pos])
            pos += 1
            offers = [o for o in self._offers() if _kind_key(o) not in self.distrusted] if self.take_offers else []
            # more parameters first: likely more of the plan done by one answer
            for offer in sorted(offers, key=lambda o: -len(_args(o["call"]))):
                call = self._fill(offer, pos)
                if call is None:
                    continue
                known = self.watched.get(offer["name"])
                if known is not None:  # seen it run: take it only if it does what the plan says next
                    start = pos - offer["matched"]
                    if known.match(self.plan[start:start + len(known.template)]) != _args(call):
                        continue
                ran = self._select(call)
                if ran is None:  # refused (its first step is impossible here): not worth a second try
                    out.declined.append(call)
                    self.distrusted.add(_kind_key(offer))
                    continue
                done = typed[-offer["matched"]:] + ran
                start = pos - offer["matched"]
                if self.plan[start:start + len(done)] != done:
                    # not what I meant: the world is already changed, so this only works because each
                    # step the robot ran was a planned one; here it was not — stop trusting the offer
                    raise RuntimeError(f"{call} did {done}, the plan said {self.plan[start:start + len(done)]}")
                args = _args(call)
                template = [re.sub("|".join(re.escape(a) for a in sorted(args, key=len, reverse=True)),
                                   lambda m: "{" + str(args.index(m.group(0))) + "}", t) for t in done]
                self.watched.setdefault(offer["name"], Watched(offer["name"], len(args), template))
                out.selected.append(call)
                pos = start + len(done)
                typed.clear()
                break
        v = self.client.demonstration("finish", timeout=60)
        finished = self._until(v["id"], ("success",), 60)[-1]
        out.instructions = finished["data"]["instructions"]
        out.goal_reached = bool(finished["data"]["goal_reached"])
        return out

    def _select(self, call: str) -> list[str] | None:
        """Select an offer; the instructions the robot ran for it (from progress), or None if refused."""
        v = self.client.demonstration("select", name=call, timeout=30)
        if not v["ok"]:
            return None
        msgs = self._until(v["id"], ("success", "error"))
        if msgs[-1]["kind"] != "success":
            raise RuntimeError(f"{call} failed: {msgs[-1]['text']}")
        ran: list[str] = []
        for m in msgs:
            text = (m.get("data") or {}).get("instruction")
            if m["kind"] == "progress" and text and text != call and (not ran or ran[-1] != text):
                ran.append(text)
        return ran
