"""Run by test_redis_auth.py with REDIS_URL set: every Redis client PersonaLab has, through its settings.

Prints, as JSON, what each one managed: the plain client (human moves, heartbeats), the Channels
layer (events to browsers), Celery's broker connection and its result backend.
"""

from __future__ import annotations

import asyncio
import json
import os

os.environ.setdefault("DJANGO_SETTINGS_MODULE", "studyapp.settings")


def _try(fn) -> str:
    try:
        return str(fn())
    except Exception as exc:  # report, the test decides
        return f"error: {type(exc).__name__}: {exc}"


def main() -> None:
    import django

    django.setup()
    from channels.layers import get_channel_layer

    from studyapp.celery import app
    from studyapp.infra.config import redis_client

    async def roundtrip() -> str:
        layer = get_channel_layer()
        name = await layer.new_channel()
        await layer.send(name, {"type": "probe", "n": 1})
        return (await asyncio.wait_for(layer.receive(name), 10))["type"]

    def broker() -> str:
        with app.connection_for_write() as conn:
            conn.ensure_connection(max_retries=1)
            return "connected"

    print(json.dumps({
        "client": _try(lambda: redis_client().ping()),
        "channels": _try(lambda: asyncio.run(roundtrip())),
        "broker": _try(broker),
        "backend": _try(lambda: app.backend.client.ping()),
    }))


if __name__ == "__main__":
    main()
