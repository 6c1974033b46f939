"""Websocket routes (and any ASGI-level HTTP routes placed in front of Django)."""

from __future__ import annotations

from channels.routing import URLRouter
from django.urls import path, re_path

from studyapp.live import consumers


def http_routes(django_app: object) -> object:
    """HTTP goes to Django, except the 3D viewer proxy, which answers before Django does (the
    experimenters' route through Channels' session and auth middleware, so it knows the user)."""
    from channels.auth import AuthMiddlewareStack

    from studyapp.live.viewer_proxy import viewer_proxy

    return URLRouter([re_path(r"^p/[^/]+/viewer", viewer_proxy),
                      re_path(r"^dashboard/sessions/[0-9]+/viewer", AuthMiddlewareStack(viewer_proxy)),
                      re_path(r"", django_app)])


def _viewer_ws() -> object:
    from studyapp.live.viewer_proxy import viewer_proxy

    return viewer_proxy


websocket_urlpatterns = [
    path("ws/health/<str:probe>/", consumers.HealthConsumer.as_asgi()),
    path("ws/p/<str:token>/session/", consumers.ParticipantSessionConsumer.as_asgi()),
    path("ws/monitor/", consumers.MonitorOverviewConsumer.as_asgi()),
    path("ws/monitor/<int:session_id>/", consumers.MonitorSessionConsumer.as_asgi()),
    re_path(r"^p/[^/]+/viewer(/|$)", _viewer_ws()),  # the viser client drops the trailing slash
    re_path(r"^dashboard/sessions/[0-9]+/viewer(/|$)", _viewer_ws()),  # experimenters (auth by the stack)
]
