"""Study design and the data a study collects. Rows hold state; services hold the logic."""

from __future__ import annotations

import secrets

from django.conf import settings
from django.core.validators import MaxValueValidator, MinValueValidator
from django.db import models

from questionnaires.models import Language as InstrumentLanguage

WEIGHT_VALIDATORS = [MinValueValidator(-1.0), MaxValueValidator(1.0)]


def new_token() -> str:
    """An unguessable participant link token (256 bits)."""
    return secrets.token_urlsafe(32)


class Study(models.Model):
    """A study: its design (conditions, personalities, schedule) and its settings."""

    class Status(models.TextChoices):
        DRAFT = "draft", "Draft"
        OPEN = "open", "Open"
        CLOSED = "closed", "Closed"

    # One list: a study runs in a language its questionnaires are worded in.
    Language = InstrumentLanguage

    name = models.CharField(max_length=200)
    slug = models.SlugField(max_length=80, unique=True)
    status = models.CharField(max_length=10, choices=Status.choices, default=Status.DRAFT)
    language = models.CharField(max_length=2, choices=Language.choices, default=Language.EN)
    sessions_per_participant = models.PositiveSmallIntegerField(default=3)
    participants_per_condition = models.PositiveIntegerField(default=24)
    seed = models.BigIntegerField(default=0)
    consent_text = models.TextField(blank=True, default="")
    human_turn_reminder_s = models.PositiveIntegerField(default=20)
    human_turn_timeout_s = models.PositiveIntegerField(default=180)
    webcam = models.BooleanField(
        default=False, help_text="Ask participants for the webcam so the robot perceives emotion and attention."
    )
    created_at = models.DateTimeField(auto_now_add=True)
    created_by = models.ForeignKey(
        settings.AUTH_USER_MODEL, null=True, blank=True, on_delete=models.SET_NULL, related_name="+"
    )

    class Meta:
        verbose_name_plural = "studies"
        ordering = ["-created_at"]

    def __str__(self) -> str:
        return self.name


class Condition(models.Model):
    """A between-subjects condition; ``verbal`` says whether the robot may speak."""

    study = models.ForeignKey(Study, on_delete=models.CASCADE, related_name="conditions")
    key = models.SlugField(max_length=40)
    label = models.CharField(max_length=100)
    verbal = models.BooleanField()
    order = models.PositiveSmallIntegerField(default=0)

    class Meta:
        ordering = ["order", "id"]
        constraints = [models.UniqueConstraint(fields=["study", "key"], name="uniq_condition_key")]

    def __str__(self) -> str:
        return self.label


class Personality(models.Model):
    """A robot personality of the design: weights on C, E, A."""

    study = models.ForeignKey(Study, on_delete=models.CASCADE, related_name="personalities")
    label = models.CharField(max_length=40)
    w_c = models.FloatField(validators=WEIGHT_VALIDATORS)
    w_e = models.FloatField(validators=WEIGHT_VALIDATORS)
    w_a = models.FloatField(validators=WEIGHT_VALIDATORS)
    order = models.PositiveSmallIntegerField(default=0)

    class Meta:
        ordering = ["order", "id"]
        verbose_name_plural = "personalities"
        constraints = [
            models.UniqueConstraint(fields=["study", "label"], name="uniq_personality_label"),
            models.CheckConstraint(
                condition=models.Q(w_c__gte=-1, w_c__lte=1, w_e__gte=-1, w_e__lte=1, w_a__gte=-1, w_a__lte=1),
                name="personality_weights_in_range",
            ),
        ]

    def __str__(self) -> str:
        return self.label

    @property
    def as_text(self) -> str:
        """The canonical ``C=…,E=…,A=…`` form the cognition library parses."""
        return f"C={self.w_c:g},E={self.w_e:g},A={self.w_a:g}"


class ScheduleRow(models.Model):
    """One participant's ordered personalities, generated in advance for balance."""

    study = models.ForeignKey(Study, on_delete=models.CASCADE, related_name="schedule_rows")
    condition = models.ForeignKey(Condition, on_delete=models.CASCADE, related_name="schedule_rows")
    index = models.PositiveIntegerField()
    pilot = models.BooleanField(default=False)

    class Meta:
        ordering = ["condition", "pilot", "index"]
        constraints = [
            models.UniqueConstraint(fields=["condition", "pilot", "index"], name="uniq_schedule_row")
        ]

    def __str__(self) -> str:
        return f"{self.condition.key}#{self.index}{' (pilot)' if self.pilot else ''}"


class ScheduleEntry(models.Model):
    """The personality met at one session position of a schedule row."""

    row = models.ForeignKey(ScheduleRow, on_delete=models.CASCADE, related_name="entries")
    position = models.PositiveSmallIntegerField()
    personality = models.ForeignKey(Personality, on_delete=models.PROTECT, related_name="+")

    class Meta:
        ordering = ["row", "position"]
        constraints = [models.UniqueConstraint(fields=["row", "position"], name="uniq_entry_position")]


class Participant(models.Model):
    """A pseudonymous participant reached only through a secret link."""

    class Status(models.TextChoices):
        INVITED = "invited", "Invited"
        DECLINED = "declined", "Declined consent"
        ACTIVE = "active", "Active"
        COMPLETED = "completed", "Completed"
        WITHDRAWN = "withdrawn", "Withdrawn"

    study = models.ForeignKey(Study, on_delete=models.CASCADE, related_name="participants")
    code = models.CharField(max_length=40)
    condition = models.ForeignKey(Condition, on_delete=models.PROTECT, related_name="participants")
    schedule_row = models.OneToOneField(
        ScheduleRow, on_delete=models.PROTECT, related_name="participant", null=True, blank=True
    )
    token = models.CharField(max_length=64, unique=True, default=new_token, editable=False)
    pilot = models.BooleanField(default=False)
    status = models.CharField(max_length=12, choices=Status.choices, default=Status.INVITED)
    consent_at = models.DateTimeField(null=True, blank=True)
    declined_at = models.DateTimeField(null=True, blank=True)
    age = models.PositiveSmallIntegerField(null=True, blank=True)
    gender = models.CharField(max_length=40, blank=True, default="")
    robot_experience = models.CharField(max_length=40, blank=True, default="")
    demographics_at = models.DateTimeField(null=True, blank=True)
    withdrawn_at = models.DateTimeField(null=True, blank=True)
    created_at = models.DateTimeField(auto_now_add=True)

    class Meta:
        ordering = ["study", "created_at", "id"]
        constraints = [models.UniqueConstraint(fields=["study", "code"], name="uniq_participant_code")]

    def __str__(self) -> str:
        return self.code


class Session(models.Model):
    """One game with one personality; its status walks scheduled → … → completed."""

    class Status(models.TextChoices):
        SCHEDULED = "scheduled", "Scheduled"
        RUNNING = "running", "Running"
        PAUSED = "paused", "Paused"
        QUESTIONNAIRE = "questionnaire", "Questionnaire"
        COMPLETED = "completed", "Completed"
        ABORTED = "aborted", "Aborted"
        INTERRUPTED = "interrupted", "Interrupted"

    participant = models.ForeignKey(Participant, on_delete=models.CASCADE, related_name="sessions")
    index = models.PositiveSmallIntegerField()
    personality = models.ForeignKey(Personality, on_delete=models.PROTECT, related_name="sessions")
    status = models.CharField(max_length=14, choices=Status.choices, default=Status.SCHEDULED)
    status_reason = models.CharField(max_length=300, blank=True, default="")
    seed = models.BigIntegerField()
    attempt = models.PositiveSmallIntegerField(default=1)
    memory = models.JSONField(null=True, blank=True)
    started_at = models.DateTimeField(null=True, blank=True)
    game_ended_at = models.DateTimeField(null=True, blank=True)
    ended_at = models.DateTimeField(null=True, blank=True)
    heartbeat_at = models.DateTimeField(null=True, blank=True)
    worker = models.CharField(max_length=200, blank=True, default="")
    paused_at = models.DateTimeField(null=True, blank=True)

    class Meta:
        ordering = ["participant", "index"]
        constraints = [models.UniqueConstraint(fields=["participant", "index"], name="uniq_session_index")]

    def __str__(self) -> str:
        return f"{self.participant.code} session {self.index}"


class SessionEvent(models.Model):
    """One typed event of a session (decision, observation, move), in order."""

    session = models.ForeignKey(Session, on_delete=models.CASCADE, related_name="events")
    seq = models.PositiveIntegerField()
    attempt = models.PositiveSmallIntegerField(default=1)
    t = models.FloatField(help_text="seconds since the session started")
    kind = models.CharField(max_length=30)
    payload = models.JSONField(default=dict)
    created_at = models.DateTimeField(auto_now_add=True)

    class Meta:
        ordering = ["session", "seq"]
        constraints = [models.UniqueConstraint(fields=["session", "seq"], name="uniq_event_seq")]
        indexes = [models.Index(fields=["session", "kind"])]


class AuditEntry(models.Model):
    """Append-only record of who did what to the data, with a hash of what it touched."""

    at = models.DateTimeField(auto_now_add=True)
    actor = models.ForeignKey(
        settings.AUTH_USER_MODEL, null=True, blank=True, on_delete=models.SET_NULL, related_name="+"
    )
    actor_label = models.CharField(max_length=150, blank=True, default="")
    study = models.ForeignKey(Study, null=True, blank=True, on_delete=models.SET_NULL, related_name="audit")
    action = models.CharField(max_length=60)
    target = models.CharField(max_length=200, blank=True, default="")
    data_hash = models.CharField(max_length=64, blank=True, default="")
    details = models.JSONField(default=dict, blank=True)

    class Meta:
        ordering = ["-at", "-id"]
        verbose_name_plural = "audit entries"


class CodebookEntry(models.Model):
    """A thematic code of a study's codebook; ``opposite`` lets Table 6 cancel contrary themes."""

    study = models.ForeignKey(Study, on_delete=models.CASCADE, related_name="codebook")
    code = models.SlugField(max_length=60)
    label = models.CharField(max_length=200, blank=True, default="")
    category = models.CharField(max_length=100, blank=True, default="")
    opposite = models.ForeignKey("self", null=True, blank=True, on_delete=models.SET_NULL, related_name="+")
    created_at = models.DateTimeField(auto_now_add=True)

    class Meta:
        ordering = ["study", "category", "code"]
        verbose_name_plural = "codebook entries"
        constraints = [models.UniqueConstraint(fields=["study", "code"], name="uniq_codebook_code")]

    def __str__(self) -> str:
        return self.code


class CodeAssignment(models.Model):
    """One code given to a session's open answer by a coder (once per session and code)."""

    session = models.ForeignKey(Session, on_delete=models.CASCADE, related_name="code_assignments")
    code = models.ForeignKey(CodebookEntry, on_delete=models.PROTECT, related_name="assignments")
    coder = models.ForeignKey(
        settings.AUTH_USER_MODEL, null=True, blank=True, on_delete=models.SET_NULL, related_name="+"
    )
    created_at = models.DateTimeField(auto_now_add=True)

    class Meta:
        ordering = ["session", "code"]
        constraints = [models.UniqueConstraint(fields=["session", "code"], name="uniq_code_assignment")]

    def __str__(self) -> str:
        return f"{self.session}: {self.code.code}"
