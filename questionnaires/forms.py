"""Forms of the participant journey and the dashboard: they parse input; services write."""

from __future__ import annotations

from django import forms
from django.utils.translation import gettext_lazy as _

# The ages a participant may enter; the demographics service (studyapp) enforces the same range.
MIN_AGE, MAX_AGE = 16, 110

GENDER_CHOICES = [
    ("", _("Choose…")),
    ("female", _("Female")),
    ("male", _("Male")),
    ("non_binary", _("Non-binary")),
    ("other", _("Other")),
    ("prefer_not", _("Prefer not to say")),
]
EXPERIENCE_CHOICES = [
    ("", _("Choose…")),
    ("none", _("None")),
    ("little", _("A little (seen robots, never used one)")),
    ("some", _("Some (used or programmed a robot a few times)")),
    ("much", _("Much (I work or study with robots)")),
]


class ConsentForm(forms.Form):
    """The participant's answer on the consent page."""

    decision = forms.ChoiceField(choices=[("agree", "agree"), ("decline", "decline")])


class DemographicsForm(forms.Form):
    """Age, gender and prior experience with robots, asked once before the first session."""

    age = forms.IntegerField(label=_("Age (years)"), min_value=MIN_AGE, max_value=MAX_AGE,
                             widget=forms.NumberInput(attrs={"inputmode": "numeric"}))
    gender = forms.ChoiceField(label=_("Gender"), choices=GENDER_CHOICES)
    robot_experience = forms.ChoiceField(label=_("Prior experience with robots"), choices=EXPERIENCE_CHOICES)


class ExcludeForm(forms.Form):
    """A researcher's reason for excluding a response from the analysis."""

    reason = forms.CharField(max_length=300, strip=True)
