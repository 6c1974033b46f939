"""When a participant was last seen: what tells a pause from a dropout.

Written at most once a minute per participant (a conditional UPDATE), so a busy questionnaire page
does not add a write per request.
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
    Participant.objects.filter(pk=participant.pk).filter(
        Q(last_seen_at__isnull=True) | Q(last_seen_at__lt=now - timedelta(seconds=SEEN_RESOLUTION_S))
    ).update(last_seen_at=now)
