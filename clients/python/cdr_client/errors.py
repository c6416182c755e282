"""The one exception type of cdr_client: a failed call with its gRPC status."""
from __future__ import annotations

import re

import grpc

# "encounter.intruders[0].filter.components[].weight: sums to 0.9, ..." -> the path.
_FIELD_PATH = re.compile(r"^([A-Za-z_][A-Za-z0-9_]*(?:\[\d*\])*(?:\.[A-Za-z_][A-Za-z0-9_]*(?:\[\d*\])*)*): ")


class CdrError(Exception):
    """A call that did not produce an answer.

    `code` is the gRPC status code (grpc.StatusCode): INVALID_ARGUMENT for a bad
    request (from the server's validation, or from parsing a request file or dict
    here), DEADLINE_EXCEEDED when the timeout expired, RESOURCE_EXHAUSTED when the
    server's queue is full, UNAVAILABLE when no server answers, and so on.
    `message` is the server's (or parser's) message; for INVALID_ARGUMENT it starts
    with the field path, e.g. "options.samples: 1000 is not in 1..500 (the cap)".
    """

    def __init__(self, code: grpc.StatusCode, message: str, field: str | None = None):
        super().__init__(f"{code.name}: {message}")
        self.code = code
        self.message = message
        # The field path of an INVALID_ARGUMENT from the server's validation, e.g.
        # "encounter.intruders[0].initial_mode_probabilities"; None otherwise (a
        # request JSON error names the field in `message`).
        self.field = field

    @classmethod
    def from_rpc_error(cls, error: grpc.RpcError) -> "CdrError":
        """The CdrError of a failed grpc call (a grpc.RpcError that is a grpc.Call)."""
        code = error.code() if hasattr(error, "code") else grpc.StatusCode.UNKNOWN
        details = (error.details() if hasattr(error, "details") else str(error)) or ""
        m = _FIELD_PATH.match(details) if code == grpc.StatusCode.INVALID_ARGUMENT else None
        return cls(code, details, m.group(1) if m else None)
