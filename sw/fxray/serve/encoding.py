"""Frame encodings and the binary frame message (docs/protocol.md).

A frame message is ``u32 little-endian N``, ``N`` bytes of UTF-8 JSON metadata, then the payload. Payloads:
``rgb`` (W*H*3 bytes, rows top to bottom), ``rgba`` (W*H*4, alpha 255: what a canvas ImageData holds), ``png``
(Pillow, zlib level 1) and ``jpeg`` (Pillow, quality 90; lossy, so a client that checks pixels must not ask for it).
"""

from __future__ import annotations

import io
import json
import struct
from typing import Any

import numpy as np
import numpy.typing as npt
from PIL import Image

ENCODINGS = ("rgb", "rgba", "png", "jpeg")
LOSSLESS = ("rgb", "rgba", "png")
PNG_LEVEL = 1
JPEG_QUALITY = 90
_HDR = struct.Struct("<I")

RGB = npt.NDArray[np.uint8]


def encode(rgb: RGB, enc: str) -> bytes:
    """The payload of an (H, W, 3) uint8 image in encoding ``enc``."""
    if enc == "rgb":
        return np.ascontiguousarray(rgb).tobytes()
    if enc == "rgba":
        h, w, _ = rgb.shape
        out = np.full((h, w, 4), 255, dtype=np.uint8)
        out[..., :3] = rgb
        return out.tobytes()
    buf = io.BytesIO()
    im = Image.fromarray(np.ascontiguousarray(rgb), "RGB")
    if enc == "png":
        im.save(buf, format="PNG", compress_level=PNG_LEVEL)
    elif enc == "jpeg":
        im.save(buf, format="JPEG", quality=JPEG_QUALITY)
    else:
        raise ValueError(f"unknown encoding {enc!r} (have: {', '.join(ENCODINGS)})")
    return buf.getvalue()


def decode(payload: bytes, enc: str, width: int, height: int) -> RGB:
    """(H, W, 3) uint8 image from a payload (the inverse of :func:`encode`; lossy for jpeg)."""
    if enc in ("rgb", "rgba"):
        ch = 3 if enc == "rgb" else 4
        if len(payload) != width * height * ch:
            raise ValueError(f"{enc} payload of {len(payload)} bytes, expected {width * height * ch} for "
                             f"{width}x{height}")
        return np.frombuffer(payload, dtype=np.uint8).reshape(height, width, ch)[..., :3].copy()
    with Image.open(io.BytesIO(payload)) as im:
        out = np.asarray(im.convert("RGB"), dtype=np.uint8)
    if out.shape != (height, width, 3):
        raise ValueError(f"{enc} payload is {out.shape[1]}x{out.shape[0]}, expected {width}x{height}")
    return out


def pack(meta: dict[str, Any], payload: bytes) -> bytes:
    """One binary frame message: header length, JSON metadata, payload."""
    head = json.dumps(meta, separators=(",", ":")).encode()
    return _HDR.pack(len(head)) + head + payload


def unpack(data: bytes) -> tuple[dict[str, Any], bytes]:
    """(metadata, payload) of a binary frame message."""
    if len(data) < _HDR.size:
        raise ValueError(f"frame message of {len(data)} bytes: shorter than its header length")
    (n,) = _HDR.unpack_from(data)
    if _HDR.size + n > len(data):
        raise ValueError(f"frame header of {n} bytes does not fit the {len(data)}-byte message")
    return json.loads(data[_HDR.size:_HDR.size + n]), data[_HDR.size + n:]
