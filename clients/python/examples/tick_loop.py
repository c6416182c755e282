#!/usr/bin/python3
"""A ground station's tick loop over one ResolveStream call (Client.stream()).

    PYTHONPATH=build/clients/python /usr/bin/python3 clients/python/examples/tick_loop.py \
        SCENARIO.json [--server HOST:PORT] [--ticks N] [--period-s S]
        [--tls-ca CA.pem [--tls-cert CERT.pem --tls-key KEY.pem]]

Stands in for a surveillance feed: every tick it moves the scenario's aircraft along
their current velocities by the tick period (dead reckoning of the state means),
sends the encounter as it is now and prints the answer to it, one line a tick:

    tick 0  t=0.0s  RESOLVED  cost 4  max PC 0.000  safe  CT+2 steps 1-4, CV steps 5-10

A real loop would build each encounter from the latest tracks and wait for the next
update instead of sleeping. Exit codes: 0 every tick answered; 2 bad input (the message
names the field); 1 any other error (unreachable server, ...).
"""
import argparse
import copy
import json
import sys
import time

from cdr_client import CdrError, Client, mode_runs

AXES = (("xM", "vxMps"), ("yM", "vyMps"), ("zM", "vzMps"))


def advanced(request: dict, seconds: float) -> dict:
    """`request` with every state mean moved `seconds` along its velocity."""
    out = copy.deepcopy(request)
    encounter = out["encounter"]
    for aircraft in [encounter["ownship"], *encounter.get("intruders", [])]:
        mean = aircraft.get("state", {}).get("mean", {})
        for position, velocity in AXES:
            mean[position] = mean.get(position, 0.0) + seconds * mean.get(velocity, 0.0)
    return out


def ticks(request: dict, count: int, period_s: float, realtime: bool):
    """The encounter at each tick: tick k is `request` advanced k * period_s."""
    for k in range(count):
        if realtime and k > 0:
            time.sleep(period_s)
        yield advanced(request, k * period_s)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("scenario",
                        help="a ResolveRequest JSON file, e.g. clients/scenarios/paper/h1-2.json")
    parser.add_argument("--server", "--target", dest="target", default="127.0.0.1:50051",
                        help="cdr-server gRPC HOST:PORT (--target: the old spelling)")
    parser.add_argument("--ticks", type=int, default=5, help="how many ticks (default 5)")
    parser.add_argument("--period-s", type=float, default=1.0,
                        help="seconds between ticks (default 1)")
    parser.add_argument("--no-wait", action="store_true",
                        help="send the ticks at once instead of one a period (a replay)")
    parser.add_argument("--tls-ca", help="TLS: the PEM CA of the server's certificate")
    parser.add_argument("--tls-cert", help="TLS client certificate (PEM), with --tls-key")
    parser.add_argument("--tls-key", help="the PEM private key of --tls-cert")
    args = parser.parse_args(argv)
    try:
        with open(args.scenario, encoding="utf-8") as f:
            request = json.load(f)
    except (OSError, ValueError) as e:
        print(f"{args.scenario}: {e}", file=sys.stderr)
        return 2
    try:
        with Client(args.target, timeout=None, tls_ca=args.tls_ca, tls_cert=args.tls_cert,
                    tls_key=args.tls_key) as client:
            stream = client.stream(ticks(request, args.ticks, args.period_s, not args.no_wait))
            for k, r in enumerate(stream):
                outcome = r.termination.name.removeprefix("TERMINATION_")
                print(f"tick {k}  t={k * args.period_s:.1f}s  {outcome}"
                      f"  cost {r.maneuver.cost:g}  max PC {r.maneuver.max_pc:.3f}"
                      f"  {'safe' if r.safe else 'NOT SAFE'}  {mode_runs(r.maneuver.mode_names)}")
    except CdrError as e:
        print(e, file=sys.stderr)
        return 2 if e.code.name == "INVALID_ARGUMENT" else 1
    except ValueError as e:  # e.g. --tls-cert without --tls-key
        print(e, file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
