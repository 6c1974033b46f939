"""Data out: export, the report's input and analysis, thematic coding, background jobs."""
