"""Typed results: frozen dataclasses mirroring cdr.v1's response messages.

Field names and units are the .proto's (proto/cdr/v1/cdr.proto): metres, m/s,
seconds, ENU frame, 0-based mode indices; `pc` lists cover steps 1..N. Every
result keeps the message it came from in `raw` (not compared, not printed).
"""
from __future__ import annotations

import enum
from collections.abc import Sequence
from dataclasses import dataclass, field

from cdr.v1 import cdr_pb2


def _proto_enum(wrapper) -> type[enum.IntEnum]:
    """An IntEnum with the values of a generated protobuf enum (names and numbers from
    its descriptor, never a copy): members compare equal to cdr_pb2's int constants."""
    descriptor = wrapper.DESCRIPTOR
    members = {v.name: v.number for v in descriptor.values}
    out = enum.IntEnum(descriptor.name, members, module=__name__)
    out.__doc__ = f"cdr.v1.{descriptor.name} (from the generated cdr_pb2 module)."
    return out


# The response enums: e.g. Termination.TERMINATION_RESOLVED, PcMethod.PC_METHOD_EXACT.
Termination = _proto_enum(cdr_pb2.Termination)  # how a resolution ended
AlertLevel = _proto_enum(cdr_pb2.AlertLevel)    # DO-365's alert levels, lowest first
PcMethod = _proto_enum(cdr_pb2.PcMethod)        # how PC was computed
Algorithm = _proto_enum(cdr_pb2.Algorithm)      # the search algorithm
StopReason = _proto_enum(cdr_pb2.StopReason)    # which limit stopped the search
SafetyGuarantee = _proto_enum(cdr_pb2.SafetyGuarantee)  # what "safe" means


def mode_runs(mode_names: Sequence[str]) -> str:
    """A plan as runs of equal modes, as cdr-cli prints it: "CT+2 steps 1-6, CV steps 7-10"."""
    runs, n, begin = [], len(mode_names), 0
    while begin < n:
        end = begin
        while end + 1 < n and mode_names[end + 1] == mode_names[begin]:
            end += 1
        span = f"step {begin + 1}" if begin == end else f"steps {begin + 1}-{end + 1}"
        runs.append(f"{mode_names[begin]} {span}")
        begin = end + 1
    return ", ".join(runs) if runs else "(empty)"


@dataclass(frozen=True)
class Kinematics:
    """[x, vx, y, vy, z] in the ENU frame: m and m/s."""
    x_m: float
    vx_mps: float
    y_m: float
    vy_mps: float
    z_m: float

    @classmethod
    def from_proto(cls, m: cdr_pb2.Kinematics) -> Kinematics:
        return cls(m.x_m, m.vx_mps, m.y_m, m.vy_mps, m.z_m)


@dataclass(frozen=True)
class GeodeticPoint:
    """A WGS-84 point: latitude and longitude in degrees, height above the ellipsoid in ft."""
    latitude_deg: float
    longitude_deg: float
    altitude_ft: float

    @classmethod
    def from_proto(cls, m: cdr_pb2.GeodeticPoint) -> GeodeticPoint:
        return cls(m.latitude_deg, m.longitude_deg, m.altitude_ft)


@dataclass(frozen=True)
class TrackPoint:
    """The ownship's predicted state at one step (0..N) along a plan."""
    step: int
    time_s: float
    mean: Kinematics
    std_dev: Kinematics  # square roots of the covariance diagonal
    # The mean position on WGS-84 when the encounter has a geodetic reference; else None.
    position_geodetic: GeodeticPoint | None = None

    @classmethod
    def from_proto(cls, m: cdr_pb2.TrackPoint) -> TrackPoint:
        return cls(m.step, m.time_s, Kinematics.from_proto(m.mean), Kinematics.from_proto(m.std_dev),
                   GeodeticPoint.from_proto(m.position_geodetic)
                   if m.HasField("position_geodetic") else None)


@dataclass(frozen=True)
class ManeuverSegment:
    """Consecutive steps flown in one ownship mode, in a controller's words
    ("turn left 2°/s for 30 s"), with the predicted track angle and altitude at its end."""
    mode: int
    mode_name: str
    first_step: int            # 1..N
    last_step: int
    start_time_s: float        # s from now
    duration_s: float
    turn_rate_deg_s: float     # positive = left
    vertical_rate_mps: float   # positive climbs
    vertical_rate_fpm: float
    end_heading_deg: float     # track angle at the end, deg clockwise from (true) north
    end_altitude_m: float      # above the ellipsoid with a geodetic reference, else ENU z
    end_altitude_ft: float
    words: str

    @classmethod
    def from_proto(cls, m: cdr_pb2.ManeuverSegment) -> ManeuverSegment:
        return cls(m.mode, m.mode_name, m.first_step, m.last_step, m.start_time_s, m.duration_s,
                   m.turn_rate_deg_s, m.vertical_rate_mps, m.vertical_rate_fpm, m.end_heading_deg,
                   m.end_altitude_m, m.end_altitude_ft, m.words)


@dataclass(frozen=True)
class IntruderPc:
    """The probability of conflict with one intruder along one plan."""
    intruder_id: str
    pc: tuple[float, ...]        # steps 1..N
    earliest_conflict_step: int  # 0 = none
    max_pc: float
    alert_level: AlertLevel
    alert_time_s: float          # s from now of the first step at that level; 0 = none
    pc_upper_bound: tuple[float, ...]  # steps 1..N; the conflict test reads it; empty for MONTE_CARLO
    pc_error_bound: tuple[float, ...]  # EXACT: |true PC - pc| <= this
    pc_pruned_weight: tuple[float, ...]  # EXACT: mixture weight cut by the budget (in the bound)
    # Set when the relevance screen proved the intruder out of reach (neither
    # sampled nor checked): the bound on its PC at every step; None otherwise.
    screened_pc_bound: float | None = None

    @classmethod
    def from_proto(cls, m: cdr_pb2.IntruderPc) -> IntruderPc:
        return cls(m.intruder_id, tuple(m.pc), m.earliest_conflict_step, m.max_pc,
                   AlertLevel(m.alert_level), m.alert_time_s, tuple(m.pc_upper_bound),
                   tuple(m.pc_error_bound), tuple(m.pc_pruned_weight),
                   m.screened_pc_bound if m.HasField("screened_pc_bound") else None)


@dataclass(frozen=True)
class PlanAssessment:
    """A plan (the mode at steps 1..N) with its cost, PC per intruder and step, and track."""
    mode_indices: tuple[int, ...]
    mode_names: tuple[str, ...]
    cost: float                  # eq. 15 in the cost unit; inf if not a trellis path
    conflict: bool               # eq. 14
    max_pc: float
    earliest_conflict_step: int  # 0 = none
    intruders: tuple[IntruderPc, ...]
    track: tuple[TrackPoint, ...]
    alert_level: AlertLevel      # the highest over intruders
    alert_time_s: float          # s from now of the earliest step at that level; 0 = none
    # The plan in a controller's words, segment by segment, and joined:
    # "turn left 2°/s for 30 s, then left 1°/s for 10 s, then straight".
    segments: tuple[ManeuverSegment, ...] = ()
    instruction: str = ""

    def pc(self, intruder_id: str) -> tuple[float, ...]:
        """The PC of `intruder_id` at steps 1..N. Raises KeyError for an unknown id."""
        for intruder in self.intruders:
            if intruder.intruder_id == intruder_id:
                return intruder.pc
        raise KeyError(intruder_id)

    @classmethod
    def from_proto(cls, m: cdr_pb2.PlanAssessment) -> PlanAssessment:
        return cls(tuple(m.mode_indices), tuple(m.mode_names), m.cost, m.conflict, m.max_pc,
                   m.earliest_conflict_step, tuple(IntruderPc.from_proto(i) for i in m.intruders),
                   tuple(TrackPoint.from_proto(p) for p in m.track), AlertLevel(m.alert_level),
                   m.alert_time_s, tuple(ManeuverSegment.from_proto(s) for s in m.segments),
                   m.instruction)


@dataclass(frozen=True)
class ManeuverOption:
    """The cheapest safe plan whose first maneuver (the mode at step 1) is `first_mode`
    (requested with options {"maneuverOptions": true})."""
    first_mode: int
    first_mode_name: str
    termination: Termination     # TERMINATION_RESOLVED: `plan` is that plan; else no plan
    safe: bool                   # termination == TERMINATION_RESOLVED
    plan: PlanAssessment | None  # the plan and its evidence (cost, PC, track), when safe
    # TERMINATION_LIMIT_REACHED: every plan with this first mode cheaper than this conflicts.
    unsafe_below_cost: float

    @classmethod
    def from_proto(cls, m: cdr_pb2.ManeuverOption) -> ManeuverOption:
        return cls(m.first_mode, m.first_mode_name, Termination(m.termination), m.safe,
                   PlanAssessment.from_proto(m.plan) if m.HasField("plan") else None,
                   m.unsafe_below_cost)


@dataclass(frozen=True)
class Guidance:
    """From the predicted step-N position to the encounter's next waypoint."""
    bearing_deg: float        # clockwise from north, [0, 360)
    distance_m: float
    vertical_offset_m: float

    @classmethod
    def from_proto(cls, m: cdr_pb2.Guidance) -> Guidance:
        return cls(m.bearing_deg, m.distance_m, m.vertical_offset_m)


@dataclass(frozen=True)
class Timing:
    """Wall times in seconds: the only non-deterministic part of a result."""
    prediction_s: float
    detection_s: float
    search_s: float
    total_s: float
    options_s: float  # the maneuver-options search

    @classmethod
    def from_proto(cls, m: cdr_pb2.Timing) -> Timing:
        return cls(m.prediction_s, m.detection_s, m.search_s, m.total_s, m.options_s)


@dataclass(frozen=True)
class Diagnostics:
    """What the answer was computed with and what the search did (cdr.v1.Diagnostics)."""
    algorithm: Algorithm            # the options' search algorithm
    search_depth: int               # rank of the answer in (cost, lexicographic) order
    paths_enumerated: int
    paths_rejected_without_pc: int
    pc_checks: int
    nodes: int
    stop_reason: StopReason         # TERMINATION_LIMIT_REACHED: which limit; else STOP_REASON_NONE
    options_pc_checks: int          # PC checks of the maneuver-options search
    options_nodes: int
    pc_method: PcMethod             # the method used (PC_METHOD_EXACT by default)
    safety_guarantee: SafetyGuarantee  # CERTIFIED (EXACT), STATISTICAL, CONFIDENCE_BOUND
    samples: int                    # Monte Carlo runs R (0 with EXACT)
    pc_threshold: float
    confidence_level: float         # PC_METHOD_MONTE_CARLO_CONFIDENCE only
    seed: int
    intruders_screened: int         # intruders the relevance screen proved out of reach
    pc_checks_screened: int         # search checks answered by the step screen (not in pc_checks)
    timing: Timing = field(compare=False)  # wall times differ from run to run

    @classmethod
    def from_proto(cls, m: cdr_pb2.Diagnostics) -> Diagnostics:
        return cls(Algorithm(m.algorithm), m.search_depth, m.paths_enumerated,
                   m.paths_rejected_without_pc, m.pc_checks, m.nodes, StopReason(m.stop_reason),
                   m.options_pc_checks, m.options_nodes, PcMethod(m.pc_method),
                   SafetyGuarantee(m.safety_guarantee), m.samples,
                   m.pc_threshold, m.confidence_level, m.seed, m.intruders_screened,
                   m.pc_checks_screened, Timing.from_proto(m.timing))


@dataclass(frozen=True)
class Resolution:
    """The answer of resolve(): termination, the maneuver with its evidence, the current
    plan's, diagnostics."""
    termination: Termination
    # The maneuver keeps every PC below the threshold (termination TERMINATION_NO_CONFLICT
    # or TERMINATION_RESOLVED); False for the least-risk plan of an unsafe outcome.
    safe: bool
    maneuver: PlanAssessment        # the plan to fly: modes, cost, PC, track
    current_plan: PlanAssessment
    guidance: Guidance | None       # None unless the encounter has a next_waypoint
    diagnostics: Diagnostics
    maneuver_options: tuple[ManeuverOption, ...]  # with options {"maneuverOptions": true}
    raw: cdr_pb2.ResolveResponse = field(repr=False, compare=False)

    @classmethod
    def from_proto(cls, m: cdr_pb2.ResolveResponse) -> Resolution:
        return cls(Termination(m.termination), m.safe, PlanAssessment.from_proto(m.maneuver),
                   PlanAssessment.from_proto(m.current_plan),
                   Guidance.from_proto(m.guidance) if m.HasField("guidance") else None,
                   Diagnostics.from_proto(m.diagnostics),
                   tuple(ManeuverOption.from_proto(o) for o in m.maneuver_options), m)


@dataclass(frozen=True)
class Detection:
    """The answer of detect(): the current plan's PC and conflict (eq. 14)."""
    current_plan: PlanAssessment
    diagnostics: Diagnostics
    raw: cdr_pb2.DetectResponse = field(repr=False, compare=False)

    @property
    def conflict(self) -> bool:
        return self.current_plan.conflict

    @classmethod
    def from_proto(cls, m: cdr_pb2.DetectResponse) -> Detection:
        return cls(PlanAssessment.from_proto(m.current_plan), Diagnostics.from_proto(m.diagnostics), m)


