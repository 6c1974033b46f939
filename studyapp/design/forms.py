"""Dashboard forms: they parse and validate input; services do the writing."""

from __future__ import annotations

from django import forms
from django.core.validators import MaxValueValidator, MinValueValidator

from cognition.personality import Personality, PersonalityError
from questionnaires import errors as q_errors
from questionnaires.instruments import DEFAULT_INSTRUMENTS, registry, researcher_label
from questionnaires.services import REQUIRED_INSTRUMENT
from studyapp.design.services import PAPER_CONDITIONS, PersonalitySpec
from studyapp.models import DominanceRule, MemoryPersistence, PoleRule, SelfCorrection, Study

CUSTOM_LINE_HELP = "One personality per line, as 'LABEL: C=1,E=-1,A=0'. Leave empty for the paper's 12."
BAD_CUSTOM_LINE = "Line {n}: {error}"
MISSING_LABEL = "expected 'LABEL: C=…,E=…,A=…'"


class StudyCreateForm(forms.Form):
    """A new study: the paper's design by default, or a custom list of personalities."""

    name = forms.CharField(max_length=200)
    slug = forms.SlugField(max_length=80, help_text="Short id used in URLs and commands.")
    language = forms.ChoiceField(choices=Study.Language.choices, initial=Study.Language.EN)
    conditions = forms.MultipleChoiceField(
        choices=[(c.key, c.label) for c in PAPER_CONDITIONS],
        initial=[c.key for c in PAPER_CONDITIONS],
        widget=forms.CheckboxSelectMultiple,
    )
    sessions_per_participant = forms.IntegerField(
        initial=3, validators=[MinValueValidator(1), MaxValueValidator(20)]
    )
    participants_per_condition = forms.IntegerField(
        initial=24, validators=[MinValueValidator(1), MaxValueValidator(10000)]
    )
    seed = forms.IntegerField(initial=0, validators=[MinValueValidator(0), MaxValueValidator(2**62)])
    consent_text = forms.CharField(widget=forms.Textarea(attrs={"rows": 4}), required=False)
    instruments = forms.MultipleChoiceField(
        choices=lambda: [(name, researcher_label(name)) for name in registry()],
        initial=list(DEFAULT_INSTRUMENTS), widget=forms.CheckboxSelectMultiple, required=False,
        help_text="Asked after each session. The BFI-10 is required: the report analyses it.",
    )
    webcam = forms.BooleanField(
        required=False, label="Ask participants for their webcam",
        help_text="The robot then perceives their emotion and attention. Without it the robot sees no face; "
                  "a wizard can set emotion and attention from the monitor.",
    )
    pole_rule = forms.ChoiceField(
        choices=PoleRule.choices, initial=PoleRule.WEIGHTED, required=False, label="Pole of each action",
        help_text="With two expressed traits, which pole shapes how an action is executed. The weighted draw "
                  "is the paper's rule; the catalogue pole makes every placement show the action's own trait.",
    )
    memory_persistence = forms.ChoiceField(
        choices=MemoryPersistence.choices, initial=MemoryPersistence.PARTICIPANT, required=False,
        label="The robot's memory of a participant",
        help_text="Carried over, the robot's Episodic Memory learns each participant's reactions across their sessions "
                  "(as the paper's architecture tailors itself to the user); fresh, every session starts alike.",
    )
    self_correction = forms.ChoiceField(
        choices=SelfCorrection.choices, initial=SelfCorrection.AT_END, required=False,
        label="The robot's own mistakes",
        help_text="When the robot re-centres a block it placed off-centre. At the end (the paper's unscrupulous robot "
                  "'makes mistakes'), participants see them during the game and the board still ends correct. A block "
                  "dropped in the participant's cell is always moved at once, so every game can finish.",
    )
    dominance_rule = forms.ChoiceField(
        choices=DominanceRule.choices, initial=DominanceRule.SUM, required=False, label="Who starts",
        help_text="Which personalities place the first block. The paper: an extrovert or disagreeable robot starts; "
                  "the rules differ where the two traits tie (an extrovert and agreeable robot, say).",
    )
    personalities = forms.CharField(
        widget=forms.Textarea(attrs={"rows": 4}), required=False, help_text=CUSTOM_LINE_HELP
    )

    def clean_instruments(self) -> list[str]:
        """The BFI-10 is what the report analyses: a study without it is refused here, in words."""
        chosen = list(self.cleaned_data["instruments"])
        if REQUIRED_INSTRUMENT not in chosen:
            raise forms.ValidationError(str(q_errors.BFI_REQUIRED))  # the service's rule, said at the field
        return chosen

    def clean_pole_rule(self) -> str:
        """Left out, a study takes the paper's rule."""
        return self.cleaned_data["pole_rule"] or PoleRule.WEIGHTED

    def clean_memory_persistence(self) -> str:
        """Left out, a study carries memory over (the paper's)."""
        return self.cleaned_data["memory_persistence"] or MemoryPersistence.PARTICIPANT

    def clean_self_correction(self) -> str:
        """Left out, the robot's mistakes stay in sight until the end (the paper-closest)."""
        return self.cleaned_data["self_correction"] or SelfCorrection.AT_END

    def clean_dominance_rule(self) -> str:
        """Left out, the paper's rule."""
        return self.cleaned_data["dominance_rule"] or DominanceRule.SUM

    def clean_personalities(self) -> list[PersonalitySpec] | None:
        """Parse custom lines with the cognition library's parser, so errors read the same."""
        text = self.cleaned_data["personalities"].strip()
        if not text:
            return None
        specs = []
        for n, line in enumerate(text.splitlines(), start=1):
            if not line.strip():
                continue
            label, sep, weights = line.partition(":")
            if not sep or not label.strip():
                raise forms.ValidationError(BAD_CUSTOM_LINE.format(n=n, error=MISSING_LABEL))
            try:
                p = Personality.parse(weights)
            except PersonalityError as exc:
                raise forms.ValidationError(BAD_CUSTOM_LINE.format(n=n, error=exc)) from exc
            specs.append(PersonalitySpec(label=label.strip(), w_c=p.c, w_e=p.e, w_a=p.a))
        return specs


class EnrollForm(forms.Form):
    """Enroll one participant; the code is optional (generated when empty)."""

    code = forms.CharField(max_length=40, required=False)
    pilot = forms.BooleanField(required=False)
