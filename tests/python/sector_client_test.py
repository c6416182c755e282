"""cdr_client's sector mode against a real cdr-server: detect_sector() and
resolve_sector() equal `cdr-cli detect-sector|resolve-sector --json` (the embedded
engine) field by field on a bundled sector file, every sector form gives the same
answer, options and max_rounds override the file, bad sectors raise CdrError naming
the field."""
import copy
import dataclasses
import json
import os
import tempfile
import unittest

import grpc
from google.protobuf import json_format

import cdr_client
from cdr.v1 import cdr_pb2
from cdr_client import CdrError, Client, Termination, UnresolvedReason
from cdr_testing import SOURCE_DIR, ServerProcess, cli_json, json_differences, load_json

SECTOR_10 = os.path.join(SOURCE_DIR, "clients/scenarios/sector/sector-10.json")


class SectorSchemaTest(unittest.TestCase):
    """The sector dataclasses cover the response schema: a field added to the .proto
    fails here until the dataclass has it."""

    def test_every_sector_response_field_is_a_dataclass_field(self):
        classes = {cdr_client.DetectSectorResult: "DetectSectorResponse",
                   cdr_client.ResolveSectorResult: "ResolveSectorResponse",
                   cdr_client.SectorDetection: "SectorDetection",
                   cdr_client.SectorPair: "SectorPair",
                   cdr_client.SectorAircraftStatus: "SectorAircraftStatus",
                   cdr_client.SectorAircraftResolution: "SectorAircraftResolution",
                   cdr_client.UnresolvedAircraft: "UnresolvedAircraft"}
        for cls, message in classes.items():
            with self.subTest(message=message):
                proto = [f.name for f in getattr(cdr_pb2, message).DESCRIPTOR.fields]
                ours = [f.name for f in dataclasses.fields(cls) if f.name != "raw"]
                self.assertEqual(sorted(ours), sorted(proto))

    def test_unresolved_reason_is_the_generated_enum(self):
        self.assertEqual({t.name: t.value for t in UnresolvedReason},
                         {v.name: v.number for v in cdr_pb2.UnresolvedReason.DESCRIPTOR.values})


def two_head_on() -> dict:
    """Two aircraft of the 10-aircraft file put head-on at the same level, 60 km apart,
    and nothing else: a conflict resolve_sector() must settle."""
    request = load_json(SECTOR_10)
    a, b = copy.deepcopy(request["sector"]["aircraft"][:2])
    for ac, x, vx in ((a, -30000.0, 200.0), (b, 30000.0, -200.0)):
        ac["state"]["mean"].update(xM=x, vxMps=vx, yM=0.0, vyMps=0.0, zM=9000.0)
    request["sector"]["aircraft"] = [a, b]
    return request


class SectorClientTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.server = ServerProcess()
        cls.client = Client(cls.server.target, timeout=60)

    @classmethod
    def tearDownClass(cls):
        cls.client.close()
        cls.server.close()

    def assert_matches_json(self, result, wire):
        diff = json_differences(result, wire)
        self.assertEqual(diff, [], "\n".join(diff[:20]))

    def test_detect_sector_equals_cli_json(self):
        d = self.client.detect_sector(SECTOR_10)
        self.assertIsInstance(d, cdr_client.DetectSectorResult)
        self.assert_matches_json(d, cli_json("detect-sector", SECTOR_10))
        self.assertTrue(d.conflict)
        self.assertEqual(d.detection.conflicting_pairs, len(d.detection.conflicts()))
        self.assertEqual([a.id for a in d.detection.aircraft],
                         [a["id"] for a in load_json(SECTOR_10)["sector"]["aircraft"]])
        # The generator aims AC000 at AC001: that pair is listed and in conflict.
        self.assertIn(("AC000", "AC001"), d.detection.conflicts())
        self.assertGreaterEqual(d.detection.status("AC000").conflicts, 1)
        self.assertEqual(d.diagnostics.pc_method, cdr_client.PcMethod.PC_METHOD_MONTE_CARLO)

    def test_resolve_sector_equals_cli_json(self):
        r = self.client.resolve_sector(SECTOR_10)
        self.assertIsInstance(r, cdr_client.ResolveSectorResult)
        self.assert_matches_json(r, cli_json("resolve-sector", SECTOR_10))
        self.assertGreater(r.before.conflicting_pairs, 0)
        self.assertEqual(r.settled, r.after.conflicting_pairs == 0)
        maneuvered = [a for a in r.aircraft if a.maneuvered]
        self.assertTrue(maneuvered)
        self.assertAlmostEqual(r.total_cost, sum(a.maneuver.cost for a in maneuvered))
        for a in maneuvered:
            self.assertTrue(a.committed)
            self.assertTrue(a.maneuver.instruction)
            self.assertEqual(len(a.maneuver.mode_indices), 12)

    def test_options_and_max_rounds_override_the_file(self):
        r = self.client.resolve_sector(SECTOR_10, options={"seed": "7"}, max_rounds=1)
        self.assertEqual(r.diagnostics.seed, 7)
        self.assertLessEqual(r.rounds, 1)
        self.assert_matches_json(r, cli_json("resolve-sector", SECTOR_10, "--seed", "7",
                                             "--max-rounds", "1"))
        d = self.client.detect_sector(SECTOR_10, options=cdr_pb2.Options(samples=500))
        self.assertEqual(d.diagnostics.samples, 500)
        self.assert_matches_json(d, cli_json("detect-sector", SECTOR_10, "--samples", "500"))

    def test_every_sector_form_gives_the_same_answer(self):
        request = two_head_on()
        want = self.client.resolve_sector(request)
        message = cdr_pb2.ResolveSectorRequest()
        json_format.ParseDict(request, message)
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "head-on.json")
            with open(path, "w") as f:
                json.dump(request, f)
            forms = {
                "request dict": (request, None),
                "sector dict": (request["sector"], request["options"]),
                "ResolveSectorRequest": (message, None),
                "DetectSectorRequest": (cdr_pb2.DetectSectorRequest(sector=message.sector,
                                                                    options=message.options), None),
                "Sector": (message.sector, message.options),
                "path": (path, None),
            }
            for form, (sector, options) in forms.items():
                with self.subTest(form=form):
                    self.assertEqual(self.client.resolve_sector(sector, options=options), want)
            self.assert_matches_json(want, cli_json("resolve-sector", path))
        # Head-on at one level: in conflict before, settled after, and the two do not
        # both keep flying at each other.
        self.assertEqual(want.before.conflicts(), [("AC000", "AC001")])
        self.assertTrue(want.settled)
        self.assertEqual(want.after.conflicting_pairs, 0)
        self.assertTrue(any(a.maneuvered for a in want.aircraft))
        self.assertIn(Termination.TERMINATION_RESOLVED,
                      {a.termination for a in want.aircraft if a.maneuvered})

    def test_not_maneuverable_aircraft_are_never_moved(self):
        request = two_head_on()
        for a in request["sector"]["aircraft"]:
            a["maneuverable"] = False
        r = self.client.resolve_sector(request)
        self.assertFalse(r.settled)
        self.assertFalse(any(a.maneuvered or a.committed for a in r.aircraft))
        self.assertEqual({u.id: (u.reason, u.conflicts_with) for u in r.unresolved},
                         {"AC000": (UnresolvedReason.UNRESOLVED_REASON_NOT_MANEUVERABLE, ("AC001",)),
                          "AC001": (UnresolvedReason.UNRESOLVED_REASON_NOT_MANEUVERABLE, ("AC000",))})

    def test_bad_sectors_raise_cdr_error_naming_the_field(self):
        request = two_head_on()
        request["sector"]["aircraft"][1]["id"] = "AC000"
        for call in (self.client.detect_sector, self.client.resolve_sector):
            with self.subTest(call=call.__name__):
                with self.assertRaises(CdrError) as e:
                    call(request)
                self.assertEqual(e.exception.code, grpc.StatusCode.INVALID_ARGUMENT)
                self.assertEqual(e.exception.field, "sector.aircraft[1].id")
                self.assertIn("duplicate", e.exception.message)
        with self.assertRaises(CdrError) as e:
            self.client.detect_sector({"sector": {"aircraft": [{"idd": "x"}]}})
        self.assertEqual(e.exception.code, grpc.StatusCode.INVALID_ARGUMENT)
        with self.assertRaises(TypeError):
            self.client.detect_sector(42)


if __name__ == "__main__":
    unittest.main()
