"""A polygon vertex that has crossed a finger link by more than the tolerance is a penetration."""

from __future__ import annotations

import numpy as np

from quasigrasp.geometry.polygon import ConvexPolygon
from quasigrasp.hand.contacts import _link_vertex_contacts


def test_vertex_crossing_a_link_is_reported_as_penetrating() -> None:
    tol = 1e-6
    square = ConvexPolygon([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    # a diamond (the square turned by 45 degrees) under a horizontal link through its top corner;
    # the link is off-centre so that no sample of a sampled chord test falls on the corner
    diamond = square.transformed(np.array([0.0, 0.0, np.pi / 4]))
    top = diamond.vertices[np.argmax(diamond.vertices[:, 1])]
    for depth, expect_contact, expect_penetrating in ((-5 * tol, False, False), (0.5 * tol, True, False),
                                                     (3 * tol, True, True), (1e-3, True, True)):
        y = top[1] - depth  # the link line sits `depth` below the top vertex
        seg = np.array([[top[0] - 1.0, y], [top[0] + 1.3, y]])
        found = _link_vertex_contacts(diamond, seg, 0.0, tol)
        assert bool(found) == expect_contact, depth
        if found:
            _, contact = found[0]
            assert np.allclose(contact.point, top)
            assert contact.penetrating == expect_penetrating, depth
            assert np.allclose(contact.normal, [0.0, -1.0])  # pushes the object down, into it
