"""Endpoints and names a newcomer mistypes on the client and daemon command lines: each is refused at once
(exit 2) naming the option, what was wrong and the valid form. Found with `executive teach … --connect
127.0.0.1:7611` (Zenoh's refusal quoted a Rust source path), `--connect tcp/127.0.0.1` (accepted, then
10 s of waiting for a daemon it could never reach) and `teach … --robot 'a b'` (blamed on --instructor)."""

import pytest
from hypothesis import given, settings, strategies as st

from cli_helpers import executive
from executive.link.config import ConfigError, check_endpoint, make_config

#: every command line that takes --connect / --listen, with the arguments it needs to get that far
LINES = {
    "teach": ["teach", "move to blue disk", "--connect", "EP"],
    "correct": ["correct", "move to blue disk", "--connect", "EP"],
    "interrupt": ["interrupt", "pause", "--connect", "EP"],
    "watch": ["watch", "--connect", "EP"],
    "execute": ["execute", "--connect", "EP", "--task", "hanoi"],
    "robots": ["robots", "--connect", "EP"],
    "gui": ["gui", "--connect", "EP"],
    "library search": ["library", "search", "fetch", "--fleet", "--connect", "EP"],
    "run": ["run", "hanoi", "--listen", "EP"],
    "router": ["router", "--listen", "EP"],
}

#: (endpoint, words the refusal must contain)
MISTAKES = [
    ("127.0.0.1:7611", ["has no protocol", "did you mean", "tcp/127.0.0.1:7611"]),
    ("localhost:7447", ["has no protocol", "tcp/localhost:7447"]),
    ("tcp/127.0.0.1", ["tcp/HOST:PORT"]),
    ("tcp/127.0.0.1:70000", ["port 70000", "..65535"]),
    ("tcp/127.0.0.1:7447 ", ["white space"]),
    ("", ["needs an endpoint"]),
]


@pytest.mark.parametrize("name", list(LINES))
def test_a_mistyped_endpoint_is_refused_naming_it_and_the_valid_form(name, tmp_path):
    # each command line meets two of the mistakes, so every mistake is met by several command lines
    index = list(LINES).index(name)
    for endpoint, words in (MISTAKES[index % len(MISTAKES)], MISTAKES[(index + 3) % len(MISTAKES)]):
        option = "--listen" if "--listen" in LINES[name] else "--connect"
        args = [endpoint if a == "EP" else a for a in LINES[name]]
        proc = executive(*args, library=tmp_path / "lib", timeout=60)
        assert proc.returncode == 2, (args, proc.returncode, proc.stderr)
        assert f"{option} " in proc.stderr and f"e.g. {option} tcp/127.0.0.1:7447" in proc.stderr, proc.stderr
        for word in words:
            assert word in proc.stderr, (args, word, proc.stderr)
        assert ".rs:" not in proc.stderr and "no daemon" not in proc.stderr, proc.stderr


@pytest.mark.parametrize("args, option", [
    (["teach", "move to blue disk", "--robot", "a b"], "--robot"),
    (["teach", "move to blue disk", "--robot", "pr*", "--instructor", "x/y"], "--robot"),
    (["teach", "move to blue disk", "--instructor", "x/y"], "--instructor"),
    (["interrupt", "pause", "--robot", "l3d/pr2"], "--robot"),
    (["correct", "move to red disk", "--instructor", " p01"], "--instructor"),
])
def test_a_bad_name_is_blamed_on_its_own_option(args, option):
    proc = executive(*args, "--connect", "tcp/127.0.0.1:1", timeout=60)
    assert proc.returncode == 2, proc.stderr
    assert f"executive {args[0]}: {option}: " in proc.stderr, proc.stderr


hosts = st.one_of(st.sampled_from(["127.0.0.1", "localhost", "10.0.0.7", "[::1]", "robot-host"]),
                  st.from_regex(r"[a-z][a-z0-9-]{0,12}", fullmatch=True))


@settings(max_examples=60, deadline=None)
@given(host=hosts, port=st.integers(1, 65535), option=st.sampled_from(["--connect", "--listen"]))
def test_host_port_without_a_protocol_suggests_tcp(host, port, option):
    with pytest.raises(ConfigError) as caught:
        check_endpoint(f"{host}:{port}", option)
    assert f"did you mean {option} tcp/{host}:{port}?" in str(caught.value)
    assert check_endpoint(f"tcp/{host}:{port}", option) == f"tcp/{host}:{port}"  # the suggestion is valid


@settings(max_examples=40, deadline=None)
@given(protocol=st.sampled_from(["tcp", "udp", "tls", "quic", "ws"]), host=hosts,
       port=st.one_of(st.none(), st.integers(65536, 10**6)))
def test_an_ip_endpoint_needs_a_port_in_range(protocol, host, port):
    endpoint = f"{protocol}/{host}" + ("" if port is None else f":{port}")
    with pytest.raises(ConfigError) as caught:
        make_config("client", connect=endpoint)
    assert repr(endpoint) in str(caught.value) and "--connect" in str(caught.value)


def test_valid_endpoints_still_configure():
    for ep in ["tcp/127.0.0.1:7447", "tcp/[::1]:7447", "tls/robot.local:7447", "tcp/0.0.0.0:7447?iface=lo"]:
        make_config("client", connect=ep)
    make_config("daemon", listen="tcp/127.0.0.1:0")
