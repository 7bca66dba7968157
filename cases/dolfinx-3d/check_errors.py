#!/usr/bin/python3
"""Check that the L2 error of an adaptive loop is lower at its last row than at its first.

Usage: check_errors.py ERRORS.csv [--min-rows 3]
ERRORS.csv is what solve.py --errors appends: a header `vertices,cells,l2,linf,h1` (h1 is
optional; the 2D case's `vertices,cells,l2,linf` is read too), one row per solve. Exit 0 when
there are at least min-rows rows and the last row's l2 is below the first row's (a single
row passes with --min-rows 1, as in the 2D case); otherwise print the table and exit 1.

This is more lenient than the 2D case's check (a strict fall at every row): a short 3D loop
at small complexities may stall, or rise a little, at one iteration and still fall overall,
so only the first and the last rows are compared. The table marks the rows where the error
did not fall, for information.
"""
import argparse
import csv
import sys

COLUMNS = ("vertices", "cells", "l2", "linf")


def read_rows(path):
    """The rows of the CSV as dicts of floats (h1 NaN where absent), or exit 1 with a message."""
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
        return [{**{key: float(row[key]) for key in COLUMNS},
                 "h1": float(row.get("h1") or "nan")} for row in rows]
    except KeyError as e:
        problem = f"no column {e} (header vertices,cells,l2,linf[,h1] wanted)"
    except (OSError, TypeError, ValueError) as e:
        problem = str(e)
    print(f"check_errors.py: error: cannot read '{path}': {problem}", file=sys.stderr)
    sys.exit(1)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("errors", help="CSV written by solve.py --errors")
    parser.add_argument("--min-rows", type=int, default=3)
    args = parser.parse_args()

    rows = read_rows(args.errors)
    enough = len(rows) >= args.min_rows
    fell = len(rows) < 2 or rows[-1]["l2"] < rows[0]["l2"]  # one row: nothing to compare
    if enough and fell:
        print(f"check_errors.py: OK: L2 error {rows[0]['l2']:.3e} -> {rows[-1]['l2']:.3e} "
              f"over {len(rows)} rows ({rows[0]['vertices']:.0f} -> "
              f"{rows[-1]['vertices']:.0f} vertices)")
        return 0

    print(f"{'row':>4} {'vertices':>9} {'cells':>9} {'l2':>12} {'linf':>12} {'h1':>12}"
          f"  l2/previous")
    for i, row in enumerate(rows):
        ratio = f"{row['l2'] / rows[i - 1]['l2']:.3f}" if i and rows[i - 1]["l2"] else ""
        mark = "  <- did not fall" if i and not row["l2"] < rows[i - 1]["l2"] else ""
        print(f"{i:>4} {row['vertices']:>9.0f} {row['cells']:>9.0f} {row['l2']:>12.4e} "
              f"{row['linf']:>12.4e} {row['h1']:>12.4e}  {ratio}{mark}")
    if not enough:
        print(f"check_errors.py: FAIL: {len(rows)} rows, at least {args.min_rows} wanted")
    if not fell:
        print("check_errors.py: FAIL: the last row's L2 error is not below the first row's")
    return 1


if __name__ == "__main__":
    sys.exit(main())
