"""The answer points rendered in Python: the same HTML the template loop gave, escaped, draft checked."""

from __future__ import annotations

import re

from django.template import Context, Template

from questionnaires.selectors import ItemView
from questionnaires.templatetags.scale_tags import scale_points

OPTIONS = [(1, "Disagree strongly"), (2, "Disagree <a little>"), (3, "Neither")]
#: the loops the tag replaced, as the questionnaire template had them
LIKERT_LOOP = ('{% for value, label in options %}<label class="q-option"><input type="radio" name="item_{{ item.id }}" '
               'value="{{ value }}" required{% if item.value == value %} checked{% endif %}><span class="q-value">'
               '{{ value }}</span><span class="q-label">{{ label }}</span></label>{% endfor %}')
DIFFERENTIAL_LOOP = ('{% for value, label in options %}<label class="q-point"><input type="radio" '
                     'name="item_{{ item.id }}" value="{{ value }}" required{% if item.value == value %} checked'
                     '{% endif %}><span>{{ value }}</span></label>{% endfor %}')


def item(kind: str = "likert", value: int | None = None, item_id: str = "bfi10_3") -> ItemView:
    return ItemView(position=3, id=item_id, kind=kind, text="t", left="", right="", value=value, answer_text="",
                    max_length=0)


def loop(source: str, it: ItemView) -> str:
    return Template(source).render(Context({"item": it, "options": OPTIONS}))


def test_the_same_html_as_the_template_loop_for_both_kinds_with_and_without_a_draft():
    for value in (None, 2):
        assert scale_points(item(value=value), OPTIONS) == loop(LIKERT_LOOP, item(value=value))
        differential = item("differential", value)
        assert scale_points(differential, OPTIONS) == loop(DIFFERENTIAL_LOOP, differential)


def test_the_draft_is_checked_and_nothing_else():
    html = scale_points(item(value=3), OPTIONS)
    assert re.findall(r'value="(\d)" required checked', html) == ["3"] and html.count("checked") == 1


def test_ids_and_labels_are_escaped():
    html = scale_points(item(item_id='x"><script>'), OPTIONS)
    assert "<script>" not in html and "&lt;a little&gt;" in html and 'name="item_x&quot;&gt;&lt;script&gt;"' in html
