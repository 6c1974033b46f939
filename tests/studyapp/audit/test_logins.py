"""Logins and failed logins, on the experimenter login page and on /admin/, are in the site-wide audit chain."""

from __future__ import annotations

import pytest
from django.urls import reverse

from studyapp.audit.logins import FAILED_ACTOR
from studyapp.audit.verify import audit_verify
from studyapp.models import AuditEntry

pytestmark = pytest.mark.django_db


@pytest.mark.parametrize("url", [reverse("login"), "/admin/login/"])
def test_login_and_failed_login_are_audited_without_ip(client, make_user, url):
    user = make_user("rita", "researcher", password="pw-for-tests-123")
    user.is_staff = True
    user.save()
    client.post(url, {"username": "rita", "password": "wrong"})
    client.post(url, {"username": "rita", "password": "pw-for-tests-123"})
    failed, ok = AuditEntry.objects.filter(chain="site").order_by("seq")
    assert (failed.action, failed.actor_label, failed.target, failed.actor) == ("login_failed", FAILED_ACTOR, "rita",
                                                                                None)
    assert (ok.action, ok.actor, ok.target) == ("login", user, "rita")
    assert "127.0.0.1" not in str(failed.details) + str(ok.details)
    assert all(check.ok for check in audit_verify())
