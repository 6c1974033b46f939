"""Logs name no participant and no address: link tokens and IP addresses are blanked before a line is written.

Participants' links carry their secret token (``/p/<token>/…``, ``/ws/p/<token>/…``); anyone
who reads a log must not be able to open a participant's pages, nor learn where they connected
from. Used by the access log (``infra.web``) and, as a logging filter, by every Django log line.
"""

from __future__ import annotations

import logging
import re

TOKEN_MARK = "<participant>"
ADDRESS_MARK = "<address>"
# A token is URL-safe base64; links may be percent-encoded inside another one (``?next=%2Fp%2F…``).
_TOKEN = re.compile(r"((?:/|%2[fF])p(?:/|%2[fF]))[A-Za-z0-9_\-]+|((?:[?&]|%3[fF]|%26)token(?:=|%3[dD]))[A-Za-z0-9_\-]+")
_IPV4 = re.compile(r"(?<![\d.])(?:\d{1,3}\.){3}\d{1,3}(?![\d.])")
_H = "[0-9a-fA-F]{1,4}"
# Eight groups, or a "::" abbreviation: never a clock time (05:30:12) or a date stamp.
_IPV6 = re.compile(rf"(?<![\w:])(?:(?:{_H}:){{7}}{_H}|(?:{_H}(?::{_H})*)?::(?:{_H}(?::{_H})*)?)(?![\w:])")


def redact(text: str) -> str:
    """The text with participant tokens and IP addresses replaced by placeholders."""
    text = _TOKEN.sub(lambda m: (m.group(1) or m.group(2)) + TOKEN_MARK, text)
    text = _IPV4.sub(ADDRESS_MARK, text)
    return _IPV6.sub(ADDRESS_MARK, text)


class RedactFilter(logging.Filter):
    """A logging filter that redacts the formatted message (and the exception text) of every record."""

    def filter(self, record: logging.LogRecord) -> bool:
        """Rewrite the record in place; never drops it."""
        message = record.getMessage()
        if record.exc_info and not record.exc_text:
            record.exc_text = logging.Formatter().formatException(record.exc_info)
        cleaned = redact(message)
        if cleaned != message:
            record.msg, record.args = cleaned, None
        if record.exc_text:
            record.exc_text = redact(record.exc_text)
        return True
