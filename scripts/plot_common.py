"""Shared helpers of the plot scripts (plot_run.py, plot_scene.py, plot_sweep.py).

Input errors are `InputError`s with a one-line message that names the file and the column or key;
`run_main` turns them into `<script>: error: <message>` on stderr and exit code 2.
Standard library + Debian's matplotlib only; the Agg backend (no display needed).
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")

# The nine cost terms in the planner's order (planner::kCostTermNames, docs/cost_terms.md).
COST_TERMS = ("velocity", "acceleration", "jolt", "driving_area", "orientation", "yaw_rate",
              "halting", "obstacle", "lateral_bias")

# Exit codes (docs/plots.md): 0 ok, 2 missing or malformed input.
EXIT_OK = 0
EXIT_INPUT = 2

DPI = 110  # dots per inch of every PNG


class InputError(Exception):
    """Missing or malformed input; the message names the file and the column/key."""


def run_main(main):
    """Runs main() (returns an exit code); an InputError becomes one line on stderr + exit 2."""
    prog = os.path.basename(sys.argv[0])
    try:
        code = main()
    except InputError as e:
        print(f"{prog}: error: {e}", file=sys.stderr)
        code = EXIT_INPUT
    sys.exit(code)


def parse_number(text, where):
    """A float from CSV text: '' -> None (missing), inf/-inf/nan accepted; else InputError."""
    text = text.strip()
    if text == "":
        return None
    try:
        return float(text)
    except ValueError:
        raise InputError(f"{where}: expected a number, got '{text}'") from None


def parse_bool(text, where):
    """true/false, 1/0, yes/no (any case) -> bool; '' -> None; else InputError."""
    t = text.strip().lower()
    if t == "":
        return None
    if t in ("true", "1", "yes"):
        return True
    if t in ("false", "0", "no"):
        return False
    raise InputError(f"{where}: expected true or false, got '{text.strip()}'")


def read_csv(path, required):
    """Reads a CSV file with a header row: (header, rows), rows as dicts of text.

    Raises InputError if the file is missing or unreadable, has no header, lacks one of the
    `required` columns, or a row has more or fewer fields than the header.
    """
    try:
        with open(path, newline="", encoding="utf-8") as f:
            reader = csv.reader(f)
            try:
                header = next(reader)
            except StopIteration:
                raise InputError(f"{path}: empty file (expected a header row)") from None
            header = [h.strip() for h in header]
            missing = [c for c in required if c not in header]
            if missing:
                raise InputError(f"{path}: missing column '{missing[0]}'")
            rows = []
            for fields in reader:
                if not fields:
                    continue  # a blank line (e.g. at the end)
                if len(fields) != len(header):
                    raise InputError(f"{path}: line {reader.line_num}: {len(fields)} fields, "
                                     f"the header has {len(header)}")
                row = dict(zip(header, fields))
                row["_line"] = reader.line_num
                rows.append(row)
            return header, rows
    except FileNotFoundError:
        raise InputError(f"{path}: no such file") from None
    except (OSError, UnicodeDecodeError, csv.Error) as e:
        raise InputError(f"{path}: cannot read: {e}") from None


def number_column(path, rows, column, allow_empty=False):
    """The column as floats (None where empty if allow_empty, else an empty field is an error)."""
    out = []
    for row in rows:
        where = f"{path}: line {row['_line']}, column {column}"
        v = parse_number(row[column], where)
        if v is None and not allow_empty:
            raise InputError(f"{where}: expected a number, got an empty field")
        out.append(v)
    return out


def finite(v):
    """True for a finite float (not None, inf or nan)."""
    return v is not None and math.isfinite(v)


def check_png(path):
    """(width, height) of a PNG file from its header; InputError if it is not a PNG."""
    with open(path, "rb") as f:
        head = f.read(24)
    if len(head) < 24 or head[:8] != b"\x89PNG\r\n\x1a\n" or head[12:16] != b"IHDR":
        raise InputError(f"{path}: not a PNG file")
    return int.from_bytes(head[16:20], "big"), int.from_bytes(head[20:24], "big")


def save_figure(fig, path):
    """Saves a figure as PNG (creating the folder) and closes it; returns the path."""
    import matplotlib.pyplot as plt
    folder = os.path.dirname(path)
    if folder:
        os.makedirs(folder, exist_ok=True)
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path
