#!/usr/bin/python3
"""Generate the meshes of the finishing machine, the workpieces, the sensor and the media as ASCII STL.

Reads config/machine.yaml (SPEC section 1) and writes
  meshes/bowl_wall.stl  the cylindrical bowl wall, normals pointing to the axis;
  meshes/disc.stl       the disc (flat centre plus toroidal rim), normals pointing up/inwards.
Reads config/workpieces.yaml (SPEC sections 3, 7, 8) and config/materials.yaml (densities) and writes
the closed bodies, one `solid <region>` block per named surface region in one file:
  meshes/workpiece_a.stl     20 mm cube with two flush side adapters: measured_face, body;
  meshes/workpiece_b.stl     20 mm cube with two adapters standing above the face: measured_face,
                             channel, body;
  meshes/force_sensor.stl    solid cube with the 10 mm contact body: contact_body, body;
  meshes/media_*.stl         display meshes of the three media shapes: body.
The front side of every triangle (the side the media are on; outside for a closed body) is given
by the right-hand vertex order: (v1 - v0) x (v2 - v0). The same normal is written into the facet line.
Every point is computed once and reused by all triangles touching it, so closed bodies are
watertight with bit-identical shared vertices, also across region boundaries.

Run with /usr/bin/python3 (needs PyYAML, Debian python3-yaml). The output is deterministic,
so test/test_meshes_regenerate.sh can compare regenerated files byte for byte.
"""

import argparse
import math
import os
import sys

import yaml

REPO_ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


# ---------------------------------------------------------------- small vector helpers

def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def unit_normal(tri):
    """Right-hand normal of a triangle of three points."""
    n = cross(sub(tri[1], tri[0]), sub(tri[2], tri[0]))
    length = math.sqrt(n[0] ** 2 + n[1] ** 2 + n[2] ** 2)
    if length == 0.0:
        raise ValueError("degenerate triangle %r" % (tri,))
    return (n[0] / length, n[1] / length, n[2] / length)


# ---------------------------------------------------------------- building blocks

def ring(radius, z, segments):
    """Points evenly spaced around the z axis, the first one on +x.

    Each point is computed once and then reused by every triangle that touches it, so
    neighbouring triangles share bit-identical coordinates (watertight after joining)."""
    points = []
    for k in range(segments):
        phi = 2.0 * math.pi * k / segments
        # "+ 0.0" turns -0.0 into 0.0 so the same point never prints two ways.
        points.append((radius * math.cos(phi) + 0.0, radius * math.sin(phi) + 0.0, z + 0.0))
    return points


def segments_for(radius, edge):
    """Segments of a ring: proportional to its radius so that chords stay near `edge`."""
    return max(3, int(round(2.0 * math.pi * radius / edge)))


def fan(centre, outer):
    """Triangles from a centre point to a ring; counter-clockwise seen from +z."""
    n = len(outer)
    return [(centre, outer[k], outer[(k + 1) % n]) for k in range(n)]


def strip(inner, outer):
    """Triangles joining two rings with possibly different segment counts.

    Walks both rings by angle and always advances along the ring whose next point comes
    first, so each triangle spans at most one segment of each ring (no slivers). The
    comparison is done in integers to keep it exact and deterministic. Vertex order
    (inner, outer, next) is counter-clockwise seen from the front side, which faces +z
    for a flat strip and tilts with the surface on the rim."""
    na, nb = len(inner), len(outer)
    tris = []
    i = j = 0
    while i < na or j < nb:
        # next outer point at angle (j+1)/nb, next inner point at (i+1)/na
        if j < nb and (i == na or (j + 1) * na <= (i + 1) * nb):
            tris.append((inner[i % na], outer[j % nb], outer[(j + 1) % nb]))
            j += 1
        else:
            tris.append((inner[i % na], outer[j % nb], inner[(i + 1) % na]))
            i += 1
    return tris


# ---------------------------------------------------------------- the machine walls

def bowl_wall(cfg):
    """Cylinder of the bowl's inner radius, z = 0 .. wall_height, normals to the axis."""
    radius = 0.5 * float(cfg["inner_diameter"])
    height = float(cfg["wall_height"])
    segments, rows = int(cfg["segments"]), int(cfg["rows"])
    if radius <= 0.0 or height <= 0.0 or segments < 3 or rows < 1:
        raise ValueError("bowl: need inner_diameter, wall_height > 0, segments >= 3, rows >= 1")
    rings = [ring(radius, height * j / rows, segments) for j in range(rows + 1)]
    tris = []
    for j in range(rows):
        low, high = rings[j], rings[j + 1]
        for k in range(segments):
            k1 = (k + 1) % segments
            # Going up then along +phi gives up x tangent = inward (towards the axis).
            tris.append((low[k], high[k], high[k1]))
            tris.append((low[k], high[k1], low[k1]))
    return tris


def disc_profile(cfg):
    """(r, z) stations from the centre out to the edge, about target_edge apart.

    Flat centre out to r0 = radius - rim_width, then the rim: a circular arc tangent to
    the flat part at r0 (arc centre above r0) that reaches z0 + rim_rise at the edge.
    Arc radius from the chord condition w^2 + (R - h)^2 = R^2."""
    radius = 0.5 * float(cfg["diameter"])
    w, h = float(cfg["rim_width"]), float(cfg["rim_rise"])
    edge, z0 = float(cfg["target_edge"]), float(cfg["z"])
    if not (0.0 < w < radius and 0.0 < h <= w and edge > 0.0):
        # h > w would make the arc pass vertical and overhang: normals would point down.
        raise ValueError("disc: need 0 < rim_width < diameter/2, 0 < rim_rise <= rim_width, target_edge > 0")
    r0 = radius - w
    arc_radius = (w * w + h * h) / (2.0 * h)
    arc_angle = math.atan2(w, arc_radius - h)

    n_flat = max(1, int(round(r0 / edge)))
    stations = [(r0 * i / n_flat, z0) for i in range(n_flat + 1)]
    n_rim = max(1, int(round(arc_radius * arc_angle / edge)))
    for k in range(1, n_rim):
        theta = arc_angle * k / n_rim
        stations.append((r0 + arc_radius * math.sin(theta), z0 + arc_radius * (1.0 - math.cos(theta))))
    stations.append((radius, z0 + h))  # exact edge, not subject to sin/cos round-off
    return stations


def disc(cfg):
    """Concentric-ring triangulation of the disc surface; the centre is a fan."""
    edge = float(cfg["target_edge"])
    stations = disc_profile(cfg)
    centre = (0.0, 0.0, stations[0][1] + 0.0)
    rings = [ring(r, z, segments_for(r, edge)) for r, z in stations[1:]]
    tris = fan(centre, rings[0])
    for inner, outer in zip(rings, rings[1:]):
        tris += strip(inner, outer)
    return tris


# ---------------------------------------------------------------- closed bodies: helpers
#
# A closed body is a list of (region_name, triangles) in a fixed order; each region becomes one
# `solid` block of the body's STL file. All bodies use their own frame (see config/workpieces.yaml).

def quad(p0, p1, p2, p3):
    """Two triangles of a planar quad whose corners run counter-clockwise seen from its front."""
    return [(p0, p1, p2), (p0, p2, p3)]


def fan_down(centre, outer):
    """Like fan() but clockwise seen from +z: a cap whose front faces -z."""
    n = len(outer)
    return [(centre, outer[(k + 1) % n], outer[k]) for k in range(n)]


def band(lower, upper):
    """Side wall between two rings of equal length, the upper one above the lower one.

    Rings run counter-clockwise seen from +z, so (lower k, lower k+1, upper k+1) faces away
    from the axis: outwards for a convex body."""
    n = len(lower)
    tris = []
    for k in range(n):
        k1 = (k + 1) % n
        tris += quad(lower[k], lower[k1], upper[k1], upper[k])
    return tris


def positive(cfg, key, what):
    value = float(cfg[key])
    if not value > 0.0:
        raise ValueError("%s: %s must be > 0, got %r" % (what, key, cfg[key]))
    return value


def end_cut_slope(cfg, what):
    """tan of the end-cut angle (degrees, 0 <= angle < 90) of an angle-cut media shape."""
    angle = float(cfg["end_cut"])
    if not 0.0 <= angle < 90.0:
        raise ValueError("%s: end_cut must be >= 0 and < 90 degrees, got %r" % (what, cfg["end_cut"]))
    return math.tan(math.radians(angle))


def box_union(xs, ys, zs, filled, region_of):
    """Closed surface of a union of cells of a rectilinear grid.

    xs, ys, zs are the sorted grid lines; filled(cx, cy, cz) says whether the cell with that
    centre is solid. Only faces between a solid cell and an empty one (or the outside) are kept,
    each as one grid rectangle with the outward normal. Because every corner is a grid point
    built from the same xs/ys/zs entries, neighbouring faces share bit-identical vertices and the
    surface has no T-junctions: it is closed and watertight by construction. region_of(axis,
    sign, centre) names the region of a face (axis 0/1/2 = x/y/z, sign +1/-1 = outward direction,
    centre = face centre). Returns {region: [triangles]} in the order faces were visited."""
    lines = (xs, ys, zs)
    cells = [len(xs) - 1, len(ys) - 1, len(zs) - 1]

    def centre_of(idx):
        return tuple(0.5 * (lines[a][idx[a]] + lines[a][idx[a] + 1]) for a in range(3))

    def solid(idx):
        if any(not 0 <= idx[a] < cells[a] for a in range(3)):
            return False
        return filled(*centre_of(idx))

    regions = {}
    for i in range(cells[0]):
        for j in range(cells[1]):
            for k in range(cells[2]):
                idx = (i, j, k)
                if not solid(idx):
                    continue
                for axis in range(3):
                    for sign in (-1, 1):
                        nb = list(idx)
                        nb[axis] += sign
                        if solid(nb):
                            continue
                        # u, v: the other two axes in cyclic order, so e_u x e_v = e_axis and
                        # corners counter-clockwise in (u, v) face +axis.
                        u, v = (axis + 1) % 3, (axis + 2) % 3
                        plane = lines[axis][idx[axis] + (1 if sign > 0 else 0)]
                        corners = []
                        for du, dv in ((0, 0), (1, 0), (1, 1), (0, 1)):
                            p = [0.0, 0.0, 0.0]
                            p[axis] = plane
                            p[u] = lines[u][idx[u] + du]
                            p[v] = lines[v][idx[v] + dv]
                            corners.append(tuple(c + 0.0 for c in p))
                        if sign < 0:
                            corners.reverse()
                        face_centre = list(centre_of(idx))
                        face_centre[axis] = plane
                        name = region_of(axis, sign, tuple(face_centre))
                        regions.setdefault(name, []).extend(quad(*corners))
    return regions


# ---------------------------------------------------------------- workpieces (SPEC 8)

def workpiece(common, variant, density, what):
    """20 mm cube clamped between two stainless steel adapter blocks on its -x and +x faces.

    Frame: origin at the centre of the cube, measured face at z = +edge/2 with normal +z, the
    adapters on the -x and +x side faces, so x_w = x + edge/2 runs 0..edge across the measured
    face (and across the channel of variant B). Each adapter block covers the full side face
    (y = -edge/2 .. +edge/2), starts at the cube's bottom face and ends `adapter_top` above the
    measured face (0: flush, as variant A; 0.010: standing 10 mm above it, as variant B; negative:
    below it, the cube's side faces then show above the adapters).
    Both variants weigh the same 105 g at one density (SPEC 2, 8), so the adapter thickness along x
    is the one that makes volume * density = mass: t = (mass/density - edge^3) / (2 edge (edge + top)).
    Regions: measured_face (the cube's top face), channel (the adapters' inner walls above the
    measured face: the sides of the channel the measured face is the floor of), body (the rest)."""
    edge = positive(common, "cube_edge", what)
    mass = positive(common, "mass", what)
    top = float(variant["adapter_top"])
    h = 0.5 * edge
    if not top > -edge:
        raise ValueError("%s: adapter_top must be > -cube_edge (adapters need a height), got %r" % (what, top))
    adapter_volume = mass / density - edge ** 3
    if not adapter_volume > 0.0:
        raise ValueError("%s: mass %g kg at density %g kg/m^3 leaves no volume for the adapters "
                         "(the cube alone is %g kg)" % (what, mass, density, density * edge ** 3))
    t = adapter_volume / (2.0 * edge * (edge + top))

    xs = [-h - t, -h, h, h + t]
    ys = [-h, h]
    zs = sorted({-h, h, h + top})  # the adapter top is one more grid line unless it is flush

    def filled(x, y, z):
        in_cube = abs(x) < h and z < h
        in_adapter = abs(x) > h and z < h + top
        return in_cube or in_adapter

    def region_of(axis, sign, c):
        if axis == 2 and sign > 0 and abs(c[2] - h) < 1e-9 * edge and abs(c[0]) < h:
            return "measured_face"
        if axis == 0 and abs(abs(c[0]) - h) < 1e-9 * edge and c[2] > h:
            return "channel"  # an adapter's inner wall above the measured face
        return "body"

    regions = box_union(xs, ys, zs, filled, region_of)
    order = ["measured_face", "channel", "body"]
    return [(name, regions[name]) for name in order if name in regions], t


# ---------------------------------------------------------------- force sensor (SPEC 7)

def square_with_hole(corners, circle):
    """Triangulate a square face with a circular hole, counter-clockwise seen from its front.

    corners: the square's corners at angles 45, 135, 225, 315 deg; circle: N points (N a
    multiple of 4, so one lies in the middle of each side; first on +x, counter-clockwise).
    Each corner fans to the quarter of the circle facing it (from the middle of one side to the
    middle of the next), and one triangle per side closes the gap between its two corners and the
    circle point in the middle of that side. The square keeps only its four corners, so the cube's
    side faces need no extra vertices."""
    n = len(circle)
    quarter = n // 4
    tris = []
    for q in range(4):
        first = quarter * q  # circle point in the middle of the side between corners q-1 and q
        tris.append((circle[first], corners[q - 1], corners[q]))
        for k in range(first, first + quarter):
            tris.append((circle[k], corners[q], circle[(k + 1) % n]))
    return tris


def force_sensor(cfg, density, what):
    """Solid cube of the sensor's mass and density with the contact body on its +z face.

    Frame: origin at the centre of the cube, contact face at z = +edge/2 with normal +z, contact
    body centred on it. Edge = cube root of (mass / density) (SPEC 7: 562 g at 3.61 g/cm^3, about
    53.8 mm). The contact body is a cylinder of contact_diameter standing contact_height proud of
    the face (0: a flat disc region of the face). Regions: contact_body (its top and, when proud,
    its side wall), body (the cube)."""
    mass = positive(cfg, "mass", what)
    radius = 0.5 * positive(cfg, "contact_diameter", what)
    height = float(cfg["contact_height"])
    n = int(cfg["contact_segments"])
    edge = (mass / density) ** (1.0 / 3.0)
    h = 0.5 * edge
    if height < 0.0:
        raise ValueError("%s: contact_height must be >= 0, got %r" % (what, cfg["contact_height"]))
    if n < 8 or n % 4:
        raise ValueError("%s: contact_segments must be a multiple of 4 (>= 8), got %r" % (what, n))
    if not radius < h:
        raise ValueError("%s: contact_diameter must be smaller than the cube edge %g m" % (what, edge))

    # c[(sx, sy, sz)]: the eight cube corners, each built once.
    c = {(sx, sy, sz): (sx * h, sy * h, sz * h) for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)}
    body = []
    body += quad(c[-1, -1, -1], c[-1, 1, -1], c[1, 1, -1], c[1, -1, -1])   # -z
    body += quad(c[1, -1, -1], c[1, 1, -1], c[1, 1, 1], c[1, -1, 1])       # +x
    body += quad(c[-1, -1, -1], c[-1, -1, 1], c[-1, 1, 1], c[-1, 1, -1])   # -x
    body += quad(c[-1, 1, -1], c[-1, 1, 1], c[1, 1, 1], c[1, 1, -1])       # +y
    body += quad(c[-1, -1, -1], c[1, -1, -1], c[1, -1, 1], c[-1, -1, 1])   # -y
    top_corners = [c[1, 1, 1], c[-1, 1, 1], c[-1, -1, 1], c[1, -1, 1]]     # at 45, 135, 225, 315 deg
    base = ring(radius, h, n)
    body += square_with_hole(top_corners, base)

    if height > 0.0:
        top = ring(radius, h + height, n)
        contact = fan((0.0, 0.0, h + height), top) + band(base, top)
    else:
        contact = fan((0.0, 0.0, h), base)
    return [("contact_body", contact), ("body", body)], edge


# ---------------------------------------------------------------- media display meshes (SPEC 3)
#
# Frame of every media shape: origin at the centroid, axis along z. Angle-cut shapes: both ends
# are cut by parallel planes z = -length/2 + x tan(end_cut) and z = +length/2 + x tan(end_cut),
# tilted about the y axis, so the side view (along y) is a parallelogram and every line parallel
# to the axis inside the body has the length `length` (also the axis between the cut centres).
# Volume = cross-section area * length (Cavalieri), centroid at the origin.

def media_sphere(cfg, what):
    """UV sphere: `bands` latitude bands, `segments` points per ring, vertices on the sphere."""
    r = 0.5 * positive(cfg, "diameter", what)
    segments, bands = int(cfg["segments"]), int(cfg["bands"])
    if segments < 3 or bands < 2:
        raise ValueError("%s: need segments >= 3 and bands >= 2" % what)
    north, south = (0.0, 0.0, r), (0.0, 0.0, -r)
    rings = []
    for k in range(1, bands):
        polar = math.pi * k / bands
        rings.append(ring(r * math.sin(polar), r * math.cos(polar), segments))  # north to south
    tris = fan(north, rings[0])
    for upper, lower in zip(rings, rings[1:]):
        tris += band(lower, upper)
    tris += fan_down(south, rings[-1])
    return [("body", tris)]


def angle_cut_prism(section, length, slope):
    """Closed prism over a convex counter-clockwise cross-section with the angle cuts above."""
    lower = [(x, y, -0.5 * length + x * slope + 0.0) for x, y in section]
    upper = [(x, y, 0.5 * length + x * slope + 0.0) for x, y in section]
    if len(section) == 3:  # a triangle is its own cap
        return [tuple(upper)] + [tuple(reversed(lower))] + band(lower, upper)
    # The cut planes pass through (0, 0, +-length/2): fan each cap from there.
    return fan((0.0, 0.0, 0.5 * length), upper) + fan_down((0.0, 0.0, -0.5 * length), lower) + band(lower, upper)


def media_cylinder(cfg, what):
    """Angle-cut cylinder (RS 07/15 ZS): `segments` points on the circle of `diameter`."""
    r = 0.5 * positive(cfg, "diameter", what)
    length = positive(cfg, "length", what)
    slope = end_cut_slope(cfg, what)
    segments = int(cfg["segments"])
    if segments < 3:
        raise ValueError("%s: need segments >= 3" % what)
    section = [(x, y) for x, y, _ in ring(r, 0.0, segments)]
    return [("body", angle_cut_prism(section, length, slope))]


def media_triangle_prism(cfg, what):
    """Angle-cut equilateral triangular prism (RS 10/15 S) of triangle `edge`.

    The triangle's centroid is on the axis, one corner on +x and the opposite side parallel to y
    at x = -edge/(2 sqrt 3): the cut planes rise from that side towards the corner."""
    edge = positive(cfg, "edge", what)
    length = positive(cfg, "length", what)
    slope = end_cut_slope(cfg, what)
    inradius = edge / (2.0 * math.sqrt(3.0))
    section = [(2.0 * inradius, 0.0), (-inradius, 0.5 * edge), (-inradius, -0.5 * edge)]
    return [("body", angle_cut_prism(section, length, slope))]


MEDIA_SHAPES = {
    "sphere": media_sphere,
    "angle_cut_cylinder": media_cylinder,
    "angle_cut_prism": media_triangle_prism,
}


# ---------------------------------------------------------------- output

def stl_text(name, tris):
    """ASCII STL; '%.9e' keeps enough digits that shared points stay identical."""
    fmt = "%.9e %.9e %.9e"
    lines = ["solid %s" % name]
    for tri in tris:
        normal = tuple(c + 0.0 for c in unit_normal(tri))
        lines.append("  facet normal " + fmt % normal)
        lines.append("    outer loop")
        for v in tri:
            lines.append("      vertex " + fmt % v)
        lines.append("    endloop")
        lines.append("  endfacet")
    lines.append("endsolid %s" % name)
    return "\n".join(lines) + "\n"


def write_stl(path, name, tris):
    with open(path, "w", encoding="ascii", newline="\n") as f:
        f.write(stl_text(name, tris))
    print("wrote %s (%d triangles)" % (path, len(tris)))


def signed_volume(regions):
    """Volume enclosed by a closed, outward-oriented surface (divergence theorem)."""
    total = 0.0
    for _, tris in regions:
        for a, b, c in tris:
            n = cross(b, c)
            total += (a[0] * n[0] + a[1] * n[1] + a[2] * n[2]) / 6.0
    return total


def write_body(path, regions, note=""):
    """One file, one `solid <region>` block per region (assimp reads each block as its own mesh)."""
    with open(path, "w", encoding="ascii", newline="\n") as f:
        for name, tris in regions:
            f.write(stl_text(name, tris))
    counts = ", ".join("%s %d" % (name, len(tris)) for name, tris in regions)
    print("wrote %s (%s triangles; volume %.6e m^3%s)" % (path, counts, signed_volume(regions), note))


def load_yaml(path):
    with open(path, encoding="utf-8") as f:
        return yaml.safe_load(f)


def density_of(materials, name, what):
    try:
        return float(materials["materials"][name]["density"])
    except (KeyError, TypeError):
        raise ValueError("%s: material %r has no density in the materials file" % (what, name))


def write_bodies(cfg, materials, out_dir):
    """Workpieces, force sensor and media display meshes from config/workpieces.yaml."""
    common = cfg["workpiece"]
    density = density_of(materials, common["material"], "workpiece")
    for key in ("variant_a", "variant_b"):
        variant = common[key]
        regions, t = workpiece(common, variant, density, "workpiece." + key)
        write_body(os.path.join(out_dir, variant["mesh_file"]), regions,
                   "; adapter thickness %.4f mm, mass %.3f g" % (t * 1e3, signed_volume(regions) * density * 1e3))

    sensor = cfg["force_sensor"]
    density = density_of(materials, sensor["material"], "force_sensor")
    regions, edge = force_sensor(sensor, density, "force_sensor")
    write_body(os.path.join(out_dir, sensor["mesh_file"]), regions,
               "; edge %.4f mm, mass %.3f g" % (edge * 1e3, signed_volume(regions) * density * 1e3))

    for name, media in cfg["display_media"].items():
        shape = media["shape"]
        if shape not in MEDIA_SHAPES:
            raise ValueError("display_media.%s: unknown shape %r (known: %s)"
                             % (name, shape, ", ".join(sorted(MEDIA_SHAPES))))
        regions = MEDIA_SHAPES[shape](media, "display_media." + name)
        write_body(os.path.join(out_dir, media["mesh_file"]), regions)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("config", nargs="?", default=os.path.join(REPO_ROOT, "config", "machine.yaml"),
                        help="machine geometry YAML (default: <repo>/config/machine.yaml)")
    parser.add_argument("--workpieces", default=os.path.join(REPO_ROOT, "config", "workpieces.yaml"),
                        help="workpiece, sensor and media display geometry (default: <repo>/config/workpieces.yaml)")
    parser.add_argument("--materials", default=os.path.join(REPO_ROOT, "config", "materials.yaml"),
                        help="densities of the materials named there (default: <repo>/config/materials.yaml)")
    parser.add_argument("-o", "--output-dir", default=os.path.join(REPO_ROOT, "meshes"),
                        help="directory for the STL files (default: <repo>/meshes)")
    args = parser.parse_args(argv)

    try:
        cfg = load_yaml(args.config)
        os.makedirs(args.output_dir, exist_ok=True)
        for key, build in (("bowl", bowl_wall), ("disc", disc)):
            part = cfg[key]
            file_name = part["mesh_file"]
            write_stl(os.path.join(args.output_dir, file_name), os.path.splitext(file_name)[0], build(part))
        write_bodies(load_yaml(args.workpieces), load_yaml(args.materials), args.output_dir)
    except (ValueError, KeyError) as e:
        # Bad parameters are refused with the message only, no traceback.
        print("make_meshes.py: error: %s" % (e if isinstance(e, ValueError) else "missing key %s" % e),
              file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
