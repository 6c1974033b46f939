"""Five failed logins in a row lock the account (the 6th attempt, right or wrong, is refused) until the cool-off;
passwords must pass Django's standard validators."""

from __future__ import annotations

import time
from datetime import timedelta

import pytest
from django.urls import reverse

from studyapp.login_throttle import LOCKED_OUT, LOCKED_OUT_STATUS
from studyapp.models import AuditEntry

pytestmark = pytest.mark.django_db
PASSWORD = "pw-for-tests-123"
ADMIN_LOGIN = "/admin/login/"


@pytest.fixture
def rita(make_user):
    user = make_user("rita", "researcher", password=PASSWORD)
    user.is_staff = True
    user.save()
    return user


def _login(client, url: str, password: str):
    return client.post(url, {"username": "rita", "password": password, "next": "/dashboard/"})


def _logged_in(client) -> bool:
    return "_auth_user_id" in client.session


@pytest.mark.parametrize("url", [reverse("login"), ADMIN_LOGIN])
def test_the_sixth_attempt_is_refused_until_the_cool_off(client, rita, settings, url):
    settings.AXES_COOLOFF_TIME = timedelta(seconds=2)
    for _ in range(4):
        assert _login(client, url, "wrong").status_code == 200  # the form again, with its error
    fifth = _login(client, url, "wrong")
    message = LOCKED_OUT.format(username="rita", minutes=1)
    assert fifth.status_code == LOCKED_OUT_STATUS
    sixth = _login(client, url, "wrong")
    assert sixth.status_code == LOCKED_OUT_STATUS and message in sixth.content.decode()
    right = _login(client, url, PASSWORD)
    assert right.status_code == LOCKED_OUT_STATUS and message in right.content.decode() and not _logged_in(client)
    assert AuditEntry.objects.filter(action="login_locked_out", target="rita").exists()
    time.sleep(2.2)  # the cool-off passes
    assert _login(client, url, PASSWORD).status_code == 302 and _logged_in(client)


def test_a_successful_login_resets_the_count(client, rita):
    url = reverse("login")
    for _ in range(4):
        _login(client, url, "wrong")
    assert _login(client, url, PASSWORD).status_code == 302
    client.logout()
    for _ in range(4):
        assert _login(client, url, "wrong").status_code == 200
    assert _login(client, url, PASSWORD).status_code == 302


@pytest.mark.parametrize(("password", "error"), [
    ("password", "This password is too common."),
    ("48151623420815", "This password is entirely numeric."),
    ("ritaresearcher", "The password is too similar to the username."),
    ("x7#q", "This password is too short."),
])
def test_new_passwords_pass_the_standard_validators(client, rita, password, error):
    client.force_login(rita)
    rita.is_superuser = True
    rita.save()
    response = client.post("/admin/auth/user/add/", {
        "username": "ritaresearcher", "password1": password, "password2": password, "usable_password": "true"})
    assert error in response.content.decode()
