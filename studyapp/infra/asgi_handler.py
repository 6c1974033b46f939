"""Django's ASGI handler with the middleware chain and the view run together in one thread per request.

Under ASGI, Django runs every old-style middleware's ``process_request``/``process_response``
through ``sync_to_async``: two thread hops each, about 17 per request with this project's chain,
and 4.5 ms of CPU for a redirect that costs 0.35 ms under WSGI. Every view here is sync, so the
chain is built in sync mode and runs as under WSGI, in the request's own thread: one hop.
"""

from __future__ import annotations

from typing import Any

import django
from asgiref.sync import sync_to_async
from django.core.handlers import base
from django.core.handlers.asgi import ASGIHandler
from django.http import HttpRequest, HttpResponseBase


class OneHopASGIHandler(ASGIHandler):
    """``ASGIHandler`` whose ``get_response_async`` is the sync ``get_response`` in one thread hop."""

    def __init__(self) -> None:
        base.BaseHandler.__init__(self)
        self.load_middleware(is_async=False)

    async def get_response_async(self, request: HttpRequest) -> HttpResponseBase:
        """The whole sync chain in the request's thread (``thread_sensitive``: the thread that later
        closes the response, so ``request_finished`` closes that thread's database connection)."""
        return await sync_to_async(self.get_response, thread_sensitive=True)(request)


def get_one_hop_asgi_application() -> Any:
    """As ``django.core.asgi.get_asgi_application``, with the one-hop handler."""
    django.setup(set_prefix=False)
    return OneHopASGIHandler()
