"""Shared by the kitchen tests (a uniquely named module: `conftest` names clash across test folders)."""

from executive.session.teaching import TeachingSession


def run_script(world, instructions, task):
    """Replay a script through the teaching session (what `executive demonstrate` does)."""
    session = TeachingSession(world, None, task=task, instructor="t", scenario=task)
    session.start()
    results = [session.command(text) for text in instructions]
    return session, results
