"""The dashboard's Personality Generator banner: progress in words while the model trains, the
failure said plainly with a retry, nothing once the model exists."""

from __future__ import annotations

import pytest
from django.urls import reverse

from cognition.generator import store
from studyapp.infra import model_training as mt
from tests.studyapp.infra.test_model_training import holding_lock

pytestmark = pytest.mark.django_db


@pytest.fixture
def fresh_var(tmp_path, monkeypatch):
    """A var/ of its own with no model in it (the status file and the model directory)."""
    monkeypatch.setenv("PERSONALAB_VAR_DIR", str(tmp_path))
    monkeypatch.setattr(store, "DEFAULT_MODEL_DIR", tmp_path / "models" / "generator")
    return tmp_path


def test_the_banner_shows_the_training_progress_on_every_dashboard_page(client, researcher, fresh_var):
    mt.write_status(mt.TrainingStatus(state="training", fraction=0.4, eta_s=70.0))
    with holding_lock(mt.status_path().with_name(mt.LOCK_FILE)):  # a training process is alive
        client.force_login(researcher)
        for url in (reverse("dashboard:study_list"), reverse("dashboard:monitor")):
            page = client.get(url).content.decode()
            assert "The robot&#x27;s Personality Generator is being trained: 40 % (about 1 min left)" in page
            assert 'id="generator-banner"' in page and "data-generator-progress" in page
        polled = client.get(reverse("dashboard:generator_status")).json()
        assert polled["state"] == "training" and polled["fraction"] == 0.4 and not polled["retry"]


def test_a_failed_training_is_said_in_words_and_offers_a_retry(client, researcher, fresh_var, eager):
    env = {"PERSONALAB_VAR_DIR": str(fresh_var)}
    mt.write_status(mt.TrainingStatus(state="failed", error="OSError: No space left on device"), env)
    client.force_login(researcher)
    page = client.get(reverse("dashboard:study_list")).content.decode()
    assert "Training the robot&#x27;s Personality Generator failed: OSError: No space left on device" in page
    assert "participants are told the robot is not available" in page
    assert "Train it again" in page and "data-generator-retry hidden" not in page
    # The retry queues the job; a training process already holding the lock keeps the job from training twice.
    with holding_lock(mt.status_path().with_name(mt.LOCK_FILE)):
        response = client.post(reverse("dashboard:generator_retry"), {"next": reverse("dashboard:monitor")})
    assert response.status_code == 302 and response.url == reverse("dashboard:monitor")
    assert mt.training_status(env).state == "queued"


def test_an_observer_sees_the_banner_but_cannot_retry(client, observer, fresh_var):
    mt.write_status(mt.TrainingStatus(state="failed", error="boom"))
    client.force_login(observer)
    page = client.get(reverse("dashboard:study_list")).content.decode()
    assert "failed: boom" in page and "data-generator-retry hidden" in page
    assert client.post(reverse("dashboard:generator_retry")).status_code == 403


def test_no_banner_once_the_model_exists(client, researcher, fresh_var):
    model = fresh_var / "models" / "generator"
    model.mkdir(parents=True)
    (model / store.MANIFEST_FILE).write_text("{}")
    (model / store.WEIGHTS_FILE).write_bytes(b"")
    client.force_login(researcher)
    assert 'id="generator-banner"' not in client.get(reverse("dashboard:study_list")).content.decode()
    assert client.get(reverse("dashboard:generator_status")).json() == {
        "state": "ready", "text": "", "fraction": 0.0, "retry": False}
