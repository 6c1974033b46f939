"""Data page, report/export jobs (Celery eager), downloads, audit log page and access control."""

from __future__ import annotations

import io
import uuid
import zipfile

import pytest
from django.urls import reverse

from studyapp import tasks
from studyapp.data import jobs
from studyapp.models import AuditEntry
from tests.studyapp.data_helpers import collect

pytestmark = pytest.mark.django_db
FETCH = {"HTTP_X_REQUESTED_WITH": "fetch"}




@pytest.fixture
def study(paper_study):
    return collect(paper_study, participants=4)


def _urls(slug: str) -> dict[str, str]:
    job = str(uuid.uuid4())
    return {
        "data": reverse("dashboard:data", args=[slug]),
        "export": reverse("dashboard:export_start", args=[slug]),
        "report": reverse("dashboard:report_start", args=[slug]),
        "status": reverse("dashboard:job_status", args=[slug, job]),
        "file": reverse("dashboard:job_file", args=[slug, job, "export.zip"]),
        "coding": reverse("dashboard:coding", args=[slug]),
        "assign": reverse("dashboard:code_assign", args=[slug]),
        "code_save": reverse("dashboard:code_save", args=[slug]),
        "audit": reverse("dashboard:audit_log", args=[slug]),
    }


@pytest.mark.parametrize("name", ["data", "export", "report", "status", "file", "coding", "assign", "code_save",
                                  "audit"])
def test_wizards_and_observers_get_403_anonymous_login(paper_study, wizard, observer, client, name):
    url = _urls(paper_study.slug)[name]
    post = name in ("export", "report", "assign", "code_save")
    call = client.post if post else client.get
    anonymous = call(url)
    assert anonymous.status_code == 302 and "/accounts/login/" in anonymous["Location"]
    for user in (wizard, observer):
        client.force_login(user)
        assert call(url).status_code == 403
    assert not AuditEntry.objects.filter(action__in=["export", "report"]).exists()


def test_study_detail_links_for_researchers_only(paper_study, researcher, wizard, client):
    client.force_login(wizard)
    assert _urls("paper")["data"] not in client.get(reverse("dashboard:study_detail", args=["paper"])).content.decode()
    client.force_login(researcher)
    body = client.get(reverse("dashboard:study_detail", args=["paper"])).content.decode()
    assert _urls("paper")["data"] in body and _urls("paper")["audit"] in body


def test_report_job_runs_and_shows_the_report(study, researcher, client, eager):
    client.force_login(researcher)
    started = client.post(_urls("paper")["report"], {"include_pilot": "on"}, **FETCH)
    assert started.status_code == 202
    job = started.json()
    assert job["state"] == "SUCCESS" and job["done"] and job["fraction"] == 1.0
    status = client.get(job["status_url"]).json()
    names = {f["name"] for f in status["files"]}
    assert {"report.html", "report.pdf", "table2_poles.csv", "figure_boxplots.png", "report.zip"} <= names
    view = client.get(status["view_url"])
    html = b"".join(view.streaming_content).decode()
    assert view["Content-Type"].startswith("text/html") and "default-src 'none'" in view["Content-Security-Policy"]
    assert status["result"]["data_sha256"] in html
    pdf = client.get(next(f["url"] for f in status["files"] if f["name"] == "report.pdf"))
    assert "attachment" in pdf["Content-Disposition"] and b"".join(pdf.streaming_content).startswith(b"%PDF")
    entry = AuditEntry.objects.get(action="report")
    assert entry.actor == researcher and entry.details["include_pilot"] is True
    assert entry.details["data_sha256"] == status["result"]["data_sha256"]
    page = client.get(_urls("paper")["data"]).content.decode()
    assert status["view_url"].replace("&", "&amp;") in page and "js/jobs.js" in page


def test_report_form_has_the_dropouts_checkbox_and_passes_it_on(study, researcher, client, eager):
    client.force_login(researcher)
    page = client.get(_urls("paper")["data"]).content.decode()
    assert 'name="include_dropouts"' in page and "dropped out" in page
    job = client.post(_urls("paper")["report"], {"include_dropouts": "on"}, **FETCH).json()
    assert job["state"] == "SUCCESS"
    entry = AuditEntry.objects.get(action="report")
    assert entry.details["include_dropouts"] is True and entry.details["include_pilot"] is False


def test_export_job_zip_download(study, researcher, client, eager):
    client.force_login(researcher)
    job = client.post(_urls("paper")["export"], {"include_excluded": "on"}, **FETCH).json()
    assert job["state"] == "SUCCESS"
    response = client.get(job["files"][0]["url"])
    assert response.streaming and "paper-export.zip" in response["Content-Disposition"]
    archive = zipfile.ZipFile(io.BytesIO(b"".join(response.streaming_content)))
    names = set(archive.namelist())
    assert {"scores_wide.csv", "codes.csv", "codebook.csv", "data.sav"} <= names
    assert archive.read("scores_wide.csv").decode().count("\n") == 13  # header + 12 sessions incl. the excluded
    entry = AuditEntry.objects.get(action="export")
    assert entry.actor == researcher and entry.details["include_excluded"] is True
    assert entry.details["data_sha256"] == job["result"]["data_sha256"]


def test_job_without_js_redirects_and_other_study_is_404(study, researcher, client, eager):
    from studyapp.design import services
    from studyapp.models import Study

    client.force_login(researcher)
    assert client.post(_urls("paper")["export"]).status_code == 302
    job = jobs.study_jobs(study=study)[0]
    services.study_create(name="Other", slug="other", status=Study.Status.OPEN)
    assert client.get(reverse("dashboard:job_status", args=["other", job.id])).status_code == 404
    assert client.get(reverse("dashboard:job_file", args=["paper", job.id, "status.json"])).status_code == 404
    assert client.get(reverse("dashboard:job_file", args=["paper", job.id, "..%2Fx"])).status_code == 404
    assert client.get(_urls("paper")["status"]).status_code == 404


def test_task_is_idempotent_and_records_failure(study, researcher, eager):
    status = jobs.job_create(kind="export", study=study, user=researcher, params={})
    first = tasks.build_export.apply(args=(study.pk, False, False, researcher.pk), task_id=status.id).get()
    again = tasks.build_export.apply(args=(study.pk, False, False, researcher.pk), task_id=status.id).get()
    assert first["state"] == again["state"] == "SUCCESS"
    assert AuditEntry.objects.filter(action="export").count() == 1
    broken = jobs.job_create(kind="report", study=study, user=researcher, params={})
    with pytest.raises(Exception, match="DoesNotExist|matching query"):
        tasks.build_report.apply(args=(999999, False, researcher.pk), task_id=broken.id).get()
    failed = jobs.job_status(job_id=broken.id)
    assert failed.state == "FAILURE" and failed.done and "DoesNotExist" in failed.error


def test_progress_goes_to_celery_backend_outside_eager(study, researcher, eager, monkeypatch):
    seen: list[dict] = []
    status = jobs.job_create(kind="export", study=study, user=researcher, params={})

    class FakeRequest:
        is_eager = False

    class FakeTask:
        request = FakeRequest()

        def update_state(self, state: str, meta: dict) -> None:
            seen.append({"state": state, **meta})

    jobs.export_job_run(job_id=status.id, study_id=study.pk, include_pilot=False, include_excluded=False,
                        user_id=researcher.pk, progress=tasks._job_progress(FakeTask()))
    assert seen and all(s["state"] == "PROGRESS" for s in seen)
    assert seen[-1]["fraction"] >= 0.9 and {"fraction", "message"} <= set(seen[0])


def test_audit_log_page_lists_and_filters(study, researcher, client):
    client.force_login(researcher)
    body = client.get(_urls("paper")["audit"]).content.decode()
    assert "response_submit" in body and "participant_enroll" in body and "participant:P001" in body
    filtered = client.get(_urls("paper")["audit"], {"action": "response_submit"}).content.decode()
    assert 'data-action="participant_enroll"' not in filtered and 'data-action="response_submit"' in filtered
    entry = AuditEntry.objects.filter(study=study, action="response_submit").first()
    assert entry.data_hash[:12] in filtered


def test_broker_down_is_a_failed_job_not_a_500(study, researcher, client, settings, tmp_path, monkeypatch):
    from kombu.exceptions import OperationalError

    settings.PERSONALAB_JOBS_DIR = str(tmp_path / "jobs")

    def down(*args: object, **kwargs: object) -> None:
        raise OperationalError("Error 111 connecting to redis")

    monkeypatch.setattr(tasks.build_report, "apply_async", down)
    client.force_login(researcher)
    job = client.post(_urls("paper")["report"], **FETCH).json()
    assert job["state"] == "FAILURE" and job["done"] and "not reachable" in job["error"]
    assert client.get(job["status_url"]).json()["state"] == "FAILURE"


def test_every_data_action_lands_in_the_audit_log(study, researcher, client, eager):
    from questionnaires import services as q
    from questionnaires.models import Response
    from studyapp.data.coding import services as coding_services
    from studyapp.models import Session

    q.response_exclude(response=Response.objects.filter(session__participant__code="P001").first(),
                       reason="fell asleep", actor=researcher)
    entry = coding_services.code_create(study=study, code="slow", actor=researcher)
    coding_services.code_assign(session=Session.objects.get(participant__code="P001", index=1), entry=entry,
                                coder=researcher)
    client.force_login(researcher)
    client.post(_urls("paper")["export"], **FETCH)
    client.post(_urls("paper")["report"], **FETCH)
    body = client.get(_urls("paper")["audit"]).content.decode()
    for action in ("response_submit", "response_exclude", "code_create", "code_assign", "export", "report"):
        assert f'data-action="{action}"' in body, action
    for e in AuditEntry.objects.filter(study=study, action__in=["response_exclude", "code_assign", "export",
                                                                "report"]):
        assert e.actor == researcher and len(e.data_hash) == 64


def test_every_download_and_inline_view_is_audited(study, researcher, client, eager):
    client.force_login(researcher)
    job = client.post(_urls("paper")["report"], **FETCH).json()
    pdf = next(f["url"] for f in job["files"] if f["name"] == "report.pdf")
    client.get(pdf)
    client.get(job["view_url"])
    downloads = list(AuditEntry.objects.filter(action="download").order_by("seq"))
    assert [(d.actor, d.details["file"], d.details["inline"]) for d in downloads] == [
        (researcher, "report.pdf", False), (researcher, "report.html", True)]
    assert downloads[0].target == f"report/{job['id']}/report.pdf" and downloads[0].study == study


def test_audit_log_page_says_whether_the_chain_is_intact(study, researcher, client):
    from django.db import connection

    from studyapp.audit import append_only

    client.force_login(researcher)
    n = AuditEntry.objects.filter(study=study).count()
    assert f"Hash chain: {n} entries, intact." in client.get(_urls("paper")["audit"]).content.decode()
    edited = AuditEntry.objects.filter(study=study, action="response_submit").order_by("seq").first()
    append_only.remove(connection)
    AuditEntry.objects.filter(pk=edited.pk).update(target="forged")
    append_only.install(connection)
    body = client.get(_urls("paper")["audit"]).content.decode()
    assert f"broken — entry #{edited.seq} of study:{study.pk} (id {edited.pk}, response_submit" in body
