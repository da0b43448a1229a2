"""The daemon's data queries (session/page.py; docs/protocol.md "Queries" and "Fleet").

Each answer is computed on the main thread, which owns the live world and SQLite, and is a dict:
`{"ok": true, ...}` or `{"ok": false, "error": ...}`. `QUERIES` is the one table the daemon dispatches
on; `PAGE_QUERIES` are the ones the link declares as `l3d/<robot>/<name>` (the fleet's are declared
by `fleet_serve`).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

from executive.session.offers import offers_for

if TYPE_CHECKING:
    from executive.session.daemon import Daemon


#: the fields each data query reads, with an example request (docs/protocol.md, Data queries); anything else
#: is refused, as a command's unknown field is: `{"Look": "left"}` must not quietly mean `{}`
FIELDS: dict[str, tuple[tuple[str, ...], str]] = {
    "vocabulary": ((), "{}"),
    "choices": (("verb", "words"), '{"verb": "put", "words": ["blue disk"]}'),
    "view": (("look",), '{"look": "left"}'),
    # (`document`: the one a pull fetched, put there by the daemon itself; fleet_serve.with_pull)
    "library": (("action", "old", "new", "from", "name", "document"), '{"action": "list"}'),
}


def _unknown_fields(name: str, req: dict) -> dict | None:
    allowed, example = FIELDS[name]
    unknown = sorted(str(k) for k in req if k not in allowed)
    if not unknown:
        return None
    valid = ", ".join(allowed) if allowed else "none"
    return {"ok": False, "error": f"{name} query: unknown field{'s' if len(unknown) > 1 else ''}"
                                  f" {', '.join(repr(u) for u in unknown)}; valid fields: {valid}; e.g. {example}"}


def _checked(name: str, answer: Callable[[Daemon, dict], dict]) -> Callable[[Daemon, dict], dict]:
    def checked(d: Daemon, req: dict) -> dict:
        return _unknown_fields(name, req) or answer(d, req)
    checked.__doc__ = answer.__doc__
    return checked


def vocabulary(d: Daemon, req: dict) -> dict:
    from executive.session.page import vocabulary as words
    listing = library(d, {})
    return words(d.scenario, tasks=listing.get("tasks", []), subtasks=[s["name"] for s in listing.get("subtasks", [])])


def choices(d: Daemon, req: dict) -> dict:
    from executive.session.page import ChoiceError, choices as next_words
    verb, words = req.get("verb"), req.get("words", [])
    if verb is not None and not isinstance(verb, str) or not isinstance(words, list) \
            or not all(isinstance(w, str) for w in words):
        return {"ok": False, "error": 'choices query: send {"verb": "put", "words": ["blue disk"]}'
                                      ' (verb a string or null, words a list of strings)'}
    try:
        return next_words(d.world, d.scenario, verb, words)
    except ChoiceError as exc:
        return {"ok": False, "error": str(exc)}


def view(d: Daemon, req: dict) -> dict:
    """Turns the camera (`look`), asks for a frame, and carries the robot's state as the `state` key
    publishes it (`state`, `mode`, `running`): the daemon publishes its state only when something changes,
    so a client that starts later (the page server) learns where things are from this answer, at once;
    `activity` is what goes on under a pause (teach, autonomous or idle)."""
    answer = d.frames.view(req)
    if answer.get("ok"):
        from executive.hw.perception import perceive
        answer["state"] = {"state": perceive(d.world).to_dict(), "mode": str(d.mode), "running": d.running_text()}
        # what a pause holds (mode `paused` says only that): a page opened then must know whether Send corrects
        # a run or instructs a demonstration, and whether Undo and Finished apply
        answer["activity"] = "teach" if d.teach is not None else "autonomous" if d.active_run is not None else "idle"
    return answer


def library(d: Daemon, req: dict) -> dict:
    from executive.session.page import library_listing, rename_subtask
    action = req.get("action", "list")
    if action == "list":
        return library_listing(d.library)
    if action == "rename":
        old, new = req.get("old"), req.get("new")
        if not isinstance(old, str) or not isinstance(new, str) or not old.strip() or not new.strip():
            return {"ok": False, "error": 'library rename: send {"action": "rename", "old": NAME, "new": NAME}'}
        if d.active_run is not None:
            return {"ok": False, "error": "an autonomous run is in progress; rename after it has ended"}
        try:
            touched = rename_subtask(d.library, old.strip(), new.strip())
        except (ValueError, KeyError) as exc:
            return {"ok": False, "error": str(exc.args[0]) if exc.args else str(exc)}
        if d.teach is not None:  # the demonstration in progress offers the new name from now on
            d.teach.matcher, d.teach.library_policy = offers_for(d.library, d.fleet)
        d.feedback("success", None, f"renamed {old} to {new}", {"renamed": {"old": old, "new": new}, "tasks": touched})
        return {"ok": True, "renamed": {"old": old, "new": new}, "tasks": touched}
    if action == "pull":  # the page's pull button (session/fleet.py; the document fetched by fleet_serve)
        from executive.session.offers import pull_answer
        return pull_answer(d, req)
    return {"ok": False, "error": f"library query action {action!r} is unknown; valid: list, rename, pull"}


def fleet(d: Daemon, req: dict) -> dict:
    from executive.session.fleet import daemon_answer
    return daemon_answer(d, req["path"])


QUERIES: dict[str, Callable[[Daemon, dict], dict]] = {
    **{name: _checked(name, answer) for name, answer in
       (("view", view), ("vocabulary", vocabulary), ("choices", choices), ("library", library))},
    "fleet": fleet}
PAGE_QUERIES = ("view", "vocabulary", "choices", "library")
