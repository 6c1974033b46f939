"""``python -m studyapp.data.analysis``: the report from an export directory, without Django.

    python -m studyapp.data.analysis EXPORT_DIR --out DIR [--include-pilot] [--include-dropouts] [--seed N]
    python -m studyapp.data.analysis --synthetic 7 --out DIR      # a generated study
"""

from __future__ import annotations

import argparse
import json
import sys
from dataclasses import replace
from pathlib import Path

from studyapp.data.analysis.export_io import read_export
from studyapp.data.analysis.report import generate_report
from studyapp.data.analysis.synthetic import make_synthetic_study

NEED_SOURCE = "give an export directory or --synthetic SEED"


def main(argv: list[str] | None = None) -> int:
    """Parse arguments, write the report, print files and timings as JSON."""
    parser = argparse.ArgumentParser(prog="python -m studyapp.data.analysis", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("export_dir", nargs="?", type=Path,
                        help="directory with scores_wide.csv, responses_long.csv [, codes.csv]")
    parser.add_argument("--out", type=Path, required=True, help="output directory")
    parser.add_argument("--synthetic", type=int, metavar="SEED",
                        help="use a generated study in the paper's design instead")
    parser.add_argument("--include-pilot", action="store_true")
    parser.add_argument("--include-dropouts", action="store_true",
                        help="analyse the sessions of participants who dropped out too")
    parser.add_argument("--seed", type=int, default=0, help="the study's seed (footer)")
    parser.add_argument("--study", default="study", help="study name (title)")
    args = parser.parse_args(argv)
    if args.synthetic is not None:
        data = replace(make_synthetic_study(seed=args.synthetic),
                       include_pilot=args.include_pilot, include_dropouts=args.include_dropouts)
    elif args.export_dir is not None:
        data = read_export(args.export_dir, study=args.study, seed=args.seed,
                           include_pilot=args.include_pilot, include_dropouts=args.include_dropouts)
    else:
        parser.error(NEED_SOURCE)
    result = generate_report(data, args.out)
    json.dump({"files": [str(p) for p in result.files], "timings": result.timings,
               "data_hash": result.data_hash}, sys.stdout, indent=2)
    sys.stdout.write("\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
