"""The study report as a pure package: DataFrames in, tables out; rendering separate.

No Django here: ``studyapp.data.report_input`` builds the input frames (schema in
``studyapp.data.analysis.schema``) and the Celery task calls :func:`generate_report`.

    from studyapp.data.analysis import ReportInput, generate_report
    result = generate_report(ReportInput(scores_wide=..., responses_long=..., codes=...),
                             out_dir, progress=lambda fraction, message: ...)

Modules: schema (input contract), poles, sample, stats (the only place tests run),
tables (Tables 2–5), themes (Table 6), reliability, compute (all tables), figures,
methods (prose), provenance (hash, versions), columns (meaning and printed heading of each
column), apa (number formatting), display (the printed form of any table), render_html (+ report.css),
render_pdf (that HTML printed by WeasyPrint), latex (booktabs .tex tables), report, synthetic
(a generated study in the paper's design), power (power of the report's tests by simulating
whole studies; cited effects in paper_effects.toml) and power_output (its files and curve).
Its benchmarks are ``studyapp.bench.report`` and ``studyapp.bench.power``.
"""

from studyapp.data.analysis.compute import ReportTables, compute_tables
from studyapp.data.analysis.report import ReportResult, generate_report
from studyapp.data.analysis.schema import ReportInput, SchemaError

__all__ = [
    "ReportInput",
    "ReportResult",
    "ReportTables",
    "SchemaError",
    "compute_tables",
    "generate_report",
]
