"""``hpe-eval``: evaluate a policy with the push-recovery protocol; exit non-zero when it falls short.

    hpe-eval --policy hpe_baselines.policies:pd_hold --env HumanoidPush/Stand-v0 --env-kwargs '{"model": "thesis72"}' \\
        --directions 8 --seeds 0 1 2 --impulses 0:60:10 --out runs/eval/pd_hold
    hpe-eval ... --min-success 0.9 --at-impulse 15        # CI gate: success rate >= 0.9 at 15 N·s
    hpe-eval ... --min-max-impulse 20                      # CI gate: max recoverable >= 20 N·s, every direction
    hpe-eval ... --baseline runs/eval/main/results.json --max-drop 1.0 --junit gates.xml   # regression gate
    hpe-eval compare runs/eval/a/results.json runs/eval/b/results.json --out runs/compare  # table + figures
    hpe-eval replay runs/eval/a/results.json --trial 3 --video trial3.mp4   # re-simulate one trial
    hpe-eval --config configs/eval/ankle_thesis72.yaml [--seeds 5 6]   # options from YAML; flags override
    hpe-eval ... --backend ray [--address ray://HEAD:10001]   # trials as Ray tasks (local Ray, or a cluster)

With ``--out DIR`` every finished trial is journaled in ``DIR/trials.jsonl`` as it finishes; after an
interruption (Ctrl-C, SIGTERM, a worker that died) ``--resume`` continues without re-running finished trials.

Exit codes: 0 pass, 1 a gate failed, 2 bad arguments (unknown env, bad policy path, bad YAML, ...), 3 the
policy failed or timed out on every trial (nothing was measured), 130 interrupted (the journal keeps what finished).
"""

from __future__ import annotations

import argparse
import json
import signal
import sys
from pathlib import Path

from humanoid_push_envs.core.config_files import apply_config_defaults, find_config, load_yaml_mapping
from humanoid_push_envs.core.errors import ConfigError
from humanoid_push_envs.evaluation.gates import baseline_gates, protocol_differences, threshold_gates, write_junit
from humanoid_push_envs.evaluation.protocol import PushScenario, SuccessRule
from humanoid_push_envs.evaluation.results import EvaluationResult
from humanoid_push_envs.evaluation.runner import TIMEOUT_REASON, SweepAborted
from humanoid_push_envs.evaluation.sweep import evaluate

#: The journal's file name in ``--out``.
JOURNAL_FILE = "trials.jsonl"


def _terminate(signum, frame):
    raise KeyboardInterrupt(f"signal {signum}")


def _impulses(text: str | list | None) -> list[float]:
    """``"a:b:step"`` (inclusive) or a comma list (a YAML list of numbers too)."""
    if not text:
        return []
    if isinstance(text, list):
        return [float(v) for v in text]
    if ":" in text:
        a, b, step = (float(v) for v in text.split(":"))
        if step <= 0 or b < a:
            raise ValueError(f"impulse range {text!r} needs low <= high and step > 0")
        n = int(round((b - a) / step))
        return [round(a + i * step, 9) for i in range(n + 1)]
    return [float(v) for v in text.split(",")]


def _directions(values: list | str | float) -> list[float]:
    values = [str(v) for v in (values if isinstance(values, list) else [values])]
    if len(values) == 1 and values[0].isdigit() and int(values[0]) in (1, 2, 4, 8, 16):
        n = int(values[0])
        return [360.0 * i / n for i in range(n)]
    return [float(v) for v in ",".join(values).split(",")]


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="hpe-eval", description=__doc__.splitlines()[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    p.add_argument("--config", default=None,
                   help="YAML file or shipped config name (ankle_thesis72) of these options (keys as the option "
                        "names, e.g. env_kwargs); flags override it")
    p.add_argument("--policy", default=None, help="module:attribute (factory(env), class with from_env, "
                                                   "object with predict, or callable)")
    p.add_argument("--env", default="HumanoidPush/Stand-v0")
    p.add_argument("--env-kwargs", default="{}", help="JSON dict of env keyword arguments")
    p.add_argument("--adapter", default=None, choices=("hydraulic",),
                   help="run a torque-mode policy through this action adapter (sets the env's action_mode)")
    p.add_argument("--impulses", default="", help="grid, 'low:high:step' or 'a,b,c' (N·s)")
    p.add_argument("--directions", nargs="+", default=["0"],
                   help="degrees (0 forward, 90 left), or a count 1/2/4/8/16 of evenly spaced ones")
    p.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    p.add_argument("--no-bisect", action="store_true", help="skip the maximum-impulse search")
    p.add_argument("--resolution", type=float, default=0.5, help="bisection resolution (N·s)")
    p.add_argument("--max-impulse", type=float, default=200.0, help="upper limit of the search (N·s)")
    p.add_argument("--duration", type=float, default=0.1, help="push duration (s)")
    p.add_argument("--shape", default="rect", choices=("rect", "half_sine"))
    p.add_argument("--settle-time", type=float, default=1.0, help="time before the push (s)")
    p.add_argument("--recovery-window", type=float, default=3.0)
    p.add_argument("--speed-threshold", type=float, default=0.1)
    p.add_argument("--success", default="rest", choices=("rest", "upright"),
                   help="rest: no fall and at rest at the end of the window (standing); upright: no fall (walking)")
    p.add_argument("--gait-phase", default=None,
                   help="phase-locked push, 'support:fraction' from the env's F/T gait clock: 'left:0.5' is 50 %% "
                        "into the left single support, 'double:0.5' mid double support (after --settle-time)")
    p.add_argument("--workers", type=int, default=None,
                   help="worker processes (default: all cores); with --backend ray, the local Ray's CPUs")
    p.add_argument("--backend", default=None, choices=("serial", "process", "ray"),
                   help="where trials run (default: serial with --workers 1, else process); ray needs the ray extra")
    p.add_argument("--address", default=None,
                   help="with --backend ray: an existing Ray cluster (auto, HOST:6379, ray://HOST:10001); "
                        "default: a local Ray started for this sweep")
    p.add_argument("--out", type=Path, default=None, help="folder for results.json and the plots")
    p.add_argument("--min-success", type=float, default=None, help="gate: success rate at --at-impulse")
    p.add_argument("--at-impulse", type=float, default=None)
    p.add_argument("--min-max-impulse", type=float, default=None, help="gate: every direction's maximum (N·s)")
    p.add_argument("--baseline", type=Path, default=None,
                   help="results.json of an earlier run (same protocol): gate on regressions against it")
    p.add_argument("--max-drop", type=float, default=1.0,
                   help="with --baseline: largest allowed fall of a direction's maximum (N·s)")
    p.add_argument("--max-rate-drop", type=float, default=None,
                   help="with --baseline and --at-impulse: largest allowed fall of the success rate there")
    p.add_argument("--junit", type=Path, default=None, help="write the gates as a JUnit XML report here")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("--trial-timeout", type=float, default=None,
                   help="wall-time limit of one trial (s); a trial over it is a failure with reason 'timeout'")
    p.add_argument("--resume", action="store_true", help="continue the sweep journaled in --out/trials.jsonl")
    return p


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv[:1] == ["compare"]:
        from humanoid_push_envs.apps.compare import main as compare_main

        return compare_main(argv[1:])
    if argv[:1] == ["replay"]:
        from humanoid_push_envs.apps.replay import main as replay_main

        return replay_main(argv[1:])
    p = build_parser()
    try:
        pre, _ = p.parse_known_args(argv)
        if pre.config is not None:
            path = find_config(pre.config, "eval")
            apply_config_defaults(p, load_yaml_mapping(path), f"config {path}")
        args = p.parse_args(argv)
        if not args.policy:
            raise ConfigError("a policy is needed: --policy module:attribute (or 'policy:' in --config)")
        env_kwargs = args.env_kwargs if isinstance(args.env_kwargs, dict) else json.loads(args.env_kwargs)
        if not isinstance(env_kwargs, dict):
            raise ValueError("--env-kwargs must be a JSON object")
        impulses = _impulses(args.impulses)
        directions = _directions(args.directions)
        if args.min_success is not None and args.at_impulse is None:
            raise ValueError("--min-success needs --at-impulse (the impulse whose success rate is gated)")
        if args.max_rate_drop is not None and (args.at_impulse is None or args.baseline is None):
            raise ValueError("--max-rate-drop needs --at-impulse and --baseline")
        if args.at_impulse is not None and args.min_success is None and args.max_rate_drop is None:
            raise ValueError("--at-impulse goes with --min-success or --max-rate-drop")
        if args.at_impulse is not None and args.at_impulse not in impulses:
            impulses = sorted(set(impulses) | {args.at_impulse})
        if args.adapter is not None:
            env_kwargs.setdefault("action_mode", args.adapter)
        scenario = PushScenario(env_id=args.env, env_kwargs=env_kwargs, duration=args.duration, shape=args.shape,
                                settle_time=args.settle_time, gait_phase=args.gait_phase)
        rule = SuccessRule(args.recovery_window, args.speed_threshold, args.success)
        baseline = None
        if args.baseline is not None:
            if not args.baseline.is_file():
                raise ConfigError(f"--baseline {args.baseline} does not exist (a results.json of an earlier run)")
            baseline = EvaluationResult.load(args.baseline)
            planned = {"scenario": scenario.as_dict(), "rule": vars(rule).copy(), "seeds": list(args.seeds),
                       "resolution": args.resolution, "bisect_success": 1.0}
            diff = protocol_differences(baseline, planned)
            if diff:  # found before any trial runs
                raise ConfigError(f"the baseline {args.baseline} used another protocol: " + "; ".join(diff))
            if args.no_bisect:
                raise ConfigError("--baseline compares maximum impulses: it needs the bisection (drop --no-bisect)")
        if args.min_max_impulse is not None and args.no_bisect:
            raise ConfigError("--min-max-impulse needs the bisection (drop --no-bisect)")
        if args.resume and args.out is None:
            raise ConfigError("--resume needs --out (the folder whose trials.jsonl to continue)")
        journal = args.out / JOURNAL_FILE if args.out is not None else None
        signal.signal(signal.SIGTERM, _terminate)  # SIGTERM unwinds like Ctrl-C: workers stopped, journal kept
        result = evaluate(args.policy, scenario, impulses, directions, args.seeds, rule, bisect=not args.no_bisect,
                          resolution=args.resolution, max_impulse=args.max_impulse, workers=args.workers,
                          progress=not args.quiet, adapter=args.adapter, journal=journal, resume=args.resume,
                          trial_timeout=args.trial_timeout, backend=args.backend, address=args.address)
    except (ConfigError, ValueError) as e:
        print(f"hpe-eval: error: {e}", file=sys.stderr)
        return 2
    except (KeyboardInterrupt, SweepAborted) as e:
        kept = f"; finished trials are kept in {journal}, continue with --resume" if journal else \
            " (no --out: nothing was journaled)"
        print(f"hpe-eval: interrupted{f' ({e})' if str(e) else ''}{kept}", file=sys.stderr)
        return 130
    records = result.records + result.bisection_records
    if records and all(r.reason in ("policy_error", TIMEOUT_REASON) for r in records):
        print(f"hpe-eval: error: the policy failed (or timed out) on every trial, e.g. {records[0].detail}",
              file=sys.stderr)
        return 3
    print(result.table())
    if args.out:
        path = result.save(args.out / "results.json")
        plots = result.plot(args.out)
        print(f"wrote {path} and {len(plots)} plot(s) in {args.out}")
    gates = threshold_gates(result, args.min_success, args.at_impulse, args.min_max_impulse)
    if baseline is not None:
        gates += baseline_gates(result, baseline, args.max_drop, args.at_impulse, args.max_rate_drop)
    if args.junit is not None:
        print(f"wrote {write_junit(args.junit, gates)}")
    for g in gates:
        if not g.passed:
            print(f"FAIL: {g.message}")
    return 1 if any(not g.passed for g in gates) else 0


if __name__ == "__main__":
    sys.exit(main())
