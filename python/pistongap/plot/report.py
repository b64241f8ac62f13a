"""DIR/report.md and DIR/report.html: the summary table, the figures, the solver statistics."""

import html
import os

from .outputs import q

# (statistics key, label, display unit, factor from SI)
ROWS = (
    (q("gap_length"), "gap length L_gap", "mm", 1e3),
    (q("chamber_pressure"), "chamber pressure p_DC", "MPa", 1e-6),
    (q("moft"), "minimum film thickness (MOFT)", "µm", 1e6),
    (q("eccentricity_x"), "eccentricity e_x at the COM", "µm", 1e6),
    (q("eccentricity_y"), "eccentricity e_y at the COM", "µm", 1e6),
    (q("tilt_x"), "tilt θ_x", "mrad", 1e3),
    (q("tilt_y"), "tilt θ_y", "mrad", 1e3),
    (q("force_x"), "film force F_x", "N", 1.0),
    (q("force_y"), "film force F_y", "N", 1.0),
    (q("moment_x"), "film moment M_x", "N m", 1.0),
    (q("moment_y"), "film moment M_y", "N m", 1.0),
    (q("friction_axial_viscous"), "axial friction, viscous", "N", 1.0),
    (q("friction_axial_contact"), "axial friction, contact", "N", 1.0),
    (q("power_loss_viscous"), "friction power, viscous", "W", 1.0),
    (q("power_loss_contact"), "friction power, contact", "W", 1.0),
    (q("leakage_outer_couette"), "leakage, Couette", "mL/min", 6e7),
    (q("leakage_outer_poiseuille"), "leakage, Poiseuille", "mL/min", 6e7),
    (q("leakage_total"), "leakage, total", "mL/min", 6e7),
    (q("contact_force"), "asperity contact force", "N", 1.0),
    (q("cavitated_area_fraction"), "cavitated area fraction", "1", 1.0),
    (q("swash_reaction"), "swash-plate reaction λ", "N", 1.0),
)

SOLVER_KEYS = ("integrator", "steps", "rhs_evaluations", "jacobian_evaluations",
               "rhs_for_jacobian", "linear_setups", "error_test_failures",
               "nonlinear_iterations", "nonlinear_failures", "film_solves",
               "steps_per_revolution", "film_solves_per_revolution", "sensitivity_jacobians")

CAPTIONS = {
    "fig07_chamber_pressure": "Chamber pressure against shaft angle (paper Fig. 7).",
    "fig08a_gap_length": "Gap length and piston axial velocity (paper Fig. 8a).",
    "fig08b_eccentricity_tilt": "Eccentricities at the COM and tilts (paper Fig. 8b).",
    "fig08c_trajectories": "Centres of the outer and inner lubrication edges in the bore, "
                           "circle = clearance (paper Fig. 8c).",
    "fig09_forces_moments": "Film forces and moments (paper Fig. 9).",
    "fig10_pressure_maps": "Film pressure maps at 0°, 45°, 90°, 180°, 270° (paper Fig. 10).",
    "fig11_moft_friction_power_leakage": "MOFT, axial friction, friction power and leakage "
                                         "(paper Fig. 11).",
    "fig12_min_moft_maps": "h, p, p_c and p + p_c at the minimum MOFT (paper Fig. 12).",
}


def _fmt(v):
    if isinstance(v, float):
        return f"{v:.4g}"
    return str(v)


def _sections(run, figures):
    """The report as (heading, kind, payload) blocks, rendered to Markdown and HTML."""
    s = run.summary
    blocks = []
    info = [("case", s.get("case_name", run.name)), ("description", s.get("case_description", "")),
            ("case file", s.get("case", "")), ("status", s.get("status", "")),
            ("revolutions", s.get("revolutions", "")),
            ("wall time", f"{s.get('wall_time_s', float('nan')):.1f} s"),
            ("pistongap", f"{s.get('pistongap', {}).get('version', '?')} "
                          f"({s.get('pistongap', {}).get('commit', '?')})"),
            ("command", s.get("command", ""))]
    if s.get("failure"):
        info.append(("stopped because", s["failure"]))
    blocks.append(("Run", "table", (("item", "value"), info)))
    key = []
    if "mean_leakage" in s:
        key.append(("mean leakage", f"{s['mean_leakage']['value'] * 6e7:.4g} mL/min "
                                    f"({s['mean_leakage']['value']:.4g} m³/s)"))
    if "mean_friction_power" in s:
        key.append(("mean friction power", f"{s['mean_friction_power']['value']:.4g} W"))
    stats = s.get("statistics", {})
    if "moft" in stats:
        key.append(("minimum MOFT", f"{stats['moft']['min'] * 1e6:.4g} µm"))
    intervals = s.get("mixed_lubrication_intervals_deg", [])
    key.append(("mixed lubrication (contact force > 0)",
                ", ".join(f"{a:g}°–{b:g}°" for a, b in intervals) or "none"))
    blocks.append(("Key results", "table", (("quantity", "value"), key)))
    rows = []
    for name, label, unit, f in ROWS:
        if name in stats:
            st = stats[name]
            rows.append((label, unit, _fmt(st["mean"] * f), _fmt(st["min"] * f),
                         _fmt(st["max"] * f)))
    blocks.append(("Over the converged revolution", "table",
                   (("quantity", "unit", "mean", "min", "max"), rows)))
    for stem in figures:
        blocks.append((CAPTIONS.get(stem, stem), "figure", f"figures/{stem}.png"))
    hist = s.get("periodic_convergence", {})
    rows = [(h["revolution"], _fmt(h["change"]), f"{h['wall_time_s']:.1f}")
            for h in hist.get("history", [])]
    start = hist.get("start", {})
    coarse = start.get("coarse_run", {})
    if start.get("kind") == "coarse":
        start_text = (f"start: periodic state on a {coarse.get('elements_circumferential')} × "
                      f"{coarse.get('elements_axial')} mesh, {coarse.get('revolutions')} "
                      f"revolutions, {coarse.get('wall_time_s', 0):.1f} s")
    else:
        start_text = "start: concentric" + (f" ({coarse['note']})" if coarse.get("note") else "")
    blocks.append((f"Periodic convergence (ε = {hist.get('tolerance', '?')}; {start_text})",
                   "table",
                   (("revolution", "max relative change", "wall time [s]"), rows)))
    per = s.get("periodic", {})
    if per:
        info = [("method", per.get("method", "")),
                ("revolutions", per.get("revolutions", "")),
                ("of which with the variational equations", per.get("sensitivity_revolutions", 0)),
                ("Newton iterations", per.get("newton_iterations", 0))]
        st = per.get("stability")
        if st:
            info.append(("verdict", f"{st.get('verdict', '')} ({st.get('source', '')})"))
            info.append(("finding", st.get("description", "")))
        dg = per.get("diagnosis")
        if dg:
            info.append(("diagnosis", dg.get("text", "")))
        for note in per.get("notes", []):
            info.append(("note", note))
        blocks.append(("Periodic orbit", "table", (("item", "value"), info)))
        if st and st.get("multipliers"):
            rows = [(i + 1, _fmt(m["re"]), _fmt(m["im"]), _fmt(m["modulus"]),
                     f"{m['frequency_ratio']:.3f}")
                    for i, m in enumerate(st["multipliers"][:8])]
            blocks.append(("Floquet multipliers (largest first)", "table",
                           (("#", "Re μ", "Im μ", "|μ|", "frequency / shaft speed (mod 1)"),
                            rows)))
    solver = s.get("solver", {})
    blocks.append(("Solver statistics", "table",
                   (("counter", "value"), [(k, _fmt(solver[k])) for k in SOLVER_KEYS
                                           if k in solver])))
    blocks.append(("Reproduce", "text",
                   "The folder holds case.resolved.toml (every value used), command.txt and "
                   "summary.json; `pistongap run case.resolved.toml --out DIR` repeats the run "
                   "and `pistongap plot DIR` redraws these figures. Fields: snapshots/*.vtu "
                   "(ParaView: open snapshots/film_unwrapped.pvd or film_wrapped.pvd)."))
    return blocks


def _markdown(title, blocks):
    out = [f"# {title}", ""]
    for heading, kind, payload in blocks:
        if kind == "figure":
            out += [f"![{heading}]({payload})", "", f"*{heading}*", ""]
            continue
        out += [f"## {heading}", ""]
        if kind == "text":
            out += [payload, ""]
        else:
            header, rows = payload
            out.append("| " + " | ".join(header) + " |")
            out.append("|" + "---|" * len(header))
            for r in rows:
                out.append("| " + " | ".join(str(c).replace("|", "\\|") for c in r) + " |")
            out.append("")
    return "\n".join(out)


def _html(title, blocks):
    e = html.escape
    out = ["<!DOCTYPE html>", "<html lang=\"en\"><head><meta charset=\"utf-8\">",
           f"<title>{e(title)}</title>",
           "<style>body{font-family:sans-serif;max-width:60em;margin:2em auto;padding:0 1em}"
           "table{border-collapse:collapse;margin:0.5em 0}td,th{border:1px solid #ccc;"
           "padding:2px 8px;text-align:left}img{max-width:100%}figure{margin:1em 0}</style>",
           "</head><body>", f"<h1>{e(title)}</h1>"]
    for heading, kind, payload in blocks:
        if kind == "figure":
            out.append(f"<figure><img src=\"{e(payload)}\" alt=\"{e(heading)}\">"
                       f"<figcaption>{e(heading)}</figcaption></figure>")
            continue
        out.append(f"<h2>{e(heading)}</h2>")
        if kind == "text":
            out.append(f"<p>{e(payload)}</p>")
        else:
            header, rows = payload
            out.append("<table><tr>" + "".join(f"<th>{e(str(h))}</th>" for h in header) + "</tr>")
            for r in rows:
                out.append("<tr>" + "".join(f"<td>{e(str(c))}</td>" for c in r) + "</tr>")
            out.append("</table>")
    out.append("</body></html>")
    return "\n".join(out)


def _write(path, text):
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text + "\n")
    os.replace(tmp, path)


def write_report(run, figure_stems):
    title = f"pistongap run report: {run.name}"
    blocks = _sections(run, figure_stems)
    md = os.path.join(run.path, "report.md")
    htm = os.path.join(run.path, "report.html")
    _write(md, _markdown(title, blocks))
    _write(htm, _html(title, blocks))
    return [md, htm]
