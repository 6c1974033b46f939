"""Template tags for dashboard pages that show questionnaire state next to other data."""

from __future__ import annotations

from collections.abc import Mapping

from django import template
from django.utils.html import format_html, format_html_join
from django.utils.safestring import SafeString

register = template.Library()


NO_FLAGS: Mapping[str, int] = {"submitted": 0, "attention": 0, "speed": 0, "excluded": 0}


@register.simple_tag
def questionnaire_flags(flags: Mapping[str, int] | None) -> SafeString:
    """Submitted count plus attention / speed / exclusion tags, so flags are visible in any list.

    ``flags`` is one participant's entry of ``selectors.participant_flags`` (one query per page,
    not one per row)."""
    flags = flags or NO_FLAGS
    tags = [(label, flags[key]) for label, key in (("attention failed", "attention"), ("fast", "speed"),
                                                     ("excluded", "excluded")) if flags[key]]
    return format_html(
        '<span class="hint">{} submitted</span> {}', flags["submitted"],
        format_html_join(" ", '<span class="tag flag">{} ×{}</span>', tags),
    )
