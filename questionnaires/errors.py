"""Messages a participant or researcher sees when a questionnaire request is refused.

They are lazy translations: formatted when raised, so the participant reads them in the study's
language; tests compare against ``str(CONSTANT)`` formatted the same way under English.
"""

from __future__ import annotations

from django.utils.translation import gettext_lazy as _

WRONG_SESSION = _("This session does not belong to your link, so nothing was saved.")
QUESTIONNAIRE_CLOSED = _("This questionnaire is not open at the moment, so nothing was saved.")
ALREADY_SUBMITTED = _("This questionnaire was already submitted; your answers are safe and cannot change.")
INSTRUMENT_NOT_ASKED = _("The questionnaire {instrument!r} is not part of this study, so nothing was saved.")
UNKNOWN_ITEM = _("There is no question {item!r} in this questionnaire, so nothing was saved.")
DUPLICATE_ITEM = _("The question {item!r} was answered twice in one request, so nothing was saved.")
VALUE_OUT_OF_RANGE = _(
    "The answer to {item!r} must be a whole number from {low} to {high} (got {value!r}), so nothing was saved."
)
TEXT_NOT_TEXT = _("The answer to {item!r} must be text, so nothing was saved.")
TEXT_TOO_LONG = _("The answer to {item!r} is longer than {limit} characters, so nothing was saved.")
NO_ANSWERS = _("The request contained no answer, so nothing was saved.")
INCOMPLETE = _("Please answer every question (still unanswered: {positions}).")
EXCLUSION_REASON_REQUIRED = _("Give a reason for excluding this response.")
ALREADY_EXCLUDED = _("This response is already excluded.")
RESTORE_REASON_REQUIRED = _("Give a reason for counting this response again.")
NOT_EXCLUDED = _("This response is not excluded, so there is nothing to restore.")
UNKNOWN_RESPONSE = _("There is no such response.")
BFI_REQUIRED = _("The BFI-10 is required: the report analyses it.")


class QuestionnaireError(Exception):
    """A questionnaire write that was refused; nothing was written. ``message`` is what the user reads."""

    def __init__(self, message: str) -> None:
        super().__init__(message)
        self.message = message
