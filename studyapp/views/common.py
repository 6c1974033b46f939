"""What every dashboard view shares: turning a study slug from the URL into a study, or a 404."""

from __future__ import annotations

from django.http import Http404

from studyapp.design import selectors
from studyapp.errors import StudyError
from studyapp.models import Study


def study_or_404(slug: str) -> Study:
    """The study of a URL; an unknown slug is a 404 that says which slug was not found."""
    try:
        return selectors.study_get(slug=slug)
    except StudyError as exc:
        raise Http404(exc.message) from exc
