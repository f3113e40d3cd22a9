"""``hpe-eval replay``: re-simulate one recorded trial of a sweep, deterministically, optionally as a video.

    hpe-eval replay runs/eval/ankle/results.json --list                 # the trials, numbered
    hpe-eval replay runs/eval/ankle/results.json --trial 12 --video runs/eval/ankle/trial12.mp4

The trial is run again with its seed, push and policy (and the adapter the sweep used); the replay must equal
the record (outcome, applied impulse, end time): exit 0 when it does, 1 when it does not (the policy or the
env is not deterministic), 2 for bad input. The video needs an OpenGL context (``MUJOCO_GL=egl``) and the
``video`` extra.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

from humanoid_push_envs.evaluation.protocol import PushScenario, SuccessRule, TrialRecord, run_trial
from humanoid_push_envs.evaluation.results import EvaluationResult
from humanoid_push_envs.evaluation.runner import resolve_factory

#: The fields a replay must reproduce.
COMPARED = ("success", "reason", "impulse", "end_time", "steps_taken")


def replay(result: EvaluationResult, k: int, recorder=None) -> tuple[TrialRecord, TrialRecord]:
    """(recorded, replayed) trial ``k`` of ``result``; ``recorder(env, info)`` sees every step."""
    trials = result.trials
    if not 0 <= k < len(trials):
        raise IndexError(f"trial {k} is out of range; this run has trials 0..{len(trials) - 1}")
    rec = trials[k]
    scenario = PushScenario(**result.scenario)
    factory = resolve_factory(result.policy, result.adapter)
    again = run_trial(scenario, factory, rec.target_impulse, rec.direction_deg, rec.seed, SuccessRule(**result.rule),
                      observer=recorder)
    return rec, again


def same(a: TrialRecord, b: TrialRecord) -> bool:
    for f in COMPARED:
        x, y = getattr(a, f), getattr(b, f)
        if isinstance(x, float) and isinstance(y, float) and math.isclose(x, y, rel_tol=1e-12, abs_tol=1e-12):
            continue
        if x != y:
            return False
    return True


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="hpe-eval replay", description=__doc__.splitlines()[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    p.add_argument("results", type=Path, help="a results.json (or its folder)")
    p.add_argument("--trial", type=int, default=None, help="index into the run's trials (see --list)")
    p.add_argument("--list", action="store_true", help="print the trials, numbered")
    p.add_argument("--video", type=Path, default=None, help="write an .mp4 of the replay here")
    p.add_argument("--fps", type=float, default=50.0)
    p.add_argument("--size", type=int, nargs=2, default=(640, 480), metavar=("WIDTH", "HEIGHT"))
    args = p.parse_args(argv)
    path = args.results / "results.json" if args.results.is_dir() else args.results
    if not path.is_file():
        print(f"hpe-eval replay: error: {path} does not exist", file=sys.stderr)
        return 2
    result = EvaluationResult.load(path)
    if args.list or args.trial is None:
        for i, t in enumerate(result.trials):
            print(f"{i:4d}  {t.target_impulse:7.2f} N·s  {t.direction_deg:6.1f}°  seed {t.seed}  "
                  f"{'recovered' if t.success else t.reason}")
        return 0
    recorder = None
    if args.video is not None:
        from humanoid_push_envs.apps.video import LazyVideoRecorder, gl_available

        if not gl_available():
            print("hpe-eval replay: error: no OpenGL context (try MUJOCO_GL=egl or osmesa)", file=sys.stderr)
            return 2
        recorder = LazyVideoRecorder(args.fps, *args.size)
    try:
        rec, again = replay(result, args.trial, recorder)
    except IndexError as e:
        print(f"hpe-eval replay: error: {e}", file=sys.stderr)
        return 2
    print(f"trial {args.trial}: {rec.target_impulse:g} N·s at {rec.direction_deg:g}°, seed {rec.seed}: recorded "
          f"{'recovered' if rec.success else rec.reason}, replayed {'recovered' if again.success else again.reason}")
    if recorder is not None and recorder.recorder is not None:
        vr = recorder.recorder
        print(f"wrote {vr.save(args.video)} ({len(vr.frames)} frames at {vr.fps:g} fps)")
        vr.close()
    if not same(rec, again):
        diffs = [f"{f}: {getattr(rec, f)!r} -> {getattr(again, f)!r}" for f in COMPARED
                 if getattr(rec, f) != getattr(again, f)]
        print("FAIL: the replay differs from the record: " + "; ".join(diffs))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
