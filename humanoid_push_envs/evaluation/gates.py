"""CI gates on an evaluation: absolute thresholds, regressions against a stored baseline, a JUnit XML report.

A regression gate compares each direction's maximum recoverable impulse (and, optionally, the success rate at
one impulse) with a baseline run's. Two runs are comparable only under the same protocol — env and its
keywords, push shape, duration, point and settle time, success rule, seeds, bisection resolution and
threshold; :func:`protocol_differences` names what differs.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

from humanoid_push_envs.evaluation.results import EvaluationResult

#: The settings two runs must share to be compared.
PROTOCOL_FIELDS = ("scenario", "rule", "seeds", "resolution", "bisect_success")


@dataclass(frozen=True)
class GateResult:
    """One gate's outcome; ``name`` is stable (a JUnit test case name), ``message`` says why."""

    name: str
    passed: bool
    message: str


def protocol(result: EvaluationResult) -> dict:
    """The settings of :data:`PROTOCOL_FIELDS` of a run."""
    return {f: getattr(result, f) for f in PROTOCOL_FIELDS}


def protocol_differences(a: EvaluationResult | dict, b: EvaluationResult | dict) -> list[str]:
    """``field: a -> b`` for every protocol setting that differs (empty: comparable); runs or their
    :func:`protocol` dicts."""
    pa = a if isinstance(a, dict) else protocol(a)
    pb = b if isinstance(b, dict) else protocol(b)
    out = []
    for f in PROTOCOL_FIELDS:
        va, vb = pa[f], pb[f]
        if isinstance(va, dict) and isinstance(vb, dict):
            out += [f"{f}.{k}: {va.get(k)!r} -> {vb.get(k)!r}" for k in sorted(set(va) | set(vb))
                    if _norm(va.get(k)) != _norm(vb.get(k))]
        elif _norm(va) != _norm(vb):
            out.append(f"{f}: {va!r} -> {vb!r}")
    return out


def _norm(v):  # JSON round trips turn tuples into lists
    return [_norm(x) for x in v] if isinstance(v, (list, tuple)) else v


def threshold_gates(result: EvaluationResult, min_success: float | None = None, at_impulse: float | None = None,
                    min_max_impulse: float | None = None) -> list[GateResult]:
    """Absolute gates: success rate at ``at_impulse`` ≥ ``min_success``; every direction's maximum ≥
    ``min_max_impulse`` (N·s)."""
    gates = []
    if min_success is not None and at_impulse is not None:
        rate = result.success_rate(at_impulse)
        gates.append(GateResult(f"success_at_{at_impulse:g}Ns", rate >= min_success,
                                f"success rate {rate:.2f} at {at_impulse:g} N·s (gate >= {min_success:g})"))
    if min_max_impulse is not None:
        for d, m in sorted(result.maxima.items()):
            gates.append(GateResult(f"max_impulse_{d:g}deg", m["impulse"] >= min_max_impulse,
                                    f"max recoverable impulse {m['impulse']:.2f} N·s at {d:g}° "
                                    f"(gate >= {min_max_impulse:g} N·s)"))
    return gates


def baseline_gates(result: EvaluationResult, baseline: EvaluationResult, max_drop: float = 1.0,
                   at_impulse: float | None = None, max_rate_drop: float | None = None) -> list[GateResult]:
    """Regression gates: per direction of the baseline, the maximum may fall by at most ``max_drop`` N·s; with
    ``at_impulse`` and ``max_rate_drop``, the success rate there may fall by at most that much. Raise
    ``ValueError`` naming the differences when the two runs' protocols differ."""
    diff = protocol_differences(baseline, result)
    if diff:
        raise ValueError("the run and the baseline used different protocols: " + "; ".join(diff))
    gates = []
    for d, base in sorted(baseline.maxima.items()):
        name = f"regression_max_impulse_{d:g}deg"
        now = result.maxima.get(d)
        if now is None:
            gates.append(GateResult(name, False, f"direction {d:g}° is in the baseline but not in this run"))
            continue
        drop = base["impulse"] - now["impulse"]
        verdict = "regressed" if drop > max_drop else "ok"
        gates.append(GateResult(name, drop <= max_drop,
                                f"{d:g}°: {verdict}, max impulse {now['impulse']:.2f} N·s against the baseline's "
                                f"{base['impulse']:.2f} ({-drop:+.2f} N·s, allowed drop {max_drop:g})"))
    if at_impulse is not None and max_rate_drop is not None:
        for d in baseline.directions:
            name = f"regression_success_{at_impulse:g}Ns_{d:g}deg"
            try:
                before, after = baseline.success_rate(at_impulse, d), result.success_rate(at_impulse, d)
            except KeyError as e:
                gates.append(GateResult(name, False, str(e)))
                continue
            gates.append(GateResult(name, before - after <= max_rate_drop,
                                    f"{d:g}°: success at {at_impulse:g} N·s {after:.2f} against {before:.2f} "
                                    f"(allowed drop {max_rate_drop:g})"))
    return gates


def write_junit(path: str | Path, gates: list[GateResult], suite: str = "hpe-eval") -> Path:
    """A JUnit XML report: one test case per gate, failures carrying their message."""
    root = ET.Element("testsuites")
    ts = ET.SubElement(root, "testsuite", name=suite, tests=str(len(gates)),
                       failures=str(sum(not g.passed for g in gates)), errors="0")
    for g in gates:
        case = ET.SubElement(ts, "testcase", classname=suite, name=g.name)
        if not g.passed:
            ET.SubElement(case, "failure", message=g.message).text = g.message
        else:
            ET.SubElement(case, "system-out").text = g.message
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    ET.ElementTree(root).write(path, encoding="utf-8", xml_declaration=True)
    return path
