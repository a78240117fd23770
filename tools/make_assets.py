#!/usr/bin/env python3
"""Generate flsim's CAD models of subsea infrastructure as Wavefront OBJ files.

Python 3 standard library only; deterministic (same bytes on every run).

    python3 tools/make_assets.py            # (re)write assets/*.obj, then verify them
    python3 tools/make_assets.py --check    # only verify the existing files on disk

Conventions for every asset: metres, z up, the base rests on z = 0 (nothing below),
origin at the centre of the x-y bounding box, x is the long / principal axis.

Every part is a closed solid (box, prism, cylinder/frustum, swept pipe, torus) with
its own vertices; triangles are wound counter-clockwise seen from outside. Parts may
interpenetrate (as in most CAD exports), so the assembly as a whole is a set of closed
shells rather than one manifold surface.
"""
import math
import os
import sys

# --------------------------------------------------------------------------- vectors


def add(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def mul(a, s):
    return (a[0] * s, a[1] * s, a[2] * s)


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def length(a):
    return math.sqrt(dot(a, a))


def normalize(a):
    n = length(a)
    if n < 1e-12:
        raise ValueError("zero-length vector")
    return (a[0] / n, a[1] / n, a[2] / n)


def lerp(a, b, t):
    return (a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t, a[2] + (b[2] - a[2]) * t)


def centroid(pts):
    n = float(len(pts))
    return (sum(p[0] for p in pts) / n, sum(p[1] for p in pts) / n, sum(p[2] for p in pts) / n)


def rotate_about(p, origin, axis, ang):
    """Rodrigues rotation of point p about the line (origin, unit axis) by ang radians."""
    k = normalize(axis)
    v = sub(p, origin)
    c, s = math.cos(ang), math.sin(ang)
    r = add(add(mul(v, c), mul(cross(k, v), s)), mul(k, dot(k, v) * (1.0 - c)))
    return add(origin, r)


def frame(d, up=None):
    """Orthonormal (d, u, v) with d the unit axis. With `up`, v is up made orthogonal to d."""
    d = normalize(d)
    if up is not None:
        v = normalize(sub(up, mul(d, dot(up, d))))
        u = cross(v, d)
        return d, u, v
    ref = (0.0, 0.0, 1.0) if abs(d[2]) < 0.9 else (1.0, 0.0, 0.0)
    u = normalize(cross(d, ref))
    v = cross(d, u)
    return d, u, v


def rot180(p):
    """180 degree rotation about the vertical z axis."""
    return (-p[0], -p[1], p[2])


X = (1.0, 0.0, 0.0)
Y = (0.0, 1.0, 0.0)
Z = (0.0, 0.0, 1.0)

# --------------------------------------------------------------------------- mesh


class Mesh:
    def __init__(self, name):
        self.name = name
        self.v = []
        self.f = []
        self.groups = []  # (group name, index of its first face)

    def group(self, name):
        self.groups.append((name, len(self.f)))

    # -- low level
    def _emit(self, base, tri, ref):
        """Append triangle (local indices) wound so its normal points away from ref."""
        a, b, c = (self.v[base + k] for k in tri)
        n = cross(sub(b, a), sub(c, a))
        if length(n) < 1e-12:
            raise ValueError("degenerate triangle in %s" % self.name)
        side = dot(n, sub(centroid((a, b, c)), ref))
        if abs(side) < 1e-14:
            raise ValueError("cannot orient triangle in %s" % self.name)
        if side < 0:
            tri = (tri[0], tri[2], tri[1])
        self.f.append((base + tri[0], base + tri[1], base + tri[2]))

    def convex(self, pts, polys):
        """A closed convex solid: points and planar convex polygons (local indices).
        Each polygon is fanned into triangles wound outward (away from the centroid)."""
        base = len(self.v)
        self.v.extend(pts)
        c = centroid(pts)
        for poly in polys:
            for i in range(1, len(poly) - 1):
                self._emit(base, (poly[0], poly[i], poly[i + 1]), c)

    def add_mesh(self, other, fn=None):
        base = len(self.v)
        self.v.extend(fn(p) if fn else p for p in other.v)
        self.f.extend((a + base, b + base, c + base) for a, b, c in other.f)

    # -- primitives
    def hexa(self, p):
        """Convex hexahedron; p[ix*4 + iy*2 + iz] like the corners of a box."""
        faces = [(0, 1, 3, 2), (4, 5, 7, 6), (0, 1, 5, 4), (2, 3, 7, 6), (0, 2, 6, 4), (1, 3, 7, 5)]
        self.convex(list(p), faces)

    def box(self, center, size, axes=(X, Y, Z)):
        u, v, w = axes
        pts = []
        for sx in (-0.5, 0.5):
            for sy in (-0.5, 0.5):
                for sz in (-0.5, 0.5):
                    pts.append(add(center, add(add(mul(u, sx * size[0]), mul(v, sy * size[1])), mul(w, sz * size[2]))))
        self.hexa(pts)

    def aabox(self, lo, hi):
        self.box(lerp(lo, hi, 0.5), sub(hi, lo))

    def beam(self, p0, p1, w, h, up=None):
        """Box-section member from p0 to p1; section w (across) x h (along `up`)."""
        d, u, v = frame(sub(p1, p0), up)
        self.box(lerp(p0, p1, 0.5), (length(sub(p1, p0)), w, h), (d, u, v))

    def prism(self, poly, offset):
        """Planar convex polygon extruded by the vector offset."""
        n = len(poly)
        pts = list(poly) + [add(p, offset) for p in poly]
        faces = [tuple(range(n)), tuple(range(n, 2 * n))]
        faces += [(i, (i + 1) % n, n + (i + 1) % n, n + i) for i in range(n)]
        self.convex(pts, faces)

    def cylinder(self, p0, p1, r0, n=16, r1=None):
        """Closed cylinder (or frustum when r1 is given) from p0 to p1."""
        r1 = r0 if r1 is None else r1
        d, u, v = frame(sub(p1, p0))
        ring0, ring1 = [], []
        for k in range(n):
            a = 2.0 * math.pi * k / n
            e = add(mul(u, math.cos(a)), mul(v, math.sin(a)))
            ring0.append(add(p0, mul(e, r0)))
            ring1.append(add(p1, mul(e, r1)))
        pts = ring0 + ring1 + [p0, p1]
        c0, c1 = 2 * n, 2 * n + 1
        faces = [(k, (k + 1) % n, n + (k + 1) % n, n + k) for k in range(n)]
        faces += [(c0, k, (k + 1) % n) for k in range(n)]
        faces += [(c1, n + k, n + (k + 1) % n) for k in range(n)]
        self.convex(pts, faces)

    def sweep(self, path, r, n=16):
        """Closed pipe of radius r swept along an open polyline (parallel-transport frames)."""
        m = len(path)
        tangents = []
        for i in range(m):
            a = path[max(i - 1, 0)]
            b = path[min(i + 1, m - 1)]
            tangents.append(normalize(sub(b, a)))
        _, u, _ = frame(tangents[0])
        rings = []
        for i in range(m):
            t = tangents[i]
            u = normalize(sub(u, mul(t, dot(u, t))))
            v = cross(t, u)
            rings.append([add(path[i], add(mul(u, r * math.cos(2 * math.pi * k / n)),
                                           mul(v, r * math.sin(2 * math.pi * k / n)))) for k in range(n)])
        base = len(self.v)
        for ring in rings:
            self.v.extend(ring)
        self.v.append(path[0])
        self.v.append(path[-1])
        c0, c1 = m * n, m * n + 1
        for i in range(m - 1):
            ref = lerp(path[i], path[i + 1], 0.5)
            for k in range(n):
                a, b = i * n + k, i * n + (k + 1) % n
                c, d = a + n, b + n
                self._emit(base, (a, b, d), ref)
                self._emit(base, (a, d, c), ref)
        for k in range(n):
            self._emit(base, (c0, k, (k + 1) % n), path[1])
            last = (m - 1) * n
            self._emit(base, (c1, last + k, last + (k + 1) % n), path[-2])

    def torus(self, center, axis, R, r, nmaj=16, nmin=8):
        d, u, v = frame(axis)
        base = len(self.v)
        for i in range(nmaj):
            a = 2 * math.pi * i / nmaj
            e = add(mul(u, math.cos(a)), mul(v, math.sin(a)))
            for j in range(nmin):
                b = 2 * math.pi * j / nmin
                self.v.append(add(center, add(mul(e, R + r * math.cos(b)), mul(d, r * math.sin(b)))))
        for i in range(nmaj):
            a = 2 * math.pi * (i + 0.5) / nmaj
            ref = add(center, mul(add(mul(u, math.cos(a)), mul(v, math.sin(a))), R))
            i2 = (i + 1) % nmaj
            for j in range(nmin):
                j2 = (j + 1) % nmin
                p, q, s, t = i * nmin + j, i * nmin + j2, i2 * nmin + j, i2 * nmin + j2
                self._emit(base, (p, s, t), ref)
                self._emit(base, (p, t, q), ref)


# --------------------------------------------------------------------------- components


def elbow_path(p, a, b, R, nseg=6):
    """Centre line of a bend starting at p heading along a, ending heading along b."""
    a = normalize(a)
    w = normalize(sub(b, mul(a, dot(b, a))))
    theta = math.acos(max(-1.0, min(1.0, dot(a, normalize(b)))))
    c = add(p, mul(w, R))
    pts = []
    for i in range(nseg + 1):
        ph = theta * i / nseg
        pts.append(add(c, mul(add(mul(w, -math.cos(ph)), mul(a, math.sin(ph))), R)))
    return pts


def handwheel(m, center, axis, R=0.18, r=0.02, spokes=4):
    """ROV/diver handwheel: rim torus, spokes and hub, in the plane normal to axis."""
    d, u, v = frame(axis)
    m.torus(center, d, R, r, 16, 8)
    m.cylinder(sub(center, mul(d, 0.03)), add(center, mul(d, 0.03)), 0.04, 12)
    for k in range(spokes):
        a = math.pi * k / spokes
        e = add(mul(u, math.cos(a)), mul(v, math.sin(a)))
        m.cylinder(sub(center, mul(e, R)), add(center, mul(e, R)), 0.012, 6)
    # ROV paddle (knob) on the rim
    m.cylinder(add(center, mul(u, R)), add(add(center, mul(u, R)), mul(d, 0.1)), 0.018, 8)


def inline_valve(m, center, axis, body_r, body_len, pipe_r, up=Z, top="wheel", bonnet_h=0.45):
    """Valve in a pipe along axis: body, end flanges with bolts, bonnet and an operator."""
    d = normalize(axis)
    half = mul(d, body_len / 2)
    m.cylinder(sub(center, half), add(center, half), body_r, 20)
    fr = body_r + max(0.04, pipe_r * 0.25)
    ft = 0.05 + pipe_r * 0.15
    for sgn in (-1, 1):
        e0 = add(center, mul(half, sgn))
        e1 = add(e0, mul(d, sgn * ft))
        m.cylinder(e0, e1, fr, 20)
        _, u, v = frame(d)
        br = (body_r + fr) / 2
        for k in range(8):
            a = 2 * math.pi * (k + 0.5) / 8
            off = add(mul(u, br * math.cos(a)), mul(v, br * math.sin(a)))
            p = add(lerp(e0, e1, 0.5), off)
            m.cylinder(sub(p, mul(d, ft * 0.8)), add(p, mul(d, ft * 0.8)), 0.014 + pipe_r * 0.04, 6)
    up = normalize(up)
    b0 = add(center, mul(up, body_r * 0.7))
    b1 = add(center, mul(up, body_r + bonnet_h))
    m.cylinder(b0, b1, body_r * 0.55, 16)
    m.cylinder(sub(b1, mul(up, 0.06)), b1, body_r * 0.7, 16)  # bonnet flange
    if top == "wheel":
        s1 = add(b1, mul(up, 0.15))
        m.cylinder(b1, s1, 0.03, 8)
        handwheel(m, s1, up, R=max(0.12, body_r * 0.9), r=0.02)
    else:  # electro-hydraulic actuator: box housing, cylinder and ROV override bucket
        a = max(0.22, body_r * 1.4)
        _, u, v = frame(up, d)
        m.box(add(b1, mul(up, a * 0.6)), (a, a, a * 1.2), (v, u, up))
        m.cylinder(add(b1, mul(up, a * 1.2)), add(b1, mul(up, a * 1.2 + 0.12)), a * 0.35, 16)
        m.cylinder(add(b1, mul(up, a * 1.2 + 0.12)), add(b1, mul(up, a * 1.2 + 0.2)), a * 0.42, 16, a * 0.3)


def padeye(m, base, up=Z, normal=Y, h=0.2, w=0.24, t=0.05):
    """Lifting padeye: doubler plate, plate with rounded head, cheek plates round the hole."""
    up = normalize(up)
    normal = normalize(normal)
    side = cross(normal, up)
    m.box(add(base, mul(up, 0.02)), (w * 1.3, w * 1.3, 0.04), (side, normal, up))
    o = add(base, mul(up, 0.04))
    hc = h - w / 2  # centre of the rounded head above o
    poly = [add(o, mul(side, -w / 2)), add(o, mul(side, w / 2))]
    for k in range(11):
        a = math.pi * k / 10
        poly.append(add(o, add(mul(side, w / 2 * math.cos(a)), mul(up, hc + w / 2 * math.sin(a)))))
    poly = [add(p, mul(normal, -t / 2)) for p in poly]
    m.prism(poly, mul(normal, t))
    hole = add(o, mul(up, hc))
    m.cylinder(sub(hole, mul(normal, t * 0.9)), add(hole, mul(normal, t * 0.9)), w * 0.3, 12)


def bolt_circle(m, c0, axis, radius, count, length_, r, phase=0.5):
    d, u, v = frame(axis)
    for k in range(count):
        a = 2 * math.pi * (k + phase) / count
        p = add(c0, add(mul(u, radius * math.cos(a)), mul(v, radius * math.sin(a))))
        m.cylinder(sub(p, mul(d, length_ / 2)), add(p, mul(d, length_ / 2)), r, 6)


def hub(m, start, axis, r, n=24):
    """Clamp hub / connector at the end of a pipe: neck, clamp ring with bolts, nose."""
    d = normalize(axis)
    p1 = add(start, mul(d, r * 1.0))
    m.cylinder(start, p1, r * 1.3, n)
    p2 = add(p1, mul(d, r * 0.7))
    m.cylinder(p1, p2, r * 1.75, n)
    bolt_circle(m, lerp(p1, p2, 0.5), d, r * 1.55, 8, r * 0.9, 0.025)
    m.cylinder(p2, add(p2, mul(d, r * 0.3)), r * 1.45, n, r * 1.0)
    return add(p2, mul(d, r * 0.3))


def symmetric(m, build):
    """Add the parts that build() puts into a scratch mesh, and their 180-degree image."""
    h = Mesh(m.name)
    build(h)
    m.add_mesh(h)
    m.add_mesh(h, rot180)


# --------------------------------------------------------------------------- assets


def manifold():
    """Subsea manifold, 6 x 4 x 2.5 m frame, symmetric under 180 degrees about z."""
    m = Mesh("manifold")
    zt, zb = 2.5, 0.1  # frame top, frame bottom (top of mudmats)
    zh = 1.0  # header centre line height

    m.group("mudmat")

    def mudmats(h):
        h.aabox((1.7, -2.0, 0.0), (3.0, 2.0, zb))
        for y in (-1.2, -0.4, 0.4, 1.2):
            h.aabox((1.75, y - 0.03, zb), (2.65, y + 0.03, 0.25))
        h.aabox((1.75, -1.65, zb), (1.81, 1.65, 0.25))
    symmetric(m, mudmats)

    m.group("frame")
    m.aabox((-2.7, -0.15, zb), (2.7, 0.15, 0.4))  # bottom spine along x

    def frame_half(h):
        h.aabox((-3.0, 1.7, zb), (3.0, 2.0, 0.4))  # bottom long beam
        h.aabox((-3.0, 1.7, 2.2), (3.0, 2.0, zt))  # top long beam
        h.aabox((2.7, -1.7, zb), (3.0, 1.7, 0.4))  # bottom end beam
        h.aabox((2.7, -1.7, 2.2), (3.0, 1.7, zt))  # top end beam
        h.aabox((2.75, -1.7, 1.7), (2.95, 1.7, 1.9))  # end mid rail
        h.aabox((2.7, 1.7, 0.4), (3.0, 2.0, 2.2))  # corner columns
        h.aabox((2.7, -2.0, 0.4), (3.0, -1.7, 2.2))
        h.aabox((-0.15, 1.7, 0.4), (0.15, 2.0, 2.2))  # mid column
        h.beam((-2.7, 1.85, 0.4), (-0.15, 1.85, 2.2), 0.15, 0.15)  # side braces
        h.beam((0.15, 1.85, 0.4), (2.7, 1.85, 2.2), 0.15, 0.15)
        h.aabox((0.85, -1.7, zb), (1.15, 1.7, 0.4))  # bottom cross beam
        h.aabox((0.85, -1.7, 2.2), (1.15, 1.7, zt))  # top cross beam
        for x in (-1.4, 1.35):  # sacrificial anodes
            h.aabox((x - 0.25, 1.58, 0.2), (x + 0.25, 1.7, 0.32))
            h.aabox((x - 0.3, 1.66, 0.24), (x + 0.3, 1.7, 0.28))
    symmetric(m, frame_half)

    m.group("header")
    m.cylinder((-2.55, 0.0, zh), (2.55, 0.0, zh), 0.2, 24)

    def header_half(h):
        h.cylinder((2.45, 0, zh), (2.55, 0, zh), 0.32, 24)  # end flange
        bolt_circle(h, (2.5, 0, zh), X, 0.27, 8, 0.16, 0.02)
        end = hub(h, (2.55, 0, zh), X, 0.225)
        assert end[0] <= 3.0 + 1e-9, end
        h.aabox((0.9, -0.12, 0.4), (1.1, 0.12, 0.75))  # saddle support
        h.aabox((0.85, -0.25, 0.75), (1.15, 0.25, 0.8))
        h.cylinder((0.95, 0, zh), (1.05, 0, zh), 0.225, 24)  # pipe clamp
        inline_valve(h, (1.45, 0, zh), X, 0.3, 0.42, 0.2, top="actuator", bonnet_h=0.2)
    symmetric(m, header_half)

    m.group("branches")

    def branch(h, xb, top):
        h.cylinder((xb, 0.05, zh), (xb, 0.3, zh), 0.13, 16)  # tee boss
        h.cylinder((xb, 0.25, zh), (xb, 0.6, zh), 0.1, 16)
        inline_valve(h, (xb, 0.8, zh), Y, 0.16, 0.3, 0.1, top=top, bonnet_h=0.35)
        h.cylinder((xb, 1.0, zh), (xb, 1.2, zh), 0.1, 16)
        path = elbow_path((xb, 1.2, zh), Y, Z, 0.25, 6)
        h.sweep(path, 0.1, 16)
        h.cylinder(path[-1], (xb, 1.45, 1.85), 0.1, 16)  # riser
        hub(h, (xb, 1.45, 1.85), Z, 0.1, 16)
        h.beam((xb, 1.85, 0.4), (xb, 1.38, 1.07), 0.08, 0.08)  # riser support strut

    def branches_half(h):
        branch(h, -2.0, "wheel")
        branch(h, -0.7, "actuator")
        branch(h, 0.7, "wheel")
    symmetric(m, branches_half)

    m.group("padeyes")

    def padeyes(h):
        padeye(h, (2.8, 1.8, zt))
        padeye(h, (2.8, -1.8, zt))
    symmetric(m, padeyes)
    return m


def wellhead():
    """Wellhead with vertical christmas tree on a 3 x 3 m guide base; wing branch to +x."""
    m = Mesh("wellhead")
    m.group("guide_base")
    def span(s, a, b):  # interval [a, b] on the +side, mirrored to [-b, -a] on the -side
        return (a, b) if s > 0 else (-b, -a)
    for s in (-1, 1):
        (a, b), (c, d), (e, f) = span(s, 1.25, 1.5), span(s, 0.55, 0.75), span(s, 0.75, 1.25)
        m.aabox((-1.5, a, 0.0), (1.5, b, 0.3))  # outer frame
        m.aabox((a, -1.25, 0.0), (b, 1.25, 0.3))
        m.aabox((-0.75, c, 0.0), (0.75, d, 0.3))  # inner frame round the conductor
        m.aabox((c, -0.55, 0.0), (d, 0.55, 0.3))
        m.aabox((e, -0.1, 0.05), (f, 0.1, 0.3))  # radial members
        m.aabox((-0.1, e, 0.05), (0.1, f, 0.3))
    for sx in (-1, 1):
        for sy in (-1, 1):
            m.beam((0.72 * sx, 0.72 * sy, 0.15), (1.28 * sx, 1.28 * sy, 0.15), 0.15, 0.2, Z)
            c = (1.375 * sx, 1.375 * sy)
            m.aabox((c[0] - 0.125, c[1] - 0.125, 0.3), (c[0] + 0.125, c[1] + 0.125, 0.42))
            m.cylinder((c[0], c[1], 0.42), (c[0], c[1], 2.3), 0.11, 16)  # guide post
            m.cylinder((c[0], c[1], 2.3), (c[0], c[1], 2.55), 0.1, 16, 0.04)
    m.group("conductor")
    m.cylinder((0, 0, 0.0), (0, 0, 0.9), 0.46, 24)
    m.cylinder((0, 0, 0.9), (0, 0, 1.0), 0.52, 24)
    m.group("wellhead_housing")
    m.cylinder((0, 0, 1.0), (0, 0, 1.35), 0.33, 24)
    m.group("tree")
    m.cylinder((0, 0, 1.35), (0, 0, 1.75), 0.55, 24)  # tree connector
    for k in range(8):  # connector clamp segments
        a = 2 * math.pi * (k + 0.5) / 8
        e = (math.cos(a), math.sin(a), 0.0)
        m.box((0.58 * e[0], 0.58 * e[1], 1.55), (0.1, 0.16, 0.3), (e, (-e[1], e[0], 0.0), Z))
    m.cylinder((0, 0, 1.75), (0, 0, 1.85), 0.53, 24, 0.42)
    m.cylinder((0, 0, 1.85), (0, 0, 1.95), 0.45, 24)
    m.aabox((-0.4, -0.4, 1.95), (0.4, 0.4, 2.55))  # master valve block
    m.cylinder((0, 0.4, 2.25), (0, 0.62, 2.25), 0.12, 16)  # manual master valve bonnet
    m.cylinder((0, 0.62, 2.25), (0, 0.75, 2.25), 0.03, 8)
    handwheel(m, (0, 0.75, 2.25), Y, 0.2)
    m.cylinder((0, -0.4, 2.25), (0, -0.5, 2.25), 0.2, 16)  # hydraulic master valve actuator
    m.cylinder((0, -0.5, 2.25), (0, -0.9, 2.25), 0.17, 16)
    m.cylinder((0, -0.9, 2.25), (0, -0.98, 2.25), 0.09, 12)
    m.cylinder((0, 0, 2.55), (0, 0, 2.65), 0.42, 24)
    bolt_circle(m, (0, 0, 2.6), Z, 0.37, 12, 0.16, 0.022)
    m.cylinder((0, 0, 2.65), (0, 0, 2.95), 0.3, 24)  # upper spool
    m.aabox((-0.275, -0.275, 2.95), (0.275, 0.275, 3.25))  # swab valve block
    m.cylinder((-0.275, 0, 3.1), (-0.45, 0, 3.1), 0.09, 16)
    m.cylinder((-0.45, 0, 3.1), (-0.55, 0, 3.1), 0.03, 8)
    handwheel(m, (-0.55, 0, 3.1), (-1.0, 0, 0), 0.15)
    m.cylinder((0, 0, 3.25), (0, 0, 3.45), 0.3, 24)  # tree cap
    m.cylinder((0, 0, 3.45), (0, 0, 3.55), 0.28, 24, 0.2)
    m.group("wing_branch")
    m.cylinder((0.4, 0, 2.25), (0.62, 0, 2.25), 0.1, 16)
    m.cylinder((0.4, 0, 2.25), (0.48, 0, 2.25), 0.16, 16)  # outlet flange
    inline_valve(m, (0.85, 0, 2.25), X, 0.18, 0.36, 0.1, top="actuator", bonnet_h=0.2)
    m.cylinder((1.08, 0, 2.25), (1.95, 0, 2.25), 0.1, 16)
    m.cylinder((1.3, 0, 2.25), (1.4, 0, 2.25), 0.13, 16)  # clamp
    end = hub(m, (1.95, 0, 2.25), X, 0.1, 16)
    m.aabox((1.29, -0.06, 0.3), (1.41, 0.06, 2.12))  # support post on guide base
    m.beam((1.35, -1.2, 0.3), (1.35, -0.05, 1.6), 0.08, 0.08)
    m.beam((1.35, 1.2, 0.3), (1.35, 0.05, 1.6), 0.08, 0.08)
    assert end[0] < 2.4
    return m


def protection_cover():
    """Trawl-friendly protection cover, 5.0 x 4.6 x 2.0 m, symmetric under 180 degrees."""
    m = Mesh("protection_cover")
    ze, ztop = 0.7, 2.0  # eave height, roof top
    EX, EY = 2.5, 2.3  # eave half extents
    TX, TY = 1.1, 0.9  # roof top half extents
    tp = 0.04  # panel thickness

    def face(sign_axis):
        """Corners (A, B on the eave; D, C on top) of the +x ('x') or +y ('y') slope."""
        if sign_axis == "x":
            return (EX, -EY, ze), (EX, EY, ze), (TX, TY, ztop), (TX, -TY, ztop)
        return (EX, EY, ze), (-EX, EY, ze), (-TX, TY, ztop), (TX, TY, ztop)

    def patch(corners, s, t):
        A, B, C, D = corners
        return lerp(lerp(A, B, s), lerp(D, C, s), t)

    def outward(corners):
        A, B, C, D = corners
        n = normalize(cross(sub(B, A), sub(D, A)))
        if dot(n, sub(centroid(corners), (0, 0, 0.5))) < 0:
            n = mul(n, -1)
        return n

    def panel(h, corners, s0, s1, t0, t1):
        n = outward(corners)
        quad = [patch(corners, s0, t0), patch(corners, s1, t0), patch(corners, s1, t1), patch(corners, s0, t1)]
        h.prism(quad, mul(n, -tp))

    def holed_panel(h, corners, holes):
        """Sloped panel with rectangular openings given as (s0, s1, t0, t1), all sharing t."""
        t0, t1 = holes[0][2], holes[0][3]
        panel(h, corners, 0, 1, 0, t0)
        panel(h, corners, 0, 1, t1, 1)
        edges = [0.0]
        for (s0, s1, _, _) in holes:
            edges += [s0, s1]
        edges.append(1.0)
        for i in range(0, len(edges), 2):
            panel(h, corners, edges[i], edges[i + 1], t0, t1)
        n = outward(corners)
        for (s0, s1, a, b) in holes:  # coaming round each opening
            c = [patch(corners, s0, a), patch(corners, s1, a), patch(corners, s1, b), patch(corners, s0, b)]
            for i in range(4):
                p, q = c[i], c[(i + 1) % 4]
                h.beam(add(p, mul(n, 0.03)), add(q, mul(n, 0.03)), 0.05, 0.06, n)

    def hatch_lid(h, corners, s0, s1, t0, t1, open_deg):
        """Lid hinged on the upper edge of an opening, swung open outward."""
        n = outward(corners)
        p0, p1 = patch(corners, s0, t1), patch(corners, s1, t1)
        quad = [patch(corners, s0 - 0.02, t0 - 0.03), patch(corners, s1 + 0.02, t0 - 0.03), p1, p0]
        quad = [add(q, mul(n, 0.06)) for q in quad]
        hinge_o, hinge_axis = add(p0, mul(n, 0.06)), sub(p1, p0)
        ang = math.radians(open_deg)
        test = rotate_about(quad[0], hinge_o, hinge_axis, ang)
        if dot(sub(test, quad[0]), n) < 0:
            ang = -ang
        quad = [rotate_about(q, hinge_o, hinge_axis, ang) for q in quad]
        nl = normalize(cross(sub(quad[1], quad[0]), sub(quad[3], quad[0])))
        h.prism(quad, mul(nl, tp))
        for s in (s0 + 0.03, s1 - 0.03):  # hinge knuckles
            p = add(patch(corners, s, t1), mul(n, 0.06))
            d = normalize(hinge_axis)
            h.cylinder(sub(p, mul(d, 0.05)), add(p, mul(d, 0.05)), 0.035, 12)

    m.group("legs")

    def legs(h):
        for (cx, cy) in ((2.4, 2.2), (2.4, -2.2), (0.0, 2.2)):
            h.aabox((cx - 0.1, cy - 0.1, 0.05), (cx + 0.1, cy + 0.1, ze - 0.2))
            px0 = cx - 0.25 if cx == 0.0 else EX - 0.5
            py0 = EY - 0.5 if cy > 0 else -EY
            h.aabox((px0, py0, 0.0), (px0 + 0.5, py0 + 0.5, 0.05))  # mud pad
        # knee braces
        h.beam((2.4, 2.1, 0.15), (2.4, 1.6, ze - 0.2), 0.1, 0.1)
        h.beam((2.4, -2.1, 0.15), (2.4, -1.6, ze - 0.2), 0.1, 0.1)
        h.beam((0.1, 2.2, 0.15), (0.6, 2.2, ze - 0.2), 0.1, 0.1)
        h.beam((-0.1, 2.2, 0.15), (-0.6, 2.2, ze - 0.2), 0.1, 0.1)
    symmetric(m, legs)

    m.group("frame")

    def frame_half(h):
        h.aabox((-EX, EY - 0.2, ze - 0.2), (EX, EY, ze))  # eave beams
        h.aabox((EX - 0.2, -EY + 0.2, ze - 0.2), (EX, EY - 0.2, ze))
        h.aabox((-TX, TY - 0.2, ztop - 0.2), (TX, TY, ztop))  # roof top ring
        h.aabox((TX - 0.2, -TY + 0.2, ztop - 0.2), (TX, TY - 0.2, ztop))
        for sy in (1, -1):  # hip rafters, and hip cappings standing proud on the hip line
            a, b = (EX - 0.1, sy * (EY - 0.1), ze - 0.1), (TX - 0.1, sy * (TY - 0.1), ztop - 0.1)
            h.beam(a, b, 0.2, 0.2)
            e, t = (EX, sy * EY, ze), (TX, sy * TY, ztop)
            h.beam(lerp(e, t, 0.05), lerp(e, t, 0.97), 0.14, 0.14)
        for corners, ss in ((face("x"), (0.25, 0.75)), (face("y"), (0.5,))):
            n = outward(corners)
            for s in ss:  # intermediate rafters under the panels
                a = add(patch(corners, s, 0.05), mul(n, -(tp + 0.08)))
                b = add(patch(corners, s, 0.95), mul(n, -(tp + 0.08)))
                h.beam(a, b, 0.12, 0.16, n)
                a = add(patch(corners, s, 0.02), mul(n, 0.025))  # external batten
                b = add(patch(corners, s, 0.98), mul(n, 0.025))
                h.beam(a, b, 0.1, 0.05, n)
            for t in (0.15, 0.85):  # purlins, outside, along the slope below/above the hatches
                a = add(patch(corners, 0.03, t), mul(n, 0.025))
                b = add(patch(corners, 0.97, t), mul(n, 0.025))
                h.beam(a, b, 0.1, 0.05, n)
    symmetric(m, frame_half)

    m.group("panels")
    hx = (0.35, 0.65, 0.3, 0.7)
    hy1 = (0.15, 0.42, 0.3, 0.7)
    hy2 = (0.58, 0.85, 0.3, 0.7)

    def panels(h):
        holed_panel(h, face("x"), [hx])
        holed_panel(h, face("y"), [hy1, hy2])
        # flat roof with a central hatch: strips round the opening (mirrored by symmetry)
        h.aabox((-TX, 0.3, ztop - tp), (TX, TY, ztop))
        h.aabox((0.4, -0.3, ztop - tp), (TX, 0.3, ztop))
    symmetric(m, panels)

    m.group("hatches")
    m.aabox((-0.46, -0.36, ztop), (0.46, 0.36, ztop + tp))  # closed roof hatch lid

    def hatches(h):
        hatch_lid(h, face("x"), *hx, open_deg=60)
        hatch_lid(h, face("y"), *hy1, open_deg=60)
        # the second long-side opening has a closed, slightly raised lid
        corners = face("y")
        n = outward(corners)
        s0, s1, t0, t1 = hy2
        quad = [patch(corners, s0 - 0.02, t0 - 0.03), patch(corners, s1 + 0.02, t0 - 0.03),
                patch(corners, s1 + 0.02, t1 + 0.03), patch(corners, s0 - 0.02, t1 + 0.03)]
        h.prism([add(q, mul(n, 0.06)) for q in quad], mul(n, tp))
        # grab handles on the roof lid
        for x in (0.25,):
            h.beam((x, -0.15, ztop + tp + 0.06), (x, 0.15, ztop + tp + 0.06), 0.03, 0.03)
            for y in (-0.15, 0.15):
                h.beam((x, y, ztop + tp), (x, y, ztop + tp + 0.075), 0.03, 0.03)
    symmetric(m, hatches)
    return m


def plet():
    """Pipeline end termination: 6 x 3 m mudmat skid, pipeline in from -x, hub at +x."""
    m = Mesh("plet")
    zp, rp = 0.85, 0.2  # pipe centre height, radius
    m.group("mudmat")
    m.aabox((-3.0, -1.5, 0.0), (3.0, 1.5, 0.12))
    for y in (-0.7, 0.7):  # stiffeners
        m.aabox((-2.7, y - 0.04, 0.12), (2.7, y + 0.04, 0.3))
    m.group("frame")
    for s in (-1, 1):
        m.aabox((-3.0, 1.15 if s > 0 else -1.45, 0.12), (3.0, 1.45 if s > 0 else -1.15, 0.42))
    for x in (-2.85, -1.5, 0.0, 1.5, 2.85):
        m.aabox((x - 0.15, -1.15, 0.12), (x + 0.15, 1.15, 0.42))
    for x in (-1.0, 1.0):  # anodes on the inner faces of the long beams
        for s in (-1, 1):
            y0 = 1.05 if s > 0 else -1.15
            m.aabox((x - 0.3, y0, 0.2), (x + 0.3, y0 + 0.1, 0.34))
    m.group("pipe_supports")
    for x in (-1.5, 0.0):
        m.aabox((x - 0.15, -0.2, 0.42), (x + 0.15, 0.2, zp - rp))
        m.cylinder((x - 0.06, 0, zp), (x + 0.06, 0, zp), rp + 0.03, 24)
    m.group("pipeline")
    m.cylinder((-4.8, 0, zp), (-1.11, 0, zp), rp, 24)
    for x in (-4.3, -3.5, -2.2):  # field-joint coating bands
        m.cylinder((x - 0.08, 0, zp), (x + 0.08, 0, zp), rp + 0.015, 24)
    m.cylinder((-0.39, 0, zp), (2.3, 0, zp), rp, 24)
    m.group("valve")
    inline_valve(m, (-0.75, 0, zp), X, 0.32, 0.6, rp, top="actuator", bonnet_h=0.35)
    m.group("branch")
    m.cylinder((0.8, 0, zp), (0.8, 0.27, zp), 0.12, 16)
    m.cylinder((0.8, 0.25, zp), (0.8, 0.45, zp), 0.07, 16)
    inline_valve(m, (0.8, 0.6, zp), Y, 0.11, 0.2, 0.07, top="wheel", bonnet_h=0.25)
    m.cylinder((0.8, 0.75, zp), (0.8, 0.9, zp), 0.07, 16)
    m.cylinder((0.8, 0.9, zp), (0.8, 0.95, zp), 0.11, 16)  # blind flange
    m.group("hub")
    m.aabox((1.95, 0.4, 0.42), (2.2, 0.6, 1.15))  # hub support stand
    m.aabox((1.95, -0.6, 0.42), (2.2, -0.4, 1.15))
    m.aabox((1.95, -0.6, 1.15), (2.2, 0.6, 1.3))
    m.aabox((1.95, -0.4, 0.42), (2.2, 0.4, zp - rp))
    m.cylinder((2.02, 0, zp), (2.13, 0, zp), rp + 0.03, 24)
    m.beam((2.07, 0.5, 1.0), (1.55, 0.5, 0.42), 0.08, 0.08)
    m.beam((2.07, -0.5, 1.0), (1.55, -0.5, 0.42), 0.08, 0.08)
    end = hub(m, (2.3, 0, zp), X, 0.23)
    assert end[0] < 3.2, end
    m.group("yoke")
    xh, zh = -2.7, 0.62
    for s in (-1, 1):
        y = 1.3 * s
        for dy in (-0.12, 0.12):  # hinge lugs: plate with a rounded head round the pin
            yl = y + dy - 0.025
            poly = [(xh - 0.12, yl, 0.42), (xh + 0.12, yl, 0.42)]
            poly += [(xh + 0.12 * math.cos(math.pi * k / 10), yl, zh + 0.12 * math.sin(math.pi * k / 10))
                     for k in range(11)]
            m.prism(poly, (0, 0.05, 0))
        m.cylinder((xh, y - 0.2, zh), (xh, y + 0.2, zh), 0.045, 12)  # hinge pin
        m.cylinder((xh, y - 0.07, zh), (xh, y + 0.07, zh), 0.1, 16)  # arm boss
        m.beam((xh, y, zh), (-4.5, y, 0.42), 0.14, 0.2)  # yoke arm
    m.beam((-4.5, -1.37, 0.42), (-4.5, 1.37, 0.42), 0.2, 0.2)  # spreader bar
    padeye(m, (-4.6, 0, 0.42), up=(-1.0, 0, 0), normal=Z, h=0.28, w=0.2, t=0.05)
    m.group("padeyes")
    for x in (-2.2, 2.2):
        for y in (-1.3, 1.3):
            padeye(m, (x, y, 0.42), up=Z, normal=X)
    return m


# --------------------------------------------------------------------------- output

ASSETS = [
    ("manifold", manifold, True),
    ("wellhead", wellhead, False),
    ("protection_cover", protection_cover, True),
    ("plet", plet, False),
]


def fmt(x):
    s = "%.6f" % x
    return "0.000000" if s == "-0.000000" else s


def finalize(m):
    """Centre the x-y bounding box on the origin and put the lowest point on z = 0."""
    xs = [p[0] for p in m.v]
    ys = [p[1] for p in m.v]
    zs = [p[2] for p in m.v]
    cx = 0.5 * (min(xs) + max(xs))
    cy = 0.5 * (min(ys) + max(ys))
    zmin = min(zs)
    if zmin < -1e-9 or zmin > 1e-9:
        raise ValueError("%s: lowest point at z=%g, expected 0" % (m.name, zmin))
    if abs(cx) < 1e-9:
        cx = 0.0
    if abs(cy) < 1e-9:
        cy = 0.0
    m.v = [(p[0] - cx, p[1] - cy, 0.0 if abs(p[2]) < 1e-9 else p[2]) for p in m.v]
    return cx, cy


def validate_parts(m):
    """Each part (connected through shared vertices) must be closed, consistently wound
    (every edge used once in each direction) and enclose positive volume."""
    parent = list(range(len(m.v)))

    def find(a):
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a
    for a, b, c in m.f:
        ra, rb, rc = find(a), find(b), find(c)
        parent[rb] = ra
        parent[find(rc)] = ra
    edges = {}
    vol = {}
    for a, b, c in m.f:
        for e in ((a, b), (b, c), (c, a)):
            edges[e] = edges.get(e, 0) + 1
        pa, pb, pc = m.v[a], m.v[b], m.v[c]
        r = find(a)
        vol[r] = vol.get(r, 0.0) + dot(pa, cross(pb, pc)) / 6.0
        if length(cross(sub(pb, pa), sub(pc, pa))) < 1e-10:
            raise ValueError("%s: degenerate triangle" % m.name)
    for (a, b), k in edges.items():
        if k != 1 or edges.get((b, a), 0) != 1:
            raise ValueError("%s: open or inconsistently wound edge %d-%d" % (m.name, a, b))
    bad = [v for v in vol.values() if v <= 0]
    if bad:
        raise ValueError("%s: %d parts with non-positive volume" % (m.name, len(bad)))
    return len(vol)


def write_obj(m, path, parts):
    lines = [
        "# flsim asset: %s" % m.name,
        "# generated by tools/make_assets.py -- do not edit; regenerate instead",
        "# units: metres; z up; base on z = 0; origin at centre of the x-y footprint",
        "# %d vertices, %d triangles, %d closed parts, CCW winding seen from outside"
        % (len(m.v), len(m.f), parts),
        "o %s" % m.name,
    ]
    lines += ["v %s %s %s" % (fmt(p[0]), fmt(p[1]), fmt(p[2])) for p in m.v]
    bounds = [g[1] for g in m.groups[1:]] + [len(m.f)]
    for (name, start), end in zip(m.groups, bounds):
        if end > start:
            lines.append("g %s" % name)
            lines += ["f %d %d %d" % (a + 1, b + 1, c + 1) for a, b, c in m.f[start:end]]
    with open(path, "w", newline="\n") as fh:
        fh.write("\n".join(lines) + "\n")


# --------------------------------------------------------------------------- checking


def read_obj(path):
    verts, tris = [], []
    with open(path) as fh:
        for line in fh:
            t = line.split()
            if not t:
                continue
            if t[0] == "v":
                verts.append(tuple(float(x) for x in t[1:4]))
            elif t[0] == "f":
                idx = [int(x.split("/")[0]) for x in t[1:]]
                for i in range(1, len(idx) - 1):
                    tris.append((idx[0] - 1, idx[i] - 1, idx[i + 1] - 1))
    return verts, tris


def symmetry_fraction(verts, tol=1e-6):
    """Fraction of vertices (x, y, z) whose image (-x, -y, z) is also a vertex (within tol)."""
    q = 1e5  # grid of 1e-5 > tol; look in neighbouring cells too
    grid = {}
    for p in verts:
        grid.setdefault((round(p[0] * q), round(p[1] * q), round(p[2] * q)), []).append(p)
    hit = 0
    for p in verts:
        r = (-p[0], -p[1], p[2])
        k = (round(r[0] * q), round(r[1] * q), round(r[2] * q))
        found = False
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                for dz in (-1, 0, 1):
                    for c in grid.get((k[0] + dx, k[1] + dy, k[2] + dz), ()):
                        if max(abs(c[0] - r[0]), abs(c[1] - r[1]), abs(c[2] - r[2])) <= tol:
                            found = True
                            break
                    if found:
                        break
                if found:
                    break
            if found:
                break
        hit += found
    return hit / float(len(verts))


def check(outdir):
    ok = True
    print("%-18s %7s %7s  %-34s %s" % ("asset", "verts", "tris", "extent x * y * z (m)", "180deg-sym"))
    for name, _, want_sym in ASSETS:
        path = os.path.join(outdir, name + ".obj")
        verts, tris = read_obj(path)
        lo = [min(p[i] for p in verts) for i in range(3)]
        hi = [max(p[i] for p in verts) for i in range(3)]
        ext = [hi[i] - lo[i] for i in range(3)]
        errs = []
        if any(math.isnan(c) or math.isinf(c) for p in verts for c in p):
            errs.append("NaN/inf")
        if any(not (0 <= i < len(verts)) for t in tris for i in t):
            errs.append("index out of range")
        if lo[2] != 0.0:
            errs.append("min z = %g" % lo[2])
        if abs(lo[0] + hi[0]) > 2e-6 or abs(lo[1] + hi[1]) > 2e-6:
            errs.append("footprint not centred")
        if not (2.0 <= max(ext) <= 8.0):
            errs.append("size out of 2..8 m")
        if ext[0] < ext[1]:
            errs.append("x is not the long axis")
        if not (300 <= len(tris) <= 20000):
            errs.append("triangle count")
        degenerate = 0
        tri_keys = set()
        dup = 0
        for a, b, c in tris:
            pa, pb, pc = verts[a], verts[b], verts[c]
            if length(cross(sub(pb, pa), sub(pc, pa))) < 1e-10:
                degenerate += 1
            key = tuple(sorted((verts[a], verts[b], verts[c])))
            dup += key in tri_keys
            tri_keys.add(key)
        if degenerate:
            errs.append("%d degenerate triangles" % degenerate)
        if dup:
            errs.append("%d duplicated triangles" % dup)
        sym = symmetry_fraction(verts)
        if want_sym and sym < 1.0:
            errs.append("not 180deg symmetric (%.4f)" % sym)
        if not want_sym and sym > 0.9:
            errs.append("unexpectedly symmetric (%.4f)" % sym)
        print("%-18s %7d %7d  x[%6.3f,%6.3f] y[%6.3f,%6.3f] z[%.3f,%.3f] = %.2f*%.2f*%.2f  %.3f%s"
              % (name, len(verts), len(tris), lo[0], hi[0], lo[1], hi[1], lo[2], hi[2],
                 ext[0], ext[1], ext[2], sym, "" if not errs else "  FAIL: " + "; ".join(errs)))
        ok = ok and not errs
    return ok


def main(argv):
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    outdir = os.path.join(root, "assets")
    if "--check" not in argv:
        os.makedirs(outdir, exist_ok=True)
        for name, build, _ in ASSETS:
            m = build()
            finalize(m)
            parts = validate_parts(m)
            write_obj(m, os.path.join(outdir, name + ".obj"), parts)
    if not check(outdir):
        print("asset check FAILED")
        return 1
    print("asset check passed")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
