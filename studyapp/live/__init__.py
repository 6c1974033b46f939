"""Live sessions: events, their lifecycle, the per-session Redis state, websockets, the viewer proxy."""
