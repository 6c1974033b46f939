"""Database triggers that refuse UPDATE and DELETE on the audit table, per database vendor.

Installed by migration 0007_issue16b_audit_chain. A wholesale wipe of the database (``flush``:
TRUNCATE on PostgreSQL, which row triggers do not see) stays possible; editing or removing an
entry does not.
"""

from __future__ import annotations

from typing import Any

TABLE = "studyapp_auditentry"
REFUSED = "the audit log is append-only"

_SQLITE_TRIGGERS = {
    f"{TABLE}_no_update": "UPDATE",
    f"{TABLE}_no_delete": "DELETE",
}
_PG_FUNCTION = "studyapp_audit_append_only"
_PG_TRIGGER = f"{TABLE}_append_only"


def install_sql(vendor: str) -> list[str]:
    """The statements that create the triggers on this vendor (none on a vendor we do not know)."""
    if vendor == "sqlite":
        return [
            f"CREATE TRIGGER IF NOT EXISTS {name} BEFORE {op} ON {TABLE} "
            f"BEGIN SELECT RAISE(ABORT, '{REFUSED}: {op} refused'); END"
            for name, op in _SQLITE_TRIGGERS.items()
        ]
    if vendor == "postgresql":
        return [
            f"CREATE OR REPLACE FUNCTION {_PG_FUNCTION}() RETURNS trigger LANGUAGE plpgsql AS $$ "
            f"BEGIN RAISE EXCEPTION '{REFUSED}: % refused', TG_OP; END $$",
            f"DROP TRIGGER IF EXISTS {_PG_TRIGGER} ON {TABLE}",
            f"CREATE TRIGGER {_PG_TRIGGER} BEFORE UPDATE OR DELETE ON {TABLE} "
            f"FOR EACH ROW EXECUTE FUNCTION {_PG_FUNCTION}()",
        ]
    return []


def remove_sql(vendor: str) -> list[str]:
    """The statements that drop the triggers (migrating backwards; tests that tamper on purpose)."""
    if vendor == "sqlite":
        return [f"DROP TRIGGER IF EXISTS {name}" for name in _SQLITE_TRIGGERS]
    if vendor == "postgresql":
        return [f"DROP TRIGGER IF EXISTS {_PG_TRIGGER} ON {TABLE}", f"DROP FUNCTION IF EXISTS {_PG_FUNCTION}()"]
    return []


def install(connection: Any) -> None:
    """Create the triggers on this connection's database."""
    with connection.cursor() as cursor:
        for statement in install_sql(connection.vendor):
            cursor.execute(statement)


def remove(connection: Any) -> None:
    """Drop the triggers on this connection's database."""
    with connection.cursor() as cursor:
        for statement in remove_sql(connection.vendor):
            cursor.execute(statement)
