#!/usr/bin/env python3
"""Decodes a .scm file (format 3.1, and 3.0) into OBJ meshes, written from
format-spec/README.md alone (standard library only).

Usage: decode_scm.py FILE.scm -o OUT.obj [--level N | --all]

Checks the magic, every chunk header, CRC-32, size, version and flag as the
spec states them, rebuilds every level from the masks (red triangles,
vertex numbering, boundary flags, closure and balance), decodes positions
(codings 0, 1, 2; predictors 0, 1), the texture coordinates, normals and
colours (written as `v x y z r g b a`), and checks the material chunk
(`mtrl`: its description, image types and sizes; --images DIR saves them).
--all writes OUT_level<k>.obj for every complete level. A truncated file
gives its complete levels with a warning (exit status 0, as scm-extract-lod).
Exit status 3 on an invalid file, 5 on a Draco-coded base (not supported)."""
import argparse
import json
import math
import os
import struct
import sys
import zlib

MAGIC = b"\x89SCM\r\n\x1a\n"
MAX_LEVELS, MAX_V, MAX_F, MAX_NEW_TRI = 21, 1 << 24, 1 << 25, 1 << 24
CRITICAL = (b"HEAD", b"BASE", b"LEVL", b"END ")
MAX_MTRL, MAX_MTRL_JSON, MAX_IMAGES = 1 << 28, 1 << 16, 16
SLOTS = ("baseColorTexture", "metallicRoughnessTexture", "normalTexture", "occlusionTexture",
         "emissiveTexture")


class Invalid(Exception):
    pass


class DracoBase(Exception):
    pass


def f64_bits(x):
    return struct.unpack("<Q", struct.pack("<d", x))[0]


def bits_f64(b):
    return struct.unpack("<d", struct.pack("<Q", b))[0]


def unzigzag(z):
    return (z >> 1) ^ -(z & 1)


def cross(u, v):
    return (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])


def dot(u, v):
    return (u[0] * v[0] + u[1] * v[1]) + u[2] * v[2]


def norm(v):
    return math.sqrt(dot(v, v))


def sub(u, v):
    return (u[0] - v[0], u[1] - v[1], u[2] - v[2])


def scale(v, s):
    return (v[0] * s, v[1] * s, v[2] * s)


AXES = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))


def planes(body, off, n, count):
    """count byte planes of n bytes -> per item the list of plane values, and the end offset."""
    return [body[off + k * n: off + (k + 1) * n] for k in range(count)], off + count * n


def gather(pl, i, d, nbytes):
    """Value of component c of item i from byte-major planes (plane d b + c holds byte b)."""
    return [sum(pl[d * b + c][i] << (8 * b) for b in range(nbytes)) for c in range(d)]


class Scm:
    def __init__(self):
        self.pos, self.tex, self.nrm, self.col = [], [], [], []
        self.red = []        # red[l]: red triangles of level l
        self.refined = []    # refined[l]: mask of level l (known once level l+1 is read)
        self.nverts = []     # nverts[l]: vertices of level l
        self.errors = []     # error bound of each level
        self.mid = {}        # (min, max) -> midpoint vertex
        self.boundary = []   # per vertex
        self.bedges = set()  # boundary edges (min, max) of the finest level read
        self.complete = False
        self.notes = []
        self.material = None  # (description, [(mime type, bytes)]) of the mtrl chunk

    # ---------------------------------------------------------------- chunks
    def read(self, data):
        if len(data) < 8:
            if MAGIC.startswith(data):
                self.notes.append("truncated: the file ends inside the magic")
                return
            raise Invalid("bad magic")
        if data[:8] != MAGIC:
            raise Invalid("bad magic")
        at, seen_head, seen_base = 8, False, False
        while True:
            if at == len(data):
                self.notes.append("truncated: the file ends after level %d of %s without END"
                                  % (len(self.nverts) - 1,
                                     self.level_count - 1 if seen_head else "?"))
                return
            if len(data) - at < 16:
                self.notes.append("truncated: the file ends inside a chunk header at 0x%x" % at)
                return
            tag, codec, r0, r1, r2, stored, raw = struct.unpack_from("<4sBBBBII", data, at)
            where = "chunk %r at 0x%x" % (tag.decode("latin-1"), at)
            if not all(65 <= ch <= 90 or 97 <= ch <= 122 or ch == 32 for ch in tag) \
                    or tag[0] == 32:
                raise Invalid(where + ": bad tag")
            if codec not in (0, 1):
                raise Invalid(where + ": unknown codec %d" % codec)
            if r0 or r1 or r2:
                raise Invalid(where + ": reserved bytes not 0")
            ancillary = 97 <= tag[0] <= 122
            if not ancillary and tag not in CRITICAL:
                raise Invalid(where + ": unknown critical chunk")
            if not seen_head and tag != b"HEAD":
                raise Invalid(where + ": the first chunk must be HEAD")
            if codec == 0 and stored != raw:
                raise Invalid(where + ": stored_size != raw_size with codec 0")
            if not ancillary:  # raw_size against what the chunk can hold, before the payload
                if tag == b"HEAD":
                    if seen_head:
                        raise Invalid(where + ": a second HEAD")
                    if codec != 0 or not 72 <= raw <= 4096:
                        raise Invalid(where + ": HEAD must be stored, raw_size 72..4096")
                elif tag == b"BASE":
                    if seen_base:
                        raise Invalid(where + ": a second BASE")
                    self.check_base_size(raw, where)
                elif tag == b"LEVL":
                    if not seen_base:
                        raise Invalid(where + ": LEVL before BASE")
                    if len(self.nverts) >= self.level_count:
                        raise Invalid(where + ": more LEVL chunks than level_count - 1")
                    self.check_levl_bounds(raw, where)
                else:  # END
                    if codec != 0 or raw != 0:
                        raise Invalid(where + ": END must be stored and empty")
                    if not seen_base or len(self.nverts) != self.level_count:
                        raise Invalid(where + ": END after %d of %d levels"
                                      % (len(self.nverts), self.level_count))
            if len(data) - at < 16 + stored + 4:
                self.notes.append("truncated: the file ends inside %s (after level %s of %s)"
                                  % (where, len(self.nverts) - 1 if seen_base else "none",
                                     self.level_count - 1))
                return
            (crc,) = struct.unpack_from("<I", data, at + 16 + stored)
            if zlib.crc32(data[at: at + 16 + stored]) != crc:
                raise Invalid(where + ": CRC mismatch")
            payload = data[at + 16: at + 16 + stored]
            at += 16 + stored + 4
            if ancillary and tag != b"mtrl":
                self.notes.append("skipped ancillary %s" % where)
                continue
            if tag == b"mtrl" and raw > MAX_MTRL:
                raise Invalid(where + ": raw_size %d beyond %d" % (raw, MAX_MTRL))
            body = payload if codec == 0 else self.inflate(payload, raw, where)
            if tag == b"HEAD":
                self.parse_head(body)
                seen_head = True
            elif tag == b"BASE":
                self.parse_base(body)
                seen_base = True
            elif tag == b"LEVL":
                self.parse_levl(body, where)
            elif tag == b"mtrl":
                self.parse_mtrl(body, where)
            else:
                if at != len(data):
                    raise Invalid("%d bytes follow END" % (len(data) - at))
                self.complete = True
                self.check_bbox()
                return

    @staticmethod
    def inflate(payload, raw, where):
        d = zlib.decompressobj()
        try:
            out = d.decompress(payload, raw)
            if not d.eof:
                if d.decompress(d.unconsumed_tail, 1):
                    raise Invalid(where + ": inflates to more than raw_size")
                if not d.eof:
                    raise Invalid(where + ": incomplete zlib stream")
        except zlib.error as e:
            raise Invalid(where + ": zlib: %s" % e)
        if len(out) != raw:
            raise Invalid(where + ": inflates to %d bytes, raw_size %d" % (len(out), raw))
        if d.unused_data:  # the spec is silent; the reference reader accepts them
            print("warning: %s: %d bytes after the zlib stream (ignored)"
                  % (where, len(d.unused_data)), file=sys.stderr)
        return out

    # ------------------------------------------------------------------ mtrl
    def parse_mtrl(self, b, where):
        if self.material is not None:
            raise Invalid(where + ": a second material chunk")
        if len(b) < 4:
            raise Invalid(where + ": shorter than its description's size")
        (n,) = struct.unpack_from("<I", b, 0)
        if not 1 <= n <= min(MAX_MTRL_JSON, len(b) - 4):
            raise Invalid(where + ": a description of %d bytes" % n)
        try:
            desc = json.loads(b[4:4 + n].decode("utf-8"))
        except (UnicodeDecodeError, ValueError):
            raise Invalid(where + ": the description is not JSON")
        if not isinstance(desc, dict) or not isinstance(desc.get("images"), list):
            raise Invalid(where + ": the description is not an object with an images array")
        if len(desc["images"]) > MAX_IMAGES:
            raise Invalid(where + ": more than %d images" % MAX_IMAGES)
        off, images = 4 + n, []
        for im in desc["images"]:
            size = im.get("byteLength") if isinstance(im, dict) else None
            if not isinstance(size, int) or size < 0 or off + size > len(b):
                raise Invalid(where + ": an image's byteLength exceeds the payload")
            if im.get("mimeType") not in ("image/png", "image/jpeg"):
                raise Invalid(where + ": image type %r" % im.get("mimeType"))
            data = b[off:off + size]
            magic = b"\x89PNG\r\n\x1a\n" if im["mimeType"] == "image/png" else b"\xff\xd8"
            if not data.startswith(magic):
                raise Invalid(where + ": an image is not the %s its entry says" % im["mimeType"])
            images.append((im["mimeType"], data))
            off += size
        if off != len(b):
            raise Invalid(where + ": %d bytes after the images" % (len(b) - off))
        for key in SLOTS:
            if key in desc:
                i = desc[key].get("image") if isinstance(desc[key], dict) else None
                if not isinstance(i, int) or not 0 <= i < len(images):
                    raise Invalid(where + ": %s names no image" % key)
        factors = desc.get("baseColorFactor", [1, 1, 1, 1])
        if not (isinstance(factors, list) and len(factors) == 4
                and all(isinstance(x, (int, float)) and 0 <= x <= 1 for x in factors)):
            raise Invalid(where + ": baseColorFactor is not 4 numbers in [0, 1]")
        for key in ("metallicFactor", "roughnessFactor"):
            x = desc.get(key, 1)
            if not isinstance(x, (int, float)) or not 0 <= x <= 1:
                raise Invalid(where + ": %s outside [0, 1]" % key)
        self.material = (desc, images)

    # ------------------------------------------------------------------ HEAD
    def parse_head(self, b):
        (major, minor, flags, levels, nv, nf) = struct.unpack_from("<HHIIII", b, 0)
        self.bbox_min = struct.unpack_from("<3d", b, 20)
        self.bbox_max = struct.unpack_from("<3d", b, 44)
        units, coding, predictor, tshift = struct.unpack_from("<BBBB", b, 68)
        if major != 3:
            raise Invalid("version %d.%d: not 3.x" % (major, minor))
        if flags & ~15:
            raise Invalid("unknown HEAD flags 0x%x" % flags)
        if not 1 <= levels <= MAX_LEVELS:
            raise Invalid("level_count %d not in 1..21" % levels)
        if not 3 <= nv <= MAX_V or not 1 <= nf <= MAX_F:
            raise Invalid("base size V=%d F=%d out of range" % (nv, nf))
        if coding > 2 or predictor > 1:
            raise Invalid("position_coding %d / predictor %d" % (coding, predictor))
        if tshift > (8 if coding == 2 else 0):
            raise Invalid("tangent shift %d with position_coding %d" % (tshift, coding))
        if flags & 4 and coding == 0:
            raise Invalid("Draco base with lossless coding")
        if units > 4:
            self.notes.append("units %d unknown" % units)
        self.version = (major, minor)
        self.flags, self.level_count, self.V, self.F = flags, levels, nv, nf
        self.units, self.coding, self.predictor, self.tshift = units, coding, predictor, tshift
        # dims, in file order: texture coordinates, normals, colours
        self.attrs = [d for bit, d in ((1, 2), (2, 3), (8, 4)) if flags & bit]

    # ------------------------------------------------------------------ BASE
    def base_attr_size(self):
        return sum(8 * d * self.V if self.coding == 0 else 8 + 4 * d * self.V for d in self.attrs)

    def check_base_size(self, raw, where):
        plain = (8 + 24 * self.V if self.coding == 0 else 16 + 12 * self.V) + 12 * self.F
        attr = self.base_attr_size()
        if self.flags & 4:
            if not 20 + attr <= raw <= plain + attr + 260:
                raise Invalid(where + ": raw_size %d out of the Draco range" % raw)
        elif raw != plain + attr:
            raise Invalid(where + ": raw_size %d, expected %d" % (raw, plain + attr))

    def parse_base(self, b):
        (err,) = struct.unpack_from("<d", b, 0)
        V, F = self.V, self.F
        if self.flags & 4:
            raise DracoBase()
        if self.coding == 0:
            pos = [struct.unpack_from("<3d", b, 8 + 24 * i) for i in range(V)]
            off = 8 + 24 * V
        else:
            (step,) = struct.unpack_from("<d", b, 8)
            if not step > 0 or not math.isfinite(step):
                raise Invalid("BASE: step %r not > 0" % step)
            bmin = self.bbox_min
            pos = []
            for i in range(V):
                q = struct.unpack_from("<3i", b, 16 + 12 * i)
                pos.append(tuple(bmin[k] + q[k] * step for k in range(3)))
            off = 16 + 12 * V
        tris = [struct.unpack_from("<3I", b, off + 12 * t) for t in range(F)]
        off += 12 * F
        attr_vals = []
        for d in self.attrs:
            if self.coding == 0:
                vals = [struct.unpack_from("<%dd" % d, b, off + 8 * d * i) for i in range(V)]
                off += 8 * d * V
            else:
                (sa,) = struct.unpack_from("<d", b, off)
                if not sa > 0 or not math.isfinite(sa):
                    raise Invalid("BASE: attribute step %r not > 0" % sa)
                vals = [tuple(q * sa for q in struct.unpack_from("<%di" % d, b, off + 8 + 4 * d * i))
                        for i in range(V)]
                off += 8 + 4 * d * V
            attr_vals.append(vals)
        assert off == len(b)
        for p in pos:
            if not all(map(math.isfinite, p)):
                raise Invalid("BASE: a position is not finite")
        for vals in attr_vals:
            for v in vals:
                if not all(map(math.isfinite, v)):
                    raise Invalid("BASE: an attribute value is not finite")
        seen_sets, directed = set(), set()
        for t, tri in enumerate(tris):
            if max(tri) >= V:
                raise Invalid("BASE: triangle %d: index >= V" % t)
            if len(set(tri)) != 3:
                raise Invalid("BASE: triangle %d repeats a vertex" % t)
            key = frozenset(tri)
            if key in seen_sets:
                raise Invalid("BASE: triangle %d repeats another's three vertices" % t)
            seen_sets.add(key)
            for j in range(3):
                e = (tri[j], tri[(j + 1) % 3])
                if e in directed:
                    raise Invalid("BASE: triangle %d: directed edge %s used twice "
                                  "(non-manifold or inconsistently oriented)" % (t, e))
                directed.add(e)
        note = self.check_vertex_manifold(tris)
        if note:
            self.notes.append(note)
        self.pos = list(pos)
        it = iter(attr_vals)
        self.tex = next(it) if self.flags & 1 else []
        self.nrm = next(it) if self.flags & 2 else []
        self.col = next(it) if self.flags & 8 else []
        self.red = [tris]
        self.nverts = [V]
        self.errors = [err]
        self.bedges = {(min(e), max(e)) for e in directed if (e[1], e[0]) not in directed}
        self.boundary = [False] * V
        for a, b2 in self.bedges:
            self.boundary[a] = self.boundary[b2] = True

    @staticmethod
    def check_vertex_manifold(tris):
        """The triangles around each vertex form one fan (a chain or a cycle of wedges)."""
        around = {}
        for tri in tris:
            for j in range(3):
                around.setdefault(tri[j], {})[tri[(j + 1) % 3]] = tri[(j + 2) % 3]
        for v, nxt in around.items():
            ends = set(nxt.values())
            starts = [x for x in nxt if x not in ends]
            cur = starts[0] if starts else next(iter(nxt))
            first, seen = cur, 0
            while cur in nxt and seen <= len(nxt):
                cur, seen = nxt[cur], seen + 1
                if cur == first:
                    break
            if seen != len(nxt):
                return "BASE: vertex %d is not manifold (accepted: the spec's test is " \
                       "directed edges, as the reference reader's)" % v
        return None

    # ------------------------------------------------------------------ LEVL
    def levl_header(self):
        return 12 if self.coding == 0 else 21

    def check_levl_bounds(self, raw, where):
        R = len(self.red[-1])
        lo = self.levl_header() + (R + 7) // 8
        hi = lo + 72 * R + sum(24 * d * R if self.coding == 0 else 8 + 12 * d * R
                               for d in self.attrs)
        if not lo <= raw <= hi:
            raise Invalid(where + ": raw_size %d not in [%d, %d]" % (raw, lo, hi))

    def parse_levl(self, b, where):
        l = len(self.nverts)
        level, err = struct.unpack_from("<Id", b, 0)
        if level != l:
            raise Invalid(where + ": level %d, expected %d" % (level, l))
        off, step, nbytes = 12, None, 8
        if self.coding:
            (step, nbytes) = struct.unpack_from("<dB", b, 12)
            off = 21
            if not step > 0 or not math.isfinite(step):
                raise Invalid(where + ": step %r not > 0" % step)
            if not 1 <= nbytes <= 4:
                raise Invalid(where + ": %d bytes per coefficient, not 1 .. 4" % nbytes)
        parents = self.red[l - 1]
        R = len(parents)
        mb = (R + 7) // 8
        mask = [bool((b[off + t // 8] >> (t % 8)) & 1) for t in range(R)]
        if R % 8 and b[off + mb - 1] >> (R % 8):
            raise Invalid(where + ": mask padding bits not 0")
        off += mb
        nref = sum(mask)
        if nref == 0:
            raise Invalid(where + ": the mask refines nothing")
        if 4 * nref > MAX_NEW_TRI:
            raise Invalid(where + ": too many refined triangles")
        # new vertices: one per distinct edge of the refined triangles, first appearance
        n0 = len(self.pos)
        new = []  # (a, b, index of the first refined triangle having it)
        for t, tri in enumerate(parents):
            if not mask[t]:
                continue
            for j in range(3):
                a, c = tri[j], tri[(j + 1) % 3]
                key = (min(a, c), max(a, c))
                if key not in self.mid:
                    self.mid[key] = n0 + len(new)
                    new.append((a, c, t))
        N = len(new)
        per_vertex = 3 * nbytes + sum(
            8 * d if self.coding == 0 else 4 * d for d in self.attrs)
        fixed = self.levl_header() + mb + (0 if self.coding == 0 else 8 * len(self.attrs))
        if len(b) != fixed + per_vertex * N:
            raise Invalid(where + ": raw_size %d, the mask implies %d"
                          % (len(b), fixed + per_vertex * N))
        # children, in the order of their parents
        children = []
        for t, tri in enumerate(parents):
            if mask[t]:
                a, bb, c = tri
                mab = self.mid[(min(a, bb), max(a, bb))]
                mbc = self.mid[(min(bb, c), max(bb, c))]
                mca = self.mid[(min(c, a), max(c, a))]
                children += [(a, mab, mca), (mab, bb, mbc), (mca, mbc, c), (mab, mbc, mca)]
        # directed edges of the red triangles of level l-1
        dedge = {}
        for t, tri in enumerate(parents):
            for j in range(3):
                dedge[(tri[j], tri[(j + 1) % 3])] = t

        def third(t, u, v):
            return [x for x in parents[t] if x != u and x != v][0]

        def across(u, v):  # corner off edge (u, v) of the red triangle having (v, u)
            t = dedge.get((v, u))
            return None if t is None else third(t, v, u)

        p = self.pos
        preds = []
        for a, bb, t in new:
            c = third(t, a, bb)
            pa, pb = p[a], p[bb]
            mid = [0.5 * (pa[k] + pb[k]) for k in range(3)]
            if self.predictor == 1:
                d = across(a, bb)
                if d is not None:
                    e1, e2 = across(bb, c), across(c, a)
                    e3, e4 = across(a, d), across(d, bb)
                    if None not in (e1, e2, e3, e4):
                        pc, pd, p1, p2, p3, p4 = p[c], p[d], p[e1], p[e2], p[e3], p[e4]
                        mid = [0.5 * (pa[k] + pb[k]) + (0.125 * (pc[k] + pd[k]) - 0.0625 * (
                            (p1[k] + p2[k]) + (p3[k] + p4[k]))) for k in range(3)]
            preds.append(mid)
        # positions
        newpos = []
        if self.coding == 0:
            pl, off = planes(b, off, N, 24)
            for i in range(N):
                x = gather(pl, i, 3, 8)
                newpos.append(tuple(bits_f64(f64_bits(preds[i][k]) ^ x[k]) for k in range(3)))
        else:
            pl, off = planes(b, off, N, 3 * nbytes)
            for i in range(N):
                r = [unzigzag(z) for z in gather(pl, i, 3, nbytes)]
                pr = preds[i]
                if self.coding == 1:
                    newpos.append(tuple(pr[k] + r[k] * step for k in range(3)))
                else:
                    f0, f1, f2 = self.frame(new[i][0], new[i][1], dedge, parents)
                    t0, t1 = r[0] << self.tshift, r[1] << self.tshift  # exact integers
                    newpos.append(tuple(pr[k] + step * (t0 * f0[k] + t1 * f1[k] + r[2] * f2[k])
                                        for k in range(3)))
        for i, q in enumerate(newpos):
            if not all(map(math.isfinite, q)):
                raise Invalid(where + ": new vertex %d: position not finite" % (n0 + i))
        # attributes, texture coordinates first; midpoint prediction
        attr_new = []
        for d in self.attrs:
            old = {2: self.tex, 3: self.nrm, 4: self.col}[d]
            vals = []
            if self.coding == 0:
                pl, off = planes(b, off, N, 8 * d)
                for i, (a, bb, _) in enumerate(new):
                    x = gather(pl, i, d, 8)
                    vals.append(tuple(bits_f64(f64_bits(0.5 * (old[a][c] + old[bb][c])) ^ x[c])
                                      for c in range(d)))
            else:
                (sa,) = struct.unpack_from("<d", b, off)
                if not sa > 0 or not math.isfinite(sa):
                    raise Invalid(where + ": attribute step %r not > 0" % sa)
                pl, off = planes(b, off + 8, N, 4 * d)
                for i, (a, bb, _) in enumerate(new):
                    r = [unzigzag(z) for z in gather(pl, i, d, 4)]
                    vals.append(tuple(0.5 * (old[a][c] + old[bb][c]) + r[c] * sa
                                      for c in range(d)))
            for v in vals:
                if not all(map(math.isfinite, v)):
                    raise Invalid(where + ": an attribute value is not finite")
            attr_new.append(vals)
        assert off == len(b)
        # commit the level
        self.pos += newpos
        it = iter(attr_new)
        if self.flags & 1:
            self.tex = self.tex + next(it)
        if self.flags & 2:
            self.nrm = self.nrm + next(it)
        if self.flags & 8:
            self.col = self.col + next(it)
        for a, bb, _ in new:  # boundary: midpoints of boundary edges
            key = (min(a, bb), max(a, bb))
            m = self.mid[key]
            isb = key in self.bedges
            self.boundary.append(isb)
            if isb:
                self.bedges.discard(key)
                self.bedges.add((min(a, m), max(a, m)))
                self.bedges.add((min(m, bb), max(m, bb)))
        self.refined.append(mask)
        self.red.append(children)
        self.nverts.append(len(self.pos))
        self.errors.append(err)
        self.level_mesh(l)  # closure and balance of the new level

    def frame(self, a, b, dedge, parents):
        if a > b:
            a, b = b, a
        p = self.pos
        n = None
        for e in ((a, b), (b, a)):
            t = dedge.get(e)
            if t is not None:
                t0, t1, t2 = parents[t]
                cr = cross(sub(p[t1], p[t0]), sub(p[t2], p[t0]))
                n = cr if n is None else (n[0] + cr[0], n[1] + cr[1], n[2] + cr[2])
        ln = norm(n)
        if ln == 0:
            return AXES
        n = scale(n, 1 / ln)
        e = sub(p[b], p[a])
        en = dot(e, n)
        e = (e[0] - n[0] * en, e[1] - n[1] * en, e[2] - n[2] * en)
        le = norm(e)
        if le == 0:
            return AXES
        f0 = scale(e, 1 / le)
        return f0, cross(n, f0), n

    # ------------------------------------------------------------ level mesh
    def level_mesh(self, l):
        """Triangles of the crack-free mesh of level l (closure rule), checking balance."""
        nl = self.nverts[l]

        def split(u, v):
            m = self.mid.get((min(u, v), max(u, v)))
            return m if m is not None and m < nl else None

        out = []
        for k in range(l + 1):
            for t, tri in enumerate(self.red[k]):
                if k == l:
                    out.append(tri)
                    continue
                if self.refined[k][t]:
                    continue
                s = [split(tri[j], tri[(j + 1) % 3]) for j in range(3)]
                js = [j for j in range(3) if s[j] is not None]
                if not js:
                    out.append(tri)
                    continue
                if len(js) > 1:
                    raise Invalid("level %d: leaf %d of level %d has %d split edges (closure)"
                                  % (l, t, k, len(js)))
                j = js[0]
                m, a, b, c = s[j], tri[j], tri[(j + 1) % 3], tri[(j + 2) % 3]
                if split(a, m) is not None or split(m, b) is not None:
                    raise Invalid("level %d: leaf %d of level %d is unbalanced" % (l, t, k))
                out += [(a, m, c), (m, b, c)]
        return out

    def check_bbox(self):
        # Quantized files: HEAD's bbox is the writer's unquantized finest level, and decoded
        # positions may lie up to a step outside it, so it is checked for coding 0 only.
        if not self.pos or self.coding != 0:
            return
        lo = tuple(min(q[k] for q in self.pos) for k in range(3))
        hi = tuple(max(q[k] for q in self.pos) for k in range(3))
        if lo != tuple(self.bbox_min) or hi != tuple(self.bbox_max):
            self.notes.append("HEAD bbox %s %s differs from the decoded %s %s"
                              % (self.bbox_min, self.bbox_max, lo, hi))


def write_obj(scm, l, path):
    n = scm.nverts[l]
    tris = scm.level_mesh(l)
    has_t, has_n = bool(scm.flags & 1), bool(scm.flags & 2)
    lines = ["# decode_scm.py: level %d, %d vertices, %d triangles" % (l, n, len(tris))]
    if scm.flags & 8:
        lines += ["v %r %r %r %r %r %r %r" % (tuple(scm.pos[i]) + tuple(scm.col[i])) for i in range(n)]
    else:
        lines += ["v %r %r %r" % tuple(scm.pos[i]) for i in range(n)]
    if has_t:
        lines += ["vt %r %r" % tuple(scm.tex[i]) for i in range(n)]
    if has_n:
        lines += ["vn %r %r %r" % tuple(scm.nrm[i]) for i in range(n)]
    for tri in tris:
        if has_t and has_n:
            lines.append("f " + " ".join("%d/%d/%d" % (v + 1, v + 1, v + 1) for v in tri))
        elif has_t:
            lines.append("f " + " ".join("%d/%d" % (v + 1, v + 1) for v in tri))
        elif has_n:
            lines.append("f " + " ".join("%d//%d" % (v + 1, v + 1) for v in tri))
        else:
            lines.append("f %d %d %d" % (tri[0] + 1, tri[1] + 1, tri[2] + 1))
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def main(argv=None):
    ap = argparse.ArgumentParser(description="Decode a .scm file (format 3.x) to OBJ.")
    ap.add_argument("file")
    ap.add_argument("-o", "--output", required=True)
    g = ap.add_mutually_exclusive_group()
    g.add_argument("--level", type=int)
    g.add_argument("--all", action="store_true")
    ap.add_argument("--images", metavar="DIR", help="save the material's images into DIR")
    args = ap.parse_args(argv)
    data = open(args.file, "rb").read()
    scm = Scm()
    try:
        scm.read(data)
    except DracoBase:
        print("Draco base: not supported by this script", file=sys.stderr)
        return 5
    except Invalid as e:
        print("%s: invalid: %s" % (args.file, e), file=sys.stderr)
        return 3
    for note in scm.notes:
        print("%s: %s" % (args.file, note), file=sys.stderr)
    if not scm.nverts:
        print("%s: no complete level" % args.file, file=sys.stderr)
        return 3
    last = len(scm.nverts) - 1
    if scm.material is not None:
        desc, images = scm.material
        print("material %r: %d images, slots %s" % (desc.get("name", ""), len(images),
              ", ".join(k for k in SLOTS if k in desc) or "none"), file=sys.stderr)
        if args.images:
            os.makedirs(args.images, exist_ok=True)
            for i, (mime, data) in enumerate(images):
                ext = ".png" if mime == "image/png" else ".jpg"
                with open(os.path.join(args.images, "image%d%s" % (i, ext)), "wb") as f:
                    f.write(data)
    if args.all:
        stem, ext = os.path.splitext(args.output)
        for l in range(last + 1):
            write_obj(scm, l, "%s_level%d%s" % (stem, l, ext or ".obj"))
    else:
        l = last if args.level is None else args.level
        if not 0 <= l <= last:
            print("%s: no level %d (complete levels 0..%d)" % (args.file, l, last),
                  file=sys.stderr)
            return 3
        write_obj(scm, l, args.output)
    for l in range(last + 1):
        print("level %d: %d vertices, %d triangles, error %r"
              % (l, scm.nverts[l], len(scm.level_mesh(l)), scm.errors[l]), file=sys.stderr)
    if not scm.complete:
        print("%s: warning: incomplete file: decoded levels 0..%d of %d"
              % (args.file, last, scm.level_count - 1), file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
