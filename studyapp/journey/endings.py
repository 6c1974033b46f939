"""How a participant's time in the study ends, and where the panel expects them to go next.

Each ending (completed, declined consent, screened out by the device check, study full, withdrawn)
has its own code and redirect, configured per study in ``Study.panel_endings``. Prolific takes its
completion URL with ``cc=<code>``; SONA and custom panels take the URL the researcher gives, with
``{code}`` and ``{id}`` (the person's panel id) filled in.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum
from urllib.parse import quote, urlencode

from django.utils.translation import gettext_lazy as _

from studyapp.models import Panel, Participant, Study

PROLIFIC_COMPLETE_URL = "https://app.prolific.com/submissions/complete"


class EndingKind(StrEnum):
    """The ways out of a study."""

    COMPLETED = "completed"
    DECLINED = "declined"
    SCREENED_OUT = "screened_out"
    FULL = "full"
    WITHDRAWN = "withdrawn"


MESSAGES = {
    EndingKind.COMPLETED: _("Thank you: you have completed the study."),
    EndingKind.DECLINED: _("You declined to take part. Thank you for considering it; nothing about you was kept."),
    EndingKind.SCREENED_OUT: _("Your device cannot run this study, so it cannot continue. Thank you for your time."),
    EndingKind.FULL: _("This study has all the participants it needs. Thank you for your interest."),
    EndingKind.WITHDRAWN: _("You have withdrawn from the study. Thank you for your time."),
}


@dataclass(frozen=True)
class Ending:
    """What the ending page shows: the message, the code to give the panel, where to go next."""

    kind: EndingKind
    message: str
    code: str = ""
    redirect_url: str = ""


def _configured(study: Study, kind: EndingKind) -> tuple[str, str]:
    entry = (study.panel_endings or {}).get(str(kind)) or {}
    return str(entry.get("code", "")).strip(), str(entry.get("url", "")).strip()


def ending_for(*, study: Study, kind: EndingKind, participant: Participant | None = None) -> Ending:
    """The ending as the study configured it for its panel (no redirect when none is configured)."""
    code, url = _configured(study, kind)
    if not url.startswith(("https://", "http://")):  # never a javascript: or relative redirect
        url = ""
    panel_id = participant.panel_id if participant is not None else ""
    if study.panel == Panel.PROLIFIC and code and not url:
        url = f"{PROLIFIC_COMPLETE_URL}?{urlencode({'cc': code})}"
    elif study.panel == Panel.PROLIFIC and code and url and "cc=" not in url:
        url = f"{url}{'&' if '?' in url else '?'}{urlencode({'cc': code})}"
    elif url:
        url = url.replace("{code}", quote(code, safe="")).replace("{id}", quote(panel_id, safe=""))
    return Ending(kind=kind, message=str(MESSAGES[kind]), code=code, redirect_url=url)
