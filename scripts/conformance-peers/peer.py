"""Evaluates a controller given as FLL with pyfuzzylite on every row of a CSV of inputs.

usage: python peer.py FILE.fll INPUTS.csv [ATOL]
Prints a CSV of the outputs (17 significant digits; NaN as `nan`). ATOL sets pyfuzzylite's
absolute and relative tolerances in comparisons (fuzzylite.settings.atol/rtol); default: its own.
"""

import sys

import fuzzylite as fl
import numpy as np


def main() -> int:
    if len(sys.argv) not in (3, 4):
        print(__doc__, file=sys.stderr)
        return 64
    if len(sys.argv) == 4:
        fl.settings.atol = float(sys.argv[3])
        fl.settings.rtol = float(sys.argv[3])
    with open(sys.argv[1]) as f:
        try:
            engine = fl.FllImporter().from_string(f.read())
        except Exception as e:  # pyfuzzylite raises many kinds; all mean "cannot import"
            print(f"pyfuzzylite cannot import {sys.argv[1]}: {e}", file=sys.stderr)
            return 2
    with open(sys.argv[2]) as f:
        names = f.readline().strip().split(",")
        rows = np.array([[float(c) for c in line.split(",")] for line in f if line.strip()])
    for i, name in enumerate(names):
        # A column named as our reader renamed the variable (`input_`) is the one in its place.
        known = [v.name for v in engine.input_variables]
        variable = engine.input_variable(name) if name in known else engine.input_variables[i]
        variable.value = rows[:, i]
    try:
        engine.process()
    except Exception as e:
        print(f"pyfuzzylite failed to process: {e}", file=sys.stderr)
        return 2
    outputs = engine.output_variables
    print(",".join(o.name for o in outputs))
    values = [np.broadcast_to(np.asarray(o.value, dtype=float), (len(rows),)) for o in outputs]
    for r in range(len(rows)):
        print(",".join(f"{v[r]:.17g}" for v in values))
    return 0


if __name__ == "__main__":
    sys.exit(main())
