"""An experimenter's pause, resume and wizard override are in the study's audit chain, by name."""

from __future__ import annotations

import pytest

from studyapp.audit.verify import audit_verify
from studyapp.live import inputs, lifecycle
from studyapp.models import AuditEntry, Session

pytestmark = pytest.mark.django_db


def test_pause_resume_and_wizard_override_are_audited(redis, participant, wizard, sent):
    session = participant.sessions.get(index=1)
    Session.objects.filter(pk=session.pk).update(status=Session.Status.RUNNING)
    lifecycle.session_pause(session_id=session.pk, reason=lifecycle.PAUSED_BY_EXPERIMENTER, by=wizard)
    lifecycle.session_unpause(session_id=session.pk, reason="resumed by the experimenter", by=wizard)
    inputs.wizard_override(session_id=session.pk, emotion="happy", attention="distracted", actor=wizard)
    entries = AuditEntry.objects.filter(study=participant.study, action__in=[
        "session_pause", "session_unpause", "wizard_override"]).order_by("seq")
    target = f"{participant.code}/1"
    assert [(e.action, e.actor, e.target) for e in entries] == [
        ("session_pause", wizard, target), ("session_unpause", wizard, target), ("wizard_override", wizard, target)]
    assert entries[2].details == {"emotion": "happy", "attention": "distracted"}
    assert audit_verify(study=participant.study)[0].ok
