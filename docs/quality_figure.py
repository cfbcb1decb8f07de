"""Draws docs/quality.png: a domain refined to a smallest angle of 33 degrees by pydelaunay and
by Triangle (``-pq33``), each triangle coloured by its smallest angle.

    python docs/quality_figure.py [docs/quality.png]
"""

from __future__ import annotations

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import triangle

import pydelaunay as pdl

MIN_ANGLE = 33.0


def domain() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A wavy ring of 60 vertices around a circular hole of 24 and a square hole of 4."""
    theta = np.linspace(0, 2 * np.pi, 60, endpoint=False)
    r = 1 + 0.15 * np.sin(5 * theta)
    outer = np.c_[r * np.cos(theta), r * np.sin(theta)]
    phi = np.linspace(0, 2 * np.pi, 24, endpoint=False)
    circle = np.c_[0.3 + 0.15 * np.cos(phi), 0.2 + 0.15 * np.sin(phi)]
    box = np.array([[-0.55, -0.35], [-0.25, -0.35], [-0.25, -0.05], [-0.55, -0.05]])
    rings = [outer, circle, box]
    points = np.concatenate(rings)
    segments, start = [], 0
    for ring in rings:
        k = np.arange(len(ring))
        segments.append(np.c_[start + k, start + (k + 1) % len(ring)])
        start += len(ring)
    holes = np.array([[0.3, 0.2], [-0.4, -0.2]])
    return points, np.concatenate(segments), holes


def smallest_angles(points: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    p = points[triangles]
    angles = []
    for i in range(3):
        u = p[:, (i + 1) % 3] - p[:, i]
        v = p[:, (i + 2) % 3] - p[:, i]
        cos = (u * v).sum(1) / np.linalg.norm(u, axis=1) / np.linalg.norm(v, axis=1)
        angles.append(np.degrees(np.arccos(np.clip(cos, -1, 1))))
    return np.min(angles, axis=0)


def main(output: str) -> None:
    points, segments, holes = domain()
    ours = pdl.ConstrainedDelaunay(points, segments, holes=holes, domain="enclosed").refine(
        MIN_ANGLE, max_area=2e-3
    )
    theirs = triangle.triangulate(
        {"vertices": points, "segments": segments, "holes": holes}, f"pq{MIN_ANGLE:g}a0.002Q"
    )
    meshes = [
        ("pydelaunay, refine(33, max_area=2e-3)", ours.points, ours.simplices),
        ("Triangle, -pq33a0.002", theirs["vertices"], theirs["triangles"]),
    ]
    fig, axes = plt.subplots(1, 2, figsize=(11, 5.4))
    for ax, (title, p, t) in zip(axes, meshes):
        worst = smallest_angles(p, t)
        art = ax.tripcolor(
            p[:, 0],
            p[:, 1],
            t,
            facecolors=worst,
            cmap="viridis",
            vmin=MIN_ANGLE,
            vmax=60,
            edgecolors="k",
            linewidth=0.15,
        )
        ax.set_title(f"{title}\n{len(t):,} triangles, smallest angle {worst.min():.1f}°")
        ax.set_aspect("equal")
        ax.axis("off")
    fig.colorbar(art, ax=axes, shrink=0.8, label="smallest angle of the triangle (degrees)")
    fig.savefig(output, dpi=110, bbox_inches="tight")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else str(Path(__file__).with_name("quality.png")))
