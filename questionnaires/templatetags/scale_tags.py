"""The answer points of one questionnaire item, rendered in Python.

The template loop this replaces rendered five variables and an ``if`` per point, fifty points a
page: a third of a questionnaire page's CPU, on the page every participant waits for. The HTML is
the same; the item id and the labels are escaped, the values are whole numbers.
"""

from __future__ import annotations

from collections.abc import Sequence

from django import template
from django.utils.html import escape
from django.utils.safestring import SafeString, mark_safe

from questionnaires.selectors import ItemView

register = template.Library()

LIKERT_POINT = ('<label class="q-option"><input type="radio" name="item_{name}" value="{value}" required{checked}>'
                '<span class="q-value">{value}</span><span class="q-label">{label}</span></label>')
DIFFERENTIAL_POINT = ('<label class="q-point"><input type="radio" name="item_{name}" value="{value}" required'
                      '{checked}><span>{value}</span></label>')


@register.simple_tag
def scale_points(item: ItemView, options: Sequence[tuple[int, str]]) -> SafeString:
    """The radio buttons of ``item`` (its saved draft checked): Likert points with their labels, or
    a semantic differential's bare numbers."""
    point = DIFFERENTIAL_POINT if item.kind == "differential" else LIKERT_POINT
    name = escape(item.id)
    return mark_safe("".join(  # noqa: S308 - every part above is escaped or an int
        point.format(name=name, value=int(value), checked=" checked" if item.value == value else "",
                     label=escape(label))
        for value, label in options))
