"""Client: typed, blocking calls to a cdr-server's cdr.v1.ConflictResolutionService."""
from __future__ import annotations

import os
from collections.abc import Iterable, Iterator

import grpc

from cdr.v1 import cdr_pb2, cdr_pb2_grpc

from .errors import CdrError
from .requests import EncounterLike, OptionsLike, SectorLike, build_request, build_sector_request
from .results import Detection, Resolution
from .sector_results import DetectSectorResult, ResolveSectorResult


class Client:
    """A connection to one cdr-server, plaintext or TLS.

    `target` is a gRPC target, e.g. "127.0.0.1:50051" or "dns:///cdr:50051".
    `timeout` (seconds) is the default deadline of each call; None = no client
    deadline (the server then applies its --default-timeout-s). The deadline is
    also the search deadline: a search stopped by it is DEADLINE_EXCEEDED.
    TLS, as cdr-cli's --tls-ca / --tls-cert / --tls-key: `tls_ca` is the path of
    the PEM CA that signed the server's certificate (None with TLS on = the
    system's roots); `tls_cert` and `tls_key` (PEM paths, together) are the
    client certificate for a mutual-TLS server. Any of them turns TLS on; `tls=True`
    turns it on with none. `channel` replaces all of this with a channel of
    your own. Use as a context manager, or call close(). Thread-safe, like grpc
    channels.
    """

    def __init__(self, target: str = "127.0.0.1:50051", *, timeout: float | None = 30.0,
                 tls: bool = False, tls_ca: str | os.PathLike | None = None,
                 tls_cert: str | os.PathLike | None = None,
                 tls_key: str | os.PathLike | None = None,
                 channel: grpc.Channel | None = None):
        self.target = target
        self.timeout = timeout
        if channel is None:
            tls = tls or any(p is not None for p in (tls_ca, tls_cert, tls_key))
            channel = (grpc.secure_channel(target, _credentials(tls_ca, tls_cert, tls_key))
                       if tls else grpc.insecure_channel(target))
        self._channel = channel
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

    def detect_sector(self, sector: SectorLike, *, timeout: float | None = None,
                      options: OptionsLike = None) -> DetectSectorResult:
        """The pair PC of every pair of a sector's aircraft along their plans (DetectSector).

        `sector`: see cdr_client.SectorLike (message, dict, or sector file path, as
        `cdr-cli detect-sector` reads it; a file's max_rounds is ignored here).
        `options` and `timeout` as in resolve(). Raises CdrError on failure, e.g.
        INVALID_ARGUMENT naming the field for a duplicate id or too many aircraft.
        """
        full = build_sector_request(sector, options)
        request = cdr_pb2.DetectSectorRequest(sector=full.sector, options=full.options)
        return DetectSectorResult.from_proto(self._call(self._stub.DetectSector, request, timeout))

    def resolve_sector(self, sector: SectorLike, *, timeout: float | None = None,
                       options: OptionsLike = None,
                       max_rounds: int | None = None) -> ResolveSectorResult:
        """Plans for the maneuverable aircraft in conflict such that every pair of returned
        plans is conflict-free (ResolveSector; docs/design.md#sector-mode).

        Arguments as detect_sector(); `max_rounds` replaces the request's rounds of
        "resolve, detect again" (None = the request's, default 3 on the server).
        Aircraft left in conflict are an outcome (`unresolved`, `settled == False`),
        not an error. Raises CdrError on failure.
        """
        request = build_sector_request(sector, options, max_rounds)
        return ResolveSectorResult.from_proto(
            self._call(self._stub.ResolveSector, request, timeout))

    def stream(self, encounters: Iterable[EncounterLike], *, timeout: float | None = None,
               options: OptionsLike = None) -> Iterator[Resolution]:
        """One Resolution per encounter, in order, over one ResolveStream call: a
        ground station's tick loop (see examples/tick_loop.py).

        `encounters` is any iterable (a generator that waits for the next
        surveillance update works: each request is sent when it is produced and its
        answer is yielded as soon as it arrives). Each item is an EncounterLike, with
        `options` merged over its own as in resolve(). `timeout` bounds the whole
        stream (None = no deadline: the server's --default-timeout-s still bounds each
        request). The first request that fails ends the stream: iterating raises
        CdrError with its status. An item that is not a valid request is not sent:
        the answers to the items before it are yielded, then its error is raised
        (CdrError(INVALID_ARGUMENT), or whatever `encounters` itself raised).
        Closing the generator early cancels the call.
        """
        # gRPC pulls the requests on its own thread and would turn an exception there
        # into UNKNOWN: keep it, end the requests, and raise it here after the answers
        # to the requests before it.
        failed: list[BaseException] = []

        def requests():
            try:
                for encounter in encounters:
                    yield cdr_pb2.ResolveStreamRequest(
                        request=build_request(encounter, options, cdr_pb2.ResolveRequest))
            except Exception as e:  # noqa: BLE001 - re-raised in the caller's thread
                failed.append(e)

        call = self._stub.ResolveStream(requests(), timeout=timeout)
        try:
            for answer in call:
                yield Resolution.from_proto(answer.response)
        except grpc.RpcError as e:
            raise CdrError.from_rpc_error(e) from None
        finally:
            call.cancel()  # a no-op after the end of the stream
        if failed:
            raise failed[0]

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


def _credentials(ca, cert, key) -> grpc.ChannelCredentials:
    """TLS channel credentials from PEM paths, as cdr-cli reads them."""
    if (cert is None) != (key is None):
        raise ValueError("tls_cert and tls_key go together (a client certificate and its key)")

    def read(path):
        if path is None:
            return None
        with open(path, "rb") as f:
            return f.read()
    return grpc.ssl_channel_credentials(root_certificates=read(ca), private_key=read(key),
                                        certificate_chain=read(cert))
