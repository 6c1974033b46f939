"""daphne, as the stack starts it, with an access log that carries no participant token and no IP address.

daphne's own access log writes the client's address and the full path (``/p/<token>/…``); this
entry point is daphne's command line with that one writer replaced.
"""

from __future__ import annotations

import datetime
from typing import Any

from daphne import cli
from daphne.access import AccessLogGenerator

from studyapp.infra.log_redaction import ADDRESS_MARK, redact


class RedactedAccessLog(AccessLogGenerator):
    """NCSA-style lines like daphne's, with the client blanked and the request path redacted."""

    def write_entry(self, host: Any, date: datetime.datetime, request: str, status: Any = None,
                    length: Any = None, ident: Any = None, user: Any = None) -> None:
        """One access-log line: no address, no token."""
        super().write_entry(ADDRESS_MARK, date, redact(request), status, length, ident, user)


def main() -> None:
    """``python -m studyapp.infra.web`` takes daphne's arguments."""
    cli.AccessLogGenerator = RedactedAccessLog  # the class daphne's CLI instantiates for its access log
    cli.CommandLineInterface.entrypoint()


if __name__ == "__main__":
    main()
