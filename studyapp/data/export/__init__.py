"""Data export: rows apart from the writers (oTree style); one writer per format."""
