"""Django's SQLite backend, with a flush that wipes the audit table the way PostgreSQL's TRUNCATE does."""
