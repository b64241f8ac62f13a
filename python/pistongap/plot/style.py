"""Shared look: shaft-angle axes with 45° ticks, the pumping and suction strokes marked,
SVG text kept as text (so titles and units are searchable), atomic file writes."""

import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

plt.rcParams.update({
    "svg.fonttype": "none",   # <text> elements in SVG, not glyph paths
    "figure.dpi": 110,
    "savefig.dpi": 130,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "font.size": 9,
    "axes.titlesize": 9,
    "legend.fontsize": 8,
})

PUMP_COLOR = "#fde9d9"
SUCTION_COLOR = "#e3eef9"


def strokes(angle_deg, axial_velocity):
    """[(start, end, 'pumping'|'suction')] from the sign of v_p (> 0 while pumping)."""
    out = []
    kind = None
    start = angle_deg[0]
    for a, v in zip(angle_deg, axial_velocity):
        k = "pumping" if v > 0 else "suction"
        if k != kind:
            if kind is not None:
                out.append((start, a, kind))
            kind, start = k, a
    out.append((start, 360.0, kind))
    return out


def angle_axis(ax, spans, label=True, mark=True):
    """0–360° with ticks every 45° and the strokes shaded (labelled on top)."""
    ax.set_xlim(0, 360)
    ax.set_xticks(np.arange(0, 361, 45))
    if label:
        ax.set_xlabel("shaft angle φ [deg]")
    if not mark:
        return
    for a, b, kind in spans:
        ax.axvspan(a, b, color=PUMP_COLOR if kind == "pumping" else SUCTION_COLOR, zorder=0,
                   lw=0)


def stroke_labels(ax, spans):
    for a, b, kind in spans:
        if b - a > 30:
            ax.text((a + b) / 2, 1.01, f"{kind} stroke", transform=ax.get_xaxis_transform(),
                    ha="center", va="bottom", fontsize=7, color="#555555")


def save(fig, out_dir, stem):
    """Writes stem.png and stem.svg atomically (temporary file, then rename)."""
    os.makedirs(out_dir, exist_ok=True)
    written = []
    for ext in ("png", "svg"):
        final = os.path.join(out_dir, f"{stem}.{ext}")
        tmp = os.path.join(out_dir, f".{stem}.tmp.{ext}")
        fig.savefig(tmp, format=ext, bbox_inches="tight")
        os.replace(tmp, final)
        written.append(final)
    plt.close(fig)
    return written
