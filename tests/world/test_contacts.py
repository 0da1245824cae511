import numpy as np
import pytest

from ilgm.world import Cube, Cylinder, Scene, Sphere, Table, capsule_contact, surface_along_ray
from ilgm.world.objects import _dodecahedron_face_normals, tilt_rotation


def _probe(solid, point_out, radius=5.0):
    """A short capsule held just outside the surface, pointing along the surface."""
    return capsule_contact(point_out, point_out + 1e-3, radius, solid)


def test_dodecahedron_face_normals_point_into_the_object():
    for center in ([0, 0, 0], [100, -300, 450]):
        s = Sphere(132, tuple(center))
        solid = s.solid()
        for n in _dodecahedron_face_normals():
            p = np.array(center) + n * (s.inradius + 3.0)  # 3 units off the face centre
            c = capsule_contact(p, p, 1.0, solid)
            np.testing.assert_allclose(c.normal, -n, atol=1e-9)
            assert abs(c.gap - 2.0) < 1e-6
            np.testing.assert_allclose(c.point, np.array(center) + n * s.inradius, atol=1e-6)


@pytest.mark.parametrize("rot", [0.0, 30.0])
def test_cube_face_normals(rot):
    cube = Cube(66, (10, -200, 300), rotation_deg=rot)
    solid = cube.solid()
    for k in range(3):
        for sgn in (-1, 1):
            n = solid.rotation[:, k] * sgn
            p = np.array(cube.center) + n * (33 + 4)
            c = capsule_contact(p, p, 1.0, solid)
            np.testing.assert_allclose(c.normal, -n, atol=1e-9)
            assert abs(c.gap - 3.0) < 1e-6


@pytest.mark.parametrize("tilt", [0.0, 45.0, 90.0])
def test_cylinder_side_and_cap_normals(tilt):
    cyl = Cylinder(100, 700, (50, -300, 500), tilt)
    solid = cyl.solid()
    axis = tilt_rotation(tilt)[:, 0]
    c0 = np.array(cyl.center)
    # Side: radial directions perpendicular to the axis.
    for ang in np.linspace(0, 2 * np.pi, 7)[:-1]:
        radial = tilt_rotation(tilt) @ np.array([0, np.cos(ang), np.sin(ang)])
        p = c0 + 0.3 * 350 * axis + radial * 110
        c = capsule_contact(p, p, 2.0, solid)
        np.testing.assert_allclose(c.normal, -radial, atol=1e-9)
        assert abs(c.gap - 8.0) < 1e-6
    # Caps: along the axis.
    for sgn in (-1, 1):
        p = c0 + sgn * axis * 360 + 20 * (tilt_rotation(tilt) @ [0, 1, 0])
        c = capsule_contact(p, p, 2.0, solid)
        np.testing.assert_allclose(c.normal, -sgn * axis, atol=1e-9)
        assert abs(c.gap - 8.0) < 1e-6


def test_capsule_gap_finds_the_closest_point_along_the_segment():
    s = Sphere(132, (0, 0, 0)).solid()
    top = _dodecahedron_face_normals()[0]
    side = np.cross(top, [1, 0, 0])
    side /= np.linalg.norm(side)
    p = top * 120 + side * 40
    a, b = p - side * 300, p + side * 300  # a long capsule tangent-ish to the top face
    c = capsule_contact(a, b, 10.0, s)
    assert c.gap == pytest.approx(120 - Sphere(132).inradius - 10.0, abs=1e-3)
    # Penetration is negative.
    c = capsule_contact(np.zeros(3), top * 10, 5.0, s)
    assert c.gap < -90


def test_table_is_a_slab_obstacle():
    t = Table(top=-400.0, thickness=40.0)
    solid = t.solid()
    above = capsule_contact([0, -380, 300], [50, -380, 300], 10.0, solid)
    assert above.gap == pytest.approx(10.0, abs=1e-6)
    np.testing.assert_allclose(above.normal, [0, -1, 0], atol=1e-12)
    inside = capsule_contact([0, -420, 300], [50, -420, 300], 10.0, solid)
    assert inside.gap < 0
    below = capsule_contact([0, -470, 300], [0, -470, 400], 10.0, solid)
    assert below.gap == pytest.approx(20.0, abs=1e-6)
    np.testing.assert_allclose(below.normal, [0, 1, 0], atol=1e-12)


def test_ray_to_surface():
    s = Sphere(132, (0, 0, 0))
    hit = surface_along_ray([0, -500, 0], [0, 1, 0], s.solid())
    assert hit is not None
    t, p, n = hit
    assert p[1] < 0 and np.dot(n, [0, 1, 0]) > 0.7
    assert surface_along_ray([0, -500, 0], [0, -1, 0], s.solid()) is None


def test_bad_sizes_raise():
    for make in (
        lambda: Sphere(-1),
        lambda: Cube(0),
        lambda: Cylinder(radius=-5),
        lambda: Cylinder(length=np.nan),
        lambda: Table(top=0, thickness=-1),
    ):
        with pytest.raises(ValueError):
            make()
    with pytest.raises(ValueError, match="centre"):
        Sphere(100, (0, np.inf, 0))
    with pytest.raises(TypeError):
        Scene("not an object")


def test_dodecahedron_distance_is_exact_at_edges_and_vertices():
    s = Sphere(132, (5.0, -7.0, 11.0))
    solid = s.solid()
    c = np.array(s.center)
    for v in solid.vertices[:5]:
        u = v / np.linalg.norm(v)
        d, n = solid.signed_distance(c + v + 10.0 * u)  # 10 units straight out of a vertex
        assert d == pytest.approx(10.0, abs=1e-9)
        np.testing.assert_allclose(n, u, atol=1e-9)
    assert np.linalg.norm(solid.vertices[0]) == pytest.approx(132.0, rel=1e-9)  # circumradius
    f = solid.faces[0]
    mid = 0.5 * (solid.vertices[f[0]] + solid.vertices[f[1]])  # an edge's midpoint
    u = mid / np.linalg.norm(mid)
    d, _ = solid.signed_distance(c + mid + 7.0 * u)
    assert d == pytest.approx(7.0, abs=1e-9)


def _hexagonal_prism_distance(p, circumradius, half_length):
    """The exact signed distance of a local point to a hexagonal prism along x (first vertex
    toward +z): the hexagon's 2-D distance in (y, z), extruded along x."""
    ang = 2 * np.pi * np.arange(6) / 6
    poly = circumradius * np.stack([np.sin(ang), np.cos(ang)], 1)
    q = np.array([p[1], p[2]])
    inside = max(
        np.dot(q, (n := (a + b) / np.linalg.norm(a + b))) - np.dot(a, n)
        for a, b in zip(poly, np.roll(poly, -1, axis=0), strict=True)
    )
    edge = min(
        np.linalg.norm(
            q - (a + np.clip(np.dot(q - a, b - a) / np.dot(b - a, b - a), 0, 1) * (b - a))
        )
        for a, b in zip(poly, np.roll(poly, -1, axis=0), strict=True)
    )
    d2 = inside if inside <= 0 else edge
    w = np.array([d2, abs(p[0]) - half_length])
    return min(max(w[0], w[1]), 0.0) + np.linalg.norm(np.maximum(w, 0.0))


@pytest.mark.parametrize("tilt", [0.0, 45.0, 90.0])
def test_hexagonal_bar_distance_is_the_extruded_hexagons(tilt):
    bar = Cylinder(100.0, 698.0, (10.0, -20.0, 30.0), tilt, sides=6)
    solid = bar.solid()
    rot, c = tilt_rotation(tilt), np.array(bar.center)
    rng = np.random.default_rng(3)
    pts = rng.uniform(-1, 1, (400, 3)) * (420.0, 160.0, 160.0)  # local: inside, out, by edges
    for p in pts:
        d, n = solid.signed_distance(c + rot @ p)
        assert d == pytest.approx(_hexagonal_prism_distance(p, 100.0, 349.0), abs=1e-9)
        assert np.linalg.norm(n) == pytest.approx(1.0)
    # flat faces up and down at tilt 0, a vertex toward the viewer (+z), as the simulator's bar
    assert solid.signed_distance(c + rot @ (0, 0, 150.0))[0] == pytest.approx(50.0)
    assert solid.signed_distance(c + rot @ (0, 150.0, 0))[0] == pytest.approx(150 - 50 * 3**0.5)
    assert bar.grasp_radius == pytest.approx(50 * 3**0.5)
    with pytest.raises(ValueError, match="sides"):
        Cylinder(sides=2)
