"""The dashboard's Personality Generator banner (shown on every dashboard page until the model exists)."""

from __future__ import annotations

from django import template

from studyapp import roles
from studyapp.views.generator import generator_banner_state

register = template.Library()


@register.inclusion_tag("studyapp/generator/banner.html", takes_context=True)
def generator_banner(context: template.Context) -> dict[str, object]:
    """The banner's first state; ``generator_banner.js`` keeps it up to date."""
    request = context.get("request")
    user = getattr(request, "user", None)
    return {**generator_banner_state(), "csrf_token": context.get("csrf_token"),
            "can_retry": user is not None and roles.can_design(user),
            "next": request.get_full_path() if request is not None else "/dashboard/"}
