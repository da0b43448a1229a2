"""A secure deployment, generated: users and passwords, TLS certificates, and the Zenoh configs of
the daemon and of every client (docs/security.md explains each piece).

What it binds together (PROTOCOL "Who may command"):
- usrpwd authentication: a session without a listed user and password is not opened at all;
- TLS: the daemon proves it holds the key of a certificate signed by this deployment's own CA, so a
  client never talks to a forged daemon (the CA is the only root its config trusts);
- access control in the daemon's session: an instructor may query only `l3d/*/*/<their name>`
  (their own command keys), everyone listed may watch `feedback`, `state`, `camera` and `alive`, and
  observers may do nothing else. The daemon itself refuses a body naming another instructor.
"""

from __future__ import annotations

import datetime
import ipaddress
import json
import os
import secrets
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

from executive.link.keys import DEFAULT_ROBOT, Keys, check_instructor, check_robot

#: what anybody with an account may watch: the daemon's publications and presence
WATCH_KEYS = ("feedback", "state", "camera", "alive")
#: read-only queries the teaching page asks (view, vocabulary, choices, library listing)
PAGE_QUERIES = ("view", "vocabulary", "choices", "library", "library/**", "status")  # last two: the fleet (read-only)
CERT_DAYS = 825


@dataclass
class Deployment:
    """What `init` wrote; paths are absolute so the configs work from any working directory."""

    directory: Path
    robot: str
    endpoint: str
    users: dict[str, str] = field(default_factory=dict)  # user -> password
    instructors: list[str] = field(default_factory=list)
    observers: list[str] = field(default_factory=list)

    @property
    def daemon_config(self) -> Path:
        return self.directory / "daemon.json5"

    def client_config(self, user: str) -> Path:
        return self.directory / "clients" / f"{user}.json5"


class SecureInitError(ValueError):
    """A secure deployment that cannot be generated as asked (the message says why)."""


def _write(path: Path, data: str | bytes, secret: bool = False) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    flags = os.O_WRONLY | os.O_CREAT | os.O_TRUNC
    fd = os.open(path, flags, 0o600 if secret else 0o644)
    with os.fdopen(fd, "wb") as f:
        f.write(data.encode() if isinstance(data, str) else data)
    os.chmod(path, 0o600 if secret else 0o644)


def _certificates(directory: Path, hosts: Sequence[str], robot: str) -> None:
    """A deployment CA and the daemon's certificate (ECDSA P-256), made with `cryptography`."""
    from cryptography import x509
    from cryptography.hazmat.primitives import hashes, serialization
    from cryptography.hazmat.primitives.asymmetric import ec
    from cryptography.x509.oid import ExtendedKeyUsageOID, NameOID

    now = datetime.datetime.now(datetime.timezone.utc) - datetime.timedelta(minutes=5)
    ca_key = ec.generate_private_key(ec.SECP256R1())
    ca_name = x509.Name([x509.NameAttribute(NameOID.COMMON_NAME, f"executive {robot} deployment CA")])
    ca = (x509.CertificateBuilder().subject_name(ca_name).issuer_name(ca_name).public_key(ca_key.public_key())
          .serial_number(x509.random_serial_number()).not_valid_before(now)
          .not_valid_after(now + datetime.timedelta(days=CERT_DAYS))
          .add_extension(x509.BasicConstraints(ca=True, path_length=0), critical=True)
          .add_extension(x509.KeyUsage(digital_signature=True, key_cert_sign=True, crl_sign=True,
                                       content_commitment=False, key_encipherment=False, data_encipherment=False,
                                       key_agreement=False, encipher_only=False, decipher_only=False), critical=True)
          .add_extension(x509.SubjectKeyIdentifier.from_public_key(ca_key.public_key()), critical=False)
          .sign(ca_key, hashes.SHA256()))
    key = ec.generate_private_key(ec.SECP256R1())
    names: list[x509.GeneralName] = []
    for host in hosts:
        try:
            names.append(x509.IPAddress(ipaddress.ip_address(host)))
        except ValueError:
            names.append(x509.DNSName(host))
    cert = (x509.CertificateBuilder()
            .subject_name(x509.Name([x509.NameAttribute(NameOID.COMMON_NAME, f"executive daemon {robot}")]))
            .issuer_name(ca_name).public_key(key.public_key()).serial_number(x509.random_serial_number())
            .not_valid_before(now).not_valid_after(now + datetime.timedelta(days=CERT_DAYS))
            .add_extension(x509.SubjectAlternativeName(names), critical=False)
            .add_extension(x509.BasicConstraints(ca=False, path_length=None), critical=True)
            .add_extension(x509.ExtendedKeyUsage([ExtendedKeyUsageOID.SERVER_AUTH, ExtendedKeyUsageOID.CLIENT_AUTH]),
                           critical=False)
            .add_extension(x509.AuthorityKeyIdentifier.from_issuer_public_key(ca_key.public_key()), critical=False)
            .sign(ca_key, hashes.SHA256()))
    pkcs8 = serialization.PrivateFormat.PKCS8
    none = serialization.NoEncryption()
    _write(directory / "tls" / "ca.pem", ca.public_bytes(serialization.Encoding.PEM))
    _write(directory / "tls" / "ca.key", ca_key.private_bytes(serialization.Encoding.PEM, pkcs8, none), secret=True)
    _write(directory / "tls" / "daemon.pem", cert.public_bytes(serialization.Encoding.PEM))
    _write(directory / "tls" / "daemon.key", key.private_bytes(serialization.Encoding.PEM, pkcs8, none), secret=True)


def _common(shared_memory: bool = False) -> dict:
    return {"mode": "peer", "scouting": {"multicast": {"enabled": False}, "delay": 0},
            "transport": {"shared_memory": {"enabled": shared_memory}}}


def access_control(robot: str, instructors: Sequence[str], observers: Sequence[str]) -> dict:
    """The daemon's policy: default deny; each instructor their own command keys; all listed users watch."""
    prefix = Keys(robot).prefix
    watch = [f"{prefix}/{k}" for k in WATCH_KEYS]
    page = [f"{prefix}/{k}" for k in PAGE_QUERIES]
    rules = [
        {"id": "declarations", "permission": "allow", "flows": ["egress"], "messages": ["declare_queryable"],
         "key_exprs": [f"{prefix}/**"]},
        {"id": "watch", "permission": "allow", "flows": ["ingress", "egress"],
         "messages": ["declare_subscriber", "put", "declare_liveliness_subscriber", "liveliness_query",
                      "liveliness_token"],
         "key_exprs": watch},
        {"id": "page", "permission": "allow", "flows": ["ingress", "egress"], "messages": ["query", "reply"],
         "key_exprs": page},
    ]
    subjects = [{"id": f"user-{u}", "usernames": [u]} for u in [*instructors, *observers]]
    policies = [{"id": "everyone-watches", "rules": ["declarations", "watch", "page"], "subjects": [s["id"] for s in subjects]}]
    for who in instructors:
        rules.append({"id": f"command-{who}", "permission": "allow", "flows": ["ingress", "egress"],
                      "messages": ["query", "reply"], "key_exprs": [f"{prefix}/*/{who}"]})
        policies.append({"id": f"commands-of-{who}", "rules": [f"command-{who}"], "subjects": [f"user-{who}"]})
    return {"enabled": True, "default_permission": "deny", "rules": rules, "subjects": subjects,
            "policies": policies}


def init(directory: str | os.PathLike, *, instructors: Sequence[str], observers: Sequence[str] = (),
         robot: str = DEFAULT_ROBOT, endpoint: str = "tls/127.0.0.1:7447", hosts: Sequence[str] = (),
         force: bool = False) -> Deployment:
    """Write the deployment into `directory` (refused if it already holds one, unless `force`)."""
    check_robot(robot)
    directory = Path(directory).expanduser().resolve()
    if not instructors:
        raise SecureInitError("give at least one --instructor (who may command the robot)")
    names = [*instructors, *observers]
    for name in names:
        try:
            check_instructor(name)
        except ValueError as exc:
            raise SecureInitError(str(exc)) from None
        if ":" in name:
            raise SecureInitError(f"user name {name!r} contains ':', which the users file uses as separator")
    dupes = sorted({n for n in names if names.count(n) > 1})
    if dupes:
        raise SecureInitError(f"user names must be unique; given twice: {', '.join(dupes)}")
    if not endpoint.startswith("tls/"):
        raise SecureInitError(f"endpoint {endpoint!r} is not TLS; use tls/HOST:PORT (e.g. tls/127.0.0.1:7447)")
    host = endpoint[4:].rsplit(":", 1)[0].strip("[]")
    if (directory / "daemon.json5").exists() and not force:
        raise SecureInitError(f"{directory} already holds a deployment (daemon.json5); pass --force to replace"
                              " it (every password and certificate changes)")
    hosts = list(dict.fromkeys([host, *hosts, "localhost"]))
    dep = Deployment(directory, robot, endpoint, instructors=list(instructors), observers=list(observers))
    daemon_user = f"daemon-{robot}"
    dep.users = {u: secrets.token_urlsafe(24) for u in [daemon_user, *names]}
    _certificates(directory, hosts, robot)
    _write(directory / "users.txt", "".join(f"{u}:{p}\n" for u, p in dep.users.items()), secret=True)
    tls = directory / "tls"
    daemon = _common()
    daemon["listen"] = {"endpoints": [endpoint]}
    daemon["connect"] = {"endpoints": []}
    daemon["transport"]["auth"] = {"usrpwd": {"user": daemon_user, "password": dep.users[daemon_user],
                                              "dictionary_file": str(directory / "users.txt")}}
    daemon["transport"]["link"] = {"tls": {"listen_private_key": str(tls / "daemon.key"),
                                           "listen_certificate": str(tls / "daemon.pem"),
                                           "root_ca_certificate": str(tls / "ca.pem")}}
    daemon["access_control"] = access_control(robot, instructors, observers)
    _write(dep.daemon_config, json.dumps(daemon, indent=2) + "\n", secret=True)
    for user in names:
        client = _common()
        client["listen"] = {"endpoints": []}
        client["connect"] = {"endpoints": [endpoint],
                             "retry": {"period_init_ms": 50, "period_max_ms": 500, "period_increase_factor": 2}}
        client["transport"]["auth"] = {"usrpwd": {"user": user, "password": dep.users[user]}}
        client["transport"]["link"] = {"tls": {"root_ca_certificate": str(tls / "ca.pem"),
                                               "verify_name_on_connect": True}}
        _write(dep.client_config(user), json.dumps(client, indent=2) + "\n", secret=True)
    return dep
