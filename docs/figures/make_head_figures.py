"""Draw docs/figures/head.png and docs/figures/scalp_uv.png.

    .venv/bin/python docs/figures/make_head_figures.py

head.png: the canonical head mesh from four sides, scalp (where hair grows) in brown.
scalp_uv.png: area ratio of uv cells for the equal-area scalp map and for plain Lambert, and
the uv grid drawn on the head.
"""
from pathlib import Path

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402

from tress.head.scalp import canonical_scalp  # noqa: E402
from tress.head.sdf import CANONICAL_HEAD  # noqa: E402

OUT = Path(__file__).resolve().parent
SKIN, HAIR = np.array([0.93, 0.80, 0.70]), np.array([0.45, 0.30, 0.18])
LIGHT = np.array([0.4, 0.5, 1.0]) / np.linalg.norm([0.4, 0.5, 1.0])  # camera frame


def camera(yaw_deg: float, pitch_deg: float) -> np.ndarray:
    """(3, 3) rows: screen right, screen up, toward the camera (orthographic)."""
    yaw, pitch = np.radians(yaw_deg), np.radians(pitch_deg)
    back = np.array([np.sin(yaw) * np.cos(pitch), np.sin(pitch), np.cos(yaw) * np.cos(pitch)])
    right = np.cross([0.0, 1.0, 0.0], back)
    right /= np.linalg.norm(right)
    return np.stack([right, np.cross(back, right), back])


def draw_mesh(ax, mesh, colour: np.ndarray, view: np.ndarray) -> None:
    """Painter's algorithm: faces turned toward the camera, far to near, Lambert-shaded."""
    v = mesh.vertices.astype(np.float64) @ view.T
    n = mesh.normals.astype(np.float64) @ view.T
    tri, face_n = v[mesh.faces], n[mesh.faces].mean(axis=1)
    front = face_n[:, 2] > 0
    tri, face_n, colour = tri[front], face_n[front], colour[front]
    order = np.argsort(tri[:, :, 2].mean(axis=1))
    shade = 0.2 + 0.75 * np.clip(face_n @ LIGHT, 0.0, 1.0)
    ax.add_collection(PolyCollection(tri[order][:, :, :2], facecolors=np.clip(
        shade[order, None] * colour[order], 0, 1), edgecolors="none", antialiased=False))
    ax.set_xlim(v[:, 0].min() - 0.01, v[:, 0].max() + 0.01)
    ax.set_ylim(v[:, 1].min() - 0.01, v[:, 1].max() + 0.01)
    ax.set_aspect("equal")
    ax.axis("off")


def head_figure(mesh, scalp) -> None:
    on_scalp = scalp.is_scalp(scalp.to_uv(mesh.vertices))[mesh.faces].mean(axis=1) > 0.5
    colour = np.where(on_scalp[:, None], HAIR, SKIN)
    fig, axes = plt.subplots(1, 4, figsize=(16, 5.2))
    for ax, (yaw, pitch, title) in zip(axes, [(0, 0, "front (+z)"), (90, 0, "side (+x)"),
                                              (40, 20, "three-quarter"), (180, 0, "back (-z)")]):
        draw_mesh(ax, mesh, colour, camera(yaw, pitch))
        ax.set_title(title)
    fig.suptitle("Tress canonical head (procedural SDF); scalp inside the hairline in brown")
    fig.tight_layout()
    fig.savefig(OUT / "head.png", dpi=90)
    plt.close(fig)


def uv_figure(mesh, scalp) -> None:
    ours, lambert = scalp.area_distortion(64), scalp.area_distortion(64, lambert=True)
    fig, axes = plt.subplots(1, 3, figsize=(17, 5.6))
    line = scalp.hairline_uv()
    for ax, d, span, title in [(axes[0], ours, 0.002, "equal-area scalp map"),
                               (axes[1], lambert, 0.25, "plain Lambert, rho = 2 sin(theta/2)")]:
        image = ax.imshow(d.ratio.T, origin="lower", extent=(0, 1, 0, 1), cmap="RdBu_r",
                          vmin=1 - span, vmax=1 + span)
        if d is ours:
            ax.plot(line[:, 0], line[:, 1], "k-", lw=1, label="hairline")
            ax.legend(loc="lower right")
        ax.set_title(f"{title}\ncell area ratio: min {d.min:.4f} max {d.max:.4f} std {d.std:.4f}")
        ax.set_xlabel("u (toward +x)")
        ax.set_ylabel("v (toward the face)")
        fig.colorbar(image, ax=ax, fraction=0.046)
    # The uv grid on the head: equal uv cells cover equal skin.
    view = camera(50, 25)
    draw_mesh(axes[2], mesh, np.tile(SKIN, (len(mesh.faces), 1)), view)
    t = np.linspace(0, 1, 800)
    for k in np.linspace(0, 1, 25)[1:-1]:
        const = np.full_like(t, k)
        for uv in (np.column_stack([const, t]), np.column_stack([t, const])):
            inside = scalp.is_scalp(uv)
            surface = scalp.from_uv(uv)
            p = (surface.points + 1e-4 * surface.normals) @ view.T
            seen = inside & (surface.normals @ view[2] > 0)
            p[~seen] = np.nan
            axes[2].plot(p[:, 0], p[:, 1], color=HAIR, lw=0.7)
    axes[2].set_title("uv grid (1/24) mapped onto the scalp")
    fig.tight_layout()
    fig.savefig(OUT / "scalp_uv.png", dpi=90)
    plt.close(fig)


def main() -> None:
    mesh, scalp = CANONICAL_HEAD.mesh(200), canonical_scalp()
    head_figure(mesh, scalp)
    uv_figure(mesh, scalp)


if __name__ == "__main__":
    main()
