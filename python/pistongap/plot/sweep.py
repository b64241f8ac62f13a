"""Comparison figures of a sweep folder (pistongap sweep): the cases overlaid against shaft
angle (paper Figs. 13–17), the mixed-lubrication intervals per case (Fig. 15), and bar charts
of the revolution means against the swept parameter."""

import os

import matplotlib.colors
import matplotlib.pyplot as plt
import numpy as np

from . import report, rundata, style
from .errors import PlotInputError
from .outputs import PERIODIC, index_key, q


def _label(row, keys):
    short = {"cylinder_length_ratio": "α_L", "pump.tilt": "γ"}
    return ", ".join(f"{short.get(k, k)} = {row[k]}" for k in keys)


def load_sweep(folder):
    path = os.path.join(folder, "index.json")
    index = rundata.read_json(path)
    if (not isinstance(index, dict) or not isinstance(index.get("rows"), list)
            or not isinstance(index.get("sweep"), dict)):
        raise PlotInputError(f"{path}: not a pistongap sweep index (no 'rows' or 'sweep')")
    params = index["sweep"].get("parameters", [])
    if not isinstance(params, list) or not all(isinstance(p, dict) and "key" in p for p in params):
        raise PlotInputError(f"{path}: sweep.parameters is not a list of parameters")
    keys = [p["key"] for p in params]
    cases = []
    for i, row in enumerate(index["rows"]):
        if not isinstance(row, dict) or not isinstance(row.get("id"), str):
            raise PlotInputError(f"{path}: row {i + 1} has no case id")
        if row.get("status") not in PERIODIC:
            continue
        run = rundata.load_run(os.path.join(folder, row.get("folder", "cases/" + row["id"])))
        cases.append((row, run))
    if not cases and not _is_map(index, keys):
        raise PlotInputError(f"{path}: no converged case to plot")
    return index, keys, cases


def _is_map(index, keys):
    """A two-parameter grid whose rows carry a stability class: a stability map."""
    return (len(keys) == 2 and index["sweep"].get("combine") == "grid"
            and any(r.get("stability") for r in index["rows"] if isinstance(r, dict)))


def _number(v):
    """A sweep value as a number for an axis ("40 mm" → 40.0), or None."""
    if isinstance(v, (int, float)):
        return float(v)
    try:
        return float(str(v).split()[0])
    except (ValueError, IndexError):
        return None


def _stability_map(index, keys, name, out):
    """Stable / unstable / not periodic over the two swept parameters, coloured by the
    largest Floquet multiplier (or, for a run that is not periodic, the estimated one)."""
    rows = [r for r in index["rows"] if isinstance(r, dict)]
    xs = [_number(r.get(keys[0])) for r in rows]
    ys = [_number(r.get(keys[1])) for r in rows]
    if any(v is None for v in xs + ys):
        raise PlotInputError(f"{name}: the stability map needs numeric parameter values")
    unit = lambda k: (str(rows[0].get(k)).split()[1:] or [""])[0]  # noqa: E731
    fig, ax = plt.subplots(figsize=(7.2, 5.0), layout="constrained")
    classes = {
        "stable": ("o", "stable"), "marginal": ("s", "marginal"),
        "unstable": ("X", "unstable periodic orbit"),
    }
    cmap = plt.cm.coolwarm
    norm = matplotlib.colors.TwoSlopeNorm(vmin=0.0, vcenter=1.0, vmax=1.5)
    seen = set()
    for r, x, y in zip(rows, xs, ys):
        st = r.get("stability") or ""
        mu = r.get("largest_multiplier")
        if r.get("status") in PERIODIC:
            marker, label = classes.get(st, ("o", st or "periodic"))
        elif r.get("status") == "not periodic":
            marker, label = "^", f"not periodic: {st}" if st else "not periodic"
        else:
            marker, label = "x", r.get("status", "failed")
        color = cmap(norm(min(mu, 1.5))) if isinstance(mu, (int, float)) else "0.5"
        ax.scatter([x], [y], s=260, marker=marker, c=[color], edgecolors="k", linewidths=0.8,
                   label=None if label in seen else label)
        seen.add(label)
        if isinstance(mu, (int, float)):
            ax.annotate(f"{mu:.2f}", (x, y), textcoords="offset points", xytext=(0, 13),
                        ha="center", fontsize=7)
    sm = plt.cm.ScalarMappable(norm=norm, cmap=cmap)
    fig.colorbar(sm, ax=ax, label="largest multiplier |μ| (estimated where not periodic)")
    ax.set_xlabel(f"{keys[0]} [{unit(keys[0])}]")
    ax.set_ylabel(f"{keys[1]} [{unit(keys[1])}]")
    ax.margins(0.1)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=4, fontsize=7,
              frameon=False)
    ax.set_title(f"Stability of the periodic motion — {name}")
    return style.save(fig, out, "sweep_stability_map")


def _overlay(cases, keys, panels, title, stem, out):
    fig, axes = plt.subplots(len(panels), 1, figsize=(6.8, 2.3 * len(panels) + 0.6),
                             sharex=True, squeeze=False)
    axes = axes[:, 0]
    first = cases[0][1].columns
    spans = style.strokes(first[q("shaft_angle")], first[q("axial_velocity")])
    colors = plt.cm.viridis(np.linspace(0, 0.9, len(cases)))
    for i, (ax, (ylabel, fn)) in enumerate(zip(axes, panels)):
        style.angle_axis(ax, spans, label=i == len(panels) - 1)
        for color, (row, run) in zip(colors, cases):
            c = run.columns
            ax.plot(c[q("shaft_angle")], fn(c), color=color, lw=1.2, label=_label(row, keys))
        ax.set_ylabel(ylabel)
    axes[0].legend(loc="best", fontsize=7)
    style.stroke_labels(axes[0], spans)
    axes[0].set_title(title, pad=14)
    return style.save(fig, out, stem)


def _mixed(cases, keys, name, out):
    fig, ax = plt.subplots(figsize=(6.8, 0.5 * len(cases) + 1.4))
    labels = []
    for i, (row, _) in enumerate(cases):
        for a, b in row.get("mixed_lubrication_intervals_deg", []):
            for lo, hi in ((a, min(b, 360.0)), (0.0, b - 360.0)) if b > 360 else ((a, b),):
                if hi > lo:
                    ax.barh(i, hi - lo, left=lo, height=0.6, color="C3")
            mid = (a + min(b, 360.0)) / 2
            ax.text(mid, i, f"{a:g}°–{b:g}°", va="center", ha="center", fontsize=7,
                    color="white")
        labels.append(_label(row, keys))
    ax.set_yticks(range(len(cases)))
    ax.set_yticklabels(labels)
    ax.set_xlim(0, 360)
    ax.set_xticks(np.arange(0, 361, 45))
    ax.set_xlabel("shaft angle φ [deg]")
    ax.set_title(f"Mixed lubrication (asperity contact) per case (paper Fig. 15) — {name}")
    ax.invert_yaxis()
    return style.save(fig, out, "sweep_mixed_lubrication")


def _means(cases, keys, name, out):
    labels = [_label(r, keys) for r, _ in cases]
    x = np.arange(len(cases))
    st = [r["statistics"] for r, _ in cases]
    fig, axes = plt.subplots(2, 2, figsize=(9.0, 6.4), layout="constrained")
    w = 0.38
    ax = axes[0, 0]
    ax.bar(x - w / 2, [s[index_key("power_loss_viscous", "mean")] for s in st], w, label="viscous")
    ax.bar(x + w / 2, [s[index_key("power_loss_contact", "mean")] for s in st], w, label="contact")
    ax.set_ylabel("mean friction power [W]")
    ax.legend()
    ax = axes[0, 1]
    ax.bar(x - w / 2, [s[index_key("leakage_outer_couette", "mean")] * 6e7 for s in st], w, label="Couette")
    ax.bar(x + w / 2, [s[index_key("leakage_outer_poiseuille", "mean")] * 6e7 for s in st], w, label="Poiseuille")
    ax.set_ylabel("mean leakage [mL/min]")
    ax.legend()
    ax = axes[1, 0]
    ax.bar(x, [s[index_key("moft", "min")] * 1e6 for s in st], 0.6, color="C2")
    ax.axhline(0, color="k", lw=0.8)
    ax.set_ylabel("minimum MOFT [µm]")
    ax = axes[1, 1]
    ax.bar(x - w / 2, [s[index_key("friction_axial_viscous", "mean")] for s in st], w, label="viscous")
    ax.bar(x + w / 2, [s[index_key("friction_axial_contact", "mean")] for s in st], w, label="contact")
    ax.set_ylabel("mean axial friction [N]")
    ax.legend()
    for a in axes.flat:
        a.set_xticks(x)
        a.set_xticklabels(labels, rotation=20, ha="right", fontsize=7)
    fig.suptitle(f"Revolution means against the swept parameter — {name}")
    return style.save(fig, out, "sweep_means")


def plot_sweep(folder):
    index, keys, cases = load_sweep(folder)
    name = index["sweep"].get("name", os.path.basename(os.path.normpath(folder)))
    out = os.path.join(folder, "figures")
    written = []
    if _is_map(index, keys):
        written += _stability_map(index, keys, name, out)
    if not cases:
        return written + _write_report(folder, index, keys, written)
    written += _overlay(cases, keys, [("gap length [mm]", lambda c: c[q("gap_length")] * 1e3)],
                        f"Gap length (paper Fig. 13b/c) — {name}", "sweep_gap_length", out)
    written += _overlay(
        cases, keys,
        [("tilt θ_x [mrad]", lambda c: c[q("tilt_x")] * 1e3),
         ("tilt θ_y [mrad]", lambda c: c[q("tilt_y")] * 1e3),
         ("e_x at COM [µm]", lambda c: c[q("eccentricity_x")] * 1e6),
         ("e_y at COM [µm]", lambda c: c[q("eccentricity_y")] * 1e6)],
        f"Tilt and eccentricity (paper Figs. 14, 17) — {name}", "sweep_tilt_eccentricity", out)
    written += _overlay(
        cases, keys,
        [("MOFT [µm]", lambda c: c[q("moft")] * 1e6),
         ("axial friction [N]",
          lambda c: c[q("friction_axial_viscous")] + c[q("friction_axial_contact")]),
         ("friction power [W]", lambda c: c[q("power_loss_viscous")] + c[q("power_loss_contact")]),
         ("leakage [mL/min]", lambda c: c[q("leakage_total")] * 6e7)],
        f"MOFT, friction, friction power, leakage (paper Figs. 14, 17) — {name}",
        "sweep_moft_friction_power_leakage", out)
    written += _overlay(
        cases, keys,
        [("Poiseuille leakage [mL/min]", lambda c: c[q("leakage_outer_poiseuille")] * 6e7),
         ("Couette leakage [mL/min]", lambda c: c[q("leakage_outer_couette")] * 6e7)],
        f"Poiseuille and Couette leakage (paper Fig. 16) — {name}", "sweep_leakage", out)
    written += _mixed(cases, keys, name, out)
    written += _means(cases, keys, name, out)
    written += _write_report(folder, index, keys, written)
    return written


def _write_report(folder, index, keys, written):
    rows = []
    for r in index["rows"]:
        s = r.get("statistics", {})
        fmt = lambda v, f=1.0: "" if v is None else f"{v * f:.4g}"  # noqa: E731
        rows.append([r["id"]] + [r.get(k, "") for k in keys] + [
            r["status"], fmt(s.get(index_key("moft", "min")), 1e6), fmt(r.get("mean_friction_power_W")),
            fmt(r.get("mean_leakage_m3_s"), 6e7),
            ", ".join(f"{a:g}°–{b:g}°" for a, b in r.get("mixed_lubrication_intervals_deg", [])),
            r.get("stability", ""),
            "" if r.get("largest_multiplier") is None else f"{r['largest_multiplier']:.3g}",
            f"{r.get('wall_time_s', 0):.1f}", r.get("reason", "")])
    header = ["case"] + keys + ["status", "min MOFT [µm]", "mean friction power [W]",
                                "mean leakage [mL/min]", "mixed lubrication", "stability",
                                "largest |μ|", "wall [s]", "reason"]
    blocks = [("Cases", "table", (header, rows))]
    for path in written:
        if path.endswith(".png"):
            stem = os.path.splitext(os.path.basename(path))[0]
            blocks.append((stem.replace("_", " "), "figure", f"figures/{stem}.png"))
    title = f"pistongap sweep report: {index['sweep'].get('name', '')}"
    md = os.path.join(folder, "report.md")
    htm = os.path.join(folder, "report.html")
    report._write(md, report._markdown(title, blocks))
    report._write(htm, report._html(title, blocks))
    return [md, htm]
