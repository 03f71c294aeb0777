"""The frame server's client messages: parsing, limits and validation (docs/protocol.md).

A client message is one JSON object, ``{"type": "frame", ...}``. Its scene edits use the scene file's own tables
and keys (``camera``, ``image``, ``light``, ``sphere``, ``cone``, ``floor``; see fxray/scenes/README.md): they are
merged into the connection's current scene document and the result goes through :func:`fxray.scene.parse`, the
validator that ``fxray render --scene FILE`` runs, so the server accepts exactly what the command line accepts.
The camera is given as x/z/yaw/pitch only: the basis is computed by the server (``fxray.scene.basis`` inside
``encode_csr``), so no client can submit a non-orthonormal one.

Every refusal is a :class:`ProtocolError` with a code, a message naming the field, and the field's path when there
is one; the server answers it on the connection, which stays open.
"""

from __future__ import annotations

import copy
import json
import math
import re
import time
from dataclasses import dataclass, field
from typing import Any

from fxray import scene
from fxray.serve.encoding import ENCODINGS

Doc = dict[str, Any]

EDIT_KEYS = ("image", "camera", "light", "sphere", "cone", "floor")
MSG_KEYS = ("type", "id", "scene", "encoding", *EDIT_KEYS)
MAX_ID = 2**53 - 1  # a JavaScript number holds it exactly


class ProtocolError(ValueError):
    """A refused message: ``code`` (docs/protocol.md), a message naming the field, the field's path or None."""

    def __init__(self, code: str, message: str, fld: str | None = None, req_id: int | None = None) -> None:
        super().__init__(message)
        self.code, self.field, self.id = code, fld, req_id

    def reply(self) -> Doc:
        return {"type": "error", "code": self.code, "message": str(self), "field": self.field, "id": self.id}


@dataclass(frozen=True)
class Limits:
    """Per-connection bounds: message bytes, frame size, messages per second (token bucket of ``burst``)."""

    max_message: int = 16384
    max_width: int = 480
    rate: float = 120.0
    burst: int = 120


@dataclass(frozen=True)
class Request:
    """A validated frame request: the scene to render, the document it came from, the encoding, the client's id."""

    scene: scene.Scene
    doc: Doc
    encoding: str
    id: int | None
    received: float = field(default_factory=time.perf_counter)


# ---------------------------------------------------------------- scene <-> document


def _hex(c: scene.RGB) -> str:
    return "#{:02x}{:02x}{:02x}".format(*c)


def scene_doc(sc: scene.Scene) -> Doc:
    """The scene as the document ``fxray.scene.parse`` reads (colours as "#rrggbb", the cone's k2)."""
    return {
        "image": {"width": sc.width, "height": sc.height, "max_depth": sc.max_depth},
        "camera": {"x": sc.camera.x, "z": sc.camera.z, "yaw": sc.camera.yaw, "pitch": sc.camera.pitch},
        "light": {"position": list(sc.light)},
        "sphere": [{"center": list(s.center), "radius": s.radius, "color": _hex(s.color), "shift": s.shift}
                   for s in sc.spheres],
        "cone": {"apex": list(sc.cone.apex), "k2": sc.cone.k2, "height": sc.cone.height, "color": _hex(sc.cone.color),
                 "shift": sc.cone.shift},
        "floor": {"pattern": sc.floor.pattern, "color1": _hex(sc.floor.color1), "color2": _hex(sc.floor.color2)},
    }


def _merge_table(base: Doc, edit: object, where: str) -> None:
    if not isinstance(edit, dict):
        raise ProtocolError("bad_value", f"{where}: expected a table (JSON object), got {_kind(edit)}", where)
    if where == "cone":  # one of half_angle or k2: an edit that gives one replaces the other
        for a, b in (("half_angle", "k2"), ("k2", "half_angle")):
            if a in edit:
                base.pop(b, None)
    base.update(copy.deepcopy(edit))


def merge(base: Doc, msg: Doc) -> Doc:
    """``base`` with the message's edits: tables merged key by key, ``sphere`` entries by index."""
    doc = copy.deepcopy(base)
    for key in EDIT_KEYS:
        if key not in msg:
            continue
        if key == "sphere":
            edits = msg[key]
            if not isinstance(edits, list) or len(edits) > len(doc["sphere"]):
                raise ProtocolError("bad_value", f"sphere: expected a list of at most {len(doc['sphere'])} tables "
                                    f"(one per sphere, in order), got {_kind(edits)}", "sphere")
            for i, e in enumerate(edits):
                _merge_table(doc["sphere"][i], e, f"sphere[{i}]")
        else:
            _merge_table(doc[key], msg[key], key)
    return doc


# ---------------------------------------------------------------- messages

_FIELD = re.compile(r"^([a-z_0-9]+(\[\d+\])?(\.[a-z_0-9]+)*(\[\d+\])?)(/[a-z_0-9]+)?:")


def _kind(v: object) -> str:
    return {dict: "an object", list: "an array", str: "a string", bool: "a boolean", type(None): "null"}.get(
        type(v), "a number")


def _scene_error(e: scene.SceneError, req_id: int | None) -> ProtocolError:
    m = _FIELD.match(str(e))
    return ProtocolError("bad_value", str(e), m.group(0)[:-1] if m else None, req_id)


def decode(text: str | bytes, limits: Limits) -> Doc:
    """The JSON object of a text message (``bad_message`` / ``too_large`` / ``bad_json`` otherwise)."""
    if isinstance(text, bytes):
        raise ProtocolError("bad_message", "binary messages are not accepted: send JSON text")
    n = len(text.encode("utf-8", "surrogatepass"))
    if n > limits.max_message:
        raise ProtocolError("too_large", f"message of {n} bytes: at most {limits.max_message} are accepted")
    try:
        msg = json.loads(text, parse_constant=_no_constant)
    except (json.JSONDecodeError, ValueError) as e:
        raise ProtocolError("bad_json", f"not valid JSON: {e}") from None
    if not isinstance(msg, dict):
        raise ProtocolError("bad_message", f"expected a JSON object, got {_kind(msg)}")
    return msg


def _no_constant(name: str) -> float:
    raise ValueError(f"{name} is not a JSON number")


def request_id(msg: Doc) -> int | None:
    v = msg.get("id")
    if v is None:
        return None
    if isinstance(v, bool) or not isinstance(v, int) or not 0 <= v <= MAX_ID:
        raise ProtocolError("bad_value", f"id: expected an integer in 0..{MAX_ID}, got {json.dumps(v)[:40]}", "id")
    return v


def parse_request(msg: Doc, base: Doc, encoding: str, limits: Limits) -> Request:
    """Validate a frame message against the connection's current document ``base`` and encoding."""
    req_id = request_id(msg)
    try:
        if msg.get("type") != "frame":
            raise ProtocolError("bad_message", f"type: expected \"frame\", got {json.dumps(msg.get('type'))[:40]}",
                                "type")
        extra = sorted(set(msg) - set(MSG_KEYS))
        if extra:
            raise ProtocolError("unknown_field", f"{extra[0]}: unknown field (allowed: {', '.join(MSG_KEYS)})",
                                extra[0])
        if "encoding" in msg:
            encoding = msg["encoding"]
            if encoding not in ENCODINGS:
                raise ProtocolError("bad_value", f"encoding: expected one of {', '.join(ENCODINGS)}, got "
                                    f"{json.dumps(encoding)[:40]}", "encoding")
        if "scene" in msg:
            base = builtin_doc(msg["scene"], base["image"])
        doc = merge(base, msg)
        try:
            sc = scene.parse(doc)
        except scene.SceneError as e:
            raise _scene_error(e, req_id) from None
        if sc.width > limits.max_width:
            raise ProtocolError("bad_value", f"image.width: at most {limits.max_width} on this server (its "
                                f"--max-size and backend), got {sc.width}", "image.width")
    except ProtocolError as e:
        e.id = req_id
        raise
    return Request(sc, doc, encoding, req_id)


def builtin_doc(name: object, image: Doc) -> Doc:
    """The document of a built-in scene (never a file path: the server reads no files for clients) at the
    connection's current size (``image``); the message's own ``image`` edits apply after it."""
    if not isinstance(name, str) or name not in scene.builtin_names():
        raise ProtocolError("bad_value", f"scene: expected a built-in scene name ({', '.join(scene.builtin_names())}), "
                            f"got {json.dumps(name)[:40]}", "scene")
    doc = scene_doc(scene.builtin(name))
    doc["image"].update(width=image["width"], height=image["height"])
    return doc


class RateLimit:
    """Token bucket: ``rate`` messages per second, at most ``burst`` at once."""

    def __init__(self, rate: float, burst: int) -> None:
        self.rate, self.burst = rate, burst
        self.tokens, self.t = float(burst), time.monotonic()
        self.dropped = 0
        self.last_error = -math.inf

    def take(self) -> bool:
        now = time.monotonic()
        self.tokens = min(self.burst, self.tokens + (now - self.t) * self.rate)
        self.t = now
        if self.tokens >= 1:
            self.tokens -= 1
            return True
        self.dropped += 1
        return False

    def error_due(self) -> ProtocolError | None:
        """One ``rate_limited`` error per second at most, counting the messages dropped since the last one."""
        now = time.monotonic()
        if now - self.last_error < 1.0:
            return None
        self.last_error, n, self.dropped = now, self.dropped, 0
        return ProtocolError("rate_limited", f"more than {self.rate:g} messages/s (burst {self.burst}): "
                             f"{n} message(s) dropped")
