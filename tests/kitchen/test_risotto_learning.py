"""Issue 6 acceptance 2: risotto learned from twelve instructors, executed with a recipe-aware corrector.

Real simulator, real library file: the demonstrations are recorded by TeachingSession (as
`executive demonstrate` does, two worker processes in parallel to keep the file fast), learned
as `learn_task` learns the shared policy, executed by ExecutionSession with help requests and
wrong steps answered by the corrector, and the corrected policy stored and reloaded as the
daemon's `saver` stores it.
"""

import multiprocessing

import pytest

from executive.decision import learn_policy
from executive.hw.world import World
from executive.memory import Library
from executive.session.execution import ExecutionSession
from executive.session.learning import demonstrations, load_policy, saver
from studies import risotto_instructors as RI
from studies.risotto_corrector import RecipeCorrector, corrected_run

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def library_dir(tmp_path_factory):
    path = str(tmp_path_factory.mktemp("risotto-library"))
    Library(path).close()  # create the schema once, before the workers write
    names = list(RI.STYLES)
    halves = [names[0::2], names[1::2]]
    with multiprocessing.get_context("spawn").Pool(2) as pool:
        summaries = [s for part in pool.starmap(RI.record, [(path, h) for h in halves]) for s in part]
    assert len(summaries) == 12 and all(s["goal_reached"] and s["bad"] == 0 for s in summaries), summaries
    return path


@pytest.fixture(scope="module")
def demos(library_dir):
    with Library(library_dir) as lib:
        return demonstrations(lib, "risotto")


@pytest.fixture(scope="module")
def shared(demos):
    return learn_policy(demos, task="risotto")


def run(scenario, policy, library, instructor=None):
    world = World(scenario)
    try:
        on_update = saver(library, "risotto", policy, instructor=instructor) if library is not None else None
        session = ExecutionSession(world, policy, library, task="risotto", scenario="risotto", wait_for_help=True,
                                   max_steps=400, on_diagram_update=on_update)
        session.start()
        return corrected_run(session)
    finally:
        world.close()


def test_twelve_instructors_teach_different_orders(demos):
    assert len(demos) == 12 and len({d["instructor"] for d in demos}) == 12
    firsts = {tuple(text for _s, text in d["steps"][:12]) for d in demos}
    assert len(firsts) >= 4  # Figure 6.11: the first twelve instructions diverge
    paths = [tuple(text for _s, text in d["steps"]) for d in demos]
    assert max(paths.count(p) for p in paths) >= 4  # and one path is the popular one


def test_subtasks_found_are_those_of_figure_6_12(shared):
    sig = {s.signature for s in shared.subtasks.values()}
    assert {"fetch(A, B)", "fetch_put(A, B)", "fetch_pour(A, B, C)", "fetch_chop(A, B, C)"} <= sig, sig
    subs = shared.subtasks
    assert subs["fetch"].flat == ("move to A", "pick up A", "move to B")
    assert subs["fetch_put"].template == ("fetch(A, B)", "put A on B")
    assert subs["fetch_pour"].template == ("fetch(A, B)", "pour A into B C")  # the amount is a parameter
    assert subs["fetch_chop"].template == ("fetch(A, B)", "chop C")
    options = set(shared.diagrams["risotto"].options)
    assert {"fetch_pour(olive oil, sauce pan, 2 tbsp)", "fetch_pour(sauce pan, bowl, all)",
            "fetch_put(mushrooms, cutting board)", "fetch_chop(knife, cutting board, mushrooms)"} <= options


def test_the_corrector_knows_the_recipe(demos):
    corrector = RecipeCorrector()
    for d in demos:
        disagreed = [i for i, (s, text) in enumerate(d["steps"]) if not corrector.accepts(s, text)]
        if d["instructor"] == "p11":  # measures the garnish into the bowl first: not the corrector's way
            assert disagreed and max(disagreed) < 20
        else:
            assert disagreed == [], (d["instructor"], disagreed)


def test_autonomous_run_reaches_the_goal_then_again_after_storing(risotto, shared, library_dir):
    with Library(library_dir) as lib:
        lib.save_diagram("risotto", shared.to_json(), meta={"format": "hierarchical"})
        first = run(risotto, shared, lib)
        assert first["outcome"] == "success" and first["goal_reached"], first
        assert len(first["corrections"]) <= 10, first["corrections"]
        stored = load_policy(lib, "risotto")
    second = run(risotto, stored, None)
    assert second["outcome"] == "success" and second["goal_reached"] and second["corrections"] == [], second


def test_corrections_teach_a_policy_that_then_runs_without_any(risotto, demos, library_dir):
    """p11's tailored policy starts the way p11 did (garnish first), which the corrector rejects:
    the correction replaces the call at the task level, is stored, and the next run needs none."""
    own = learn_policy(demos, task="risotto", instructor="p11")
    with Library(library_dir) as lib:
        lib.save_diagram("risotto", own.to_json(), instructor="p11", meta={"format": "hierarchical"})
        first = run(risotto, own, lib, instructor="p11")
        assert first["outcome"] == "success" and first["goal_reached"], first
        assert 1 <= len(first["corrections"]) <= 10, first["corrections"]
        assert first["corrections"][0]["wrong"] == "move to chives"
        stored = load_policy(lib, "risotto", instructor="p11")
    assert "move to sauce pan" in stored.diagrams["risotto"].options
    second = run(risotto, stored, None)
    assert second["outcome"] == "success" and second["goal_reached"] and second["corrections"] == [], second
