#!/usr/bin/python3
"""Generate the wall meshes of the finishing machine (SPEC section 1) as ASCII STL.

Reads config/machine.yaml and writes
  meshes/bowl_wall.stl  the cylindrical bowl wall, normals pointing to the axis;
  meshes/disc.stl       the disc (flat centre plus toroidal rim), normals pointing up/inwards.
The front side of every triangle (the side the media are on) is given by the right-hand
vertex order: (v1 - v0) x (v2 - v0). The same normal is written into the facet line.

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


# ---------------------------------------------------------------- the two meshes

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


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("config", nargs="?", default=os.path.join(REPO_ROOT, "config", "machine.yaml"),
                        help="machine geometry YAML (default: <repo>/config/machine.yaml)")
    parser.add_argument("-o", "--output-dir", default=os.path.join(REPO_ROOT, "meshes"),
                        help="directory for the STL files (default: <repo>/meshes)")
    args = parser.parse_args(argv)

    with open(args.config, encoding="utf-8") as f:
        cfg = yaml.safe_load(f)
    os.makedirs(args.output_dir, exist_ok=True)
    for key, build in (("bowl", bowl_wall), ("disc", disc)):
        part = cfg[key]
        file_name = part["mesh_file"]
        write_stl(os.path.join(args.output_dir, file_name), os.path.splitext(file_name)[0], build(part))
    return 0


if __name__ == "__main__":
    sys.exit(main())
