"""Questionnaire data: which instruments a study asks, per-study wording, responses, answers, page times.

Rows hold state; ``questionnaires.services`` holds the logic. Nothing here is ever deleted by the
application: a bad response is marked ``excluded`` with a reason. Studies, participants and sessions
belong to the study app; they are named by string (``"studyapp.Session"``) so this package never
imports it.
"""

from __future__ import annotations

from django.conf import settings
from django.db import models

from questionnaires.instruments import registry


class Language(models.TextChoices):
    """A language the instruments are worded in, and so a language a study can run in."""

    IT = "it", "Italiano"
    EN = "en", "English"


def instrument_choices() -> list[tuple[str, str]]:
    """Every registered instrument, for admin select boxes."""
    return [(name, name) for name in registry()]


class StudyInstrument(models.Model):
    """An instrument a study asks after each session, in order (none listed: BFI-10 + open question)."""

    study = models.ForeignKey("studyapp.Study", on_delete=models.CASCADE, related_name="questionnaire_instruments")
    instrument = models.CharField(max_length=40, choices=instrument_choices)
    order = models.PositiveSmallIntegerField(default=0)

    class Meta:
        ordering = ["study", "order", "id"]
        constraints = [
            models.UniqueConstraint(fields=["study", "instrument"], name="uniq_study_instrument")
        ]

    def __str__(self) -> str:
        return f"{self.study.slug}: {self.instrument}"


class ItemTextOverride(models.Model):
    """A study's own wording for one item, because researchers check it against the validated version."""

    study = models.ForeignKey("studyapp.Study", on_delete=models.CASCADE, related_name="item_overrides")
    instrument = models.CharField(max_length=40, choices=instrument_choices)
    item_id = models.CharField(max_length=60)
    language = models.CharField(max_length=2, choices=Language.choices)
    text = models.TextField(blank=True, default="", help_text="Likert/open items: the item text.")
    left = models.CharField(max_length=100, blank=True, default="", help_text="Differentials: left anchor.")
    right = models.CharField(max_length=100, blank=True, default="", help_text="Differentials: right anchor.")

    class Meta:
        ordering = ["study", "instrument", "item_id", "language"]
        constraints = [
            models.UniqueConstraint(
                fields=["study", "instrument", "item_id", "language"], name="uniq_item_override"
            )
        ]

    def __str__(self) -> str:
        return f"{self.study.slug}: {self.item_id} ({self.language})"


class Response(models.Model):
    """One participant's answers to one instrument after one session, with the order they saw."""

    class Status(models.TextChoices):
        DRAFT = "draft", "Draft"
        SUBMITTED = "submitted", "Submitted"

    session = models.ForeignKey("studyapp.Session", on_delete=models.CASCADE, related_name="questionnaire_responses")
    instrument = models.CharField(max_length=40)
    language = models.CharField(max_length=2)
    seed = models.BigIntegerField(help_text="Seed of the item shuffle; the order below is what it gave.")
    order = models.JSONField(help_text="Item ids in the order shown (position 1 first).")
    texts = models.JSONField(default=dict, help_text="The wording shown, per item id.")
    status = models.CharField(max_length=10, choices=Status.choices, default=Status.DRAFT)
    started_at = models.DateTimeField(auto_now_add=True)
    submitted_at = models.DateTimeField(null=True, blank=True)
    duration_ms = models.PositiveIntegerField(null=True, blank=True, help_text="Active time on the items.")
    scores = models.JSONField(null=True, blank=True)
    attention_ok = models.BooleanField(null=True, blank=True)
    speed_flag = models.BooleanField(default=False)
    speed_median_ms = models.FloatField(null=True, blank=True, help_text="Study median when flagged.")
    excluded = models.BooleanField(default=False)
    exclusion_reason = models.CharField(max_length=300, blank=True, default="")
    excluded_at = models.DateTimeField(null=True, blank=True)
    excluded_by = models.ForeignKey(
        settings.AUTH_USER_MODEL, null=True, blank=True, on_delete=models.SET_NULL, related_name="+"
    )

    class Meta:
        ordering = ["session", "id"]
        constraints = [
            models.UniqueConstraint(fields=["session", "instrument"], name="uniq_response_per_instrument")
        ]

    def __str__(self) -> str:
        return f"{self.session} · {self.instrument}"


class Answer(models.Model):
    """One item's answer: saved as soon as it is given (a draft until the response is submitted)."""

    response = models.ForeignKey(Response, on_delete=models.CASCADE, related_name="answers")
    item_id = models.CharField(max_length=60)
    position = models.PositiveSmallIntegerField(help_text="1-based position in the order shown.")
    value = models.SmallIntegerField(null=True, blank=True, help_text="Raw answer, never reverse-keyed.")
    text = models.TextField(blank=True, default="")
    answered_at = models.DateTimeField()
    ms_on_item = models.PositiveIntegerField(default=0, help_text="Time spent on the item, summed over changes.")
    changes = models.PositiveSmallIntegerField(default=1)

    class Meta:
        ordering = ["response", "position"]
        constraints = [
            models.UniqueConstraint(fields=["response", "item_id"], name="uniq_answer_item"),
            models.UniqueConstraint(fields=["response", "position"], name="uniq_answer_position"),
            models.CheckConstraint(
                condition=models.Q(value__isnull=True) | models.Q(value__gte=1, value__lte=10),
                name="answer_value_in_range",
            ),
        ]

    def __str__(self) -> str:
        return f"{self.item_id}={self.value if self.value is not None else self.text[:20]}"


class PageView(models.Model):
    """One showing of a participant page, so the time spent on each page is known."""

    participant = models.ForeignKey("studyapp.Participant", on_delete=models.CASCADE, related_name="page_views")
    page = models.CharField(max_length=40)
    session = models.ForeignKey("studyapp.Session", null=True, blank=True, on_delete=models.CASCADE, related_name="+")
    shown_at = models.DateTimeField(auto_now_add=True)
    left_at = models.DateTimeField(null=True, blank=True)
    ms = models.PositiveIntegerField(null=True, blank=True)

    class Meta:
        ordering = ["participant", "shown_at", "id"]
        indexes = [models.Index(fields=["participant", "page"])]
