"""The audit log: what was done, by whom, to what — appended, read, never edited."""
