"""Command line for the simple models: the push-limit table and the chapter-3 figures.

    hpe-simple-models limits --params thesis72 [--json out.json] [--max-step 0.5] [--no-simulate]
    hpe-simple-models plots --params thesis72 --out runs/ch3
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from hpe_baselines.simple_models.limits import strategy_table
from hpe_baselines.simple_models.plots import write_all
from humanoid_push_envs.core.errors import ConfigError
from humanoid_push_envs.models import PRESETS, SimpleModelParams, simple_params


def _params(args) -> SimpleModelParams:
    p = simple_params(args.params)
    overrides = {k: v for k, v in (("mass", args.mass), ("com_height", args.com_height),
                                   ("foot_front", args.foot_front), ("tau_max", args.tau_max),
                                   ("flywheel_inertia", args.inertia), ("theta_max", args.theta_max)) if v is not None}
    return p.replace(**overrides) if overrides else p


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="hpe-simple-models", description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    for name in ("limits", "plots"):
        sp = sub.add_parser(name)
        sp.add_argument("--params", default="thesis72", choices=sorted(PRESETS),
                        help="robot preset whose simple-model parameters are used")
        for opt in ("mass", "com-height", "foot-front", "tau-max", "inertia", "theta-max"):
            sp.add_argument(f"--{opt}", type=float, default=None)
        if name == "limits":
            sp.add_argument("--json", type=Path, default=None, help="also write the table as JSON here")
            sp.add_argument("--max-step", type=float, default=0.5, help="longest step (m) for the step rows")
            sp.add_argument("--no-simulate", action="store_true", help="skip the simulated optimal-control row")
        else:
            sp.add_argument("--out", type=Path, default=Path("runs/ch3"))
    args = ap.parse_args(argv)
    try:
        p = _params(args)
    except ConfigError as e:
        ap.error(str(e))
    if args.cmd == "plots":
        for path in write_all(p, args.out):
            print(f"wrote {path}")
        return 0
    rows = strategy_table(p, max_step=args.max_step, simulate=not args.no_simulate)
    print(f"Maximum recoverable forward push from rest: m = {p.mass:g} kg, z0 = {p.com_height:g} m, "
          f"δ+ = {p.foot_front:g} m, τ_max = {p.tau_max:g} N·m, I = {p.flywheel_inertia:g} kg·m², "
          f"θ_max = {p.theta_max:g} rad")
    print("| strategy | source | Δv (m/s) | J (N·s) | Table 4.1 model (N·s) |")
    print("|---|---|---|---|---|")
    for r in rows:
        ref = "" if r["table_4_1"] is None else f"{r['table_4_1']:g}"
        print(f"| {r['strategy']} | {r['source']} | {r['delta_v']:.4f} | {r['impulse']:.2f} | {ref} |")
    payload = {"params": p.__dict__, "rows": rows}
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(payload, indent=2))
        print(f"wrote {args.json}")
    else:
        print(json.dumps(payload))
    return 0


if __name__ == "__main__":
    sys.exit(main())
