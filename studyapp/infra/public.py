"""Online mode: ``PERSONALAB_PUBLIC_URL=https://…`` turns a laptop install into a deployment behind TLS.

Every participant link becomes absolute from the public URL (never the address the request came
in on), the host and CSRF origin are derived from it, cookies are secure, HSTS is on, and the
reverse proxy's ``X-Forwarded-Proto`` is trusted (daphne gets ``--proxy-headers``). Without the
variable nothing changes for the embedded default.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from urllib.parse import urlsplit

BAD_PUBLIC_URL = ("PERSONALAB_PUBLIC_URL must be an https:// address with a host name and no path "
                  "(e.g. https://study.example.org), got {url!r}.")
HSTS_SECONDS = 365 * 24 * 3600


class PublicUrlError(ValueError):
    """The public URL cannot be deployed behind TLS as given."""


@dataclass(frozen=True)
class PublicSite:
    """Where participants reach the study from the internet."""

    url: str          # https://host[:port], no trailing slash
    host: str

    def absolute(self, path: str) -> str:
        """``path`` (from ``reverse``) as the link a participant opens."""
        return self.url + (path if path.startswith("/") else "/" + path)


def public_site(env: Mapping[str, str]) -> PublicSite | None:
    """The public site from the environment, or None on a laptop (no PERSONALAB_PUBLIC_URL)."""
    raw = env.get("PERSONALAB_PUBLIC_URL", "").strip()
    if not raw:
        return None
    parts = urlsplit(raw)
    if parts.scheme != "https" or not parts.hostname or parts.path.strip("/") or parts.query or parts.fragment:
        raise PublicUrlError(BAD_PUBLIC_URL.format(url=raw))
    return PublicSite(url=f"https://{parts.netloc}", host=parts.hostname)


def deployment_settings(site: PublicSite, env: Mapping[str, str]) -> dict[str, object]:
    """The Django settings online mode sets (``settings.py`` applies them over the laptop defaults)."""
    extra_hosts = [h for h in env.get("ALLOWED_HOSTS", "").split(",") if h]
    return {
        "ALLOWED_HOSTS": [site.host, *extra_hosts],
        "CSRF_TRUSTED_ORIGINS": [site.url],
        "SECURE_PROXY_SSL_HEADER": ("HTTP_X_FORWARDED_PROTO", "https"),
        "SECURE_SSL_REDIRECT": env.get("PERSONALAB_SSL_REDIRECT", "1") != "0",
        "SESSION_COOKIE_SECURE": True,
        "CSRF_COOKIE_SECURE": True,
        "SECURE_HSTS_SECONDS": HSTS_SECONDS,
        "SECURE_HSTS_INCLUDE_SUBDOMAINS": True,
        "SECURE_HSTS_PRELOAD": True,
        "SECURE_CONTENT_TYPE_NOSNIFF": True,
        "SECURE_REFERRER_POLICY": "same-origin",
        # nothing Django serves is framed except the inline report (which says so itself)
        "X_FRAME_OPTIONS": "DENY",
        "PERSONALAB_PUBLIC_URL": site.url,
    }
