"""Study design and the data a study collects. Rows hold state; services hold the logic."""

from __future__ import annotations

import secrets

from django.conf import settings
from django.core.validators import MaxValueValidator, MinValueValidator
from django.db import models
from django.utils import timezone

from questionnaires.models import Language as InstrumentLanguage

WEIGHT_VALIDATORS = [MinValueValidator(-1.0), MaxValueValidator(1.0)]


def new_token() -> str:
    """An unguessable participant link token (256 bits)."""
    return secrets.token_urlsafe(32)


class Panel(models.TextChoices):
    """Where a study's remote participants are recruited (what their arrival URL carries)."""

    NONE = "none", "None (public link only)"
    PROLIFIC = "prolific", "Prolific"
    SONA = "sona", "SONA"
    CUSTOM = "custom", "Custom panel"


class PoleRule(models.TextChoices):
    """`cognition.dispatcher.POLE_RULES`, worded for researchers (a test keeps the two equal)."""

    WEIGHTED = "weighted", "Weighted draw: each action expresses one of the robot's poles, drawn by |weight| (paper)"
    CATALOGUE = "catalogue", "Catalogue pole: an action expresses its own pole when the robot has it"


class MemoryPersistence(models.TextChoices):
    """Where a session's Episodic Memory starts."""

    PARTICIPANT = ("participant",
                   "Carried over: a session starts from the memory the participant's last session ended with")
    SESSION = "session", "Fresh: every session starts from the initial memory"


class SelfCorrection(models.TextChoices):
    """`cognition.dispatcher.SELF_CORRECTIONS`: when the robot fixes its own off-centre blocks."""

    AT_END = "at_end", "At the end: its mistakes stay in sight during the game, fixed once the board is full (paper)"
    NOW = "now", "At once: the robot re-centres a block it placed off-centre straight away"
    HUMAN = "human", "Left to the participant: the robot never re-centres its own blocks"


class DominanceRule(models.TextChoices):
    """`cognition.prospection.dominance.DOMINANCE_RULES`: who places the first block."""

    SUM = "sum", "Extroversion minus agreeableness; a tie lets the participant start (paper)"
    SUM_ROBOT_TIES = "sum_robot_ties", "Extroversion minus agreeableness; a tie lets the robot start"
    EITHER_POLE = "either_pole", "The robot starts if it is extrovert or disagreeable"
    HUMAN_FIRST = "human_first", "The participant always starts"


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
    abandon_after_s = models.PositiveIntegerField(
        default=300, help_text="A participant disconnected from a running game this long has left: the session is "
                               "interrupted and its slot freed; coming back resumes it from the last board.")
    webcam = models.BooleanField(
        default=False, help_text="Ask participants for the webcam so the robot perceives emotion and attention."
    )
    pole_rule = models.CharField(
        max_length=12, choices=PoleRule.choices, default=PoleRule.WEIGHTED,
        help_text="Which of the robot's poles shapes each action's behavioural parameters.",
    )
    memory_persistence = models.CharField(
        max_length=12, choices=MemoryPersistence.choices, default=MemoryPersistence.PARTICIPANT,
        help_text="Whether the robot's Episodic Memory of a participant carries over from one session to the next.",
    )
    self_correction = models.CharField(
        max_length=12, choices=SelfCorrection.choices, default=SelfCorrection.AT_END,
        help_text="When the robot re-centres a block it placed off-centre itself.",
    )
    dominance_rule = models.CharField(
        max_length=16, choices=DominanceRule.choices, default=DominanceRule.SUM,
        help_text="Who places the first block, from the robot's personality.",
    )
    created_at = models.DateTimeField(auto_now_add=True)
    created_by = models.ForeignKey(
        settings.AUTH_USER_MODEL, null=True, blank=True, on_delete=models.SET_NULL, related_name="+"
    )
    # Online recruitment: one public link (/join/<code>/) and the panel people arrive from.
    join_code = models.CharField(max_length=43, unique=True, null=True, blank=True, editable=False)
    join_enabled = models.BooleanField(default=False)
    panel = models.CharField(max_length=10, choices=Panel.choices, default=Panel.NONE)
    panel_param = models.CharField(
        max_length=40, blank=True, default="",
        help_text="Custom panels: the URL parameter that carries the person's id on the panel.")
    dropout_after_s = models.PositiveIntegerField(
        default=2 * 3600,
        help_text="A consented participant inactive this long drops out; their schedule row goes to the next arrival.")
    panel_endings = models.JSONField(
        default=dict, blank=True,
        help_text="Per ending (completed, declined, screened_out, full, withdrawn): its code and redirect URL.")
    retention_days = models.PositiveIntegerField(
        default=365,
        help_text="Days after a participation ends that its identifying data are kept (purge_study removes them).")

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
        DROPPED_OUT = "dropped_out", "Dropped out"
        ERASED = "erased", "Erased on request"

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
    # When retention (purge_study) or an erasure on request removed the identifying data.
    purged_at = models.DateTimeField(null=True, blank=True)
    created_at = models.DateTimeField(auto_now_add=True)
    # The person's id on the recruitment panel (identifying: exported apart, said so in the codebook).
    panel_id = models.CharField(max_length=128, blank=True, default="")
    panel_extra = models.JSONField(default=dict, blank=True)
    # Dropouts: the last time a participant page saw them, and the row they gave back for a replacement.
    last_seen_at = models.DateTimeField(null=True, blank=True)
    released_row = models.ForeignKey(ScheduleRow, null=True, blank=True, on_delete=models.SET_NULL, related_name="+")

    class Meta:
        ordering = ["study", "created_at", "id"]
        constraints = [
            models.UniqueConstraint(fields=["study", "code"], name="uniq_participant_code"),
            models.UniqueConstraint(fields=["study", "panel_id"], condition=~models.Q(panel_id=""),
                                    name="uniq_participant_panel_id"),
        ]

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
    #: When the session was last handed to the live queue: a worker must claim it within a bound.
    queued_at = models.DateTimeField(null=True, blank=True)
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
    """Append-only record of who did what to the data, hash-chained to the entry before it.

    The log outlives what it names: deleting a study or a user never touches its entries (no
    database constraint, nothing cascades), and triggers refuse UPDATE and DELETE on this table.
    """

    at = models.DateTimeField(default=timezone.now, editable=False)  # set before hashing, not at save
    actor = models.ForeignKey(
        settings.AUTH_USER_MODEL, null=True, blank=True, on_delete=models.DO_NOTHING, db_constraint=False,
        related_name="+",
    )
    actor_label = models.CharField(max_length=150, blank=True, default="")
    study = models.ForeignKey(Study, null=True, blank=True, on_delete=models.DO_NOTHING, db_constraint=False,
                              related_name="audit")
    action = models.CharField(max_length=60)
    target = models.CharField(max_length=200, blank=True, default="")
    data_hash = models.CharField(max_length=64, blank=True, default="")
    details = models.JSONField(default=dict, blank=True)
    chain = models.CharField(max_length=40)
    seq = models.PositiveBigIntegerField()
    prev_hash = models.CharField(max_length=64)
    entry_hash = models.CharField(max_length=64)

    class Meta:
        ordering = ["-at", "-id"]
        verbose_name_plural = "audit entries"
        constraints = [models.UniqueConstraint(fields=["chain", "seq"], name="audit_chain_seq_unique")]


class AuditChain(models.Model):
    """The head of one audit chain: its length and last hash, the row appends lock.

    Locking it serialises appends to the chain (no fork), and it tells ``audit_verify`` that
    entries were deleted from the end or appended outside ``audit_record``.
    """

    key = models.CharField(max_length=40, unique=True)
    length = models.PositiveBigIntegerField(default=0)
    head_hash = models.CharField(max_length=64)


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
