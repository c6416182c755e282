"""cdr_client against a real cdr-server: typed results equal cdr-cli's JSON field by
field, every encounter form gives the same answer, errors carry the gRPC code."""
import dataclasses
import json
import os
import pathlib
import socket
import tempfile
import unittest

import grpc

import cdr_client
from cdr.v1 import cdr_pb2
from cdr_client import CdrError, Client, Termination
from cdr_testing import (PAPER_SCENARIOS, SOURCE_DIR, ServerProcess, cli_json, json_differences,
                         load_json, make_pki, scenario, very_hard_request)


class SchemaTest(unittest.TestCase):
    """The typed results cover the whole response schema: a field added to the .proto
    fails here until the dataclass has it."""

    def test_every_response_enum_is_a_typed_enum_of_the_generated_values(self):
        seen, todo = set(), [cdr_pb2.ResolveResponse.DESCRIPTOR, cdr_pb2.DetectResponse.DESCRIPTOR]
        enums = {}
        while todo:
            message = todo.pop()
            for f in message.fields:
                if f.enum_type is not None:
                    enums[f.enum_type.name] = f.enum_type
                if f.message_type is not None and f.message_type.full_name not in seen:
                    seen.add(f.message_type.full_name)
                    todo.append(f.message_type)
        self.assertEqual(sorted(enums), ["AlertLevel", "Algorithm", "PcMethod", "SafetyGuarantee",
                                         "StopReason", "Termination"])
        for name, descriptor in enums.items():
            with self.subTest(enum=name):
                typed = getattr(cdr_client, name)
                self.assertEqual({t.name: t.value for t in typed},
                                 {v.name: v.number for v in descriptor.values})
                for v in descriptor.values:  # equal to the generated module's constants
                    self.assertEqual(typed[v.name], getattr(cdr_pb2, v.name))

    def test_every_response_field_is_a_dataclass_field(self):
        for cls in (cdr_client.Resolution, cdr_client.Detection, cdr_client.PlanAssessment,
                    cdr_client.IntruderPc, cdr_client.TrackPoint, cdr_client.Kinematics,
                    cdr_client.ManeuverOption, cdr_client.Guidance, cdr_client.Diagnostics,
                    cdr_client.Timing, cdr_client.ManeuverSegment, cdr_client.GeodeticPoint):
            message = {"Resolution": "ResolveResponse", "Detection": "DetectResponse"}.get(
                cls.__name__, cls.__name__)
            with self.subTest(message=message):
                proto = [f.name for f in getattr(cdr_pb2, message).DESCRIPTOR.fields]
                ours = [f.name for f in dataclasses.fields(cls) if f.name != "raw"]
                self.assertEqual(sorted(ours), sorted(proto))


class ModeRunsTest(unittest.TestCase):
    def test_groups_equal_modes_into_step_ranges(self):
        self.assertEqual(cdr_client.mode_runs(["CT+2", "CT+2", "CV", "CT+1", "CT+1", "CT+1"]),
                         "CT+2 steps 1-2, CV step 3, CT+1 steps 4-6")
        self.assertEqual(cdr_client.mode_runs([]), "(empty)")


class ClientTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.server = ServerProcess()
        cls.client = Client(cls.server.target, timeout=30)

    @classmethod
    def tearDownClass(cls):
        cls.client.close()
        cls.server.close()

    def assert_matches_json(self, result, wire):
        diff = json_differences(result, wire)
        self.assertEqual(diff, [], "\n".join(diff[:20]))

    def test_resolve_equals_cli_json_for_every_paper_scenario(self):
        for name in PAPER_SCENARIOS:
            with self.subTest(scenario=name):
                r = self.client.resolve(scenario(name))
                self.assertIsInstance(r, cdr_client.Resolution)
                self.assert_matches_json(r, cli_json("resolve", scenario(name)))
                self.assertEqual(r.safe, r.termination in (Termination.TERMINATION_RESOLVED,
                                                           Termination.TERMINATION_NO_CONFLICT))
                self.assertEqual(r.diagnostics.algorithm, cdr_client.Algorithm.ALGORITHM_BEST_FIRST)
                self.assertEqual(r.diagnostics.pc_method, cdr_client.PcMethod.PC_METHOD_EXACT)
                self.assertEqual(r.diagnostics.safety_guarantee,
                                 cdr_client.SafetyGuarantee.SAFETY_GUARANTEE_CERTIFIED)

    def test_paper_answers(self):
        h12 = self.client.resolve(scenario("h1-2"))
        self.assertEqual(h12.termination, Termination.TERMINATION_RESOLVED)
        self.assertEqual(h12.maneuver.cost, 4)
        self.assertTrue(h12.safe)
        self.assertTrue(h12.current_plan.conflict)
        self.assertFalse(h12.maneuver.conflict)
        self.assertEqual([i.intruder_id for i in h12.current_plan.intruders], ["B1", "B2"])
        self.assertEqual(len(h12.current_plan.pc("B1")), 10)
        self.assertGreaterEqual(h12.current_plan.max_pc, h12.diagnostics.pc_threshold)
        self.assertLess(h12.maneuver.max_pc, h12.diagnostics.pc_threshold)
        unavoidable = self.client.resolve(scenario("unavoidable"))
        self.assertEqual(unavoidable.termination, Termination.TERMINATION_NO_SAFE_MANEUVER)
        self.assertFalse(unavoidable.safe)

    def test_the_maneuver_in_words_and_the_geodetic_form(self):
        # h1-1: CT+1 for a step, CT+2 for eight, CV; heading 090 -> 085 -> 005.
        r = self.client.resolve(scenario("h1-1"))
        self.assertEqual(r.maneuver.instruction,
                         "turn left 1°/s for 5 s, then left 2°/s for 40 s, then straight")
        self.assertEqual([s.words for s in r.maneuver.segments],
                         ["turn left 1°/s for 5 s", "left 2°/s for 40 s", "straight"])
        self.assertIsInstance(r.maneuver.segments[0], cdr_client.ManeuverSegment)
        self.assertAlmostEqual(r.maneuver.segments[1].end_heading_deg, 5, places=9)
        self.assertIsNone(r.maneuver.track[0].position_geodetic)
        # The same scenario in the geodetic form: the same plan and words, and
        # positions on WGS-84 (the reference is 0 N, 30 W, 30000 ft).
        g = self.client.resolve(os.path.join(SOURCE_DIR, "clients/scenarios/paper-geodetic/h1-1.json"))
        self.assertEqual(g.maneuver.mode_indices, r.maneuver.mode_indices)
        self.assertEqual(g.maneuver.instruction, r.maneuver.instruction)
        start = g.maneuver.track[0].position_geodetic
        self.assertIsInstance(start, cdr_client.GeodeticPoint)
        self.assertAlmostEqual(start.latitude_deg, 0, places=9)
        self.assertAlmostEqual(start.longitude_deg, -30, places=9)
        self.assertAlmostEqual(start.altitude_ft, 30000, places=3)

    def test_every_encounter_form_gives_the_same_resolution(self):
        path = scenario("h2-2")
        want = self.client.resolve(path)
        as_dict = load_json(path)
        request = cdr_client.load_request(path)
        forms = {
            "request dict": (as_dict, None),
            "encounter dict": (as_dict["encounter"], as_dict["options"]),
            "ResolveRequest": (request, None),
            "DetectRequest": (cdr_pb2.DetectRequest(encounter=request.encounter,
                                                    options=request.options), None),
            "Encounter": (request.encounter, request.options),
            "PathLike": (pathlib.Path(path), None),
        }
        for form, (encounter, options) in forms.items():
            with self.subTest(form=form):
                self.assertEqual(self.client.resolve(encounter, options=options), want)

    def test_options_override_the_request_file(self):
        # h1-2 with the paper's Monte Carlo at seed 3 is NO_SAFE_MANEUVER (its
        # description; docs/design.md#paper-scenarios).
        r = self.client.resolve(scenario("h1-2"),
                                options={"pcMethod": "PC_METHOD_MONTE_CARLO", "seed": "3"})
        self.assertEqual(r.termination, Termination.TERMINATION_NO_SAFE_MANEUVER)
        self.assertFalse(r.safe)
        self.assertEqual(r.diagnostics.safety_guarantee,
                         cdr_client.SafetyGuarantee.SAFETY_GUARANTEE_STATISTICAL)
        self.assert_matches_json(r, cli_json("resolve", scenario("h1-2"), "--seed", "3",
                                             "--pc-method", "monte-carlo"))
        cslva = self.client.resolve(scenario("h1-2"),
                                    options=cdr_pb2.Options(algorithm=cdr_pb2.ALGORITHM_CSLVA))
        self.assertEqual(cslva.diagnostics.algorithm, cdr_client.Algorithm.ALGORITHM_CSLVA)
        self.assert_matches_json(cslva, cli_json("resolve", scenario("h1-2"), "--algorithm", "cslva"))

    def test_guidance_when_the_encounter_has_a_next_waypoint(self):
        request = load_json(scenario("h1-1"))
        self.assertIsNone(self.client.resolve(request).guidance)
        request["encounter"]["nextWaypoint"] = {"xM": 40000, "yM": 3000, "zM": 0}
        g = self.client.resolve(request).guidance
        self.assertIsInstance(g, cdr_client.Guidance)
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "waypoint.json")
            with open(path, "w") as f:
                json.dump(request, f)
            self.assert_matches_json(self.client.resolve(path), cli_json("resolve", path))

    def test_maneuver_options_and_pc_bounds_equal_cli_json(self):
        with_options = load_json(scenario("v-2"))
        with_options["options"]["maneuverOptions"] = True
        confidence = load_json(scenario("h1-2"))
        confidence["options"].update(pcMethod="PC_METHOD_MONTE_CARLO_CONFIDENCE", samples=3000)
        r = self.client.resolve(with_options)
        self.assertTrue(any(o.plan is not None for o in r.maneuver_options))
        self.assertTrue(any(o.plan is None for o in r.maneuver_options))
        d = self.client.detect(confidence)
        self.assertEqual(d.diagnostics.pc_method,
                         cdr_client.PcMethod.PC_METHOD_MONTE_CARLO_CONFIDENCE)
        self.assertTrue(d.current_plan.intruders[0].pc_upper_bound)
        with tempfile.TemporaryDirectory() as tmp:
            for command, request, result in (("resolve", with_options, r),
                                             ("detect", confidence, d)):
                path = os.path.join(tmp, command + ".json")
                with open(path, "w") as f:
                    json.dump(request, f)
                self.assert_matches_json(result, cli_json(command, path))

    def test_detect_equals_cli_json(self):
        for name in ("h1-2", "v-1", "unavoidable"):
            with self.subTest(scenario=name):
                d = self.client.detect(scenario(name))
                self.assertIsInstance(d, cdr_client.Detection)
                self.assertTrue(d.conflict)
                self.assert_matches_json(d, cli_json("detect", scenario(name)))

    def test_invalid_request_raises_invalid_argument_naming_the_field(self):
        bad = load_json(scenario("h1-2"))
        bad["encounter"]["intruders"][1]["initialModeProbabilities"] = [0.8, 0.1, 0.0]
        with self.assertRaises(CdrError) as e:
            self.client.resolve(bad)
        self.assertEqual(e.exception.code, grpc.StatusCode.INVALID_ARGUMENT)
        self.assertEqual(e.exception.field, "encounter.intruders[1].initial_mode_probabilities")
        self.assertIn("sums to 0.9", e.exception.message)
        self.assertIn("INVALID_ARGUMENT", str(e.exception))

        with self.assertRaises(CdrError) as e:
            self.client.detect(scenario("h1-2"), options={"samples": 0})
        self.assertEqual(e.exception.code, grpc.StatusCode.INVALID_ARGUMENT)
        self.assertEqual(e.exception.field, "options.samples")

    def test_bad_request_json_raises_invalid_argument(self):
        bad = load_json(scenario("h1-2"))
        bad["encounter"]["ownship"]["turnRate"] = 1
        with self.assertRaises(CdrError) as e:
            self.client.resolve(bad)
        self.assertEqual(e.exception.code, grpc.StatusCode.INVALID_ARGUMENT)
        self.assertIn("turnRate", e.exception.message)
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "bad.json")
            with open(path, "w") as f:
                json.dump(bad, f)
            with self.assertRaises(CdrError) as e:
                self.client.resolve(path)
            self.assertEqual(e.exception.code, grpc.StatusCode.INVALID_ARGUMENT)
            self.assertIn(path, e.exception.message)
            self.assertIn("turnRate", e.exception.message)
        with self.assertRaises(TypeError):
            self.client.resolve(42)

    def test_tiny_timeout_is_deadline_exceeded(self):
        # 1 ms leaves no time to answer (the engine stops a margin of at least
        # 2 ms before the deadline): DEADLINE_EXCEEDED.
        with self.assertRaises(CdrError) as e:
            self.client.resolve(very_hard_request(), timeout=0.001)
        self.assertEqual(e.exception.code, grpc.StatusCode.DEADLINE_EXCEEDED)
        with Client(self.server.target, timeout=0.001) as short:  # the client's default
            with self.assertRaises(CdrError) as e:
                short.resolve(very_hard_request())
            self.assertEqual(e.exception.code, grpc.StatusCode.DEADLINE_EXCEEDED)

    def test_deadline_with_time_left_answers_the_best_candidate_unsafe(self):
        # As options.timeout_s: the search stops before the deadline and the
        # least-risk candidate comes back, marked unsafe.
        slow = very_hard_request()
        slow["options"]["samples"] = 20000  # slower checks: the search does not end
        # 2 s: room for the prediction on a loaded machine; whether the deadline
        # or the search's memory cap stops it, the answer is the best candidate.
        r = self.client.resolve(slow, timeout=2.0)
        self.assertEqual(r.termination, Termination.TERMINATION_LIMIT_REACHED)
        self.assertFalse(r.safe)
        # The server stopped those searches: a normal call is answered.
        self.assertEqual(self.client.resolve(scenario("h1-1"), timeout=10).termination,
                         Termination.TERMINATION_RESOLVED)

    def test_no_server_is_unavailable(self):
        with socket.socket() as s:  # a port nobody listens on
            s.bind(("127.0.0.1", 0))
            port = s.getsockname()[1]
        with Client(f"127.0.0.1:{port}", timeout=5) as nobody:
            with self.assertRaises(CdrError) as e:
                nobody.resolve(scenario("h1-1"))
        self.assertEqual(e.exception.code, grpc.StatusCode.UNAVAILABLE)
        self.assertIsNone(e.exception.field)


if __name__ == "__main__":
    unittest.main()


class StreamTest(unittest.TestCase):
    """Client.stream() over ResolveStream: one answer per tick, in order, each equal to
    the unary answer; a bad tick ends the stream with its status."""

    @classmethod
    def setUpClass(cls):
        cls.server = ServerProcess()
        cls.client = Client(cls.server.target, timeout=30)

    @classmethod
    def tearDownClass(cls):
        cls.client.close()
        cls.server.close()

    def test_one_answer_per_request_in_order_equal_to_resolve(self):
        names = ["h1-2", "v-1", "unavoidable", "h1-2", "h2-1"]

        def ticks():  # a generator, as a tick loop produces its requests
            for name in names:
                yield scenario(name)

        answers = list(self.client.stream(ticks()))
        self.assertEqual(len(answers), len(names))
        for name, r in zip(names, answers):
            with self.subTest(scenario=name):
                self.assertEqual(r, self.client.resolve(scenario(name)))

    def test_options_apply_to_every_request(self):
        answers = list(self.client.stream([scenario("h1-2")] * 2,
                                          options={"algorithm": "ALGORITHM_CSLVA"}))
        self.assertEqual([a.diagnostics.algorithm for a in answers],
                         [cdr_client.Algorithm.ALGORITHM_CSLVA] * 2)

    def test_a_bad_request_ends_the_stream_with_its_status(self):
        bad = load_json(scenario("h1-2"))
        bad["options"]["samples"] = 0
        got = []
        with self.assertRaises(CdrError) as e:
            for r in self.client.stream([scenario("v-1"), bad, scenario("v-1")]):
                got.append(r)
        self.assertEqual(len(got), 1)
        self.assertEqual(e.exception.code, grpc.StatusCode.INVALID_ARGUMENT)
        self.assertEqual(e.exception.field, "options.samples")

    def test_a_malformed_item_raises_its_error_after_the_answers_before_it(self):
        got = []
        with self.assertRaises(CdrError) as e:
            for r in self.client.stream([scenario("v-1"), {"encounter": {"bogusField": 1}},
                                         scenario("v-1")]):
                got.append(r)
        self.assertEqual(len(got), 1)
        self.assertEqual(e.exception.code, grpc.StatusCode.INVALID_ARGUMENT)
        self.assertIn("bogusField", e.exception.message)

        def feed():  # the caller's own generator fails: its exception, not UNKNOWN
            yield scenario("v-1")
            raise RuntimeError("surveillance feed lost")
        with self.assertRaisesRegex(RuntimeError, "surveillance feed lost"):
            list(self.client.stream(feed()))


class TlsTest(unittest.TestCase):
    """tls_ca / tls_cert / tls_key against a mutual-TLS cdr-server on 127.0.0.1."""

    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.TemporaryDirectory()
        cls.pki = make_pki(cls.dir.name)
        cert, key = cls.pki["server"]
        cls.server = ServerProcess("--tls-cert=" + cert, "--tls-key=" + key,
                                   "--tls-client-ca=" + cls.pki["ca"][0])

    @classmethod
    def tearDownClass(cls):
        cls.server.close()
        cls.dir.cleanup()

    def test_mutual_tls_resolves(self):
        cert, key = self.pki["client"]
        with Client(self.server.target, timeout=30, tls_ca=self.pki["ca"][0], tls_cert=cert,
                    tls_key=key) as client:
            r = client.resolve(scenario("h1-2"))
            self.assertEqual(r.termination, Termination.TERMINATION_RESOLVED)
            self.assertEqual(len(list(client.stream([scenario("v-1")] * 2))), 2)

    def test_without_a_client_certificate_or_without_tls_the_call_fails(self):
        for kwargs in ({"tls_ca": self.pki["ca"][0]}, {}):
            with self.subTest(tls=bool(kwargs)):
                with Client(self.server.target, timeout=5, **kwargs) as client:
                    with self.assertRaises(CdrError) as e:
                        client.detect(scenario("h1-2"))
                    self.assertEqual(e.exception.code, grpc.StatusCode.UNAVAILABLE)

    def test_a_certificate_needs_its_key(self):
        with self.assertRaises(ValueError):
            Client(self.server.target, tls_ca=self.pki["ca"][0], tls_cert=self.pki["client"][0])
