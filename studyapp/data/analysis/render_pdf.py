"""report.pdf from report.html itself, with WeasyPrint: one source, so the PDF cannot drift.

The print rules (A4, landscape pages for wide tables, page numbers, captions kept with their
tables, header rows repeated) live in report.css beside the screen rules. WeasyPrint needs
Pango from the system (Debian's libpango-1.0-0 and libpangoft2-1.0-0, installed by `make`);
without it the import fails, and we say so in words instead of a ctypes trace.
"""

from __future__ import annotations

import logging
from pathlib import Path
from types import ModuleType


class PdfUnavailable(RuntimeError):
    """WeasyPrint or its system libraries are missing."""


def _weasyprint() -> ModuleType:
    """Imported on first use, so a machine without Pango still gets the HTML and CSVs."""
    try:
        import weasyprint
    except (ImportError, OSError) as exc:  # OSError: libpango not found by cffi
        raise PdfUnavailable(
            "report.pdf needs WeasyPrint and the Pango libraries: run `make setup` (Debian "
            f"packages libpango-1.0-0, libpangoft2-1.0-0); the HTML report is written. ({exc})"
        ) from exc
    return weasyprint


def render_pdf(path: Path, html: str) -> None:
    """Write ``html`` (a self-contained page: inline CSS and images) as a PDF at ``path``.

    No creation date is written, so identical data give an identical file."""
    weasyprint = _weasyprint()
    logging.getLogger("weasyprint").setLevel(logging.ERROR)  # font-fallback chatter
    logging.getLogger("fontTools").setLevel(logging.ERROR)
    document = weasyprint.HTML(string=html, base_url=None).render()
    document.write_pdf(Path(path), uncompressed_pdf=False)
