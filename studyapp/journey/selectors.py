"""Reading who a participant link belongs to: the one lookup every participant page and socket uses."""

from __future__ import annotations

from studyapp.models import Participant

TOKEN_MAX_LENGTH = 64


def participant_by_token(*, token: str) -> Participant | None:
    """The participant behind a secret link, or None (tampered, over-long or unknown link)."""
    if not token or len(token) > TOKEN_MAX_LENGTH:
        return None
    try:  # get(), not first(): a unique key needs no ORDER BY (compiling one was a third of the lookup)
        return Participant.objects.select_related("study", "condition").get(token=token)
    except Participant.DoesNotExist:
        return None
