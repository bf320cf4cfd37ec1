#!/usr/bin/env python3
"""Writes tests/data/osm/hostile/*.osm.pbf: truncated and hostile variants of
tests/data/osm/tags.osm.pbf for the PBF reader's tests and fuzz corpus.

Run from the repository root: python3 scripts/make-hostile-pbf.py
"""
import os
import struct
import zlib

SRC = "tests/data/osm/tags.osm.pbf"
OUT = "tests/data/osm/hostile"


def varint(v):
    out = bytearray()
    v &= (1 << 64) - 1
    while True:
        b = v & 0x7F
        v >>= 7
        if v:
            out.append(b | 0x80)
        else:
            out.append(b)
            return bytes(out)


def field(num, wire, payload):
    key = varint(num << 3 | wire)
    if wire == 0:
        return key + varint(payload)
    return key + varint(len(payload)) + payload


def zigzag(v):
    return (v << 1) ^ (v >> 63)


def packed_sint(values):
    return b"".join(varint(zigzag(v)) for v in values)


def frame(kind, blob):
    header = field(1, 2, kind.encode()) + field(3, 0, len(blob))
    return struct.pack(">I", len(header)) + header + blob


def blobs(data):
    """[(header bytes, blob bytes)] of a PBF file."""
    out, at = [], 0
    while at < len(data):
        (n,) = struct.unpack(">I", data[at:at + 4])
        header = data[at + 4:at + 4 + n]
        # datasize is field 3; parse the header's fields
        i, size = 0, None
        while i < len(header):
            key = header[i]; i += 1
            if key & 7 == 2:
                ln = header[i]; i += 1 + ln
            else:
                v, s = 0, 0
                while True:
                    b = header[i]; i += 1
                    v |= (b & 0x7F) << s; s += 7
                    if b < 0x80:
                        break
                if key >> 3 == 3:
                    size = v
        blob = data[at + 4 + n:at + 4 + n + size]
        out.append((header, blob))
        at += 4 + n + size
    return out


def zlib_blob(raw, raw_size=None):
    return field(2, 0, len(raw) if raw_size is None else raw_size) + field(3, 2, zlib.compress(raw))


def main():
    data = open(SRC, "rb").read()
    parts = blobs(data)
    head = struct.pack(">I", len(parts[0][0])) + parts[0][0] + parts[0][1]
    files = {}
    files["empty.osm.pbf"] = b""
    files["truncated-length.osm.pbf"] = data[:2]
    files["truncated-after-header-blob.osm.pbf"] = head + b"\x00\x00"
    files["truncated-in-header.osm.pbf"] = data[:10]
    files["truncated-in-blob.osm.pbf"] = data[:len(head) + 40]
    files["truncated-last-byte.osm.pbf"] = data[:-1]
    files["huge-header-length.osm.pbf"] = b"\xff\xff\xff\xff" + data[4:]
    def claim(size):
        header = field(1, 2, b"OSMData") + field(3, 0, size)
        return struct.pack(">I", len(header)) + header + b"x" * 64
    files["huge-datasize.osm.pbf"] = head + claim(0x7FFFFFFF)
    files["negative-datasize.osm.pbf"] = head + claim(-5)
    block = b"\x0a\x02\x0a\x00"  # a string table with one empty string, no groups
    files["huge-raw-size.osm.pbf"] = head + frame("OSMData", zlib_blob(block, 0x7FFFFFFF))
    files["bad-zlib.osm.pbf"] = head + frame("OSMData", field(2, 0, 100) + field(3, 2, b"\x78\x9c not zlib at all"))
    bomb = zlib.compress(b"\x00" * (40 * 1024 * 1024), 9)
    files["zlib-bomb.osm.pbf"] = head + frame("OSMData", field(2, 0, 1000) + field(3, 2, bomb))
    files["lzma-blob.osm.pbf"] = head + frame("OSMData", field(2, 0, 10) + field(4, 2, b"\x5d\x00\x00"))
    files["no-data-blob.osm.pbf"] = head + frame("OSMData", field(2, 0, 10))
    files["first-blob-data.osm.pbf"] = b"".join(struct.pack(">I", len(h)) + h + b for h, b in parts[1:])
    files["bad-wire-type.osm.pbf"] = head + struct.pack(">I", 3) + b"\x0f\x01\x02"
    files["garbage.osm.pbf"] = bytes((i * 97 + 13) % 256 for i in range(3000))
    # Dense nodes whose arrays disagree in length, and tags indexing past the string table.
    dense = field(1, 2, packed_sint([1, 1, 1])) + field(8, 2, packed_sint([480000000])) + field(9, 2, packed_sint([110000000])) + field(10, 2, b"\x05\x06\x00")
    group = field(2, 2, dense)
    block = field(1, 2, field(1, 2, b"")) + field(2, 2, group)
    files["dense-mismatch.osm.pbf"] = head + frame("OSMData", zlib_blob(block))
    way = field(1, 0, 7) + field(2, 2, b"\x09") + field(3, 2, b"\x09") + field(8, 2, packed_sint([1, 2]))
    block = field(1, 2, field(1, 2, b"")) + field(2, 2, field(3, 2, way))
    files["way-bad-string-index.osm.pbf"] = head + frame("OSMData", zlib_blob(block))
    os.makedirs(OUT, exist_ok=True)
    for name, content in sorted(files.items()):
        with open(os.path.join(OUT, name), "wb") as f:
            f.write(content)
        print(f"{name}: {len(content)} bytes")


if __name__ == "__main__":
    main()
