#!/usr/bin/env python3
"""Dumps a .scm file field by field, written from format-spec/README.md alone
(standard library only): an independent reader of the chunk layout, the HEAD,
BASE and LEVL payloads, and the CRC-32s. Usage: dump_scm.py FILE.scm"""
import struct
import sys
import zlib

MAGIC = b"\x89SCM\r\n\x1a\n"


def main(path):
    data = open(path, "rb").read()
    assert data[:8] == MAGIC, "bad magic"
    print(f"0x0000  magic  {data[:8].hex(' ')}")
    at, n_red = 8, None
    while at < len(data):
        tag, codec, r0, r1, r2, stored, raw = struct.unpack_from("<4sBBBBII", data, at)
        payload = data[at + 16: at + 16 + stored]
        (crc,) = struct.unpack_from("<I", data, at + 16 + stored)
        ok = zlib.crc32(data[at: at + 16 + stored]) == crc
        print(f"0x{at:04x}  chunk {tag.decode()!r} codec {codec} stored {stored} raw {raw} "
              f"crc 0x{crc:08x} ({'ok' if ok else 'MISMATCH'})")
        body = zlib.decompress(payload) if codec == 1 else payload
        assert len(body) == raw
        if tag == b"HEAD":
            (major, minor, flags, levels, nv, nf) = struct.unpack_from("<HHIIII", body, 0)
            bbox = struct.unpack_from("<6d", body, 20)
            units, coding, predictor, tangent_shift = struct.unpack_from("<BBBB", body, 68)
            print(f"        version {major}.{minor} flags {flags} levels {levels} base vertices {nv} "
                  f"base triangles {nf}")
            print(f"        bbox min {bbox[:3]} max {bbox[3:]} units {units} position coding {coding} "
                  f"predictor {predictor} ({'butterfly' if predictor == 1 else 'edge midpoint'})"
                  + (f" tangent shift {tangent_shift}" if tangent_shift else ""))
        elif tag == b"BASE":
            (err,) = struct.unpack_from("<d", body, 0)
            if flags & 4:  # a Draco stream of the grid and the triangles
                (step,) = struct.unpack_from("<d", body, 8)
                (n,) = struct.unpack_from("<I", body, 16)
                print(f"        error {err!r} step {step!r}")
                print(f"        Draco stream of {n} bytes: {body[20:28]!r}...")
                n_red = nf
                at += 16 + stored + 4
                continue
            if coding == 0:
                pts = [struct.unpack_from("<3d", body, 8 + 24 * i) for i in range(nv)]
                off = 8 + 24 * nv
            else:
                (step,) = struct.unpack_from("<d", body, 8)
                grid = [struct.unpack_from("<3i", body, 16 + 12 * i) for i in range(nv)]
                pts = [tuple(bbox[k] + g[k] * step for k in range(3)) for g in grid]
                off = 16 + 12 * nv
                print(f"        step {step!r}")
            tris = [struct.unpack_from("<3I", body, off + 12 * i) for i in range(nf)]
            print(f"        error {err!r}")
            print(f"        vertex 0 {pts[0]}, vertex {nv - 1} {pts[-1]}")
            print(f"        triangles {tris}")
            n_red = nf
        elif tag == b"LEVL":
            level, err = struct.unpack_from("<Id", body, 0)
            fixed = 12 if coding == 0 else 21
            k = 8 if coding == 0 else body[20]  # bytes per coefficient
            mask_bytes = (n_red + 7) // 8
            mask = [(body[fixed + t // 8] >> (t % 8)) & 1 for t in range(n_red)]
            per_vertex = 3 * k
            attr = 0  # bytes per new vertex and fixed bytes of the attribute sections
            for present, d in ((flags & 1, 2), (flags & 2, 3)):
                if present:
                    per_vertex += 8 * d if coding == 0 else 4 * d
                    attr += 0 if coding == 0 else 8
            n_new = (len(body) - fixed - mask_bytes - attr) // per_vertex
            print(f"        level {level} error {err!r}" +
                  ("" if coding == 0 else f" step {struct.unpack_from('<d', body, 12)[0]!r} "
                                          f"bytes per coefficient {k}"))
            print(f"        mask of {n_red} parent triangles: {''.join(map(str, mask))} "
                  f"({sum(mask)} refined)")
            print(f"        {n_new} new vertices, {per_vertex} byte planes of {n_new} bytes "
                  f"(low bytes of x, y, z first)")
            n_red = 4 * sum(mask)
        at += 16 + stored + 4


if __name__ == "__main__":
    main(sys.argv[1])
