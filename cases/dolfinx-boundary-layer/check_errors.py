#!/usr/bin/python3
"""Check that the L2 error of an adaptive loop falls strictly from each row to the next.

Usage: check_errors.py ERRORS.csv [--min-rows 5]
ERRORS.csv is what solve.py --errors appends: a header `vertices,cells,l2,linf`, one row per
solve. Exit 0 when there are at least min-rows rows and every l2 is below the one before;
otherwise print the table (rows where the error did not fall are marked) and exit 1.
"""
import argparse
import csv
import sys


def read_rows(path):
    """The rows of the CSV as dicts of floats, or exit 1 with a message."""
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
        return [{key: float(row[key]) for key in ("vertices", "cells", "l2", "linf")}
                for row in rows]
    except KeyError as e:
        problem = f"no column {e} (header vertices,cells,l2,linf wanted)"
    except (OSError, TypeError, ValueError) as e:
        problem = str(e)
    print(f"check_errors.py: error: cannot read '{path}': {problem}", file=sys.stderr)
    sys.exit(1)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("errors", help="CSV written by solve.py --errors")
    parser.add_argument("--min-rows", type=int, default=5)
    args = parser.parse_args()

    rows = read_rows(args.errors)
    # Rows whose L2 error is not strictly below the previous row's.
    bad = [i for i in range(1, len(rows)) if not rows[i]["l2"] < rows[i - 1]["l2"]]
    ok = len(rows) >= args.min_rows and not bad
    if ok:
        print(f"check_errors.py: OK: L2 error falls over all {len(rows)} rows, "
              f"{rows[0]['l2']:.3e} -> {rows[-1]['l2']:.3e}")
        return 0

    print(f"{'row':>4} {'vertices':>9} {'cells':>9} {'l2':>12} {'linf':>12}  l2/previous")
    for i, row in enumerate(rows):
        ratio = f"{row['l2'] / rows[i - 1]['l2']:.3f}" if i and rows[i - 1]["l2"] else ""
        mark = "  <- did not fall" if i in bad else ""
        print(f"{i:>4} {row['vertices']:>9.0f} {row['cells']:>9.0f} {row['l2']:>12.4e} "
              f"{row['linf']:>12.4e}  {ratio}{mark}")
    if len(rows) < args.min_rows:
        print(f"check_errors.py: FAIL: {len(rows)} rows, at least {args.min_rows} wanted")
    if bad:
        print(f"check_errors.py: FAIL: the L2 error did not fall at row(s) "
              f"{', '.join(map(str, bad))}")
    return 1


if __name__ == "__main__":
    sys.exit(main())
