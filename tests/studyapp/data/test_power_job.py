"""The Data page's power analysis: a job with progress, the power files and the curve shown."""

from __future__ import annotations

import pytest
from django.urls import reverse

from studyapp.data import jobs
from studyapp.data.analysis import power
from studyapp.models import AuditEntry

pytestmark = pytest.mark.django_db
FETCH = {"HTTP_X_REQUESTED_WITH": "fetch"}
FORM = {"effects": "paper", "participants": "6,12", "simulations": "20", "alpha": "0.05", "target": "0.8",
        "seed": "3"}


def test_power_job_runs_and_shows_the_curve(paper_study, researcher, client, eager):
    client.force_login(researcher)
    page = client.get(reverse("dashboard:data", args=["paper"])).content.decode()
    assert reverse("dashboard:power_start", args=["paper"]) in page and "Power analysis" in page
    started = client.post(reverse("dashboard:power_start", args=["paper"]), FORM, **FETCH)
    assert started.status_code == 202
    job = started.json()
    assert job["kind"] == "power" and job["state"] == "SUCCESS" and job["fraction"] == 1.0
    assert [f["name"] for f in job["files"]] == ["power.csv", "power.json", "power_curve.png"]
    assert set(job["result"]["smallest_n_table2"]) and job["result"]["target"] == 0.8
    curve = client.get(job["view_url"])
    assert curve["Content-Type"] == "image/png"
    assert b"".join(curve.streaming_content).startswith(b"\x89PNG")
    table = client.get(job["files"][0]["url"])
    assert b"power_low" in b"".join(table.streaming_content)
    entry = AuditEntry.objects.get(action="power")
    assert entry.actor == researcher and entry.details["participants"] == [6, 12]
    listed = client.get(reverse("dashboard:data", args=["paper"])).content.decode()
    assert "view curve" in listed


def test_bad_sizes_are_refused_in_words_and_nothing_is_queued(paper_study, researcher, client, eager):
    client.force_login(researcher)
    bad = client.post(reverse("dashboard:power_start", args=["paper"]), {**FORM, "participants": "6,x"}, **FETCH)
    assert bad.status_code == 400
    assert power.BAD_PARTICIPANTS.format(value="6,x") in bad.json()["error"]
    assert jobs.study_jobs(study=paper_study) == []


def test_data_effects_without_data_fail_the_job_with_the_reason(paper_study, researcher, client, eager):
    client.force_login(researcher)
    with pytest.raises(power.PowerError):  # eager mode propagates what a worker would record
        client.post(reverse("dashboard:power_start", args=["paper"]), {**FORM, "effects": "data"}, **FETCH)
    (failed,) = jobs.study_jobs(study=paper_study)
    assert failed.state == "FAILURE"
    assert power.NO_DATA.format(source="collected (non-pilot)", detail=power.NONE_COMPLETED) in failed.error


def test_wizards_cannot_start_a_power_analysis(paper_study, wizard, client, eager):
    client.force_login(wizard)
    assert client.post(reverse("dashboard:power_start", args=["paper"]), FORM).status_code == 403
