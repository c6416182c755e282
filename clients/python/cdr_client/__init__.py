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
Client.stream() is a ResolveStream tick loop; Client.detect_sector() and
resolve_sector() are sector mode (every aircraft of a picture in one call). Errors raise CdrError (gRPC code +
message).
"""
from .client import Client
from .errors import CdrError
from .requests import (EncounterLike, OptionsLike, SectorLike, build_request,
                       build_sector_request, load_request, load_sector_request)
from .results import (AlertLevel, Algorithm, Detection, Diagnostics, GeodeticPoint, Guidance,
                      IntruderPc, Kinematics, ManeuverOption, ManeuverSegment, PcMethod,
                      PlanAssessment, Resolution,
                      SafetyGuarantee,
                      StopReason, Termination, Timing, TrackPoint, mode_runs)
from .sector_results import (DetectSectorResult, ResolveSectorResult, SectorAircraftResolution,
                             SectorAircraftStatus, SectorDetection, SectorPair,
                             UnresolvedAircraft, UnresolvedReason)

__all__ = ["Client", "CdrError", "EncounterLike", "OptionsLike", "build_request", "load_request",
           "AlertLevel", "Algorithm", "Detection", "Diagnostics", "GeodeticPoint", "Guidance",
           "IntruderPc", "Kinematics", "ManeuverOption", "ManeuverSegment", "PcMethod", "PlanAssessment", "Resolution", "SafetyGuarantee",
           "StopReason", "Termination", "Timing", "TrackPoint", "mode_runs",
           "SectorLike", "build_sector_request", "load_sector_request",
           "DetectSectorResult", "ResolveSectorResult", "SectorAircraftResolution",
           "SectorAircraftStatus", "SectorDetection", "SectorPair", "UnresolvedAircraft",
           "UnresolvedReason"]
