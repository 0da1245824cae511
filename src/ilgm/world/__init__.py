"""The world: objects (sphere as dodecahedron, cube, dowel), the table, and contact queries."""

from ilgm.world.objects import Cube, Cylinder, Solid, Sphere, WorldObject, make_object
from ilgm.world.scene import CapsuleContact, Scene, capsule_contact, surface_along_ray
from ilgm.world.table import Table, table_penetrations

__all__ = [
    "CapsuleContact",
    "Cube",
    "Cylinder",
    "Scene",
    "Solid",
    "Sphere",
    "Table",
    "WorldObject",
    "capsule_contact",
    "make_object",
    "surface_along_ray",
    "table_penetrations",
]
