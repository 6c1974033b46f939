"""Template tags for dashboard pages that show questionnaire state next to other data."""

from __future__ import annotations

from django import template
from django.db.models import Model
from django.utils.html import format_html, format_html_join
from django.utils.safestring import SafeString

from questionnaires.models import Response

register = template.Library()


@register.simple_tag
def questionnaire_flags(participant: Model) -> SafeString:
    """Submitted count plus attention / speed / exclusion tags, so flags are visible in any list."""
    rows = list(Response.objects.filter(session__participant=participant).values_list(
        "status", "attention_ok", "speed_flag", "excluded"))
    submitted = sum(status == Response.Status.SUBMITTED for status, *_ in rows)
    tags = [
        (label, n) for label, n in (
            ("attention failed", sum(att is False for _, att, _s, _e in rows)),
            ("fast", sum(bool(s) for *_, s, _e in rows)),
            ("excluded", sum(bool(e) for *_, e in rows)),
        ) if n
    ]
    return format_html(
        '<span class="hint">{} submitted</span> {}', submitted,
        format_html_join(" ", '<span class="tag flag">{} ×{}</span>', tags),
    )
