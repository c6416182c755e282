"""Client: typed, blocking calls to a cdr-server's cdr.v1.ConflictResolutionService."""
from __future__ import annotations

import grpc

from cdr.v1 import cdr_pb2, cdr_pb2_grpc

from .errors import CdrError
from .requests import EncounterLike, OptionsLike, build_request
from .results import Detection, Resolution


class Client:
    """A connection to one cdr-server (plaintext gRPC).

    `target` is a gRPC target, e.g. "127.0.0.1:50051" or "dns:///cdr:50051".
    `timeout` (seconds) is the default deadline of each call; None = no client
    deadline (the server then applies its --default-timeout-s). The deadline is
    also the search deadline: a search stopped by it is DEADLINE_EXCEEDED.
    Use as a context manager, or call close(). Thread-safe, like grpc channels.
    """

    def __init__(self, target: str = "127.0.0.1:50051", *, timeout: float | None = 30.0,
                 channel: grpc.Channel | None = None):
        self.target = target
        self.timeout = timeout
        self._channel = channel if channel is not None else grpc.insecure_channel(target)
        self._stub = cdr_pb2_grpc.ConflictResolutionServiceStub(self._channel)

    def resolve(self, encounter: EncounterLike, *, timeout: float | None = None,
                options: OptionsLike = None) -> Resolution:
        """Detection, then resolution when the current plan conflicts (Resolve).

        `encounter`: see cdr_client.EncounterLike (message, dict, or request file path).
        `options`: fields that override the request's options. `timeout`: this call's
        deadline in seconds (None = the client's). "No safe maneuver" is a Resolution
        with termination TERMINATION_NO_SAFE_MANEUVER, not an error. Raises CdrError on
        failure.
        """
        request = build_request(encounter, options, cdr_pb2.ResolveRequest)
        return Resolution.from_proto(self._call(self._stub.Resolve, request, timeout))

    def detect(self, encounter: EncounterLike, *, timeout: float | None = None,
               options: OptionsLike = None) -> Detection:
        """Conflict detection on the current plan (Detect); arguments as resolve()."""
        request = build_request(encounter, options, cdr_pb2.DetectRequest)
        return Detection.from_proto(self._call(self._stub.Detect, request, timeout))

    def close(self) -> None:
        self._channel.close()

    def __enter__(self) -> Client:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def _call(self, method, request, timeout: float | None):
        try:
            return method(request, timeout=timeout if timeout is not None else self.timeout)
        except grpc.RpcError as e:
            raise CdrError.from_rpc_error(e) from None
