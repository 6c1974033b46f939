"""Scale-out Redis behind a password or an ACL user, and over TLS (``rediss://``): every PersonaLab client and a
real worker get in; a wrong password or an unverifiable certificate is refused, not ignored. Against
redis-servers of the test's own (the bundled binary; Debian's, built with TLS, for rediss)."""

from __future__ import annotations

import json
import os
import shutil
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

from studyapp.infra.config import redis_endpoint
from studyapp.infra.stack import Stack, redis_server_binary

ROOT = Path(__file__).resolve().parents[3]
PROBE = Path(__file__).with_name("redis_probe.py")
PASSWORD = "s3cret-redis-pw"
ACL_USER, ACL_PASSWORD = "personalab", "acl-user-pw"


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _wait_listening(port: int, timeout: float = 10.0) -> None:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        try:
            socket.create_connection(("127.0.0.1", port), timeout=0.2).close()
            return
        except OSError:
            time.sleep(0.05)


@pytest.fixture(scope="module")
def protected_redis(tmp_path_factory):
    """redis-server (the bundled binary) on a free port: ``requirepass`` for the default user, plus an ACL user."""
    port, data = _free_port(), tmp_path_factory.mktemp("redis-auth")
    proc = subprocess.Popen([str(redis_server_binary()), "--port", str(port), "--bind", "127.0.0.1",
                             "--dir", str(data), "--save", "", "--appendonly", "no", "--requirepass", PASSWORD,
                             "--user", ACL_USER, "on", f">{ACL_PASSWORD}", "~*", "&*", "+@all"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT)
    _wait_listening(port)
    yield port
    proc.terminate()
    proc.wait(timeout=10)


def _probe(url: str, tmp_path: Path) -> dict[str, str]:
    env = dict(os.environ, PERSONALAB_VAR_DIR=str(tmp_path / "var"), PYTHONPATH=str(ROOT), REDIS_URL=url)
    done = subprocess.run([sys.executable, str(PROBE)], cwd=ROOT, env=env, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr[-3000:]
    return json.loads(done.stdout.strip().splitlines()[-1])


@pytest.mark.parametrize("credentials", [f":{PASSWORD}", f"{ACL_USER}:{ACL_PASSWORD}"])
def test_every_client_authenticates(protected_redis, tmp_path, credentials):
    out = _probe(f"redis://{credentials}@127.0.0.1:{protected_redis}/0", tmp_path)
    assert out == {"client": "True", "channels": "probe", "broker": "connected", "backend": "True"}


def test_a_wrong_password_is_refused(protected_redis, tmp_path):
    out = _probe(f"redis://{ACL_USER}:wrong@127.0.0.1:{protected_redis}/0", tmp_path)
    assert all(v.startswith("error:") for v in out.values()), out
    assert "invalid username-password pair" in out["client"].lower() or "wrongpass" in out["client"].lower()


def test_a_worker_runs_tasks_through_the_acl_user(protected_redis, tmp_path):
    """A real Celery worker (as ``make worker`` starts it) answers a ping over the protected broker."""
    url = f"redis://{ACL_USER}:{ACL_PASSWORD}@127.0.0.1:{protected_redis}/1"
    env = {**os.environ, "PERSONALAB_VAR_DIR": str(tmp_path / "var"), "REDIS_URL": url}
    subprocess.run([sys.executable, str(ROOT / "manage.py"), "migrate", "-v0"], cwd=ROOT, env=env, check=True,
                   timeout=300)
    stack = Stack(env=env)
    try:
        assert stack.start_redis() is None  # REDIS_URL set: no embedded server
        stack.start_worker(concurrency=1)
        from celery import Celery

        client = Celery(broker=url, backend=url)
        replies = client.control.ping(timeout=5)
        assert replies and all(r[next(iter(r))] == {"ok": "pong"} for r in replies)
    finally:
        stack.stop()
    log = (stack.log_dir / "worker.log").read_text()
    assert ACL_PASSWORD not in log  # the banner masks the broker password


def test_tls_urls_verify_the_certificate_by_default():
    endpoint = redis_endpoint({"REDIS_URL": f"rediss://{ACL_USER}:{ACL_PASSWORD}@redis.lab:6380/0"})
    assert endpoint.celery_url.endswith("/0?ssl_cert_reqs=required")
    assert endpoint.channels_host == f"rediss://{ACL_USER}:{ACL_PASSWORD}@redis.lab:6380/0"
    chosen = redis_endpoint({"REDIS_URL": "rediss://redis.lab:6380/0?ssl_cert_reqs=none"})
    assert chosen.celery_url == "rediss://redis.lab:6380/0?ssl_cert_reqs=none"


def _certificates(directory: Path) -> Path:
    """A throw-away CA and a server certificate for 127.0.0.1 signed by it; returns the CA file."""
    def openssl(*args: str) -> None:
        subprocess.run(["openssl", *args], cwd=directory, check=True, capture_output=True, timeout=60)

    openssl("req", "-x509", "-newkey", "rsa:2048", "-nodes", "-keyout", "ca.key", "-out", "ca.crt", "-days", "2",
            "-subj", "/CN=personalab-test-ca")
    openssl("req", "-newkey", "rsa:2048", "-nodes", "-keyout", "server.key", "-out", "server.csr", "-subj",
            "/CN=127.0.0.1")
    (directory / "san.cnf").write_text("subjectAltName=IP:127.0.0.1\n")
    openssl("x509", "-req", "-in", "server.csr", "-CA", "ca.crt", "-CAkey", "ca.key", "-CAcreateserial", "-out",
            "server.crt", "-days", "2", "-extfile", "san.cnf")
    return directory / "ca.crt"


@pytest.fixture(scope="module")
def tls_redis(tmp_path_factory):
    """Debian's redis-server with TLS only (no plain port) and a password; yields (port, CA file)."""
    binary = shutil.which("redis-server")
    if binary is None or shutil.which("openssl") is None:
        pytest.fail("the rediss:// test needs Debian's redis-server and openssl (make installs them as root)")
    directory = tmp_path_factory.mktemp("redis-tls")
    ca = _certificates(directory)
    port = _free_port()
    proc = subprocess.Popen([binary, "--port", "0", "--tls-port", str(port), "--bind", "127.0.0.1",
                             "--tls-cert-file", "server.crt", "--tls-key-file", "server.key",
                             "--tls-ca-cert-file", "ca.crt", "--tls-auth-clients", "no", "--requirepass", PASSWORD,
                             "--save", "", "--appendonly", "no", "--dir", str(directory)],
                            cwd=directory, stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT)
    _wait_listening(port)
    yield port, ca
    proc.terminate()
    proc.wait(timeout=10)


def test_every_client_speaks_tls_and_verifies_the_server(tls_redis, tmp_path):
    port, ca = tls_redis
    out = _probe(f"rediss://:{PASSWORD}@127.0.0.1:{port}/0?ssl_ca_certs={ca}", tmp_path)
    assert out == {"client": "True", "channels": "probe", "broker": "connected", "backend": "True"}
    unverified = _probe(f"rediss://:{PASSWORD}@127.0.0.1:{port}/0", tmp_path)  # the system CAs do not know it
    assert all("CERTIFICATE_VERIFY_FAILED" in v for v in unverified.values()), unverified
