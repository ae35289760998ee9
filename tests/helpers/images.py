"""Pictures the tests plant: what a hostile file shows a reader."""

from __future__ import annotations


def png_header_only(width: int, height: int) -> bytes:
    """A PNG whose header says width x height and whose data is one short row: what a decompression bomb
    shows before it is decoded (its size), made without the memory to hold it."""
    import struct
    import zlib

    def chunk(kind: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    header = struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)  # 8-bit grey
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(b"\0" * 64))
            + chunk(b"IEND", b""))
