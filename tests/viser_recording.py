"""Read back the scene data an exported viewer page carries: the base64 recording in
window.__VISER_EMBED_DATA__, in viser's file format (8-byte size, zstd of: 8-byte msgpack
length, msgpack {messages, binaryBufferLengths, ...}, 8-byte-aligned binary buffers that
the messages' placeholders {"__binary_index", "dtype", ...} point to)."""

from __future__ import annotations

import base64
import re

import msgspec
import numpy as np
import zstandard


def decode(page: str) -> tuple[dict, list[tuple[float, dict]]]:
    """(header, [(time s, message dict with arrays resolved)]) of an exported page."""
    m = re.search(r'window\.__VISER_EMBED_DATA__="([A-Za-z0-9+/=]+)"', page)
    assert m, "the page carries no viser recording"
    raw = base64.b64decode(m.group(1))
    size = int.from_bytes(raw[:8], "little")
    inner = zstandard.ZstdDecompressor().decompress(raw[8:], max_output_size=size)
    n = int.from_bytes(inner[:8], "little")
    header = msgspec.msgpack.decode(inner[8:8 + n])
    buffers, offset = [], 8 + n
    for length in header["binaryBufferLengths"]:
        offset += (8 - offset % 8) % 8
        buffers.append(inner[offset:offset + length])
        offset += length

    def resolve(v):
        if isinstance(v, dict) and "__binary_index" in v and "dtype" in v:
            a = np.frombuffer(buffers[v["__binary_index"]], dtype=np.dtype(v["dtype"]))
            return a.reshape(v["shape"]) if "shape" in v else a
        if isinstance(v, dict):
            return {k: resolve(x) for k, x in v.items()}
        if isinstance(v, list):
            return [resolve(x) for x in v]
        return v

    return header, [(t, resolve(msg)) for t, msg in header["messages"]]


def node_messages(messages, name: str, kind: str | None = None) -> list[tuple[float, dict]]:
    """The (time, message) pairs of scene node ``name``, of message type ``kind`` if given."""
    return [(t, m) for t, m in messages if m.get("name") == name and kind in (None, m["type"])]
