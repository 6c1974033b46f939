"""Logins, failed logins and lockouts into the audit log (the experimenter pages and /admin/ share the signals).

No IP address is recorded, and of a failed attempt only the user name typed.
"""

from __future__ import annotations

from typing import Any

from axes.signals import user_locked_out
from django.contrib.auth.signals import user_logged_in, user_login_failed

from studyapp.audit.services import audit_record

FAILED_ACTOR = "anonymous"


def _logged_in(sender: Any, request: Any, user: Any, **kwargs: Any) -> None:
    audit_record(actor=user, action="login", target=user.get_username())


def _login_failed(sender: Any, credentials: dict[str, Any], request: Any = None, **kwargs: Any) -> None:
    audit_record(actor=FAILED_ACTOR, action="login_failed", target=str(credentials.get("username", ""))[:150])


def _locked_out(sender: Any, request: Any = None, username: str = "", **kwargs: Any) -> None:
    audit_record(actor=FAILED_ACTOR, action="login_locked_out", target=str(username or "")[:150])


def connect() -> None:
    """Called once from the app's ``ready``."""
    user_logged_in.connect(_logged_in, dispatch_uid="studyapp.audit.login")
    user_login_failed.connect(_login_failed, dispatch_uid="studyapp.audit.login_failed")
    user_locked_out.connect(_locked_out, dispatch_uid="studyapp.audit.login_locked_out")
