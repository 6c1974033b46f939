"""Repeated failed logins lock the account for a while (django-axes), on /accounts/login/ and /admin/ alike.

Axes counts failures per user name and per client address; after ``AXES_FAILURE_LIMIT`` in a row every further attempt —
even with the right password — is refused until the cool-off has passed or a researcher unlocks
the account in the admin.
"""

from __future__ import annotations

from typing import Any

from axes.backends import AxesStandaloneBackend
from axes.helpers import get_cool_off
from django.http import HttpRequest, HttpResponse
from django.shortcuts import render

LOCKED_OUT = ("Too many failed logins (as “{username}” or from this computer): logging in is blocked for {minutes} "
              "minutes, even with the right password. Wait, or ask a researcher to unlock it in the admin "
              "(Axes → Access attempts).")
LOCKED_OUT_STATUS = 429


class WebLoginThrottle(AxesStandaloneBackend):
    """Axes' check for logins that arrive with a request (the login page, the admin).

    ``authenticate()`` without a request (the shell, a test client's ``login``) is not a web login
    and is left to the next backend, instead of failing as axes' own backend does.
    """

    def authenticate(self, request: HttpRequest | None, username: str | None = None, password: str | None = None,
                     **kwargs: Any) -> None:
        """Refuse a locked-out user; never authenticates by itself."""
        if request is None:
            return None
        return super().authenticate(request, username, password, **kwargs)


def locked_out(request: HttpRequest, original_response: HttpResponse | None = None,
               credentials: dict[str, Any] | None = None) -> HttpResponse:
    """The page a locked-out login attempt gets (``AXES_LOCKOUT_CALLABLE``)."""
    username = str((credentials or {}).get("username") or request.POST.get("username", ""))
    cool_off = get_cool_off(request)
    minutes = max(1, round(cool_off.total_seconds() / 60)) if cool_off else 0
    message = LOCKED_OUT.format(username=username, minutes=minutes)
    return render(request, "registration/locked_out.html", {"message": message}, status=LOCKED_OUT_STATUS)
