#!/usr/bin/python3
"""Resolves a scenario file on a cdr-server and prints the maneuver, as cdr-cli does.

    PYTHONPATH=build/clients/python /usr/bin/python3 \
        clients/python/examples/resolve_scenario.py SCENARIO.json [--server HOST:PORT]
        [--timeout-s S] [--seed N] [--algorithm best-first|cslva|slva|brute]
        [--pc-method exact|monte-carlo|confidence]

SCENARIO.json is a cdr.v1.ResolveRequest in protobuf's JSON mapping (the format
cdr-cli reads, e.g. clients/scenarios/paper/h1-2.json). Prints the termination, the
maneuver, the step x intruder PC table of the current and the new plan, and the
search diagnostics. Exit codes: 0 answered; 2 bad input (the message names the
field); 1 any other error (unreachable server, deadline, ...).
"""
import argparse
import enum
import math
import re
import sys

import grpc

from cdr_client import (Algorithm, CdrError, Client, PcMethod, PlanAssessment, Resolution,
                        SafetyGuarantee, StopReason, Termination, mode_runs)

ALGORITHMS = {"best-first": Algorithm.ALGORITHM_BEST_FIRST, "cslva": Algorithm.ALGORITHM_CSLVA,
              "slva": Algorithm.ALGORITHM_SLVA, "brute": Algorithm.ALGORITHM_BRUTE}
PC_METHODS = {"exact": PcMethod.PC_METHOD_EXACT, "monte-carlo": PcMethod.PC_METHOD_MONTE_CARLO,
              "confidence": PcMethod.PC_METHOD_MONTE_CARLO_CONFIDENCE}
GUARANTEES = {SafetyGuarantee.SAFETY_GUARANTEE_CERTIFIED: "certified (upper bound of the exact PC)",
              SafetyGuarantee.SAFETY_GUARANTEE_STATISTICAL: "statistical (Monte Carlo estimate)",
              SafetyGuarantee.SAFETY_GUARANTEE_CONFIDENCE_BOUND:
                  "confidence bound (Monte Carlo upper bound)"}

OUTCOMES = {
    Termination.TERMINATION_NO_CONFLICT: "the current plan is conflict-free; keep it",
    Termination.TERMINATION_RESOLVED: "the cheapest conflict-free maneuver was found",
    Termination.TERMINATION_NO_SAFE_MANEUVER:
        "every maneuver conflicts; the least-risk candidate is shown, UNSAFE",
    Termination.TERMINATION_LIMIT_REACHED:
        "the search stopped early; the least-risk candidate is shown, UNSAFE",
}


def short(value: enum.Enum) -> str:
    """An enum value without its enum's prefix, as cdr-cli prints it: RESOLVED for
    Termination.TERMINATION_RESOLVED."""
    prefix = re.sub(r"(?<!^)(?=[A-Z])", "_", type(value).__name__).upper() + "_"
    return value.name.removeprefix(prefix)


def cost_text(cost: float) -> str:
    return f"{cost:g}" if math.isfinite(cost) else "inf (not a trellis path)"


def plan_block(title: str, plan: PlanAssessment, threshold: float) -> str:
    conflict = (f"CONFLICT from step {plan.earliest_conflict_step}" if plan.conflict
                else "no conflict")
    lines = [f"{title}: {mode_runs(plan.mode_names)}",
             f"  cost {cost_text(plan.cost)}, max PC {plan.max_pc:.3f}, {conflict}",
             f"  (* = conflict: PC, or its upper bound where the method gives one, >= {threshold:g})"]
    header = ["step", "mode", "x (m)", "y (m)", "z (m)"] + [i.intruder_id for i in plan.intruders]
    rows = []
    for n, point in enumerate(plan.track):
        row = [str(n), "start" if n == 0 else plan.mode_names[n - 1],
               f"{point.mean.x_m:.0f}", f"{point.mean.y_m:.0f}", f"{point.mean.z_m:.0f}"]
        for intruder in plan.intruders:
            pc = intruder.pc[n - 1] if 0 < n <= len(intruder.pc) else None
            # The conflict test reads the upper bound where there is one (EXACT, confidence).
            tested = intruder.pc_upper_bound[n - 1] if pc is not None and intruder.pc_upper_bound else pc
            row.append("" if pc is None else f"{pc:.3f}" + ("*" if tested >= threshold else " "))
        rows.append(row)
    widths = [max(len(r[c]) for r in [header] + rows) for c in range(len(header))]
    for r in [header, ["-" * w for w in widths]] + rows:
        lines.append("  " + "  ".join(cell.rjust(w) if c != 1 else cell.ljust(w)
                                      for c, (cell, w) in enumerate(zip(r, widths))).rstrip())
    return "\n".join(lines) + "\n"


def report(r: Resolution) -> str:
    d = r.diagnostics
    searched = r.termination != Termination.TERMINATION_NO_CONFLICT
    outcome = OUTCOMES.get(r.termination, "")
    if r.termination == Termination.TERMINATION_LIMIT_REACHED:
        outcome = f"({short(d.stop_reason)}) - {outcome}"
    else:
        outcome = f"- {outcome}"
    m = r.maneuver
    out = [f"Termination: {short(r.termination)} {outcome}", "",
           f"Maneuver: {mode_runs(m.mode_names) if searched else 'keep the current plan'}",
           f"  cost {cost_text(m.cost)}, max PC {m.max_pc:.3f}, "
           f"{'safe' if r.safe else 'NOT SAFE'}", "",
           plan_block("Current plan", r.current_plan, d.pc_threshold)]
    if searched and m.mode_indices != r.current_plan.mode_indices:
        out.append(plan_block("New plan", m, d.pc_threshold))
    elif searched:
        out += ["New plan: the current plan", ""]
    out.append("Diagnostics")
    items = [("algorithm", short(d.algorithm)), ("search depth", d.search_depth),
             ("paths enumerated", d.paths_enumerated),
             ("paths rejected without PC", d.paths_rejected_without_pc),
             ("PC checks", d.pc_checks), ("nodes", d.nodes)] if searched else []
    if d.stop_reason != StopReason.STOP_REASON_NONE:
        items.append(("stop reason", short(d.stop_reason)))
    items.append(("PC method", short(d.pc_method)))
    if d.safety_guarantee in GUARANTEES:
        items.append(("safety guarantee", GUARANTEES[d.safety_guarantee]))
    if d.samples > 0:
        items += [("samples R", d.samples), ("seed", d.seed)]
    items += [("PC threshold", f"{d.pc_threshold:g}"),
              ("wall time (ms)", f"total {d.timing.total_s * 1e3:.3f}")]
    out += [f"  {key:<27} {value}" for key, value in items]
    if r.guidance is not None:
        g = r.guidance
        out += ["", f"Guidance to the next waypoint (from the step-N position): bearing "
                    f"{g.bearing_deg:.1f} deg, distance {g.distance_m:.0f} m, vertical offset "
                    f"{g.vertical_offset_m:+.0f} m"]
    return "\n".join(out) + "\n"


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenario", metavar="SCENARIO.json", help="ResolveRequest JSON file")
    parser.add_argument("--server", "--target", dest="target", default="127.0.0.1:50051",
                        help="cdr-server gRPC HOST:PORT (--target: the old spelling)")
    parser.add_argument("--timeout-s", "--timeout", dest="timeout", type=float, default=30.0,
                        help="deadline in seconds (--timeout: the old spelling)")
    parser.add_argument("--seed", type=int, help="seed of all random draws (overrides the file)")
    parser.add_argument("--algorithm", choices=sorted(ALGORITHMS), help="search algorithm")
    parser.add_argument("--pc-method", choices=sorted(PC_METHODS),
                        help="PC method (default exact: certified)")
    args = parser.parse_args(argv)
    options = {}
    if args.seed is not None:
        options["seed"] = str(args.seed)
    if args.algorithm:
        options["algorithm"] = ALGORITHMS[args.algorithm].name
    if args.pc_method:
        options["pcMethod"] = PC_METHODS[args.pc_method].name
    try:
        with Client(args.target, timeout=args.timeout) as client:
            resolution = client.resolve(args.scenario, options=options)
    except CdrError as e:
        print(f"{parser.prog}: {args.scenario}: {e}", file=sys.stderr)
        return 2 if e.code == grpc.StatusCode.INVALID_ARGUMENT else 1
    except OSError as e:
        print(f"{parser.prog}: {e}", file=sys.stderr)
        return 2
    sys.stdout.write(report(resolution))
    return 0


if __name__ == "__main__":
    sys.exit(main())
