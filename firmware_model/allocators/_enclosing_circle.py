"""Smallest circle enclosing a few points in the plane, exactly (pairs and triples)."""

from __future__ import annotations

import itertools

__all__ = ["enclosing_circle"]

_REL_TOL = 1e-12


def enclosing_circle(points: list[tuple[float, float]]) -> tuple[float, float, float]:
    """Centre (x, y) and radius of the smallest circle holding every point.

    The smallest enclosing circle passes through two points (as a diameter) or three; for the
    handful of points here, trying every pair and triple is exact and cheaper than Welzl.
    """
    best_r2 = float("inf")
    best = (points[0][0], points[0][1])
    for (ax, ay), (bx, by) in itertools.combinations(points, 2):
        cx, cy = 0.5 * (ax + bx), 0.5 * (ay + by)
        r2 = (ax - cx) ** 2 + (ay - cy) ** 2
        if r2 < best_r2 and _holds(points, cx, cy, r2):
            best_r2, best = r2, (cx, cy)
    for (ax, ay), (bx, by), (qx, qy) in itertools.combinations(points, 3):
        d = 2.0 * (ax * (by - qy) + bx * (qy - ay) + qx * (ay - by))
        if d == 0.0:
            continue  # collinear: a pair circle covers it
        a2, b2, q2 = ax * ax + ay * ay, bx * bx + by * by, qx * qx + qy * qy
        cx = (a2 * (by - qy) + b2 * (qy - ay) + q2 * (ay - by)) / d
        cy = (a2 * (qx - bx) + b2 * (ax - qx) + q2 * (bx - ax)) / d
        r2 = (ax - cx) ** 2 + (ay - cy) ** 2
        if r2 < best_r2 and _holds(points, cx, cy, r2):
            best_r2, best = r2, (cx, cy)
    if best_r2 == float("inf"):  # all points coincide
        best_r2 = 0.0
    return best[0], best[1], best_r2**0.5


def _holds(points: list[tuple[float, float]], cx: float, cy: float, r2: float) -> bool:
    limit = r2 * (1.0 + _REL_TOL) + 1e-18
    return all((x - cx) ** 2 + (y - cy) ** 2 <= limit for x, y in points)
