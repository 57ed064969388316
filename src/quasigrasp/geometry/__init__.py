"""Geometry of objects and contacts: convex polygons (with the C-functions of Fig. 1),
convex polyhedra and triangle meshes, each giving contact points and inward normals.

Every contact normal points INTO the object (the direction of the contact force on it),
the convention of :class:`quasigrasp.Grasp`. ``trimesh`` is imported only by the mesh
functions, so this package imports without it.
"""

from .contact import DEFAULT_CONTACT_TOLERANCE, Contact
from .mesh import box_mesh, load_mesh, mesh_contact
from .polygon import (
    ConvexPolygon,
    Edge,
    EdgeVertexCFunctions,
    as_pose,
    c_function_edge_vertex,
    contact_with_disk,
    contact_with_point,
    edge_vertex_c_functions,
    polygon_polygon_contacts,
    random_convex_polygon,
    rotation_2d,
    transform_points,
)
from .polyhedron import ConvexPolyhedron, as_pose_matrix, nearest_surface_contact, pose_matrix

__all__ = [
    "DEFAULT_CONTACT_TOLERANCE",
    "Contact",
    "ConvexPolygon",
    "ConvexPolyhedron",
    "Edge",
    "EdgeVertexCFunctions",
    "as_pose",
    "as_pose_matrix",
    "box_mesh",
    "c_function_edge_vertex",
    "contact_with_disk",
    "contact_with_point",
    "edge_vertex_c_functions",
    "load_mesh",
    "mesh_contact",
    "nearest_surface_contact",
    "polygon_polygon_contacts",
    "pose_matrix",
    "random_convex_polygon",
    "rotation_2d",
    "transform_points",
]
