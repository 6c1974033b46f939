"""The dashboard's "Run pilot": a Celery job with progress, ending in the pilot's report."""

from __future__ import annotations

import pytest
from django.urls import reverse

from studyapp.design.services import ConditionSpec, PersonalitySpec
from studyapp.models import AuditEntry, Participant, Study

FETCH = {"HTTP_ACCEPT": "application/json", "HTTP_X_REQUESTED_WITH": "fetch"}
pytestmark = pytest.mark.django_db(transaction=True)




@pytest.fixture
def one_session_study(db, embedded_redis):
    from studyapp.design import services

    return services.study_create(
        name="Tiny pilot", slug="tiny-pilot", status=Study.Status.OPEN, participants_per_condition=2,
        conditions=[ConditionSpec("speaking", "Speaking", True)],
        personalities=[PersonalitySpec("HE+HA", 0, 1, 1)], sessions_per_participant=1)


def test_run_pilot_button_runs_the_pilot_and_reports(one_session_study, researcher, wizard, client, eager):
    url = reverse("dashboard:pilot_start", args=["tiny-pilot"])
    client.force_login(wizard)
    assert client.post(url, {"participants": 1, "seed": 2}).status_code == 403
    client.force_login(researcher)
    bad = client.post(url, {"participants": 0, "seed": 2}, **FETCH)
    assert bad.status_code == 400 and not Participant.objects.exists()
    job = client.post(url, {"participants": 1, "seed": 2}, **FETCH)
    assert job.status_code == 202
    status = job.json()
    assert status["state"] == "SUCCESS" and status["kind"] == "pilot", status
    assert status["result"]["sessions"] == 1 and status["result"]["valid_boards"] == 1
    assert {"report.html", "table2_poles.csv", "report.zip"} <= {f["name"] for f in status["files"]}
    assert Participant.objects.get().pilot
    assert AuditEntry.objects.filter(action="pilot").exists()
