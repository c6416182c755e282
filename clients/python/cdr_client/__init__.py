"""cdr_client: the Python client of cdr-server (probabilistic conflict detection and
resolution, proto/cdr/v1/cdr.proto).

    from cdr_client import Client
    with Client("127.0.0.1:50051", timeout=5) as client:
        r = client.resolve("clients/scenarios/paper/h1-2.json")
        print(r.termination.name, r.maneuver.mode_names, r.maneuver.cost, r.safe)
        # TERMINATION_RESOLVED ('CT+2', ...) 4.0 True
        print(r.maneuver.instruction)  # the maneuver in a controller's words

The generated stubs (cdr.v1.cdr_pb2, cdr_pb2_grpc) come from the build: either put
the build tree's clients/python on PYTHONPATH, or `pip install ./clients/python`
(its build generates them; docs/clients.md). The result enums (Termination, ...) are
IntEnums built from them. Client(..., tls_ca=, tls_cert=, tls_key=) speaks TLS;
Client.stream() is a ResolveStream tick loop. Errors raise CdrError (gRPC code +
message).
"""
from .client import Client
from .errors import CdrError
from .requests import EncounterLike, OptionsLike, build_request, load_request
from .results import (AlertLevel, Algorithm, Detection, Diagnostics, GeodeticPoint, Guidance,
                      IntruderPc, Kinematics, ManeuverOption, ManeuverSegment, PcMethod,
                      PlanAssessment, Resolution,
                      SafetyGuarantee,
                      StopReason, Termination, Timing, TrackPoint, mode_runs)

__all__ = ["Client", "CdrError", "EncounterLike", "OptionsLike", "build_request", "load_request",
           "AlertLevel", "Algorithm", "Detection", "Diagnostics", "GeodeticPoint", "Guidance",
           "IntruderPc", "Kinematics", "ManeuverOption", "ManeuverSegment", "PcMethod", "PlanAssessment", "Resolution", "SafetyGuarantee",
           "StopReason", "Termination", "Timing", "TrackPoint", "mode_runs"]
