"""Request building: an encounter in any accepted form -> a cdr.v1 request message."""
from __future__ import annotations

import os
from collections.abc import Mapping
from typing import Any, TypeVar, Union

import grpc
from google.protobuf import json_format

from cdr.v1 import cdr_pb2

from .errors import CdrError

# What resolve() / detect() accept as the encounter:
#  - a cdr.v1.Encounter, ResolveRequest or DetectRequest message;
#  - a dict in protobuf's JSON mapping (lowerCamelCase or snake_case keys): either a
#    request {"encounter": {...}, "options": {...}} as cdr-cli reads, or an Encounter;
#  - a str or os.PathLike: the path of a request JSON file (clients/scenarios/paper/*.json).
EncounterLike = Union[cdr_pb2.Encounter, cdr_pb2.ResolveRequest, cdr_pb2.DetectRequest,
                      Mapping[str, Any], str, os.PathLike]
# Options: a cdr.v1.Options message or its JSON-mapping dict, e.g.
# {"algorithm": "ALGORITHM_CSLVA", "seed": 3}. Fields set here override the request's
# (as cdr-cli's flags override a file's).
OptionsLike = Union[cdr_pb2.Options, Mapping[str, Any], None]

Request = TypeVar("Request", cdr_pb2.ResolveRequest, cdr_pb2.DetectRequest)

# What detect_sector() / resolve_sector() accept as the sector:
#  - a cdr.v1.Sector, ResolveSectorRequest or DetectSectorRequest message;
#  - a dict in protobuf's JSON mapping: a request {"sector": {...}, "options": {...}}
#    (a sector file, as cdr-cli detect-sector|resolve-sector reads it), or a Sector;
#  - a str or os.PathLike: the path of a sector file (clients/scenarios/sector/*.json).
SectorLike = Union[cdr_pb2.Sector, cdr_pb2.ResolveSectorRequest, cdr_pb2.DetectSectorRequest,
                   Mapping[str, Any], str, os.PathLike]


def _invalid(where: str, error: Exception) -> CdrError:
    return CdrError(grpc.StatusCode.INVALID_ARGUMENT, f"{where} JSON: {error}")


def _parse_dict(data: Mapping[str, Any], message, where: str):
    try:
        json_format.ParseDict(data, message)
    except json_format.ParseError as e:
        raise _invalid(where, e) from None
    return message


def load_request(path: str | os.PathLike, request_type: type[Request] = cdr_pb2.ResolveRequest) -> Request:
    """The request in the JSON file at `path` (protobuf's JSON mapping, unknown fields
    rejected, as cdr-cli reads it). Raises CdrError(INVALID_ARGUMENT) for bad JSON or
    an unknown field, OSError if the file cannot be read."""
    with open(path, encoding="utf-8") as f:
        text = f.read()
    try:
        return json_format.Parse(text, request_type())
    except json_format.ParseError as e:
        raise _invalid(f"{os.fspath(path)}: request", e) from None


def load_sector_request(path: str | os.PathLike) -> cdr_pb2.ResolveSectorRequest:
    """The sector file at `path`: a ResolveSectorRequest in protobuf's JSON mapping (unknown
    fields rejected, as cdr-cli reads it). Raises CdrError(INVALID_ARGUMENT) for bad JSON
    or an unknown field, OSError if the file cannot be read."""
    with open(path, encoding="utf-8") as f:
        text = f.read()
    try:
        return json_format.Parse(text, cdr_pb2.ResolveSectorRequest())
    except json_format.ParseError as e:
        raise _invalid(f"{os.fspath(path)}: sector request", e) from None


def _merge_options(request, options: OptionsLike) -> None:
    if isinstance(options, cdr_pb2.Options):
        request.options.MergeFrom(options)
    elif isinstance(options, Mapping):
        request.options.MergeFrom(_parse_dict(options, cdr_pb2.Options(), "options"))
    elif options is not None:
        raise TypeError(f"options: unsupported type {type(options).__name__}")


def build_sector_request(sector: SectorLike, options: OptionsLike,
                         max_rounds: int | None = None) -> cdr_pb2.ResolveSectorRequest:
    """A ResolveSectorRequest from a sector in any accepted form, with `options` merged over
    the request's options and `max_rounds` (when given) replacing the request's. A
    DetectSectorRequest is (sector, options) of it. Raises CdrError(INVALID_ARGUMENT) for
    a dict or file that is not a valid sector request, TypeError for an unsupported type."""
    if isinstance(sector, cdr_pb2.ResolveSectorRequest):
        request = cdr_pb2.ResolveSectorRequest()
        request.CopyFrom(sector)
    elif isinstance(sector, cdr_pb2.DetectSectorRequest):
        request = cdr_pb2.ResolveSectorRequest(sector=sector.sector, options=sector.options)
    elif isinstance(sector, cdr_pb2.Sector):
        request = cdr_pb2.ResolveSectorRequest(sector=sector)
    elif isinstance(sector, Mapping):
        if "sector" in sector or "options" in sector:
            request = _parse_dict(sector, cdr_pb2.ResolveSectorRequest(), "sector request")
        else:
            request = cdr_pb2.ResolveSectorRequest(
                sector=_parse_dict(sector, cdr_pb2.Sector(), "sector"))
    elif isinstance(sector, (str, os.PathLike)):
        request = load_sector_request(sector)
    else:
        raise TypeError(f"sector: unsupported type {type(sector).__name__}")
    _merge_options(request, options)
    if max_rounds is not None:
        request.max_rounds = max_rounds
    return request


def build_request(encounter: EncounterLike, options: OptionsLike,
                  request_type: type[Request]) -> Request:
    """A `request_type` message from an encounter in any accepted form, with `options`
    merged over the request's options. Raises CdrError(INVALID_ARGUMENT) for a dict or
    file that is not a valid request, TypeError for an unsupported type."""
    if isinstance(encounter, (cdr_pb2.ResolveRequest, cdr_pb2.DetectRequest)):
        request = request_type(encounter=encounter.encounter, options=encounter.options)
    elif isinstance(encounter, cdr_pb2.Encounter):
        request = request_type(encounter=encounter)
    elif isinstance(encounter, Mapping):
        if "encounter" in encounter or "options" in encounter:
            request = _parse_dict(encounter, request_type(), "request")
        else:
            request = request_type(encounter=_parse_dict(encounter, cdr_pb2.Encounter(), "encounter"))
    elif isinstance(encounter, (str, os.PathLike)):
        request = load_request(encounter, request_type)
    else:
        raise TypeError(f"encounter: unsupported type {type(encounter).__name__}")
    _merge_options(request, options)
    return request


__all__ = ["EncounterLike", "OptionsLike", "SectorLike", "build_request", "build_sector_request",
           "load_request", "load_sector_request"]
