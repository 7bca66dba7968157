#!/usr/bin/env python3
"""The closed surface meshes of the bundled 3D cases (issue #8): cube, ball, cube-cavity and
wing-box.

Run it from anywhere (Python 3, standard library only, no other program or build needed):

    python3 cases/make_surfaces.py            # rewrites the five .mesh files below, then checks
                                              # them (about 30 s; exit 1 if a check fails)
    python3 cases/make_surfaces.py --check    # only checks the files as they are (a few s)
    python3 cases/make_surfaces.py --check FILE.mesh ...   # checks other Medit surface files

It writes

    cases/cube/surface.mesh         the unit cube [0, 1]^3, spacing 0.1
    cases/cube/surface-0.05.mesh    the same at spacing 0.05
    cases/ball/surface.mesh         the unit sphere, an icosphere (4 subdivisions)
    cases/cube-cavity/surface.mesh  [-2, 2]^3 at spacing 0.25, and the sphere of radius 0.5
                                    (an icosphere, 3 subdivisions)
    cases/wing-box/surface.mesh     the box [-1.5, 2.5] x [-1.5, 1.5] x [-1, 1] at spacing 0.25
                                    and an elliptic wing of NACA 0012 sections at spacing 0.05

in Medit ASCII (MeshVersionFormatted 2, Dimension 3, Vertices x y z ref, Triangles v1 v2 v3
ref, 1-based, End), coordinates written by repr (the shortest text that reads back as the same
double). Every triangle has the domain on its positive side: its normal (b - a) x (c - a)
points into the meshed volume, so the outer boundary's normals point inwards and a cavity's
outwards. Face markers: box faces x = lo 1, x = hi 2, y = lo 3, y = hi 4, z = lo 5, z = hi 6;
the ball's sphere 1; the cavity's sphere 7; the wing 7.

The output is deterministic: only +, -, *, / and sqrt are used in anything written (no libm
transcendental), all of which IEEE 754 rounds exactly, and every loop runs in a fixed order, so
a rerun rewrites the files byte for byte.

How the surfaces are made:
 - Plane faces: each rectangle, in units of the spacing h (a grid of nx x ny squares), starts
   as the structured grid cut by diagonals and is remeshed to equilateral triangles of side 1
   (the isotropic remeshing of Botsch and Kobbelt 2004: split sides longer than 4/3, collapse
   sides shorter than 4/5, flip sides towards the larger smallest angle, smooth tangentially;
   then smoothing that only accepts a move raising the local smallest angle), the boundary
   nodes kept at the integers, so that the copies on neighbouring faces share their nodes
   exactly. The six faces are affine copies, merged by position.
 - Spheres: the icosahedron, each triangle split in four k times, the new points projected on
   the sphere.
 - Wing: chord along x, span along y (-1..1), thickness along z; at span y the chord is
   c = sqrt(1 - y^2) (an elliptic planform, root chord 1, the quarter-chord line straight at
   x = 0.25), the section the NACA 0012 of that chord (thickness 12% of it, closed trailing
   edge: the x^4 coefficient -0.1036). The surface is the image of the unit sphere u under
   y = u_y, chord c = sqrt(u_x^2 + u_z^2), the section point at the angle atan2(u_z, u_x)
   (0 the trailing edge, pi the leading edge), so the tips are the sphere's poles. It is
   remeshed as the plane faces (projection on the surface by Gauss-Newton in the sphere's
   parameters), the trailing edge kept as a feature line of vertices and sides, the two tip
   points fixed.

--check verifies each file: closed and manifold (each side in exactly two triangles, in
opposite directions; the triangles around each vertex one fan), no zero-area triangle, no two
vertices at the same place, no vertex outside the triangles, markers >= 1, no two triangles
crossing or touching beyond their shared vertices and side (a float test of every pair whose
boxes overlap; aftmesh's own check_closed_surface, remesh/surface3d.hpp, does it exactly),
and prints the counts, the shells with their volumes, the enclosed volume -sum det(a, b, c)/6
(positive with this orientation: the cavities' shells count negative), the triangles' smallest
and largest angle, side lengths, the domain's dihedral angles at the sides, and per marker the
triangles, smallest angle and side lengths.
"""

import math
import os
import sys

# ----------------------------------------------------------------------------------------------
# Vectors


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def add(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def mul(s, a):
    return (s * a[0], s * a[1], s * a[2])


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def norm(a):
    return math.sqrt(dot(a, a))


def unit(a):
    n = norm(a)
    return (a[0] / n, a[1] / n, a[2] / n)


def det3(a, b, c):
    return dot(a, cross(b, c))


def tri_maxcos(a, b, c):
    """The largest cosine of the angles of triangle abc (1 when degenerate)."""
    worst = -1.0
    for p, q, r in ((a, b, c), (b, c, a), (c, a, b)):
        u, v = sub(q, p), sub(r, p)
        nu, nv = norm(u), norm(v)
        if nu == 0 or nv == 0:
            return 1.0
        cs = dot(u, v) / (nu * nv)
        if cs > worst:
            worst = cs
    return worst


COS_20 = 0.9396926207859084  # cos 20 degrees (a threshold only)
COS_35 = 0.8191520442889918  # cos 35 degrees (a threshold only)

# ----------------------------------------------------------------------------------------------
# Surfaces to remesh: a parameter per vertex, its point, orientation in the parameters,
# projection of a point near the surface.


class Plane:
    """The plane z = 0, parameters (x, y, 0)."""

    def pos(self, u):
        return (u[0], u[1], 0.0)

    def orient(self, a, b, c):
        return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])

    def project(self, u, p):
        return (p[0], p[1], 0.0)

    def crosses_feature(self, u_old, u_new):
        return False


NACA = (0.2969, -0.1260, -0.3516, 0.2843, -0.1036)


def naca_half_thickness(xi, t=0.12):
    if xi >= 1.0:
        return 0.0
    if xi <= 0.0:
        return 0.0
    a0, a1, a2, a3, a4 = NACA
    return 5.0 * t * (a0 * math.sqrt(xi) + xi * (a1 + xi * (a2 + xi * (a3 + xi * a4))))


class Wing:
    """The elliptic wing as the image of the unit sphere (see the module docstring)."""

    def __init__(self, semispan=1.0, x_ref=0.25):
        self.s = semispan
        self.x_ref = x_ref

    def pos(self, u):
        ux, uy, uz = u
        c = math.sqrt(ux * ux + uz * uz)
        y = self.s * uy
        if c == 0.0:
            return (self.x_ref, y, 0.0)
        cb = ux / c  # cos of the angle round the section
        if cb > 1.0:
            cb = 1.0
        elif cb < -1.0:
            cb = -1.0
        # xi = 1 - sin(|angle|/2): linear at the trailing edge, quadratic at the leading edge
        xi = 1.0 - math.sqrt((1.0 - cb) * 0.5)
        th = naca_half_thickness(xi)
        x = self.x_ref + c * (xi - self.x_ref)
        z = c * th if uz >= 0.0 else -c * th
        return (x, y, z)

    def orient(self, a, b, c):
        return det3(a, b, c)

    @staticmethod
    def basis(u):
        ax = (1.0, 0.0, 0.0) if abs(u[1]) > 0.9 else (0.0, 1.0, 0.0)
        e1 = unit(cross(u, ax))
        e2 = cross(u, e1)
        return e1, e2

    def crosses_feature(self, u_old, u_new):
        """Whether a move crosses or reaches the planform outline u_z = 0 (the leading and
        trailing edges), which only the outline's own vertices lie on."""
        return (u_old[2] > 0.0) != (u_new[2] > 0.0) or u_new[2] == 0.0

    def project(self, u, p):
        """The parameters near u whose point is nearest p (Gauss-Newton, damped)."""
        best = u
        fb = self.pos(u)
        rb = dot(sub(p, fb), sub(p, fb))
        h = 1e-7
        for _ in range(12):
            e1, e2 = self.basis(best)
            j1 = mul(1.0 / h, sub(self.pos(unit(add(best, mul(h, e1)))), fb))
            j2 = mul(1.0 / h, sub(self.pos(unit(add(best, mul(h, e2)))), fb))
            r = sub(p, fb)
            a11, a12, a22 = dot(j1, j1), dot(j1, j2), dot(j2, j2)
            b1, b2 = dot(j1, r), dot(j2, r)
            det = a11 * a22 - a12 * a12
            if det <= 0.0:
                break
            d1 = (a22 * b1 - a12 * b2) / det
            d2 = (a11 * b2 - a12 * b1) / det
            step = 1.0
            accepted = False
            while step > 1e-3:
                un = unit(add(best, add(mul(step * d1, e1), mul(step * d2, e2))))
                if not self.crosses_feature(u, un):
                    fn = self.pos(un)
                    rn = dot(sub(p, fn), sub(p, fn))
                    if rn < rb:
                        best, fb, rb = un, fn, rn
                        accepted = True
                        break
                step *= 0.5
            if not accepted or rb < 1e-26:
                break
        return best

    # The planform outline: u = (+-sqrt(1 - uy^2), uy, 0), + the trailing edge, - the leading
    # edge, the two meeting at the tips uy = +-1.
    @staticmethod
    def crease_u(uy, sign):
        return (sign * math.sqrt(max(0.0, 1.0 - uy * uy)), uy, 0.0)

    def crease_equidistant(self, ua, ub):
        """The outline point between ua and ub (both on the same edge, leading or trailing)
        equally far from both."""
        sign = 1.0 if ua[0] + ub[0] > 0.0 else -1.0
        pa, pb = self.pos(ua), self.pos(ub)
        lo, hi = ua[1], ub[1]
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            pm = self.pos(self.crease_u(mid, sign))
            da = dot(sub(pm, pa), sub(pm, pa))
            db = dot(sub(pm, pb), sub(pm, pb))
            if da < db:
                lo = mid
            else:
                hi = mid
        return self.crease_u(0.5 * (lo + hi), sign)


# ----------------------------------------------------------------------------------------------
# Isotropic remeshing (Botsch and Kobbelt 2004) with fixed vertices and one feature line.

FREE, FEATURE, FIXED = 0, 1, 2


class Remesher:
    def __init__(self, surf, params, tris, kinds, feature_edges, length):
        self.surf = surf
        self.u = list(params)
        self.p = [surf.pos(u) for u in self.u]
        self.kind = list(kinds)
        self.alive = [True] * len(self.u)
        self.tris = [list(t) for t in tris]
        self.v2t = [set() for _ in self.u]
        for i, t in enumerate(self.tris):
            for v in t:
                self.v2t[v].add(i)
        self.feat = set(self.key(a, b) for a, b in feature_edges)
        self.L = length

    @staticmethod
    def key(a, b):
        return (a, b) if a < b else (b, a)

    # -- queries
    def edges(self):
        out = set()
        for t in self.tris:
            if t is None:
                continue
            for k in range(3):
                out.add(self.key(t[k], t[(k + 1) % 3]))
        return sorted(out)

    def elen(self, a, b):
        return norm(sub(self.p[a], self.p[b]))

    def nbrs(self, v):
        s = set()
        for t in self.v2t[v]:
            s.update(self.tris[t])
        s.discard(v)
        return s

    def normal(self, t, pos=None):
        a, b, c = self.tris[t]
        P = self.p if pos is None else pos
        return cross(sub(P[b], P[a]), sub(P[c], P[a]))

    def vertex_normal(self, v):
        n = (0.0, 0.0, 0.0)
        for t in sorted(self.v2t[v]):
            n = add(n, self.normal(t))
        return unit(n)

    def opposite(self, t, a, b):
        """For triangle t holding side ab: (x, y, z) rotated so that {x, y} = {a, b}."""
        x, y, z = self.tris[t]
        for _ in range(3):
            if {x, y} == {a, b}:
                return x, y, z
            x, y, z = y, z, x
        raise AssertionError("side not in triangle")

    def tri_ok(self, ua, ub, uc, pa, pb, pc, n_old):
        if self.surf.orient(ua, ub, uc) <= 0.0:
            return False
        n = cross(sub(pb, pa), sub(pc, pa))
        nn, no = norm(n), norm(n_old)
        if nn == 0.0 or no == 0.0:
            return False
        return dot(n, n_old) > 0.5 * nn * no

    # -- operations
    def add_vertex(self, u, kind):
        self.u.append(u)
        self.p.append(self.surf.pos(u))
        self.kind.append(kind)
        self.alive.append(True)
        self.v2t.append(set())
        return len(self.u) - 1

    def set_tri(self, t, verts):
        old = self.tris[t]
        if old is not None:
            for v in old:
                self.v2t[v].discard(t)
        self.tris[t] = verts
        if verts is not None:
            for v in verts:
                self.v2t[v].add(t)

    def new_tri(self, verts):
        self.tris.append(None)
        self.set_tri(len(self.tris) - 1, verts)

    def midpoint(self, a, b):
        """Parameters and kind of the point splitting side ab."""
        if self.key(a, b) in self.feat:
            return self.surf.crease_equidistant(self.u[a], self.u[b]), FEATURE
        ua, ub = self.u[a], self.u[b]
        um = (0.5 * (ua[0] + ub[0]), 0.5 * (ua[1] + ub[1]), 0.5 * (ua[2] + ub[2]))
        if isinstance(self.surf, Wing):
            # the side (upper u_z > 0, lower u_z < 0) of the free end(s)
            side = ua[2] if ua[2] != 0.0 else ub[2]
            um = unit(um)
            if side == 0.0 or (um[2] > 0.0) != (side > 0.0) or um[2] == 0.0:
                return None, None
            # the surface point nearest the side's midpoint (project stays on um's side)
            um = self.surf.project(um, mul(0.5, add(self.p[a], self.p[b])))
        return um, FREE

    def split(self, a, b):
        ts = sorted(self.v2t[a] & self.v2t[b])
        um, kind = self.midpoint(a, b)
        if um is None:
            return False
        pm = self.surf.pos(um)
        plan = []
        for t in ts:
            x, y, z = self.opposite(t, a, b)
            n_old = self.normal(t)
            for tri in ((x, None, z), (None, y, z)):
                us = [um if v is None else self.u[v] for v in tri]
                ps = [pm if v is None else self.p[v] for v in tri]
                if not self.tri_ok(us[0], us[1], us[2], ps[0], ps[1], ps[2], n_old):
                    return False
            plan.append((t, x, y, z))
        m = self.add_vertex(um, kind)
        for t, x, y, z in plan:
            self.set_tri(t, [x, m, z])
            self.new_tri([m, y, z])
        k = self.key(a, b)
        if k in self.feat:
            self.feat.discard(k)
            self.feat.add(self.key(a, m))
            self.feat.add(self.key(m, b))
        return True

    def collapse(self, a, b, hi):
        ts = sorted(self.v2t[a] & self.v2t[b])
        if len(ts) != 2:
            return False
        ka, kb = self.kind[a], self.kind[b]
        fe = self.key(a, b) in self.feat
        if ka == FIXED and kb == FIXED:
            return False
        if fe:
            if ka == FIXED:
                keep, um = a, self.u[a]
            elif kb == FIXED:
                keep, um = b, self.u[b]
            else:
                keep, um = a, self.surf.crease_equidistant(self.u[a], self.u[b])
        else:
            if ka != FREE and kb != FREE:
                return False
            if ka != FREE:
                keep, um = a, self.u[a]
            elif kb != FREE:
                keep, um = b, self.u[b]
            else:
                um, _ = self.midpoint(a, b)
                if um is None:
                    return False
                keep = a
        gone = b if keep == a else a
        # link condition
        opp = set()
        for t in ts:
            opp.update(self.tris[t])
        opp.discard(a)
        opp.discard(b)
        if self.nbrs(a) & self.nbrs(b) != opp:
            return False
        pm = self.surf.pos(um)
        changed = sorted((self.v2t[a] | self.v2t[b]) - set(ts))
        for t in changed:
            tri = [keep if v == gone else v for v in self.tris[t]]
            us = [um if v == keep else self.u[v] for v in tri]
            ps = [pm if v == keep else self.p[v] for v in tri]
            if not self.tri_ok(us[0], us[1], us[2], ps[0], ps[1], ps[2], self.normal(t)):
                return False
            old_cos = tri_maxcos(*[self.p[v] for v in self.tris[t]])
            if tri_maxcos(*ps) > max(old_cos, COS_20):
                return False
            for v in tri:
                if v != keep and norm(sub(self.p[v], pm)) > hi:
                    return False
        # apply
        for t in ts:
            self.set_tri(t, None)
        for t in changed:
            self.set_tri(t, [keep if v == gone else v for v in self.tris[t]])
        self.u[keep] = um
        self.p[keep] = pm
        if fe:
            self.kind[keep] = max(ka, kb)
        self.alive[gone] = False
        newfeat = set()
        for e in self.feat:
            if gone in e:
                x, y = e
                x = keep if x == gone else x
                y = keep if y == gone else y
                if x != y:
                    newfeat.add(self.key(x, y))
            else:
                newfeat.add(e)
        self.feat = newfeat
        return True

    def flip(self, a, b, max_dihedral_cos=0.94):
        if self.key(a, b) in self.feat:
            return False
        ts = sorted(self.v2t[a] & self.v2t[b])
        if len(ts) != 2:
            return False
        x1, y1, c = self.opposite(ts[0], a, b)
        x2, y2, d = self.opposite(ts[1], a, b)
        # orient so that ts[0] = (a, b, c) and ts[1] = (b, a, d)
        if (x1, y1) != (a, b):
            a, b = b, a
            x1, y1, c = self.opposite(ts[0], a, b)
            x2, y2, d = self.opposite(ts[1], a, b)
        if (x1, y1) != (a, b) or (x2, y2) != (b, a):
            return False
        if c == d or d in self.nbrs(c):
            return False
        P, U = self.p, self.u
        if self.surf.orient(U[a], U[d], U[c]) <= 0 or self.surf.orient(U[d], U[b], U[c]) <= 0:
            return False
        old = max(tri_maxcos(P[a], P[b], P[c]), tri_maxcos(P[b], P[a], P[d]))
        new = max(tri_maxcos(P[a], P[d], P[c]), tri_maxcos(P[d], P[b], P[c]))
        if not new < old - 1e-12:
            return False
        n1 = cross(sub(P[d], P[a]), sub(P[c], P[a]))
        n2 = cross(sub(P[b], P[d]), sub(P[c], P[d]))
        o1 = cross(sub(P[b], P[a]), sub(P[c], P[a]))
        o2 = cross(sub(P[a], P[b]), sub(P[d], P[b]))
        cn = dot(n1, n2) / (norm(n1) * norm(n2))
        co = dot(o1, o2) / (norm(o1) * norm(o2))
        if cn < min(co, max_dihedral_cos):
            return False
        self.set_tri(ts[0], [a, d, c])
        self.set_tri(ts[1], [d, b, c])
        return True

    def local_maxcos(self, v, pv):
        worst = -1.0
        for t in self.v2t[v]:
            ps = [pv if w == v else self.p[w] for w in self.tris[t]]
            cs = tri_maxcos(*ps)
            if cs > worst:
                worst = cs
        return worst

    def relax_target(self, v):
        """Parameters of the tangential smoothing target of v (None if none)."""
        if self.kind[v] == FIXED:
            return None
        if self.kind[v] == FEATURE:
            fn = sorted(w for e in self.feat if v in e for w in e if w != v)
            if len(fn) != 2:
                return None
            a, b = fn
            if self.u[a][1] > self.u[b][1]:
                a, b = b, a
            return self.surf.crease_equidistant(self.u[a], self.u[b])
        nb = sorted(self.nbrs(v))
        q = (0.0, 0.0, 0.0)
        for w in nb:
            q = add(q, self.p[w])
        q = mul(1.0 / len(nb), q)
        n = self.vertex_normal(v)
        d = sub(q, self.p[v])
        d = sub(d, mul(dot(d, n), n))
        target = add(self.p[v], d)
        un = self.surf.project(self.u[v], target)
        if self.surf.crosses_feature(self.u[v], un):
            return None
        return un

    def try_move(self, v, un, need_better):
        pn = self.surf.pos(un)
        for t in self.v2t[v]:
            tri = self.tris[t]
            us = [un if w == v else self.u[w] for w in tri]
            ps = [pn if w == v else self.p[w] for w in tri]
            if not self.tri_ok(us[0], us[1], us[2], ps[0], ps[1], ps[2], self.normal(t)):
                return False
        old = self.local_maxcos(v, self.p[v])
        new = self.local_maxcos(v, pn)
        if need_better:
            if not new < old - 1e-12:
                return False
        elif new > max(old, COS_35):
            return False
        self.u[v] = un
        self.p[v] = pn
        return True

    # -- passes
    def split_pass(self, hi):
        n = 0
        while True:
            cand = [(-self.elen(a, b), a, b) for a, b in self.edges() if self.elen(a, b) > hi]
            if not cand:
                return n
            cand.sort()
            done = 0
            for _, a, b in cand:
                if not (self.v2t[a] & self.v2t[b]) or self.elen(a, b) <= hi:
                    continue
                if self.split(a, b):
                    done += 1
            n += done
            if done == 0:
                return n

    def collapse_pass(self, lo, hi):
        cand = [(self.elen(a, b), a, b) for a, b in self.edges() if self.elen(a, b) < lo]
        cand.sort()
        n = 0
        for _, a, b in cand:
            if not (self.alive[a] and self.alive[b]):
                continue
            if not (self.v2t[a] & self.v2t[b]) or self.elen(a, b) >= lo:
                continue
            if self.collapse(a, b, hi):
                n += 1
        return n

    def flip_pass(self, sweeps=10):
        total = 0
        for _ in range(sweeps):
            n = 0
            for a, b in self.edges():
                if self.v2t[a] & self.v2t[b] and self.flip(a, b):
                    n += 1
            total += n
            if n == 0:
                break
        return total

    def relax_pass(self, need_better=False):
        n = 0
        for v in range(len(self.u)):
            if not self.alive[v] or self.kind[v] == FIXED:
                continue
            un = self.relax_target(v)
            if un is not None and self.try_move(v, un, need_better):
                n += 1
        return n

    def run(self, rounds=12, log=None):
        lo, hi = 0.8 * self.L, 4.0 / 3.0 * self.L
        for r in range(rounds):
            s = self.split_pass(hi)
            c = self.collapse_pass(lo, hi)
            f = self.flip_pass()
            m = 0
            for _ in range(3):
                m += self.relax_pass()
                self.flip_pass(2)
            if log:
                log("  round %d: %d splits, %d collapses, %d flips, %d moves, min angle %.2f"
                    % (r, s, c, f, m, self.min_angle()))
        # polish: moves that raise the local smallest angle, flips
        for _ in range(30):
            m = self.relax_pass(need_better=True)
            f = self.flip_pass(2)
            if m + f == 0:
                break
        if log:
            log("  polished: min angle %.2f" % self.min_angle())

    def min_angle(self):
        worst = -1.0
        for t in self.tris:
            if t is not None:
                worst = max(worst, tri_maxcos(*[self.p[v] for v in t]))
        return math.degrees(math.acos(min(1.0, worst)))

    def result(self):
        """(params, points, triangles, kinds), compacted."""
        index = {}
        us, ps, ks = [], [], []
        for v in range(len(self.u)):
            if self.alive[v] and self.v2t[v]:
                index[v] = len(us)
                us.append(self.u[v])
                ps.append(self.p[v])
                ks.append(self.kind[v])
        tris = [[index[v] for v in t] for t in self.tris if t is not None]
        return us, ps, tris, ks


# ----------------------------------------------------------------------------------------------
# Rectangles, boxes, spheres, the wing


def rectangle(nx, ny, log=None):
    """A triangulation of [0, nx] x [0, ny], sides near 1, boundary nodes at the integers.
    Returns (points (x, y), triangles (counter-clockwise), on_boundary)."""
    params, kinds = [], []
    for j in range(ny + 1):
        for i in range(nx + 1):
            params.append((float(i), float(j), 0.0))
            kinds.append(FIXED if i in (0, nx) or j in (0, ny) else FREE)
    tris = []
    for j in range(ny):
        for i in range(nx):
            a = j * (nx + 1) + i
            b, c, d = a + 1, a + nx + 2, a + nx + 1
            if (i + j) % 2 == 0:
                tris += [[a, b, c], [a, c, d]]
            else:
                tris += [[a, b, d], [b, c, d]]
    rm = Remesher(Plane(), params, tris, kinds, [], 1.0)
    rm.run(log=log)
    us, _, tris, ks = rm.result()
    return [(u[0], u[1]) for u in us], tris, [k == FIXED for k in ks]


class Builder:
    """Vertices merged by position, triangles with markers."""

    def __init__(self):
        self.verts, self.tris, self.refs, self.index = [], [], [], {}

    def vertex(self, p, merge):
        p = tuple(0.0 if x == 0.0 else x for x in p)  # no -0.0
        if merge:
            if p in self.index:
                return self.index[p]
            self.index[p] = len(self.verts)
        self.verts.append(p)
        return len(self.verts) - 1

    def triangle(self, a, b, c, ref):
        self.tris.append((a, b, c))
        self.refs.append(ref)


def add_box(builder, lo, hi, n, log=None):
    """The six faces of the box lo..hi with n[k] cells along axis k, normals inwards."""
    cache = {}
    marker = 0
    for k in range(3):
        i_ax, j_ax = [a for a in range(3) if a != k]
        for side in (0, 1):
            marker += 1
            key = (n[i_ax], n[j_ax])
            if key not in cache:
                if log:
                    log(" rectangle %d x %d" % key)
                cache[key] = rectangle(key[0], key[1], log)
            pts, tris, bnd = cache[key]
            w = lo[k] if side == 0 else hi[k]
            ids = []
            for (x, y), on_b in zip(pts, bnd):
                p = [0.0, 0.0, 0.0]
                p[i_ax] = lo[i_ax] + (hi[i_ax] - lo[i_ax]) * (x / n[i_ax])
                p[j_ax] = lo[j_ax] + (hi[j_ax] - lo[j_ax]) * (y / n[j_ax])
                p[k] = w
                ids.append(builder.vertex(tuple(p), on_b))
            # e_i x e_j = +e_k for (i, j, k) a cyclic permutation; the domain is at +e_k on the
            # lower face, -e_k on the upper one
            sign = 1 if (i_ax, j_ax, k) in ((0, 1, 2), (1, 2, 0), (2, 0, 1)) else -1
            if side == 1:
                sign = -sign
            for a, b, c in tris:
                if sign > 0:
                    builder.triangle(ids[a], ids[b], ids[c], marker)
                else:
                    builder.triangle(ids[a], ids[c], ids[b], marker)


def icosphere(levels):
    """Unit vectors and outward triangles."""
    g = (1.0 + math.sqrt(5.0)) / 2.0
    pts = [(-1, g, 0), (1, g, 0), (-1, -g, 0), (1, -g, 0), (0, -1, g), (0, 1, g), (0, -1, -g),
           (0, 1, -g), (g, 0, -1), (g, 0, 1), (-g, 0, -1), (-g, 0, 1)]
    pts = [unit(tuple(float(x) for x in p)) for p in pts]
    tris = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4),
            (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8),
            (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    for _ in range(levels):
        mid = {}

        def m(a, b):
            k = (a, b) if a < b else (b, a)
            if k not in mid:
                mid[k] = len(pts)
                pts.append(unit(add(pts[a], pts[b])))
            return mid[k]

        new = []
        for a, b, c in tris:
            ab, bc, ca = m(a, b), m(b, c), m(c, a)
            new += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        tris = new
    for a, b, c in tris:
        assert det3(pts[a], pts[b], pts[c]) > 0
    return pts, tris


def add_sphere(builder, centre, radius, levels, outward, ref):
    pts, tris = icosphere(levels)
    ids = [builder.vertex(add(centre, mul(radius, p)), False) for p in pts]
    for a, b, c in tris:
        if outward:
            builder.triangle(ids[a], ids[b], ids[c], ref)
        else:
            builder.triangle(ids[a], ids[c], ids[b], ref)


def wing_surface(length, log=None):
    """The wing's points and outward triangles (normals out of the wing)."""
    surf = Wing()
    rings, m = 40, 16  # rings along the span; 4m directions round the sections
    dirs = []
    for side in range(4):
        for k in range(m):
            t = -1.0 + 2.0 * k / m
            d = [(1.0, t), (-t, 1.0), (-1.0, -t), (t, -1.0)][side]
            dirs.append(d)
    # start at (1, 0): the trailing edge
    start = dirs.index((1.0, 0.0))
    dirs = dirs[start:] + dirs[:start]
    dirs = [(dx / math.sqrt(dx * dx + dz * dz), dz / math.sqrt(dx * dx + dz * dz))
            for dx, dz in dirs]
    params, kinds, feat = [(0.0, 1.0, 0.0)], [FIXED], []
    ring_ids = []
    for i in range(1, rings):
        uy = 1.0 - 2.0 * i / rings
        c = math.sqrt(1.0 - uy * uy)
        ids = []
        for j, (dx, dz) in enumerate(dirs):
            if j in (0, 2 * m):
                params.append(surf.crease_u(uy, 1.0 if j == 0 else -1.0))
                kinds.append(FEATURE)
            else:
                params.append(unit((c * dx, uy, c * dz)))
                kinds.append(FREE)
            ids.append(len(params) - 1)
        ring_ids.append(ids)
    params.append((0.0, -1.0, 0.0))
    kinds.append(FIXED)
    south = len(params) - 1
    nd = len(dirs)
    tris = []

    def tri(a, b, c):
        if det3(params[a], params[b], params[c]) > 0:
            tris.append([a, b, c])
        else:
            tris.append([a, c, b])

    for j in range(nd):
        tri(0, ring_ids[0][j], ring_ids[0][(j + 1) % nd])
        tri(south, ring_ids[-1][j], ring_ids[-1][(j + 1) % nd])
    for r in range(len(ring_ids) - 1):
        A, B = ring_ids[r], ring_ids[r + 1]
        for j in range(nd):
            j1 = (j + 1) % nd
            tri(A[j], A[j1], B[j1])
            tri(A[j], B[j1], B[j])
    for j in (0, 2 * m):
        feat.append((0, ring_ids[0][j]))
        feat.append((south, ring_ids[-1][j]))
        for r in range(len(ring_ids) - 1):
            feat.append((ring_ids[r][j], ring_ids[r + 1][j]))
    rm = Remesher(surf, params, tris, kinds, feat, length)
    rm.run(rounds=15, log=log)
    _, ps, tris, _ = rm.result()
    return ps, tris


def add_wing(builder, length, ref, log=None):
    ps, tris = wing_surface(length, log)
    ids = [builder.vertex(p, False) for p in ps]
    for a, b, c in tris:
        builder.triangle(ids[a], ids[b], ids[c], ref)


# ----------------------------------------------------------------------------------------------
# Files


def fmt(x):
    return repr(0.0 if x == 0.0 else float(x))


def write_medit(path, verts, tris, refs):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    lines = ["MeshVersionFormatted 2", "", "Dimension 3", "", "Vertices", str(len(verts))]
    for p in verts:
        lines.append("%s %s %s 0" % (fmt(p[0]), fmt(p[1]), fmt(p[2])))
    lines += ["", "Triangles", str(len(tris))]
    for (a, b, c), r in zip(tris, refs):
        lines.append("%d %d %d %d" % (a + 1, b + 1, c + 1, r))
    lines += ["", "End", ""]
    with open(path, "w", newline="\n") as f:
        f.write("\n".join(lines))


def read_medit(path):
    with open(path) as f:
        tok = f.read().split()
    i, verts, tris, refs = 0, [], [], []
    while i < len(tok):
        w = tok[i]
        i += 1
        if w == "Dimension":
            assert tok[i] == "3", "Dimension must be 3"
            i += 1
        elif w == "Vertices":
            n = int(tok[i])
            i += 1
            for _ in range(n):
                verts.append((float(tok[i]), float(tok[i + 1]), float(tok[i + 2])))
                i += 4
        elif w == "Triangles":
            n = int(tok[i])
            i += 1
            for _ in range(n):
                tris.append((int(tok[i]) - 1, int(tok[i + 1]) - 1, int(tok[i + 2]) - 1))
                refs.append(int(tok[i + 3]))
                i += 4
        elif w == "End":
            break
    return verts, tris, refs


# ----------------------------------------------------------------------------------------------
# Checks


def orient2(a, b, c):
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])


def seg_seg_touch2(p, q, a, b):
    """Whether closed segments pq and ab in the plane meet."""
    o1, o2 = orient2(p, q, a), orient2(p, q, b)
    o3, o4 = orient2(a, b, p), orient2(a, b, q)
    if o1 * o2 > 0 or o3 * o4 > 0:
        return False
    if o1 == 0 and o2 == 0:  # collinear: overlapping ranges
        k = 0 if abs(q[0] - p[0]) >= abs(q[1] - p[1]) else 1
        lo1, hi1 = sorted((p[k], q[k]))
        lo2, hi2 = sorted((a[k], b[k]))
        return lo1 <= hi2 and lo2 <= hi1
    return True


def seg_tri_touch(p, q, a, b, c):
    """Whether closed segment pq meets closed triangle abc (float test)."""
    d1, d2 = det3(sub(a, p), sub(b, p), sub(c, p)), det3(sub(a, q), sub(b, q), sub(c, q))
    if d1 == 0.0 and d2 == 0.0:
        # in the triangle's plane: drop the normal's largest coordinate
        n = cross(sub(b, a), sub(c, a))
        k = max(range(3), key=lambda i: abs(n[i]))
        P = [tuple(x[i] for i in range(3) if i != k) for x in (p, q, a, b, c)]
        p2, q2, a2, b2, c2 = P
        for x in (p2, q2):
            o = (orient2(a2, b2, x), orient2(b2, c2, x), orient2(c2, a2, x))
            if min(o) >= 0 or max(o) <= 0:
                return True
        return any(seg_seg_touch2(p2, q2, u, v) for u, v in ((a2, b2), (b2, c2), (c2, a2)))
    if d1 * d2 > 0:
        return False
    s1 = det3(sub(a, p), sub(b, p), sub(q, p))
    s2 = det3(sub(b, p), sub(c, p), sub(q, p))
    s3 = det3(sub(c, p), sub(a, p), sub(q, p))
    return min(s1, s2, s3) >= 0 or max(s1, s2, s3) <= 0


def check(path):
    verts, tris, refs = read_medit(path)
    problems = []
    nv, nt = len(verts), len(tris)
    if not tris:
        problems.append("no triangles")
    # duplicate vertices, unused vertices
    seen = {}
    for i, p in enumerate(verts):
        k = tuple(round(x * 1e9) for x in p)
        if k in seen:
            problems.append("vertices %d and %d at the same place" % (seen[k] + 1, i + 1))
        seen[k] = i
    used = set(v for t in tris for v in t)
    if len(used) != nv:
        problems.append("%d vertices in no triangle" % (nv - len(used)))
    # faces: repeated vertex, zero area, markers
    min_cos_hi, max_cos_lo = -1.0, 1.0
    lmin, lmax, area_min = float("inf"), 0.0, float("inf")
    for f, (a, b, c) in enumerate(tris):
        if len({a, b, c}) < 3:
            problems.append("triangle %d has a repeated vertex" % (f + 1))
            continue
        pa, pb, pc = verts[a], verts[b], verts[c]
        ar = 0.5 * norm(cross(sub(pb, pa), sub(pc, pa)))
        area_min = min(area_min, ar)
        if ar <= 1e-14:
            problems.append("triangle %d has zero area" % (f + 1))
        min_cos_hi = max(min_cos_hi, tri_maxcos(pa, pb, pc))
        # the largest angle: smallest cosine
        for p, q, r in ((pa, pb, pc), (pb, pc, pa), (pc, pa, pb)):
            cs = dot(sub(q, p), sub(r, p)) / (norm(sub(q, p)) * norm(sub(r, p)))
            max_cos_lo = min(max_cos_lo, cs)
        for p, q in ((pa, pb), (pb, pc), (pc, pa)):
            l = norm(sub(p, q))
            lmin, lmax = min(lmin, l), max(lmax, l)
    if min(refs) < 1:
        problems.append("a marker below 1")
    # closed, consistently oriented: each directed side once, its reverse once
    directed = {}
    for f, (a, b, c) in enumerate(tris):
        for x, y in ((a, b), (b, c), (c, a)):
            if (x, y) in directed:
                problems.append("side %d-%d twice in the same direction" % (x + 1, y + 1))
            directed[(x, y)] = f
    for (x, y) in directed:
        if (y, x) not in directed:
            problems.append("open or badly oriented side %d-%d" % (x + 1, y + 1))
            break
    # manifold vertices: the triangles around each vertex form one fan
    around = {}
    for f, (a, b, c) in enumerate(tris):
        for v, nxt in ((a, b), (b, c), (c, a)):
            around.setdefault(v, {})[nxt] = f
    for v, succ in around.items():
        # follow the fan: triangle (v, x, y) -> next starts at y
        nexts = {}
        for f in set(succ.values()):
            t = tris[f]
            k = t.index(v)
            nexts[t[(k + 1) % 3]] = t[(k + 2) % 3]
        start = next(iter(nexts))
        x, count = start, 0
        while True:
            x = nexts.get(x)
            count += 1
            if x is None or x == start or count > len(nexts):
                break
        if x != start or count != len(nexts):
            problems.append("vertex %d is not manifold" % (v + 1))
    # shells
    parent = list(range(nv))

    def find(x):
        while parent[x] != x:
            parent[x] = parent[parent[x]]
            x = parent[x]
        return x

    for a, b, c in tris:
        for x, y in ((a, b), (a, c)):
            rx, ry = find(x), find(y)
            if rx != ry:
                parent[max(rx, ry)] = min(rx, ry)
    shell_vol = {}
    for (a, b, c) in tris:
        r = find(a)
        shell_vol[r] = shell_vol.get(r, 0.0) - det3(verts[a], verts[b], verts[c]) / 6.0
    volume = sum(shell_vol.values())
    # self-intersection: pairs of triangles whose boxes overlap, through a grid
    cell = 2.0 * (lmax if lmax > 0 else 1.0)
    grid = {}
    boxes = []
    for f, (a, b, c) in enumerate(tris):
        pts = (verts[a], verts[b], verts[c])
        lo = tuple(min(p[k] for p in pts) for k in range(3))
        hi = tuple(max(p[k] for p in pts) for k in range(3))
        boxes.append((lo, hi))
        for i in range(math.floor(lo[0] / cell), math.floor(hi[0] / cell) + 1):
            for j in range(math.floor(lo[1] / cell), math.floor(hi[1] / cell) + 1):
                for k in range(math.floor(lo[2] / cell), math.floor(hi[2] / cell) + 1):
                    grid.setdefault((i, j, k), []).append(f)
    crossings = 0
    tested = set()
    for fs in grid.values():
        for x in range(len(fs)):
            for y in range(x + 1, len(fs)):
                f, g = fs[x], fs[y]
                if (f, g) in tested:
                    continue
                tested.add((f, g))
                (l1, h1), (l2, h2) = boxes[f], boxes[g]
                if any(h1[k] < l2[k] or h2[k] < l1[k] for k in range(3)):
                    continue
                tf, tg = tris[f], tris[g]
                shared = set(tf) & set(tg)
                if len(shared) >= 2:
                    # folded onto each other: the two opposite vertices on the same side, flat
                    a, b = sorted(shared)
                    c = [v for v in tf if v not in shared][0]
                    d = [v for v in tg if v not in shared][0]
                    pa, pb = verts[a], verts[b]
                    e = unit(sub(pb, pa))
                    uc = sub(verts[c], pa)
                    ud = sub(verts[d], pa)
                    uc = sub(uc, mul(dot(uc, e), e))
                    ud = sub(ud, mul(dot(ud, e), e))
                    if dot(uc, ud) > (1.0 - 1e-12) * norm(uc) * norm(ud):
                        crossings += 1
                    continue
                P = [verts[v] for v in tf]
                Q = [verts[v] for v in tg]
                hit = False
                for s_t, o_t, s_pts, o_pts in ((tf, tg, P, Q), (tg, tf, Q, P)):
                    for k in range(3):
                        a, b = s_t[k], s_t[(k + 1) % 3]
                        if a in shared or b in shared:
                            continue
                        if seg_tri_touch(s_pts[k], s_pts[(k + 1) % 3], *o_pts):
                            hit = True
                if hit:
                    crossings += 1
    if crossings:
        problems.append("%d pairs of triangles crossing or touching" % crossings)
    # the domain's dihedral angle at each side (90 at a box edge, above 180 at a reflex one)
    dih_min, dih_max = 360.0, 0.0
    for (x, y), f in directed.items():
        if x > y or (y, x) not in directed:
            continue
        g = directed[(y, x)]
        c = [v for v in tris[f] if v not in (x, y)][0]
        d = [v for v in tris[g] if v not in (x, y)][0]
        pa, e = verts[x], unit(sub(verts[y], verts[x]))
        uc, ud = sub(verts[c], pa), sub(verts[d], pa)
        uc, ud = sub(uc, mul(dot(uc, e), e)), sub(ud, mul(dot(ud, e), e))
        phi = math.degrees(math.acos(max(-1.0, min(1.0, dot(uc, ud) / (norm(uc) * norm(ud))))))
        n1 = cross(sub(verts[tris[f][1]], verts[tris[f][0]]),
                   sub(verts[tris[f][2]], verts[tris[f][0]]))
        ang = phi if dot(n1, ud) >= 0 else 360.0 - phi
        dih_min, dih_max = min(dih_min, ang), max(dih_max, ang)
    # per marker: triangles, smallest angle, side lengths
    per = {}
    for (a, b, c), r in zip(tris, refs):
        pa, pb, pc = verts[a], verts[b], verts[c]
        st = per.setdefault(r, [0, -1.0, float("inf"), 0.0, 0.0, 0])
        st[0] += 1
        st[1] = max(st[1], tri_maxcos(pa, pb, pc))
        for p, q in ((pa, pb), (pb, pc), (pc, pa)):
            l = norm(sub(p, q))
            st[2], st[3] = min(st[2], l), max(st[3], l)
            st[4] += l
            st[5] += 1
    markers = sorted(set(refs))
    info = {
        "dihedral": (dih_min, dih_max),
        "per marker": [(r, per[r][0], math.degrees(math.acos(min(1.0, per[r][1]))), per[r][2],
                        per[r][3], per[r][4] / per[r][5]) for r in markers],
        "vertices": nv, "triangles": nt, "shells": len(shell_vol), "volume": volume,
        "shell volumes": sorted(shell_vol.values(), reverse=True), "markers": markers,
        "min angle": math.degrees(math.acos(min(1.0, min_cos_hi))),
        "max angle": math.degrees(math.acos(max(-1.0, max_cos_lo))),
        "side min": lmin, "side max": lmax, "area min": area_min,
        "bytes": os.path.getsize(path),
    }
    return problems, info


def report(path):
    problems, info = check(path)
    print("%s: %d vertices, %d triangles, %d shell(s) (volumes %s), markers %s"
          % (path, info["vertices"], info["triangles"], info["shells"],
             ", ".join("%.6f" % v for v in info["shell volumes"]), info["markers"]))
    print("  enclosed volume %.9f; angles %.2f..%.2f deg; sides %.4f..%.4f; smallest area %.3g;"
          " %d bytes" % (info["volume"], info["min angle"], info["max angle"], info["side min"],
                         info["side max"], info["area min"], info["bytes"]))
    print("  the domain's dihedral angles at the sides %.1f..%.1f deg" % info["dihedral"])
    for r, n, amin, lmin, lmax, lmean in info["per marker"]:
        print("  marker %d: %d triangles, smallest angle %.2f deg, sides %.4f..%.4f (mean %.4f)"
              % (r, n, amin, lmin, lmax, lmean))
    for p in problems[:20]:
        print("  PROBLEM: " + p)
    print("  " + ("ok: closed, manifold, oriented, no crossing" if not problems else
                  "%d problem(s)" % len(problems)))
    return not problems


# ----------------------------------------------------------------------------------------------

ROOT = os.path.dirname(os.path.abspath(__file__))
FILES = ["cube/surface.mesh", "cube/surface-0.05.mesh", "ball/surface.mesh",
         "cube-cavity/surface.mesh", "wing-box/surface.mesh"]


def generate(log):
    def write(name, b):
        write_medit(os.path.join(ROOT, name), b.verts, b.tris, b.refs)
        log("wrote cases/%s" % name)

    for name, n in (("cube/surface.mesh", 10), ("cube/surface-0.05.mesh", 20)):
        log("cube, %d cells a side" % n)
        b = Builder()
        add_box(b, (0.0, 0.0, 0.0), (1.0, 1.0, 1.0), (n, n, n), log)
        write(name, b)
    log("ball")
    b = Builder()
    add_sphere(b, (0.0, 0.0, 0.0), 1.0, 4, False, 1)
    write("ball/surface.mesh", b)
    log("cube-cavity")
    b = Builder()
    add_box(b, (-2.0, -2.0, -2.0), (2.0, 2.0, 2.0), (16, 16, 16), log)
    add_sphere(b, (0.0, 0.0, 0.0), 0.5, 3, True, 7)
    write("cube-cavity/surface.mesh", b)
    log("wing-box")
    b = Builder()
    add_box(b, (-1.5, -1.5, -1.0), (2.5, 1.5, 1.0), (16, 12, 8), log)
    add_wing(b, 0.05, 7, log)
    write("wing-box/surface.mesh", b)


def main(argv):
    def log(msg):
        print(msg, file=sys.stderr, flush=True)

    args = argv[1:]
    if args and args[0] == "--check":
        paths = args[1:] or [os.path.join(ROOT, f) for f in FILES]
    elif args:
        print(__doc__)
        return 0 if args[0] in ("-h", "--help") else 2
    else:
        generate(log)
        paths = [os.path.join(ROOT, f) for f in FILES]
    ok = True
    for p in paths:
        ok = report(p) and ok
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
