"""The daemon's data queries refuse a field they do not read, naming it and the valid ones, as commands do:
`{"Look": "left"}` on `view`, `{"task": "hanoi"}` on `library` or `{"verb": "put", "word": [...]}` on
`choices` used to be answered as if the field were absent (found probing them with raw Zenoh queries)."""

from __future__ import annotations

import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from daemon_helpers import DaemonProcess
from executive.session.daemon_queries import FIELDS

pytestmark = [pytest.mark.daemon]

VALID = {"vocabulary": {}, "choices": {"verb": "put", "words": ["blue disk"]}, "view": {"look": "ahead"},
         "library": {"action": "list"}}


@pytest.fixture(scope="module")
def client(tmp_path_factory):
    d = DaemonProcess(tmp_path_factory.mktemp("queries") / "lib")
    c = d.client(60)
    yield c
    d.close()


@pytest.mark.parametrize("name", list(VALID))
def test_the_documented_requests_are_answered(client, name):
    answer = client.ask(name, VALID[name], timeout=20)
    assert answer["ok"] is True, answer


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(name=st.sampled_from(list(VALID)),
       field=st.one_of(st.sampled_from(["Look", "task", "word", "verbs", "instructor", "x", "Action"]),
                       st.text(min_size=1, max_size=12)),
       value=st.one_of(st.none(), st.integers(), st.text(max_size=5)))
def test_a_field_a_query_does_not_read_is_refused_naming_it(client, name, field, value):
    if field in FIELDS[name][0]:
        return
    answer = client.ask(name, {**VALID[name], field: value}, timeout=20)
    assert answer["ok"] is False, answer
    assert f"{name} query: unknown field {field!r}" in answer["error"], answer
    assert "valid fields: " in answer["error"] and "e.g. {" in answer["error"], answer
