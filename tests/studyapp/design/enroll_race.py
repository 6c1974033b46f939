"""Run by test_concurrency.py as a subprocess: N processes enroll at the same instant.

It uses whatever DATABASE_URL says (PostgreSQL or an SQLite file), migrates, creates the paper's
study, then releases N processes from a barrier into ``participant_enroll`` and prints, as JSON,
the schedule row each one received.
"""

from __future__ import annotations

import json
import multiprocessing as mp
import os
import sys

os.environ.setdefault("DJANGO_SETTINGS_MODULE", "studyapp.settings")


def _enroll(barrier: mp.Barrier, out: mp.Queue) -> None:
    import django

    django.setup()
    from django.db import connection

    from studyapp.design import services
    from studyapp.errors import StudyError
    from studyapp.models import Study

    study = Study.objects.get(slug="race")
    connection.ensure_connection()
    barrier.wait()
    try:
        p = services.participant_enroll(study=study)
        out.put({"code": p.code, "row": p.schedule_row_id, "condition": p.condition.key})
    except StudyError as exc:
        out.put({"error": exc.message})
    except Exception as exc:  # report, the test decides
        out.put({"crash": repr(exc)})


def main(n: int) -> None:
    import django

    django.setup()
    from django.core.management import call_command

    from studyapp.design import services
    from studyapp.models import Study

    call_command("migrate", verbosity=0)
    services.study_create(name="Race", slug="race", seed=1, status=Study.Status.OPEN,
                          participants_per_condition=n)
    from django.db import connections

    connections.close_all()
    ctx = mp.get_context("spawn")
    barrier = ctx.Barrier(n)
    out = ctx.Queue()
    procs = [ctx.Process(target=_enroll, args=(barrier, out)) for _ in range(n)]
    for p in procs:
        p.start()
    results = [out.get(timeout=120) for _ in procs]
    for p in procs:
        p.join(timeout=60)
    print(json.dumps(results))


if __name__ == "__main__":
    main(int(sys.argv[1]))
