"""Forms of the Data, Coding and Audit pages: they parse input; services do the writing."""

from __future__ import annotations

from django import forms

TOO_MANY_PARTICIPANTS = "at most 1000 participants per condition can be simulated here"


class ExportJobForm(forms.Form):
    """What an export should include."""

    include_pilot = forms.BooleanField(required=False, label="Include pilot participants (flagged)")
    include_excluded = forms.BooleanField(required=False, label="Include excluded sessions (flagged)")


class ReportJobForm(forms.Form):
    """What a report should include (excluded sessions are always counted by reason)."""

    include_pilot = forms.BooleanField(required=False, label="Include pilot participants (flagged)")
    include_dropouts = forms.BooleanField(required=False,
                                          label="Include sessions of participants who dropped out (flagged)")


class PilotJobForm(forms.Form):
    """How many simulated participants to run through the real pipeline, and from which seed."""

    participants = forms.IntegerField(min_value=1, max_value=500, initial=4,
                                      label="Simulated participants (pilot, never counted in the balance)")
    seed = forms.IntegerField(min_value=0, max_value=2**31, initial=0)


class PowerJobForm(forms.Form):
    """A power analysis: whose effects, which sample sizes, how many simulated studies."""

    effects = forms.ChoiceField(choices=(("paper", "the paper's Table 2"), ("pilot", "this study's pilot"),
                                         ("data", "this study's collected sessions")), initial="paper")
    participants = forms.CharField(max_length=100, initial="24,36,48,72",
                                   label="Participants per condition (comma-separated)")
    simulations = forms.IntegerField(min_value=10, max_value=20000, initial=1000, label="Simulated studies per size")
    alpha = forms.FloatField(min_value=0.0001, max_value=0.5, initial=0.05)
    target = forms.FloatField(min_value=0.05, max_value=0.99, initial=0.8, label="Target power")
    seed = forms.IntegerField(min_value=0, max_value=2**31, initial=0)

    def clean_participants(self) -> list[int]:
        from studyapp.data.analysis.power import PowerError, check_inputs, parse_participants

        try:
            sizes = parse_participants(self.cleaned_data["participants"])
            check_inputs(participants=sizes, simulations=1, alpha=0.05, target=0.8)
        except PowerError as exc:
            raise forms.ValidationError(str(exc)) from exc
        if max(sizes) > 1000:
            raise forms.ValidationError(TOO_MANY_PARTICIPANTS)
        return sizes


class CodeForm(forms.Form):
    """A codebook entry: the code is fixed once created; label, category and opposite may change."""

    code = forms.CharField(max_length=60, required=False)
    label = forms.CharField(max_length=200, required=False)
    category = forms.CharField(max_length=100, required=False)
    opposite = forms.CharField(max_length=60, required=False)


class AssignForm(forms.Form):
    """One code given to (or taken from) one session's open answer."""

    session = forms.IntegerField(min_value=1)
    code = forms.CharField(max_length=60)


class CodingViewForm(forms.Form):
    """How the coding page shows the answers: all or one at a time, blind or not, pilots or not."""

    mode = forms.ChoiceField(choices=[("list", "list"), ("one", "one by one")], required=False)
    blind = forms.BooleanField(required=False)
    pilot = forms.BooleanField(required=False)
    themes = forms.BooleanField(required=False)
    i = forms.IntegerField(min_value=1, required=False)

    def state(self) -> dict[str, object]:
        """The cleaned view state with defaults (invalid input falls back to them)."""
        data = self.cleaned_data if self.is_valid() else {}
        return {"mode": data.get("mode") or "list", "blind": bool(data.get("blind")),
                "pilot": bool(data.get("pilot")), "themes": bool(data.get("themes")), "i": data.get("i") or 1}


class AuditFilterForm(forms.Form):
    """Filter the audit log by action."""

    action = forms.CharField(max_length=60, required=False)
    page = forms.IntegerField(min_value=1, required=False)
