#!/usr/bin/env python3
"""The 3D geometry files of the bundled geo-* cases (docs/geometry.md, issue #9).

Run it from anywhere (Python 3, standard library only):

    python3 cases/make_geometries.py           # rewrites the seven files below, then checks them
    python3 cases/make_geometries.py --check   # only checks the files as they are

It writes

    cases/geo-cube/geometry.json                the unit cube [0, 1]^3, spacing 0.1
    cases/geo-cylinder/geometry.json            the solid cylinder r <= 0.5, 0 <= z <= 1, 0.08
    cases/geo-sphere/geometry.json              the unit ball, two hemispheres, 0.15
    cases/geo-cube-cylinder-hole/geometry.json  the unit cube minus the cylinder of radius 0.25
                                                about the line x = y = 0.5, 0.08
    cases/geo-wing/geometry.json                a box minus a tapered, swept wing of bicubic
                                                B-spline surfaces; 0.4, sources 0.06 at the wing
    cases/geo-cone/geometry.json                a solid frustum of a cone about z: radius 0.6 at
                                                z = 0, 0.3 at z = 0.8 (apex z = 1.6), 0.06
    cases/geo-torus/geometry.json               the solid torus about z, radii 1 and 0.35, four
                                                quadrant patches of one torus surface, 0.1

Box faces are named by axis and side: x0 is the face x = lo, x1 x = hi (markers 1 x0, 2 x1,
3 y0, 4 y1, 5 z0, 6 z1); a box edge is named by its direction and the sides of the other two
coordinates in order (y, z), (x, z) or (x, y): x01 runs along x at y = lo, z = hi, from x = lo to
x = hi.

The orientation rule of docs/geometry.md: each patch's loops run counter-clockwise about the
normal that points into the meshed domain (holes the other way), so that each shared curve is
run once forwards and once backwards. Each plane's `normal` is written as the inward one.

The wing: chord along x, thickness along y, span along z from 0 (root) to 2 (tip); at span
fraction w the leading edge is at x = 0.3 w and the chord c = 1 - 0.4 w; each section is the
NACA 0012 of that chord (12 %, closed trailing edge: the x^4 coefficient -0.1036). With
x = s^2 the half-thickness is a polynomial in s, and a cubic B-spline in s on clamped uniform
knots reproduces x = s^2 exactly (control x at the blossoms of s^2); the y of the control
points is the least-squares fit of the NACA polynomial, the end ones 0. The upper and lower
surfaces (10 x 4 control points each, the default clamped uniform knots) share their leading-
and trailing-edge control columns (identical numbers), and so their edge curves; the trailing
edge is sharp. control_points[i][j] is the section's control point i at w = j / 3 (a linear
loft), so the root points [i][0] lie in z = 0 and the tip points [i][3] in z = 2, the planes
of the two flat caps. The
curves on the B-spline surfaces are `bspline` curves (a type this script assumes: fields
`control_points` and optional `knots`, default clamped uniform cubic), each a boundary row or
column of both surfaces' control nets.

The cone and the torus (the parameterizations of remesh/src/geometry3d.cpp): a `cone` is the
points apex + v (cos(a) axis + sin(a) radial(u)), u the angle about the axis, v >= 0 the
distance from the apex along the generator, a = half_angle; a `torus` is centre +
(R + r cos(phi)) radial(theta) + r sin(phi) axis, u = R theta, v = r phi. The frustum's cone
has its apex above the top disc and axis -z, so the solid (and every patch) keeps away from
the apex. The torus is cut at theta = 0 and pi (the tube circles, each two arcs: the upper
half phi in [0, pi] and the lower half, meeting at the equator z = 0) and at phi = 0 and pi
(the outer and inner equators, each two arcs meeting at theta = 0 and pi): four patches, the
quadrants of the (theta, phi) torus, each bounded by four arcs.

Checks, run after every write (exit 1 if one fails):
 1. every curve bounds exactly two patches, once forwards and once backwards;
 2. every loop closes exactly (the end points of the curves' definitions), and curve ends
    closer than 1e-6 are identical;
 3. orientation: each loop sampled into a polygon (lines, arcs, B-spline curves by de Boor);
    its Newell normal against the inward normal of the patch at a point of it (the surface's
    normal, signed by a geometric rule of the case: towards the box's centre, towards or away
    from an axis, away from the wing, towards the torus's tube centre circle); holes the
    opposite way; a periodic patch must not wrap (a torus patch in neither angle), nor reach
    a cone's apex;
 4. every curve lies on the surfaces of the patches it bounds (sampled, distance < 1e-9); a
    curve on a B-spline surface must be one of its boundary rows or columns, control points
    and knots identical, and the surface evaluated there matches the curve.
The output is deterministic (a fixed order, no randomness; the wing's numbers rounded to 6
decimals).
"""

import json
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
TOL = 1e-9


# ---------------------------------------------------------------------------- vectors

def add(a, b):
    return tuple(x + y for x, y in zip(a, b))


def sub(a, b):
    return tuple(x - y for x, y in zip(a, b))


def mul(s, a):
    return tuple(s * x for x in a)


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def norm(a):
    return math.sqrt(dot(a, a))


def unit(a):
    n = norm(a)
    if n == 0:
        raise ValueError("zero vector")
    return mul(1 / n, a)


def lerp(a, b, t):
    return tuple((1 - t) * x + t * y for x, y in zip(a, b))


def num(x):
    """A number as written: integral values as integers (so no -0)."""
    if x == int(x):
        return int(x)
    return x


def point(p, digits=None):
    """A point as written, its coordinates rounded to digits decimals if given."""
    return [num(round(x, digits) if digits is not None else x) for x in p]


# ---------------------------------------------------------------------------- B-splines

def clamped_uniform_knots(n, degree=3):
    """n + degree + 1 knots on [0, 1], the ends repeated degree + 1 times."""
    spans = n - degree
    return [0.0] * (degree + 1) + [k / spans for k in range(1, spans)] + [1.0] * (degree + 1)


def de_boor(knots, ctrl, u, degree=3):
    """The B-spline curve of the control points ctrl (tuples) at u."""
    n = len(ctrl)
    if u >= knots[n]:
        k = n - 1
        while knots[k] == knots[k + 1]:
            k -= 1
    else:
        k = degree
        while not (knots[k] <= u < knots[k + 1]):
            k += 1
    d = [tuple(ctrl[j + k - degree]) for j in range(degree + 1)]
    for r in range(1, degree + 1):
        for j in range(degree, r - 1, -1):
            i = j + k - degree
            alpha = (u - knots[i]) / (knots[i + degree - r + 1] - knots[i])
            d[j] = lerp(d[j - 1], d[j], alpha)
    return d[degree]


def surface_knots(s):
    cp = s["control_points"]
    ku = s.get("knots_u") or clamped_uniform_knots(len(cp))
    kv = s.get("knots_v") or clamped_uniform_knots(len(cp[0]))
    return ku, kv


def bspline_surface(s, u, v):
    cp = s["control_points"]
    ku, kv = surface_knots(s)
    column = [de_boor(kv, [tuple(p) for p in row], v) for row in cp]
    return de_boor(ku, column, u)


def bspline_surface_normal(s, u, v):
    h = 1e-6
    u0, u1 = max(u - h, 0.0), min(u + h, 1.0)
    v0, v1 = max(v - h, 0.0), min(v + h, 1.0)
    ru = sub(bspline_surface(s, u1, v), bspline_surface(s, u0, v))
    rv = sub(bspline_surface(s, u, v1), bspline_surface(s, u, v0))
    return unit(cross(ru, rv))


def solve(a, b):
    """Gaussian elimination with partial pivoting (a small dense system)."""
    n = len(b)
    m = [list(row) + [b[i]] for i, row in enumerate(a)]
    for c in range(n):
        p = max(range(c, n), key=lambda r: abs(m[r][c]))
        m[c], m[p] = m[p], m[c]
        for r in range(c + 1, n):
            f = m[r][c] / m[c][c]
            for k in range(c, n + 1):
                m[r][k] -= f * m[c][k]
    x = [0.0] * n
    for r in range(n - 1, -1, -1):
        x[r] = (m[r][n] - sum(m[r][k] * x[k] for k in range(r + 1, n))) / m[r][r]
    return x


# ---------------------------------------------------------------------------- curves

def curve_ends(c):
    t = c["type"]
    if t == "line":
        return tuple(c["points"][0]), tuple(c["points"][1])
    if t == "arc":
        return tuple(c["from"]), tuple(c["to"])
    if t == "spline":
        return tuple(c["points"][0]), tuple(c["points"][-1])
    if t == "bspline":
        return tuple(c["control_points"][0]), tuple(c["control_points"][-1])
    raise ValueError("unknown curve type " + t)


def arc_frame(c):
    centre, n = tuple(c["centre"]), unit(tuple(c["normal"]))
    e1 = sub(tuple(c["from"]), centre)
    radius = norm(e1)
    e1 = mul(1 / radius, e1)
    e2 = cross(n, e1)
    d = sub(tuple(c["to"]), centre)
    if tuple(c["to"]) == tuple(c["from"]):
        angle = 2 * math.pi
    else:
        angle = math.atan2(dot(d, e2), dot(d, e1))
        if angle <= 0:
            angle += 2 * math.pi
    return centre, radius, e1, e2, angle


def sample_curve(c, m):
    """m + 1 points of the curve from its start to its end."""
    t = c["type"]
    if t == "line":
        a, b = curve_ends(c)
        return [lerp(a, b, i / m) for i in range(m + 1)]
    if t == "arc":
        centre, radius, e1, e2, angle = arc_frame(c)
        pts = []
        for i in range(m + 1):
            a = angle * i / m
            offset = add(mul(radius * math.cos(a), e1), mul(radius * math.sin(a), e2))
            pts.append(add(centre, offset))
        pts[0], pts[-1] = curve_ends(c)
        return pts
    if t == "bspline":
        cp = [tuple(p) for p in c["control_points"]]
        k = c.get("knots") or clamped_uniform_knots(len(cp))
        return [de_boor(k, cp, k[3] + (k[-4] - k[3]) * i / m) for i in range(m + 1)]
    if t == "spline":  # the polygon of its points: enough for an orientation
        return [tuple(p) for p in c["points"]]
    raise ValueError("unknown curve type " + t)


# ---------------------------------------------------------------------------- JSON

def dumps(x, indent=0, width=100, key=None):
    """Readable JSON: what fits on a line stays on it; a B-spline net one row a line."""
    compact = json.dumps(x, separators=(", ", ": "))
    pad = " " * (indent + 2)
    if key == "control_points" and x and isinstance(x[0][0], list):
        rows = [pad + json.dumps(row, separators=(", ", ": ")) for row in x]
        return "[\n" + ",\n".join(rows) + "\n" + " " * indent + "]"
    if len(compact) + indent <= width or not isinstance(x, (list, dict)):
        return compact
    if isinstance(x, dict):
        items = [pad + json.dumps(k) + ": " + dumps(v, indent + 2, width, k) for k, v in x.items()]
        return "{\n" + ",\n".join(items) + "\n" + " " * indent + "}"
    items = [pad + dumps(v, indent + 2, width) for v in x]
    return "[\n" + ",\n".join(items) + "\n" + " " * indent + "]"


# ---------------------------------------------------------------------------- builders

def box(lo, hi):
    """The six faces of a box bounding the domain inside it: planes x0..z1, lines, patches
    (markers 1..6), each loop counter-clockwise about the inward normal. Returns surfaces,
    curves, patches, the patches' hints (towards the box's centre)."""
    corner = lambda i, j, k: (num((lo[0], hi[0])[i]), num((lo[1], hi[1])[j]),
                              num((lo[2], hi[2])[k]))
    curves, by_ends = [], {}
    for axis in range(3):
        a, b = [x for x in range(3) if x != axis]
        for sa in (0, 1):
            for sb in (0, 1):
                idx0, idx1 = [0, 0, 0], [0, 0, 0]
                idx0[a] = idx1[a] = sa
                idx0[b] = idx1[b] = sb
                idx1[axis] = 1
                p, q = corner(*idx0), corner(*idx1)
                name = "xyz"[axis] + str(sa) + str(sb)
                curves.append({"name": name, "type": "line", "points": [list(p), list(q)]})
                by_ends[(p, q)] = name
    surfaces, patches = [], []
    for axis in range(3):
        a, b = (axis + 1) % 3, (axis + 2) % 3  # e_a x e_b = e_axis
        for side in (0, 1):
            sign = 1 if side == 0 else -1
            normal = [0, 0, 0]
            normal[axis] = sign
            origin = list(corner(*([side] * 3)))
            square = [(0, 0), (1, 0), (1, 1), (0, 1)]  # counter-clockwise about +e_axis
            if sign < 0:
                square.reverse()
            pts = []
            for sa, sb in square:
                idx = [0, 0, 0]
                idx[axis], idx[a], idx[b] = side, sa, sb
                pts.append(corner(*idx))
            loop = []
            for p, q in zip(pts, pts[1:] + pts[:1]):
                loop.append(by_ends[(p, q)] if (p, q) in by_ends else "-" + by_ends[(q, p)])
            face = "xyz"[axis] + str(side)
            surfaces.append({"name": "plane_" + face, "type": "plane", "origin": origin,
                             "normal": normal})
            patches.append({"name": face, "surface": "plane_" + face,
                            "marker": 2 * axis + side + 1, "loops": [loop]})
    centre = mul(0.5, add(lo, hi))
    hints = {p["name"]: (lambda x, c=centre: sub(c, x)) for p in patches}
    return surfaces, curves, patches, hints


def geometry(spacing, surfaces, curves, patches):
    return {"dimension": 3, "spacing": spacing, "surfaces": surfaces, "curves": curves,
            "patches": patches}


def make_cube():
    s, c, p, hints = box((0, 0, 0), (1, 1, 1))
    return geometry(0.1, s, c, p), hints


def make_cylinder():
    r = 0.5
    surfaces = [
        {"name": "bottom", "type": "plane", "origin": [0, 0, 0], "normal": [0, 0, 1]},
        {"name": "top", "type": "plane", "origin": [0, 0, 1], "normal": [0, 0, -1]},
        {"name": "side", "type": "cylinder", "centre": [0, 0, 0], "axis": [0, 0, 1], "radius": r},
    ]
    curves = [
        {"name": "seam0", "type": "line", "points": [[r, 0, 0], [r, 0, 1]]},
        {"name": "seam1", "type": "line", "points": [[-r, 0, 0], [-r, 0, 1]]},
    ]
    for z, level in ((0, "bottom"), (1, "top")):
        # 0: angle 0 -> pi (y > 0), 1: pi -> 2 pi (y < 0), counter-clockwise about +z.
        curves.append({"name": level + "0", "type": "arc", "centre": [0, 0, z],
                       "normal": [0, 0, 1], "from": [r, 0, z], "to": [-r, 0, z]})
        curves.append({"name": level + "1", "type": "arc", "centre": [0, 0, z],
                       "normal": [0, 0, 1], "from": [-r, 0, z], "to": [r, 0, z]})
    patches = [
        {"name": "bottom", "surface": "bottom", "marker": 1, "loops": [["bottom0", "bottom1"]]},
        {"name": "top", "surface": "top", "marker": 2, "loops": [["-top0", "-top1"]]},
        {"name": "side0", "surface": "side", "marker": 3,
         "loops": [["-bottom0", "seam0", "top0", "-seam1"]]},
        {"name": "side1", "surface": "side", "marker": 4,
         "loops": [["-bottom1", "seam1", "top1", "-seam0"]]},
    ]
    towards_centre = lambda x: sub((0, 0, 0.5), x)
    towards_axis = lambda x: (-x[0], -x[1], 0)
    hints = {"bottom": towards_centre, "top": towards_centre,
             "side0": towards_axis, "side1": towards_axis}
    return geometry(0.08, surfaces, curves, patches), hints


def make_sphere():
    surfaces = [
        {"name": "north", "type": "sphere", "centre": [0, 0, 0], "radius": 1, "axis": [0, 0, 1]},
        {"name": "south", "type": "sphere", "centre": [0, 0, 0], "radius": 1, "axis": [0, 0, -1]},
    ]
    curves = [{"name": "equator", "type": "arc", "centre": [0, 0, 0], "normal": [0, 0, 1],
               "from": [1, 0, 0], "to": [1, 0, 0]}]
    patches = [
        {"name": "north", "surface": "north", "marker": 1, "loops": [["-equator"]]},
        {"name": "south", "surface": "south", "marker": 2, "loops": [["equator"]]},
    ]
    towards_centre = lambda x: mul(-1, x)
    return geometry(0.15, surfaces, curves, patches), {"north": towards_centre,
                                                       "south": towards_centre}


def make_cube_cylinder_hole():
    surfaces, curves, patches, hints = box((0, 0, 0), (1, 1, 1))
    cx, cy, r = 0.5, 0.5, 0.25
    surfaces.append({"name": "hole", "type": "cylinder", "centre": [cx, cy, 0],
                     "axis": [0, 0, 1], "radius": r})
    curves += [
        {"name": "seam0", "type": "line", "points": [[cx + r, cy, 0], [cx + r, cy, 1]]},
        {"name": "seam1", "type": "line", "points": [[cx - r, cy, 0], [cx - r, cy, 1]]},
    ]
    for z, level in ((0, "hole_bottom"), (1, "hole_top")):
        # 0: the half y > 0.5, 1: y < 0.5, counter-clockwise about +z.
        curves.append({"name": level + "0", "type": "arc", "centre": [cx, cy, z],
                       "normal": [0, 0, 1], "from": [cx + r, cy, z], "to": [cx - r, cy, z]})
        curves.append({"name": level + "1", "type": "arc", "centre": [cx, cy, z],
                       "normal": [0, 0, 1], "from": [cx - r, cy, z], "to": [cx + r, cy, z]})
    by_name = {p["name"]: p for p in patches}
    by_name["z0"]["loops"].append(["-hole_bottom0", "-hole_bottom1"])  # clockwise about +z
    by_name["z1"]["loops"].append(["hole_top0", "hole_top1"])  # clockwise about -z
    patches += [
        {"name": "hole0", "surface": "hole", "marker": 7,
         "loops": [["hole_bottom0", "seam1", "-hole_top0", "-seam0"]]},
        {"name": "hole1", "surface": "hole", "marker": 8,
         "loops": [["hole_bottom1", "seam0", "-hole_top1", "-seam1"]]},
    ]
    away_from_axis = lambda x: (x[0] - cx, x[1] - cy, 0)
    hints["hole0"] = hints["hole1"] = away_from_axis
    return geometry(0.08, surfaces, curves, patches), hints


CONE = {"bottom_radius": 0.6, "top_radius": 0.3, "height": 0.8}


def make_cone():
    r0, r1, top = CONE["bottom_radius"], CONE["top_radius"], CONE["height"]
    apex_z = top * r0 / (r0 - r1)  # 1.6: above the top disc, outside the solid
    half_angle = math.degrees(math.atan(r0 / apex_z))
    surfaces = [
        {"name": "bottom", "type": "plane", "origin": [0, 0, 0], "normal": [0, 0, 1]},
        {"name": "top", "type": "plane", "origin": [0, 0, top], "normal": [0, 0, -1]},
        # Opening downwards from the apex: apex + v (cos(a) (-z) + sin(a) radial).
        {"name": "side", "type": "cone", "apex": [0, 0, num(apex_z)], "axis": [0, 0, -1],
         "half_angle": half_angle},
    ]
    curves = [
        {"name": "seam0", "type": "line", "points": [[r0, 0, 0], [r1, 0, top]]},
        {"name": "seam1", "type": "line", "points": [[-r0, 0, 0], [-r1, 0, top]]},
    ]
    for z, r, level in ((0, r0, "bottom"), (top, r1, "top")):
        # 0: angle 0 -> pi (y > 0), 1: pi -> 2 pi (y < 0), counter-clockwise about +z.
        curves.append({"name": level + "0", "type": "arc", "centre": [0, 0, z],
                       "normal": [0, 0, 1], "from": [r, 0, z], "to": [-r, 0, z]})
        curves.append({"name": level + "1", "type": "arc", "centre": [0, 0, z],
                       "normal": [0, 0, 1], "from": [-r, 0, z], "to": [r, 0, z]})
    patches = [
        {"name": "bottom", "surface": "bottom", "marker": 1, "loops": [["bottom0", "bottom1"]]},
        {"name": "top", "surface": "top", "marker": 2, "loops": [["-top0", "-top1"]]},
        {"name": "side0", "surface": "side", "marker": 3,
         "loops": [["-bottom0", "seam0", "top0", "-seam1"]]},
        {"name": "side1", "surface": "side", "marker": 4,
         "loops": [["-bottom1", "seam1", "top1", "-seam0"]]},
    ]
    towards_centre = lambda x: sub((0, 0, top / 2), x)
    towards_axis = lambda x: (-x[0], -x[1], 0)
    hints = {"bottom": towards_centre, "top": towards_centre,
             "side0": towards_axis, "side1": towards_axis}
    info = "cone: apex (0, 0, %g), half angle atan(%g / %g) = %.12g degrees" % (
        apex_z, r0, apex_z, half_angle)
    return geometry(0.06, surfaces, curves, patches), hints, info


TORUS = {"major_radius": 1, "minor_radius": 0.35}


def make_torus():
    big, small = TORUS["major_radius"], TORUS["minor_radius"]
    outer, inner = num(big + small), num(big - small)  # 1.35, 0.65
    surfaces = [{"name": "torus", "type": "torus", "centre": [0, 0, 0], "axis": [0, 0, 1],
                 "major_radius": big, "minor_radius": small}]
    curves = []
    # The equators (phi = 0 outer, phi = pi inner), counter-clockwise about +z: 0 from
    # theta = 0 to pi (y > 0), 1 from pi to 2 pi (y < 0).
    for name, r in (("outer", outer), ("inner", inner)):
        curves.append({"name": name + "0", "type": "arc", "centre": [0, 0, 0],
                       "normal": [0, 0, 1], "from": [r, 0, 0], "to": [-r, 0, 0]})
        curves.append({"name": name + "1", "type": "arc", "centre": [0, 0, 0],
                       "normal": [0, 0, 1], "from": [-r, 0, 0], "to": [r, 0, 0]})
    # The tube circles at theta = 0 (x > 0) and pi (x < 0), in the plane y = 0, counter-
    # clockwise in phi (about -t, t the direction of increasing theta: (0, -1, 0) at theta = 0,
    # (0, 1, 0) at pi): upper from the outer equator over the top (phi 0 -> pi) to the inner,
    # lower from the inner under the bottom (phi pi -> 2 pi) back to the outer.
    for k, side in ((0, 1), (1, -1)):
        centre = [num(side * big), 0, 0]
        normal = [0, -side, 0]
        o, i = [num(side * outer), 0, 0], [num(side * inner), 0, 0]
        curves.append({"name": "tube%d_upper" % k, "type": "arc", "centre": centre,
                       "normal": normal, "from": o, "to": i})
        curves.append({"name": "tube%d_lower" % k, "type": "arc", "centre": centre,
                       "normal": normal, "from": i, "to": o})
    # (theta, phi) = (u / R, v / r) with r_theta x r_phi the outward normal: counter-clockwise
    # about the inward normal is clockwise in (theta, phi).
    patches = [
        {"name": "upper0", "surface": "torus", "marker": 1,  # theta 0..pi, phi 0..pi
         "loops": [["tube0_upper", "inner0", "-tube1_upper", "-outer0"]]},
        {"name": "upper1", "surface": "torus", "marker": 2,  # theta pi..2 pi, phi 0..pi
         "loops": [["tube1_upper", "inner1", "-tube0_upper", "-outer1"]]},
        {"name": "lower0", "surface": "torus", "marker": 3,  # theta 0..pi, phi pi..2 pi
         "loops": [["tube0_lower", "outer0", "-tube1_lower", "-inner0"]]},
        {"name": "lower1", "surface": "torus", "marker": 4,  # theta pi..2 pi, phi pi..2 pi
         "loops": [["tube1_lower", "outer1", "-tube0_lower", "-inner1"]]},
    ]

    def towards_tube_centre(x):
        rho = math.hypot(x[0], x[1])
        return sub((big * x[0] / rho, big * x[1] / rho, 0), x)

    hints = {p["name"]: towards_tube_centre for p in patches}
    return geometry(0.1, surfaces, curves, patches), hints


def naca_half_thickness(s, t=0.12):
    """NACA 00xx half-thickness at x = s^2 (closed trailing edge)."""
    return 5 * t * (0.2969 * s - 0.1260 * s ** 2 - 0.3516 * s ** 4 + 0.2843 * s ** 6
                    - 0.1036 * s ** 8)


def naca_section(n=10, samples=400):
    """Control points (X, Y) of the cubic B-spline on clamped uniform knots that gives the upper
    side of the unit NACA 0012 section from the leading edge (0, 0) to the trailing edge (1, 0):
    X exact (x = s^2), Y the least-squares fit with Y_0 = Y_(n-1) = 0. Returns X, Y and the
    largest error in y."""
    k = clamped_uniform_knots(n)
    xs = [(k[i + 1] * k[i + 2] + k[i + 1] * k[i + 3] + k[i + 2] * k[i + 3]) / 3 for i in range(n)]
    basis = []  # rows: N_1..N_(n-2) at each sample
    target = []
    for m in range(samples + 1):
        s = m / samples
        row = []
        for i in range(1, n - 1):
            e = [(1.0 if j == i else 0.0,) for j in range(n)]
            row.append(de_boor(k, e, s)[0])
        basis.append(row)
        target.append(naca_half_thickness(s))
    q = n - 2
    ata = [[sum(basis[m][i] * basis[m][j] for m in range(len(basis))) for j in range(q)]
           for i in range(q)]
    atb = [sum(basis[m][i] * target[m] for m in range(len(basis))) for i in range(q)]
    ys = [0.0] + solve(ata, atb) + [0.0]
    err = 0.0
    for m in range(samples + 1):
        s = m / samples
        x, y = de_boor(k, [(xs[i], ys[i]) for i in range(n)], s)
        err = max(err, abs(x - s * s), abs(y - naca_half_thickness(s)))
    return xs, ys, err


WING = {"root_chord": 1.0, "tip_chord": 0.6, "sweep": 0.3, "span": 2.0, "n_u": 10}


def make_wing():
    lo, hi = (-1, -1.5, -1), (3, 1.5, 3)
    surfaces, curves, patches, hints = box(lo, hi)
    xs, ys, fit_error = naca_section(WING["n_u"])
    n_v = 4
    digits = 6
    upper, lower = [], []
    for i in range(WING["n_u"]):
        row_u, row_l = [], []
        for j in range(n_v):
            w = j / (n_v - 1)
            chord = WING["root_chord"] + (WING["tip_chord"] - WING["root_chord"]) * w
            x = WING["sweep"] * w + chord * xs[i]
            z = WING["span"] * w
            row_u.append(point((x, chord * ys[i], z), digits))
            row_l.append(point((x, -chord * ys[i], z), digits))
        if i in (0, WING["n_u"] - 1):
            row_l = row_u  # the shared edges: the same numbers
        upper.append(row_u)
        lower.append(row_l)
    surfaces += [
        {"name": "upper", "type": "bspline", "control_points": upper},
        {"name": "lower", "type": "bspline", "control_points": lower},
        {"name": "root", "type": "plane", "origin": [0, 0, 0], "normal": [0, 0, -1]},
        {"name": "tip", "type": "plane", "origin": point((0, 0, WING["span"])),
         "normal": [0, 0, 1]},
    ]
    curves += [
        {"name": "leading_edge", "type": "bspline", "control_points": upper[0]},
        {"name": "trailing_edge", "type": "bspline", "control_points": upper[-1]},
        {"name": "root_upper", "type": "bspline", "control_points": [row[0] for row in upper]},
        {"name": "root_lower", "type": "bspline", "control_points": [row[0] for row in lower]},
        {"name": "tip_upper", "type": "bspline", "control_points": [row[-1] for row in upper]},
        {"name": "tip_lower", "type": "bspline", "control_points": [row[-1] for row in lower]},
    ]
    patches += [
        {"name": "upper", "surface": "upper", "marker": 7,
         "loops": [["-root_upper", "leading_edge", "tip_upper", "-trailing_edge"]]},
        {"name": "lower", "surface": "lower", "marker": 8,
         "loops": [["root_lower", "trailing_edge", "-tip_lower", "-leading_edge"]]},
        {"name": "root", "surface": "root", "marker": 9, "loops": [["root_upper", "-root_lower"]]},
        {"name": "tip", "surface": "tip", "marker": 10, "loops": [["tip_lower", "-tip_upper"]]},
    ]
    # Away from the wing: from the chord plane y = 0 (a little inside the caps).
    inset = 0.1
    away = lambda x: sub(x, (x[0], 0, min(max(x[2], inset), WING["span"] - inset)))
    for name in ("upper", "lower", "root", "tip"):
        hints[name] = away
    le_root, te_root = (0, 0, 0), (WING["root_chord"], 0, 0)
    le_tip = (WING["sweep"], 0, WING["span"])
    te_tip = (WING["sweep"] + WING["tip_chord"], 0, WING["span"])
    source = {"delta1": 0.06, "D": 0.3, "xc": 0.1}
    spacing = {
        "constant": {"spacing": 0.4},
        "sources": [
            dict({"type": "triangle", "points": [point(q, digits) for q in tri]}, **source)
            for tri in ((le_root, te_root, te_tip), (le_root, te_tip, le_tip))
        ],
    }
    info = "section fit: largest error %.2e of the chord" % fit_error
    return geometry(spacing, surfaces, curves, patches), hints, info


# ---------------------------------------------------------------------------- checks

class CheckError(Exception):
    pass


def require(ok, what):
    if not ok:
        raise CheckError(what)


def surface_frame(s):
    """Two orthonormal vectors perpendicular to a cylinder's or sphere's axis, and the axis."""
    a = unit(tuple(s.get("axis", (0, 0, 1))))
    helper = (1, 0, 0) if abs(a[0]) < 0.9 else (0, 1, 0)
    e1 = unit(sub(helper, mul(dot(helper, a), a)))
    return e1, cross(a, e1), a


def distance_to_surface(s, x):
    t = s["type"]
    if t == "plane":
        return abs(dot(sub(x, tuple(s["origin"])), unit(tuple(s["normal"]))))
    if t == "cylinder":
        d = sub(x, tuple(s["centre"]))
        a = unit(tuple(s["axis"]))
        return abs(norm(sub(d, mul(dot(d, a), a))) - s["radius"])
    if t == "sphere":
        return abs(norm(sub(x, tuple(s["centre"]))) - s["radius"])
    if t == "cone":
        # The distance to the nappe apex + v g, v >= 0 (g at half_angle to the axis): in the
        # plane of the axis and x, |rho cos(a) - h sin(a)| where the foot is on the nappe.
        d = sub(x, tuple(s["apex"]))
        a = unit(tuple(s["axis"]))
        h = dot(d, a)
        rho = norm(sub(d, mul(h, a)))
        ca, sa = math.cos(math.radians(s["half_angle"])), math.sin(math.radians(s["half_angle"]))
        if h * ca + rho * sa < 0:
            return norm(d)
        return abs(rho * ca - h * sa)
    if t == "torus":
        d = sub(x, tuple(s["centre"]))
        a = unit(tuple(s["axis"]))
        h = dot(d, a)
        rho = norm(sub(d, mul(h, a)))
        return abs(math.hypot(rho - s["major_radius"], h) - s["minor_radius"])
    raise CheckError("no distance to a %s surface" % t)


def bspline_boundary(s, c):
    """The boundary of the B-spline surface s that the bspline curve c is, as the function
    t -> surface point at the curve's parameter t, or None."""
    cp = s["control_points"]
    ku, kv = surface_knots(s)
    ccp = c.get("control_points") if c["type"] == "bspline" else None
    if ccp is None:
        return None
    ck = c.get("knots") or clamped_uniform_knots(len(ccp))
    candidates = [
        ([row[0] for row in cp], ku, lambda t: bspline_surface(s, t, kv[0])),
        ([row[-1] for row in cp], ku, lambda t: bspline_surface(s, t, kv[-1])),
        (cp[0], kv, lambda t: bspline_surface(s, ku[0], t)),
        (cp[-1], kv, lambda t: bspline_surface(s, ku[-1], t)),
    ]
    for pts, knots, f in candidates:
        if [list(p) for p in pts] == [list(p) for p in ccp] and list(knots) == list(ck):
            return f
    return None


def unwrap(angles):
    out = [angles[0]]
    for a in angles[1:]:
        d = a - out[-1]
        while d > math.pi:
            d -= 2 * math.pi
        while d <= -math.pi:
            d += 2 * math.pi
        out.append(out[-1] + d)
    return out


def probe(s, poly):
    """A point of the patch bounded by the polygon poly on surface s (the centroid of the
    loop in the surface's chart, mapped back), and the surface's unit normal there (either
    sign)."""
    m = len(poly)
    centroid = mul(1 / m, [sum(p[k] for p in poly) for k in range(3)])
    t = s["type"]
    if t == "plane":
        n = unit(tuple(s["normal"]))
        return sub(centroid, mul(dot(sub(centroid, tuple(s["origin"])), n), n)), n
    if t == "cylinder":
        e1, e2, a = surface_frame(s)
        c, r = tuple(s["centre"]), s["radius"]
        ds = [sub(p, c) for p in poly]
        angles = unwrap([math.atan2(dot(d, e2), dot(d, e1)) for d in ds + ds[:1]])
        winding = angles.pop() - angles[0]
        require(abs(winding) < 1e-6, "the loop winds %.3f about the axis: the patch wraps"
                % winding)
        phi = sum(angles) / m
        h = sum(dot(d, a) for d in ds) / m
        radial = add(mul(math.cos(phi), e1), mul(math.sin(phi), e2))
        return add(c, add(mul(r, radial), mul(h, a))), radial
    if t == "cone":
        e1, e2, a = surface_frame(s)
        c = tuple(s["apex"])
        ca, sa = math.cos(math.radians(s["half_angle"])), math.sin(math.radians(s["half_angle"]))
        ds = [sub(p, c) for p in poly]
        angles = unwrap([math.atan2(dot(d, e2), dot(d, e1)) for d in ds + ds[:1]])
        winding = angles.pop() - angles[0]
        require(abs(winding) < 1e-6, "the loop winds %.3f about the axis: the patch wraps (or "
                "holds the apex)" % winding)
        # v: the distance from the apex along the generator (geometry3d.cpp's parameters()).
        vs = [dot(d, a) * ca + norm(sub(d, mul(dot(d, a), a))) * sa for d in ds]
        require(min(vs) > 1e-6, "the loop reaches the cone's apex (v = %.3g)" % min(vs))
        phi = sum(angles) / m
        v = sum(vs) / m
        radial = add(mul(math.cos(phi), e1), mul(math.sin(phi), e2))
        generator = add(mul(ca, a), mul(sa, radial))
        return add(c, mul(v, generator)), sub(mul(ca, radial), mul(sa, a))
    if t == "torus":
        e1, e2, a = surface_frame(s)
        c, big, small = tuple(s["centre"]), s["major_radius"], s["minor_radius"]
        ds = [sub(p, c) for p in poly]
        thetas = unwrap([math.atan2(dot(d, e2), dot(d, e1)) for d in ds + ds[:1]])
        phis = unwrap([math.atan2(dot(d, a), math.hypot(dot(d, e1), dot(d, e2)) - big)
                       for d in ds + ds[:1]])
        for what, angles in (("the axis", thetas), ("the tube", phis)):
            winding = angles.pop() - angles[0]
            require(abs(winding) < 1e-6, "the loop winds %.3f about %s: the patch wraps"
                    % (winding, what))
        theta, phi = sum(thetas) / m, sum(phis) / m
        radial = add(mul(math.cos(theta), e1), mul(math.sin(theta), e2))
        outward = add(mul(math.cos(phi), radial), mul(math.sin(phi), a))
        return add(c, add(mul(big, radial), mul(small, outward))), outward
    if t == "sphere":
        e1, e2, a = surface_frame(s)
        c, r = tuple(s["centre"]), s["radius"]
        xi = [0.0, 0.0]
        for p in poly:
            w = mul(1 / r, sub(p, c))
            require(1 + dot(w, a) > 1e-3, "the loop reaches the chart's singular pole")
            xi[0] += dot(w, e1) / (1 + dot(w, a)) / m
            xi[1] += dot(w, e2) / (1 + dot(w, a)) / m
        q = xi[0] ** 2 + xi[1] ** 2
        w = mul(1 / (1 + q), add(mul(2 * xi[0], e1), add(mul(2 * xi[1], e2), mul(1 - q, a))))
        return add(c, mul(r, w)), w
    if t == "bspline":
        best = None
        g = 40
        for i in range(g + 1):
            for j in range(g + 1):
                x = bspline_surface(s, i / g, j / g)
                d = norm(sub(x, centroid))
                if best is None or d < best[0]:
                    best = (d, x, i / g, j / g)
        _, x, u, v = best
        return x, bspline_surface_normal(s, u, v)
    raise CheckError("unknown surface type " + t)


def check_geometry(geo, hints):
    """Runs the checks; returns lines of findings, raises CheckError on a failure."""
    report = []
    surfaces = {s["name"]: s for s in geo["surfaces"]}
    curves = {c["name"]: c for c in geo["curves"]}
    require(len(surfaces) == len(geo["surfaces"]), "two surfaces of one name")
    require(len(curves) == len(geo["curves"]), "two curves of one name")
    require(len({p["name"] for p in geo["patches"]}) == len(geo["patches"]),
            "two patches of one name")
    require(len({p["marker"] for p in geo["patches"]}) == len(geo["patches"]),
            "two patches of one marker")

    # Well-formed definitions.
    for c in geo["curves"]:
        if c["type"] == "arc":
            centre, n = tuple(c["centre"]), unit(tuple(c["normal"]))
            f, t = sub(tuple(c["from"]), centre), sub(tuple(c["to"]), centre)
            require(abs(norm(f) - norm(t)) < TOL, "arc %s: from and to at different radii"
                    % c["name"])
            require(abs(dot(f, n)) < TOL and abs(dot(t, n)) < TOL,
                    "arc %s: from or to off the plane of the circle" % c["name"])
        if c["type"] == "bspline":
            k = c.get("knots") or clamped_uniform_knots(len(c["control_points"]))
            require(len(c["control_points"]) >= 4 and len(k) == len(c["control_points"]) + 4,
                    "bspline %s: n >= 4 and n + 4 knots" % c["name"])
    for s in geo["surfaces"]:
        if s["type"] == "bspline":
            cp = s["control_points"]
            ku, kv = surface_knots(s)
            require(len(cp) >= 4 and all(len(row) == len(cp[0]) for row in cp)
                    and len(cp[0]) >= 4, "bspline %s: n_u x n_v >= 4 x 4" % s["name"])
            require(len(ku) == len(cp) + 4 and len(kv) == len(cp[0]) + 4,
                    "bspline %s: n + 4 knots" % s["name"])

    # 1. Each curve run exactly twice, once each way.
    uses = {name: [] for name in curves}
    for p in geo["patches"]:
        require(p["surface"] in surfaces, "patch %s: no surface %s" % (p["name"], p["surface"]))
        for loop in p["loops"]:
            for ref in loop:
                name = ref.lstrip("-")
                require(name in curves, "patch %s: no curve %s" % (p["name"], name))
                uses[name].append((p["name"], not ref.startswith("-")))
    for name, u in uses.items():
        require(len(u) == 2 and u[0][1] != u[1][1] and u[0][0] != u[1][0],
                "curve %s: used %s, not once forwards and once backwards by two patches"
                % (name, u))
    report.append("1. %d curves, each run once each way by two patches" % len(curves))

    # 2. Loops close exactly; near ends are identical.
    ends = {name: curve_ends(c) for name, c in curves.items()}
    signed_ends = lambda ref: (ends[ref[1:]][::-1] if ref.startswith("-") else ends[ref])
    nloops = 0
    for p in geo["patches"]:
        for loop in p["loops"]:
            nloops += 1
            for a, b in zip(loop, loop[1:] + loop[:1]):
                require(signed_ends(a)[1] == signed_ends(b)[0],
                        "patch %s: %s ends at %s, %s starts at %s" % (
                            p["name"], a, signed_ends(a)[1], b, signed_ends(b)[0]))
    vertices = sorted({e for pair in ends.values() for e in pair})
    for i, a in enumerate(vertices):
        for b in vertices[i + 1:]:
            require(norm(sub(a, b)) > 1e-6, "curve ends %s and %s nearly coincide" % (a, b))
    report.append("2. %d loops close exactly; %d vertices" % (nloops, len(vertices)))

    # 3. Orientation.
    cosines = []
    for p in geo["patches"]:
        s = surfaces[p["surface"]]
        polys = []
        for loop in p["loops"]:
            poly = []
            for ref in loop:
                pts = sample_curve(curves[ref.lstrip("-")], 64)
                if ref.startswith("-"):
                    pts.reverse()
                poly += pts[:-1]
            polys.append(poly)
        x, n_surface = probe(s, polys[0])
        hint = hints[p["name"]](x)
        along = dot(unit(hint), n_surface)
        require(abs(along) > 0.5, "patch %s: the inward hint %s is not along the surface's "
                "normal %s" % (p["name"], hint, n_surface))
        inward = mul(1 if along > 0 else -1, n_surface)
        for k, poly in enumerate(polys):
            newell = (0.0, 0.0, 0.0)
            for a, b in zip(poly, poly[1:] + poly[:1]):
                newell = add(newell, cross(a, b))
            cos = dot(unit(newell), inward)
            if k == 0:
                require(cos > 0.2, "patch %s: the outer loop turns clockwise about the inward "
                        "normal %s (cosine %.3f)" % (p["name"], inward, cos))
                cosines.append(cos)
            else:
                require(cos < -0.2, "patch %s: hole loop %d turns counter-clockwise about "
                        "the inward normal %s (cosine %.3f)" % (p["name"], k, inward, cos))
        if s["type"] == "plane":
            require(dot(unit(tuple(s["normal"])), inward) > 1 - 1e-12,
                    "plane %s: the normal written is not the inward one" % s["name"])
    report.append("3. %d patches oriented by the inward normal (Newell cosines %.3f to %.3f)"
                  % (len(cosines), min(cosines), max(cosines)))

    # 4. Curves on the surfaces.
    worst = 0.0
    for p in geo["patches"]:
        s = surfaces[p["surface"]]
        for loop in p["loops"]:
            for ref in loop:
                c = curves[ref.lstrip("-")]
                if s["type"] == "bspline":
                    f = bspline_boundary(s, c)
                    require(f is not None, "curve %s is no boundary row or column of the "
                            "control net of %s" % (c["name"], s["name"]))
                    k = c.get("knots") or clamped_uniform_knots(len(c["control_points"]))
                    cp = [tuple(q) for q in c["control_points"]]
                    for i in range(65):
                        t = k[3] + (k[-4] - k[3]) * i / 64
                        worst = max(worst, norm(sub(f(t), de_boor(k, cp, t))))
                else:
                    for x in sample_curve(c, 64):
                        worst = max(worst, distance_to_surface(s, x))
                require(worst < TOL, "curve %s is %.3g off surface %s" % (c["name"], worst,
                                                                       s["name"]))
    report.append("4. every curve on its patches' surfaces (largest distance %.1e)" % worst)
    return report


# ---------------------------------------------------------------------------- main

CASES = [
    ("geo-cube", make_cube),
    ("geo-cylinder", make_cylinder),
    ("geo-sphere", make_sphere),
    ("geo-cube-cylinder-hole", make_cube_cylinder_hole),
    ("geo-wing", make_wing),
    ("geo-cone", make_cone),
    ("geo-torus", make_torus),
]


def main(argv):
    check_only = "--check" in argv[1:]
    failed = False
    for name, make in CASES:
        made = make()
        geo, hints = made[0], made[1]
        info = made[2] if len(made) > 2 else None
        path = os.path.join(HERE, name, "geometry.json")
        if not check_only:
            os.makedirs(os.path.dirname(path), exist_ok=True)
            with open(path, "w") as f:
                f.write(dumps(geo) + "\n")
        with open(path) as f:
            on_disk = json.load(f)
        print("%s: %d surfaces, %d curves, %d patches" % (
            os.path.relpath(path, os.path.dirname(HERE)), len(on_disk["surfaces"]),
            len(on_disk["curves"]), len(on_disk["patches"])))
        if info:
            print("   " + info)
        try:
            for line in check_geometry(on_disk, hints):
                print("   " + line)
        except CheckError as e:
            print("   FAILED: %s" % e)
            failed = True
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
