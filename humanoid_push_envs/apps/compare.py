"""``hpe-eval compare``: put several evaluation runs side by side.

    hpe-eval compare runs/eval/pd_hold/results.json runs/eval/ankle/results.json --names "PD hold" "DBFC ankle" \\
        --at 10 20 --out runs/compare

Prints a Markdown table (maximum impulse and Δv per direction, success at the ``--at`` impulses) and, with
``--out``, writes the recovery envelope (``recovery_envelope.png``: every run's maxima by direction on one polar
plot) and one figure per direction with the success curves overlaid. Runs under different protocols are
compared only with ``--allow-different-protocols`` (the differences are printed).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from humanoid_push_envs.evaluation.compare import compare_table, plot_curves, plot_envelope
from humanoid_push_envs.evaluation.gates import protocol_differences
from humanoid_push_envs.evaluation.results import EvaluationResult


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="hpe-eval compare", description=__doc__.splitlines()[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    p.add_argument("runs", nargs="+", type=Path, help="results.json files (or the folders holding them)")
    p.add_argument("--names", nargs="+", default=None, help="one label per run (default: the policies)")
    p.add_argument("--at", nargs="+", type=float, default=[], help="impulses (N·s) for success-rate columns")
    p.add_argument("--out", type=Path, default=None, help="folder for the figures")
    p.add_argument("--allow-different-protocols", action="store_true")
    args = p.parse_args(argv)
    results = []
    for path in args.runs:
        f = path / "results.json" if path.is_dir() else path
        if not f.is_file():
            print(f"hpe-eval compare: error: {f} does not exist", file=sys.stderr)
            return 2
        try:
            results.append(EvaluationResult.load(f))
        except (ValueError, KeyError) as e:
            print(f"hpe-eval compare: error: {f} is not a results file ({e})", file=sys.stderr)
            return 2
    if args.names is not None and len(args.names) != len(results):
        print(f"hpe-eval compare: error: {len(args.names)} --names for {len(results)} runs", file=sys.stderr)
        return 2
    for other, path in zip(results[1:], args.runs[1:]):
        diff = protocol_differences(results[0], other)
        if diff:
            print(f"{path} differs from {args.runs[0]} in: " + "; ".join(diff), file=sys.stderr)
            if not args.allow_different_protocols:
                print("hpe-eval compare: error: different protocols (--allow-different-protocols to compare anyway)",
                      file=sys.stderr)
                return 2
    print(compare_table(results, args.names, tuple(args.at)))
    if args.out is not None:
        env = plot_envelope(results, args.out / "recovery_envelope.png", args.names)
        curves = plot_curves(results, args.out, args.names)
        print(f"wrote {env} and {len(curves)} curve figure(s) in {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
