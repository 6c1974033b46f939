"""When a participant was last seen: what tells a pause from a dropout.

Written at most once a minute per participant, so a busy questionnaire page does not add a write
per request. The row the page just loaded says whether a write is due: on SQLite even an UPDATE that
matches nothing takes the database's single write lock, so a recent stamp issues no statement at all.
"""

from __future__ import annotations

from datetime import timedelta

from django.db.models import Q
from django.utils import timezone

from studyapp.models import Participant

SEEN_RESOLUTION_S = 60


def participant_seen(*, participant: Participant) -> None:
    """Note that the participant is here now (their page or their game)."""
    now = timezone.now()
    cutoff = now - timedelta(seconds=SEEN_RESOLUTION_S)
    if participant.last_seen_at is not None and participant.last_seen_at >= cutoff:
        return
    Participant.objects.filter(pk=participant.pk).filter(
        Q(last_seen_at__isnull=True) | Q(last_seen_at__lt=cutoff)
    ).update(last_seen_at=now)
    participant.last_seen_at = now  # this write, or another one since the row was read
