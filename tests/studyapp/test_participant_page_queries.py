"""What a participant's page costs the database once the participant is in the questionnaire: how
many queries, and how many times it takes SQLite's single write lock (each taking queues behind
every other participant's writes, so that count is what the pages' p95 under load follows)."""

from __future__ import annotations

import json

import pytest
from django.db import connection
from django.test import Client
from django.test.utils import CaptureQueriesContext

from studyapp.bench.load import INSTRUMENT_RE, ITEM_RE, SESSION_RE, prepare

PAGE_QUERIES, AUTOSAVE_QUERIES, SUBMIT_QUERIES, FIRST_PAGE_QUERIES = 7, 10, 24, 16
#: statements an autosave runs while it holds the write lock (the session's and the response's state,
#: the item's draft, its write): the reads that need no lock come before BEGIN
AUTOSAVE_LOCKED_STATEMENTS = 4


def write_lock_takings(sql: list[str]) -> int:
    """BEGIN IMMEDIATE, plus each write statement run outside a transaction (autocommit)."""
    takings, in_transaction = 0, False
    for statement in (s.lstrip().upper() for s in sql):
        if statement.startswith("BEGIN"):
            takings, in_transaction = takings + 1, True
        elif statement.startswith(("COMMIT", "ROLLBACK")) and not statement.startswith("ROLLBACK TO"):
            in_transaction = False
        elif not in_transaction and statement.startswith(("INSERT", "UPDATE", "DELETE", "REPLACE")):
            takings += 1
    return takings


def statements_under_the_lock(sql: list[str]) -> int:
    """How many statements ran between BEGIN and COMMIT/ROLLBACK (the time other writers wait)."""
    count, in_transaction = 0, False
    for statement in (s.lstrip().upper() for s in sql):
        if statement.startswith("BEGIN"):
            in_transaction = True
        elif statement.startswith(("COMMIT", "ROLLBACK")) and not statement.startswith("ROLLBACK TO"):
            in_transaction = False
        elif in_transaction:
            count += 1
    return count


def test_counting_write_lock_takings():
    assert write_lock_takings(["SELECT 1", "UPDATE p SET x=1", "BEGIN IMMEDIATE", "INSERT INTO a VALUES (1)",
                               "UPDATE b SET y=2", "COMMIT", "INSERT INTO v VALUES (2)"]) == 3


def test_counting_statements_under_the_lock():
    assert statements_under_the_lock(["SELECT 1", "BEGIN IMMEDIATE", "SELECT 2", "UPDATE b SET y=2", "COMMIT",
                                      "SELECT 3"]) == 2


def _measure(client: Client, fn, under_lock: list[int] | None = None) -> tuple[int, int, int]:
    with CaptureQueriesContext(connection) as ctx:
        status = fn().status_code
    sql = [q["sql"] for q in ctx.captured_queries]
    if under_lock is not None:
        under_lock.append(statements_under_the_lock(sql))
    return status, len(sql), write_lock_takings(sql)


@pytest.mark.django_db(transaction=True)
def test_a_reopened_questionnaire_page_and_an_autosave_take_the_write_lock_once():
    token = prepare(1)[0]
    client = Client()
    first = client.get(f"/p/{token}/", follow=True)
    url = first.redirect_chain[-1][0]
    html = first.content.decode()
    items = ITEM_RE.findall(html)
    values = {item: 5 if item.endswith("_attention") else 3 for item in items}
    def body(chosen: list[str]) -> str:
        return json.dumps({"session": int(SESSION_RE.search(html).group(1)),
                           "instrument": INSTRUMENT_RE.search(html).group(1),
                           "answers": [{"item": item, "value": values[item], "ms": 800} for item in chosen]})

    status, queries, takings = _measure(client, lambda: client.get(url))
    assert status == 200 and takings == 1, "only the page view is written; the response is only read"
    assert queries <= PAGE_QUERIES, f"{queries} queries for the questionnaire page"
    under_lock: list[int] = []
    status, queries, takings = _measure(client, lambda: client.post(
        f"/p/{token}/answer/", data=body(items[:1]), content_type="application/json"), under_lock)
    assert status == 200 and takings == 1, "one transaction; being seen a moment ago writes nothing"
    assert queries <= AUTOSAVE_QUERIES, f"{queries} queries for an autosave"
    assert under_lock == [AUTOSAVE_LOCKED_STATEMENTS], "only the state the write needs is read under the lock"
    assert _measure(client, lambda: client.get("/"))[1:] == (0, 0)  # the bench's trivial view
    assert client.post(f"/p/{token}/answer/", data=body(items[1:]), content_type="application/json").status_code == 200
    form = {"action": "submit", **{f"item_{item}": str(v) for item, v in values.items()}}
    status, queries, takings = _measure(client, lambda: client.post(url, data=form))
    assert status == 302 and takings == 1, "drafts already autosaved: only the submit takes the write lock"
    assert queries <= SUBMIT_QUERIES, f"{queries} queries to submit answers already autosaved"


@pytest.mark.django_db(transaction=True)
def test_a_first_opened_questionnaire_page_takes_the_write_lock_once():
    """Creating the response (its stored order and wording) and the page view share one transaction."""
    token = prepare(1)[0]
    client = Client()
    url = client.get(f"/p/{token}/")["Location"]
    status, queries, takings = _measure(client, lambda: client.get(url))
    assert status == 200 and takings == 1
    assert queries <= FIRST_PAGE_QUERIES, f"{queries} queries for the questionnaire page opened the first time"
