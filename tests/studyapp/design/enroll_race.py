"""Run by the concurrency tests as a subprocess: N processes enroll (or join) at the same instant.

It uses whatever DATABASE_URL says (PostgreSQL or an SQLite file), migrates, creates the paper's
study, then releases N processes from a barrier into ``participant_enroll`` — or, in ``join`` mode,
into the public link's ``participant_join`` with a panel id each (``join-same-id``: all with one
id) against ``ROWS`` rows per condition — and prints, as JSON, what each one received.
"""

from __future__ import annotations

import json
import multiprocessing as mp
import os
import sys

os.environ.setdefault("DJANGO_SETTINGS_MODULE", "studyapp.settings")


def _arrive(study, mode: str, i: int):  # noqa: ANN001, ANN202 - runs after django.setup()
    from studyapp.design import services
    from studyapp.journey.public_link import Arrival, participant_join

    if mode == "enroll":
        return services.participant_enroll(study=study)
    panel_id = "SAME" if mode == "join-same-id" else f"PID{i:03d}"
    return participant_join(study=study, arrival=Arrival(panel_id=panel_id))


def _enroll(barrier: mp.Barrier, out: mp.Queue, mode: str = "enroll", i: int = 0) -> None:
    import django

    django.setup()
    from django.db import connection

    from studyapp.errors import StudyError
    from studyapp.models import Study

    study = Study.objects.get(slug="race")
    connection.ensure_connection()
    barrier.wait()
    try:
        p = _arrive(study, mode, i)
        out.put({"code": p.code, "row": p.schedule_row_id, "condition": p.condition.key, "panel_id": p.panel_id})
    except StudyError as exc:
        out.put({"error": exc.message})
    except Exception as exc:  # report, the test decides
        out.put({"crash": repr(exc)})


def main(n: int, mode: str = "enroll", rows: int = 0) -> None:
    import django

    django.setup()
    from django.core.management import call_command

    from studyapp.design import services
    from studyapp.models import Study

    call_command("migrate", verbosity=0)
    study = services.study_create(name="Race", slug="race", seed=1, status=Study.Status.OPEN,
                                  participants_per_condition=rows or n)
    if mode != "enroll":
        from studyapp.journey.public_link import study_join_link_set

        Study.objects.filter(pk=study.pk).update(panel="prolific")
        study_join_link_set(study=study, enabled=True, actor="race")
    from django.db import connections

    connections.close_all()
    ctx = mp.get_context("spawn")
    barrier = ctx.Barrier(n)
    out = ctx.Queue()
    procs = [ctx.Process(target=_enroll, args=(barrier, out, mode, i)) for i in range(n)]
    for p in procs:
        p.start()
    results = [out.get(timeout=900) for _ in procs]  # 50 spawned Django processes on 2 cores take a while
    for p in procs:
        p.join(timeout=60)
    print(json.dumps(results))


if __name__ == "__main__":
    main(int(sys.argv[1]), *(sys.argv[2:3] or ["enroll"]), *[int(a) for a in sys.argv[3:4]])
