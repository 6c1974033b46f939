"""The documented nginx configuration (docs/deploy/) run for real in front of a test stack.

The site file is the README's one, with only its host name, ports, certificate and include path
substituted (each substitution must match, so the test breaks when the documentation drifts) and
an access log into the test's directory (the documented one logs nothing: participant links carry
their token). nginx runs in the foreground in a private prefix: its own pid, logs and temp paths.
"""

from __future__ import annotations

import os
import shutil
import socket
import subprocess
import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SITE = ROOT / "docs" / "deploy" / "nginx.conf"
PROXY = ROOT / "docs" / "deploy" / "personalab_proxy.conf"
NGINX = shutil.which("nginx") or "/usr/sbin/nginx"
TEMPS = ("client_body", "proxy", "fastcgi", "uwsgi", "scgi")

MAIN = """# the test's nginx.conf: a private prefix around the documented site file
{user}pid {prefix}/nginx.pid;
error_log {prefix}/logs/error.log info;
events {{ worker_connections 256; }}
http {{
    log_format proxied '$request_method $uri $status upgrade=$http_upgrade';
{temps}
    include {prefix}/personalab.conf;
}}
"""


@dataclass(frozen=True)
class Proxy:
    """A running nginx: where participants reach it and what it logged."""

    prefix: Path
    https_port: int
    http_port: int

    @property
    def base_url(self) -> str:
        return f"https://127.0.0.1:{self.https_port}"

    def access_log(self) -> list[str]:
        path = self.prefix / "logs" / "access.log"
        return path.read_text().splitlines() if path.exists() else []

    def error_log(self) -> str:
        path = self.prefix / "logs" / "error.log"
        return path.read_text()[-3000:] if path.exists() else ""


def self_signed(prefix: Path) -> tuple[Path, Path]:
    """A throwaway certificate for 127.0.0.1 (openssl), valid for two days."""
    cert, key = prefix / "cert.pem", prefix / "key.pem"
    subprocess.run(["openssl", "req", "-x509", "-newkey", "rsa:2048", "-nodes", "-days", "2",
                    "-subj", "/CN=127.0.0.1", "-addext", "subjectAltName=IP:127.0.0.1",
                    "-keyout", str(key), "-out", str(cert)], check=True, capture_output=True)
    return cert, key


def _substitute(text: str, replacements: list[tuple[str, str]]) -> str:
    for old, new in replacements:
        assert old in text, f"docs/deploy/nginx.conf no longer contains {old!r}: update the test's template"
        text = text.replace(old, new)
    return text


def site_config(prefix: Path, *, https_port: int, http_port: int, upstream_port: int) -> str:
    """docs/deploy/nginx.conf for this machine's loopback, this stack and this prefix."""
    cert, key = self_signed(prefix)
    shutil.copy(PROXY, prefix / "personalab_proxy.conf")
    return _substitute(SITE.read_text(), [
        ("listen 443 ssl", f"listen 127.0.0.1:{https_port} ssl"),
        ("listen 80;", f"listen 127.0.0.1:{http_port};"),
        ("server_name study.example.org;", "server_name 127.0.0.1;"),
        ("/etc/ssl/certs/study.example.org.pem", str(cert)),
        ("/etc/ssl/private/study.example.org.key", str(key)),
        ("http://127.0.0.1:8000", f"http://127.0.0.1:{upstream_port}"),
        ("/etc/nginx/personalab_proxy.conf", str(prefix / "personalab_proxy.conf")),
        ("access_log off;", f"access_log {prefix}/logs/access.log proxied;"),
    ])


def write_config(prefix: Path, *, https_port: int, http_port: int, upstream_port: int) -> Path:
    """The whole configuration in ``prefix``: nginx.conf including the documented site file."""
    (prefix / "logs").mkdir(parents=True, exist_ok=True)
    temps = "\n".join(f"    {t}_temp_path {prefix}/temp/{t};" for t in TEMPS)
    for t in TEMPS:
        (prefix / "temp" / t).mkdir(parents=True, exist_ok=True)
    (prefix / "personalab.conf").write_text(
        site_config(prefix, https_port=https_port, http_port=http_port, upstream_port=upstream_port))
    # as root the workers would drop to nobody, who cannot enter pytest's private tmp directory
    user = "user root;\n" if os.geteuid() == 0 else ""
    main = prefix / "nginx.conf"
    main.write_text(MAIN.format(user=user, prefix=prefix, temps=temps))
    return main


def _listening(port: int) -> bool:
    with socket.socket() as s:
        return s.connect_ex(("127.0.0.1", port)) == 0


@contextmanager
def nginx(prefix: Path, *, https_port: int, http_port: int, upstream_port: int) -> Iterator[Proxy]:
    """nginx in the foreground (``daemon off``) with the test's configuration; stopped afterwards."""
    if not Path(NGINX).exists():
        pytest.fail("Debian's nginx is required for the HTTPS test (make test installs it as root)")
    conf = write_config(prefix, https_port=https_port, http_port=http_port, upstream_port=upstream_port)
    check = subprocess.run([NGINX, "-t", "-p", str(prefix), "-c", str(conf)], capture_output=True, text=True)
    assert check.returncode == 0, f"nginx rejects the documented configuration:\n{check.stderr}"
    with open(prefix / "logs" / "stderr.log", "wb") as stderr:
        proc = subprocess.Popen([NGINX, "-p", str(prefix), "-c", str(conf), "-g", "daemon off;"],
                                stdout=subprocess.DEVNULL, stderr=stderr)
    proxy = Proxy(prefix=prefix, https_port=https_port, http_port=http_port)
    try:
        deadline = time.monotonic() + 20
        while not _listening(https_port) and proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.1)
        assert _listening(https_port), f"nginx did not start:\n{proxy.error_log()}"
        yield proxy
    finally:
        proc.terminate()
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
