"""Thematic coding: codebook with symmetric opposites, audited assignments, the page, Table 6."""

from __future__ import annotations

import pytest
from django.urls import reverse

from studyapp.data.analysis import compute_tables
from studyapp.data.coding import services as coding_services
from studyapp.data.report_input import report_input
from studyapp.design import services
from studyapp.errors import StudyError
from studyapp.models import AuditEntry, CodeAssignment, CodebookEntry, Session, Study
from tests.studyapp.data_helpers import collect

pytestmark = pytest.mark.django_db


@pytest.fixture
def study(paper_study):
    return collect(paper_study, participants=4)


def _session(code: str, index: int) -> Session:
    return Session.objects.get(participant__code=code, index=index)


def test_opposites_are_symmetric_and_relinked(study, researcher):
    slow = coding_services.code_create(study=study, code="Slow", opposite="fast", category="Robot", actor=researcher)
    fast = CodebookEntry.objects.get(study=study, code="fast")
    assert slow.code == "slow" and slow.opposite == fast and fast.opposite == slow and fast.category == "Robot"
    coding_services.code_update(entry=slow, label="Slow", category="Robot", opposite="quick", actor=researcher)
    fast.refresh_from_db()
    slow.refresh_from_db()
    assert fast.opposite is None and slow.opposite.code == "quick" and slow.opposite.opposite == slow
    other = coding_services.code_create(study=study, code="careful", opposite="quick", actor=researcher)
    slow.refresh_from_db()
    assert slow.opposite is None and other.opposite.code == "quick" and other.opposite.opposite == other
    with pytest.raises(StudyError, match="already has"):
        coding_services.code_create(study=study, code="slow", actor=researcher)
    with pytest.raises(StudyError, match="own opposite"):
        coding_services.code_create(study=study, code="odd", opposite="odd", actor=researcher)
    with pytest.raises(StudyError, match="lowercase"):
        coding_services.code_create(study=study, code="no spaces", actor=researcher)
    assert AuditEntry.objects.filter(action="code_create").count() == 2
    assert AuditEntry.objects.filter(action="code_update").count() == 1


def test_assign_is_audited_idempotent_and_checked(study, researcher):
    slow = coding_services.code_create(study=study, code="slow", actor=researcher)
    session = _session("P001", 1)
    first = coding_services.code_assign(session=session, entry=slow, coder=researcher)
    again = coding_services.code_assign(session=session, entry=slow, coder=researcher)
    assert first.pk == again.pk and first.coder == researcher
    entry = AuditEntry.objects.get(action="code_assign")
    assert entry.actor == researcher and entry.target == "P001/1" and len(entry.data_hash) == 64
    assert coding_services.code_unassign(session=session, entry=slow, coder=researcher)
    assert not coding_services.code_unassign(session=session, entry=slow, coder=researcher)
    assert AuditEntry.objects.filter(action="code_unassign").count() == 1
    other = services.study_create(name="Other", slug="other", status=Study.Status.OPEN)
    foreign = coding_services.code_create(study=other, code="slow", actor=researcher)
    with pytest.raises(StudyError, match="another study"):
        coding_services.code_assign(session=session, entry=foreign, coder=researcher)
    fresh = services.participant_enroll(study=study).sessions.first()
    with pytest.raises(StudyError, match="no submitted open answer"):
        coding_services.code_assign(session=fresh, entry=slow, coder=researcher)


def _page(client, study, **query):
    return client.get(reverse("dashboard:coding", args=[study.slug]), query)


def test_page_codes_counts_and_escapes(study, researcher, client):
    client.force_login(researcher)
    url = reverse("dashboard:code_save", args=[study.slug])
    client.post(url, {"code": "slow", "opposite": "fast", "category": "Robot perception"})
    s1, s2 = _session("P001", 1), _session("P003", 2)
    for s in (s1, s2):
        response = client.post(reverse("dashboard:code_assign", args=[study.slug]),
                               {"session": s.pk, "code": "slow", "mode": "list", "blind": "1"})
        assert response.status_code == 302 and "blind=1" in response["Location"]
    page = _page(client, study)
    body = page.content.decode()
    assert page.status_code == 200
    assert 'data-count="2"' in body and 'data-count="0"' in body  # slow 2, fast 0
    assert CodeAssignment.objects.filter(code__code="slow").count() == 2
    assert "<script>alert" not in body
    assert "&lt;script&gt;alert(&#x27;x&#x27;)&lt;/script&gt; weird robot" in body
    client.post(reverse("dashboard:code_unassign", args=[study.slug]), {"session": s2.pk, "code": "slow"})
    assert 'data-count="1"' in _page(client, study).content.decode()


def test_blind_hides_personality_and_condition(study, researcher, client):
    client.force_login(researcher)
    seen = _page(client, study).content.decode()
    blind = _page(client, study, blind="1").content.decode()
    label = _session("P001", 1).personality.label
    assert f"<td>{label}</td>" in seen and "P001 / 1" in seen
    assert f"<td>{label}</td>" not in blind and "P001 / 1" not in blind and "not_speaking" not in blind
    one = _page(client, study, mode="one", i="2", blind="1").content.decode()
    assert "Answer 2 of 12" in one and one.count('data-session="') == 1


def test_codes_feed_table6_with_opposites_cancelled(study, researcher):
    slow = coding_services.code_create(study=study, code="slow", opposite="fast", category="Robot", actor=researcher)
    fast = CodebookEntry.objects.get(code="fast")
    sessions = list(Session.objects.filter(participant__study=study, participant__pilot=False))
    for s in sessions:
        coding_services.code_assign(session=s, entry=slow, coder=researcher)
    cancelled = _session("P001", 1)
    coding_services.code_assign(session=cancelled, entry=fast, coder=researcher)
    data = report_input(study=study, min_theme_count=1)
    assert set(data.codes.code) == {"slow", "fast"}
    table6 = compute_tables(data).table6
    wide = data.scores_wide[~data.scores_wide.excluded]
    for row in table6[table6.code == "slow"].itertuples():
        trait = {"conscientiousness": "w_c", "extraversion": "w_e", "agreeableness": "w_a"}[row.trait]
        high = row.pole.startswith("H")
        part = wide[(wide.condition == row.condition) & ((wide[trait] >= 1 / 3) if high else (wide[trait] <= -1 / 3))]
        n_fast = int(((part.participant == "P001") & (part.session_index == 1)).sum())
        assert row.n == len(part) and row.n_opposite == n_fast and row.n_net == len(part) - n_fast
    assert (table6.code == "slow").sum() >= 4


def test_page_shows_the_table6_preview(study, researcher, client):
    slow = coding_services.code_create(study=study, code="slow", opposite="fast", actor=researcher)
    fast = CodebookEntry.objects.get(code="fast")
    for s in Session.objects.filter(participant__study=study, participant__pilot=False):
        coding_services.code_assign(session=s, entry=fast if s.pk % 4 == 0 else slow, coder=researcher)
    client.force_login(researcher)
    body = _page(client, study, themes="1").content.decode()
    expected = compute_tables(report_input(study=study, min_theme_count=1)).table6
    assert "Table 6 preview" in body and len(expected) > 0
    for row in expected.itertuples():
        assert f'data-theme="{row.pole}-{row.condition}-{row.code}"' in body
    assert "<h2>Table 6 preview</h2>" not in _page(client, study).content.decode()


def test_assign_and_next_in_one_by_one_mode(study, researcher, client):
    coding_services.code_create(study=study, code="slow", actor=researcher)
    client.force_login(researcher)
    page = _page(client, study, mode="one", i="3", blind="1").content.decode()
    assert "Assign &amp; next" in page
    session_id = int(page.split('data-session="')[1].split('"')[0])
    response = client.post(reverse("dashboard:code_assign", args=[study.slug]),
                           {"session": session_id, "code": "slow", "mode": "one", "i": "3", "blind": "1",
                            "advance": "1"})
    assert "i=4" in response["Location"] and "blind=1" in response["Location"]
    assert CodeAssignment.objects.get().session_id == session_id


def test_only_a_code_nobody_was_given_can_be_removed(study, researcher, observer, client):
    slow = coding_services.code_create(study=study, code="slow", opposite="fast", actor=researcher)
    coding_services.code_assign(session=_session("P001", 1), entry=slow, coder=researcher)
    url = reverse("dashboard:code_delete", args=[study.slug])
    client.force_login(observer)
    assert client.post(url, {"code": "fast"}).status_code == 403
    client.force_login(researcher)
    page = client.post(url, {"code": "slow"}, follow=True).content.decode()
    assert "given to 1 answer(s)" in page and CodebookEntry.objects.filter(code="slow").exists()
    page = client.post(url, {"code": "fast", "mode": "one", "i": "3"}, follow=True).content.decode()
    assert "removed from the codebook" in page and not CodebookEntry.objects.filter(code="fast").exists()
    slow.refresh_from_db()
    assert slow.opposite is None  # unlinked, not removed
    assert "no such code" in client.post(url, {"code": "fast"}, follow=True).content.decode()
    assert "no such code" in client.post(url, {"code": "<script>"}, follow=True).content.decode()
    entry = AuditEntry.objects.get(action="code_delete")
    assert entry.target == "fast" and entry.details["opposite"] == "slow"
    coding_services.code_create(study=study, code="unused", actor=researcher)
    body = _page(client, study).content.decode()
    delete_forms = body.count(f'action="{url}"')
    assert delete_forms == 1  # "unused" may go; "slow" is given, so it has no Remove button


def test_a_code_removed_meanwhile_is_said_so_not_a_crash(study, researcher):
    """Two researchers: one removes a code while the other, with the page still open, gives it."""
    stale = coding_services.code_create(study=study, code="typo", actor=researcher)
    CodebookEntry.objects.filter(pk=stale.pk).delete()  # the colleague's removal
    with pytest.raises(StudyError, match="no longer in the codebook"):
        coding_services.code_assign(session=_session("P001", 1), entry=stale, coder=researcher)
    with pytest.raises(StudyError, match="no longer in the codebook"):
        coding_services.code_delete(entry=stale, actor=researcher)
    assert not CodeAssignment.objects.exists()
