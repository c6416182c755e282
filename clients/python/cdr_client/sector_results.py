"""Typed sector-mode results: frozen dataclasses mirroring cdr.v1's DetectSectorResponse
and ResolveSectorResponse (proto/cdr/v1/cdr.proto, docs/design.md#sector-mode).

Field names and units are the .proto's, as in results.py; every aircraft is named by
its id, pairs by (first_id, second_id) in the request's order. Each top-level result
keeps the message it came from in `raw` (not compared, not printed).
"""
from __future__ import annotations

from dataclasses import dataclass, field

from cdr.v1 import cdr_pb2

from .results import (AlertLevel, Diagnostics, IntruderPc, PlanAssessment, StopReason, Termination,
                      TrackPoint, _proto_enum)

# Why an aircraft is left in conflict after resolve_sector(), e.g.
# UnresolvedReason.UNRESOLVED_REASON_NO_SAFE_MANEUVER.
UnresolvedReason = _proto_enum(cdr_pb2.UnresolvedReason)


@dataclass(frozen=True)
class SectorPair:
    """One pair {first, second} with both views of its pair PC."""
    first_id: str
    second_id: str
    first_view: IntruderPc       # first along its plan, second as the intruder
    second_view: IntruderPc      # the roles swapped
    conflict: bool               # either view conflicts
    earliest_conflict_step: int  # the earlier of the views'; 0 = none
    alert_level: AlertLevel      # the higher of the views'
    alert_time_s: float          # s from now of its first step; 0 = none
    max_pc: float                # over both views

    @classmethod
    def from_proto(cls, m: cdr_pb2.SectorPair) -> SectorPair:
        return cls(m.first_id, m.second_id, IntruderPc.from_proto(m.first_view),
                   IntruderPc.from_proto(m.second_view), m.conflict, m.earliest_conflict_step,
                   AlertLevel(m.alert_level), m.alert_time_s, m.max_pc)


@dataclass(frozen=True)
class SectorAircraftStatus:
    """One aircraft in a sector detection: its highest alert over its pairs and its track."""
    id: str
    alert_level: AlertLevel
    alert_time_s: float          # s from now of that alert's first step; 0 = none
    max_pc: float                # over its pairs, both views
    conflicts: int               # pairs in conflict it is part of
    plan_cost: float             # eq. 15 of its plan; inf when not a trellis path
    track: tuple[TrackPoint, ...]  # its prediction along its plan, steps 0..N

    @classmethod
    def from_proto(cls, m: cdr_pb2.SectorAircraftStatus) -> SectorAircraftStatus:
        return cls(m.id, AlertLevel(m.alert_level), m.alert_time_s, m.max_pc, m.conflicts,
                   m.plan_cost, tuple(TrackPoint.from_proto(p) for p in m.track))


@dataclass(frozen=True)
class SectorDetection:
    """Every pair of a sector along the plans detected: the pairs in conflict or alerting
    (others have neither), and every aircraft in the request's order."""
    pairs: tuple[SectorPair, ...]
    conflicting_pairs: int
    aircraft: tuple[SectorAircraftStatus, ...]
    intruders_screened: int      # by the relevance screen, over every aircraft's Detect
    pairs_screened: int          # pairs whose both views the screen removed
    predictions_made: int
    predictions_reused: int
    wall_s: float = field(compare=False)  # wall time differs from run to run

    def status(self, aircraft_id: str) -> SectorAircraftStatus:
        """The status of `aircraft_id`. Raises KeyError for an unknown id."""
        for a in self.aircraft:
            if a.id == aircraft_id:
                return a
        raise KeyError(aircraft_id)

    def conflicts(self) -> list[tuple[str, str]]:
        """The pairs in conflict as (first_id, second_id), in the response's order."""
        return [(p.first_id, p.second_id) for p in self.pairs if p.conflict]

    @classmethod
    def from_proto(cls, m: cdr_pb2.SectorDetection) -> SectorDetection:
        return cls(tuple(SectorPair.from_proto(p) for p in m.pairs), m.conflicting_pairs,
                   tuple(SectorAircraftStatus.from_proto(a) for a in m.aircraft),
                   m.intruders_screened, m.pairs_screened, m.predictions_made,
                   m.predictions_reused, m.wall_s)


@dataclass(frozen=True)
class DetectSectorResult:
    """The answer of detect_sector(): the detection and the options in force."""
    detection: SectorDetection
    diagnostics: Diagnostics
    raw: cdr_pb2.DetectSectorResponse = field(repr=False, compare=False)

    @property
    def conflict(self) -> bool:
        """Some pair conflicts."""
        return self.detection.conflicting_pairs > 0

    @classmethod
    def from_proto(cls, m: cdr_pb2.DetectSectorResponse) -> DetectSectorResult:
        return cls(SectorDetection.from_proto(m.detection), Diagnostics.from_proto(m.diagnostics), m)


@dataclass(frozen=True)
class UnresolvedAircraft:
    """An aircraft of a pair still in conflict after the last round, and why."""
    id: str
    reason: UnresolvedReason
    conflicts_with: tuple[str, ...]  # the other aircraft of its pairs in conflict

    @classmethod
    def from_proto(cls, m: cdr_pb2.UnresolvedAircraft) -> UnresolvedAircraft:
        return cls(m.id, UnresolvedReason(m.reason), tuple(m.conflicts_with))


@dataclass(frozen=True)
class SectorAircraftResolution:
    """One aircraft in a sector resolution: the plan to issue and its evidence."""
    id: str
    committed: bool              # resolved in some round: `maneuver` is issued
    termination: Termination     # of its last Resolve; TERMINATION_NO_CONFLICT when never resolved
    stop_reason: StopReason
    maneuvered: bool             # the returned plan differs from the request's
    maneuver: PlanAssessment     # the returned plan: modes, cost, track, words, its pairs' PC
    max_pc: float                # over its pairs after resolution, both views
    alert_level: AlertLevel
    alert_time_s: float
    resolve_calls: int

    @classmethod
    def from_proto(cls, m: cdr_pb2.SectorAircraftResolution) -> SectorAircraftResolution:
        return cls(m.id, m.committed, Termination(m.termination), StopReason(m.stop_reason),
                   m.maneuvered, PlanAssessment.from_proto(m.maneuver), m.max_pc,
                   AlertLevel(m.alert_level), m.alert_time_s, m.resolve_calls)


@dataclass(frozen=True)
class ResolveSectorResult:
    """The answer of resolve_sector(): a plan per aircraft such that every pair of returned
    plans is conflict-free, or the aircraft left unresolved and why."""
    aircraft: tuple[SectorAircraftResolution, ...]  # in the request's order
    before: SectorDetection      # the request's plans
    after: SectorDetection       # the returned plans, resolved aircraft committed
    rounds: int
    resolve_calls: int
    total_cost: float            # sum of the maneuvered aircraft's plan costs
    # Every aircraft of a pair still in conflict; empty exactly when after.conflicting_pairs == 0.
    unresolved: tuple[UnresolvedAircraft, ...]
    diagnostics: Diagnostics
    raw: cdr_pb2.ResolveSectorResponse = field(repr=False, compare=False)

    @property
    def settled(self) -> bool:
        """Every pair of the returned plans is conflict-free."""
        return not self.unresolved

    def resolution(self, aircraft_id: str) -> SectorAircraftResolution:
        """The resolution of `aircraft_id`. Raises KeyError for an unknown id."""
        for a in self.aircraft:
            if a.id == aircraft_id:
                return a
        raise KeyError(aircraft_id)

    @classmethod
    def from_proto(cls, m: cdr_pb2.ResolveSectorResponse) -> ResolveSectorResult:
        return cls(tuple(SectorAircraftResolution.from_proto(a) for a in m.aircraft),
                   SectorDetection.from_proto(m.before), SectorDetection.from_proto(m.after),
                   m.rounds, m.resolve_calls, m.total_cost,
                   tuple(UnresolvedAircraft.from_proto(u) for u in m.unresolved),
                   Diagnostics.from_proto(m.diagnostics), m)


__all__ = ["DetectSectorResult", "ResolveSectorResult", "SectorAircraftResolution",
           "SectorAircraftStatus", "SectorDetection", "SectorPair", "UnresolvedAircraft",
           "UnresolvedReason"]
