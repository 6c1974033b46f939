"""Run by test_append_only.py as a subprocess: N processes append to one audit chain at the same instant.

It uses whatever DATABASE_URL says (PostgreSQL or an SQLite file): migrates, creates a study,
releases N processes from a barrier into ``audit_record`` (each appends K entries), then prints
as JSON the chain's verdict and what the database answered to an UPDATE and a DELETE.
"""

from __future__ import annotations

import json
import multiprocessing as mp
import os
import sys

os.environ.setdefault("DJANGO_SETTINGS_MODULE", "studyapp.settings")
PER_PROCESS = 5


def _append(barrier: mp.Barrier, out: mp.Queue, n: int) -> None:
    import django

    django.setup()
    from django.db import connection

    from studyapp.audit.services import audit_record
    from studyapp.models import Study

    study = Study.objects.get(slug="race")
    connection.ensure_connection()
    barrier.wait()
    try:
        for i in range(PER_PROCESS):
            audit_record(actor=f"process:{n}", action="race", study=study, details={"i": i})
        out.put({"ok": n})
    except Exception as exc:  # report, the test decides
        out.put({"crash": repr(exc)})


def _refusal(sql: str) -> str:
    from django.db import connection, transaction

    try:
        with transaction.atomic(), connection.cursor() as cursor:
            cursor.execute(sql)
    except Exception as exc:  # the trigger's refusal, whatever the driver calls it
        return str(exc)
    return ""


def main(n: int) -> None:
    import django

    django.setup()
    from django.core.management import call_command
    from django.db import connections

    from studyapp.audit.verify import audit_verify
    from studyapp.design import services
    from studyapp.models import AuditEntry, Study

    call_command("migrate", verbosity=0)
    study = services.study_create(name="Race", slug="race", seed=1, status=Study.Status.OPEN)
    connections.close_all()
    ctx = mp.get_context("spawn")
    barrier = ctx.Barrier(n)
    out = ctx.Queue()
    procs = [ctx.Process(target=_append, args=(barrier, out, i)) for i in range(n)]
    for p in procs:
        p.start()
    results = [out.get(timeout=120) for _ in procs]
    for p in procs:
        p.join(timeout=60)
    check = audit_verify(study=study)[0]
    seqs = sorted(AuditEntry.objects.filter(study=study).values_list("seq", flat=True))
    print(json.dumps({
        "results": results, "problem": check.problem, "entries": check.entries, "seqs": seqs,
        "update": _refusal("UPDATE studyapp_auditentry SET target = 'forged'"),
        "delete": _refusal("DELETE FROM studyapp_auditentry"),
        "left": AuditEntry.objects.count(),
    }))


if __name__ == "__main__":
    main(int(sys.argv[1]))
