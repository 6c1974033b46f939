"""Online mode: one environment variable makes links absolute, cookies secure and check --deploy clean."""

from __future__ import annotations

import os
import secrets
import subprocess
import sys
from pathlib import Path

import pytest

from studyapp.infra.public import BAD_PUBLIC_URL, PublicUrlError, deployment_settings, public_site
from studyapp.infra.stack import Stack

ROOT = Path(__file__).resolve().parents[3]


def test_no_public_url_changes_nothing():
    assert public_site({}) is None
    assert public_site({"PERSONALAB_PUBLIC_URL": "  "}) is None


@pytest.mark.parametrize("url", ["http://study.example.org", "https://", "https://study.example.org/p/",
                                 "https://study.example.org?x=1", "study.example.org"])
def test_public_url_must_be_a_bare_https_origin(url):
    with pytest.raises(PublicUrlError) as err:
        public_site({"PERSONALAB_PUBLIC_URL": url})
    assert str(err.value) == BAD_PUBLIC_URL.format(url=url)


def test_public_site_derives_hosts_origins_and_absolute_links():
    site = public_site({"PERSONALAB_PUBLIC_URL": "https://study.example.org:8443/"})
    assert site is not None and site.url == "https://study.example.org:8443" and site.host == "study.example.org"
    assert site.absolute("/p/abc/") == "https://study.example.org:8443/p/abc/"
    conf = deployment_settings(site, {"ALLOWED_HOSTS": "10.0.0.5"})
    assert conf["ALLOWED_HOSTS"] == ["study.example.org", "10.0.0.5"]
    assert conf["CSRF_TRUSTED_ORIGINS"] == ["https://study.example.org:8443"]
    assert conf["SESSION_COOKIE_SECURE"] and conf["CSRF_COOKIE_SECURE"]
    assert conf["SECURE_PROXY_SSL_HEADER"] == ("HTTP_X_FORWARDED_PROTO", "https")


def test_daphne_trusts_the_proxy_headers_only_online(tmp_path):
    assert Stack(env={"PERSONALAB_VAR_DIR": str(tmp_path)}, log_dir=tmp_path)._proxy_args() == []
    online = Stack(env={"PERSONALAB_VAR_DIR": str(tmp_path), "PERSONALAB_PUBLIC_URL": "https://s.example.org"},
                   log_dir=tmp_path)
    assert online._proxy_args() == ["--proxy-headers"]


def _check_deploy(tmp_path: Path, **extra: str) -> subprocess.CompletedProcess[str]:
    env = {k: v for k, v in os.environ.items() if not k.startswith(("DJANGO_", "PERSONALAB_"))}
    env.update(PERSONALAB_VAR_DIR=str(tmp_path), DJANGO_SETTINGS_MODULE="studyapp.settings", **extra)
    return subprocess.run([sys.executable, "manage.py", "check", "--deploy", "--fail-level", "WARNING"],
                          cwd=ROOT, env=env, capture_output=True, text=True, timeout=120)


def test_check_deploy_reports_no_warnings_online(tmp_path):
    proc = _check_deploy(tmp_path, PERSONALAB_PUBLIC_URL="https://study.example.org",
                         DJANGO_SECRET_KEY=secrets.token_urlsafe(64))
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "System check identified no issues" in proc.stdout


def test_check_deploy_does_warn_on_the_laptop_default(tmp_path):
    """The online test above means something: the same check does warn without the public URL."""
    proc = _check_deploy(tmp_path)
    assert proc.returncode != 0 and "security.W" in proc.stdout + proc.stderr


def test_participant_links_come_from_the_public_url(client, django_user_model, settings):
    from django.urls import reverse

    from studyapp.design import services
    from studyapp.models import Study

    settings.PUBLIC_SITE = public_site({"PERSONALAB_PUBLIC_URL": "https://study.example.org"})
    researcher = django_user_model.objects.create_superuser("rina", password="pw-1234-long-enough")
    study = services.study_create(name="Online", slug="online", status=Study.Status.OPEN, seed=1,
                                  sessions_per_participant=1, participants_per_condition=2)
    participant = services.participant_enroll(study=study)
    client.force_login(researcher)
    page = client.post(reverse("dashboard:participant_link_reveal", args=[study.slug, participant.code]))
    assert f"https://study.example.org/p/{participant.token}/" in page.content.decode()
