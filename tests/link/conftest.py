"""Fixtures for the link tests: the toy daemon as a real process on a free loopback port, clients."""

from __future__ import annotations

import pytest
from link_daemon import Daemon


@pytest.fixture(scope="module")
def daemon():
    d = Daemon()
    yield d
    d.stop()


@pytest.fixture
def fresh_daemon():
    d = Daemon()
    yield d
    d.stop()


@pytest.fixture
def client(daemon):
    c = daemon.client()
    assert c.wait_for_daemon(20), "the toy daemon never declared its liveliness token"
    yield c
    c.close()
