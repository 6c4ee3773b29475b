"""Figures (matplotlib, headless): the report edge of suspga.

Each function takes computed data and a path, draws one PNG and writes it
atomically (a temporary file renamed into place), so an interrupted run never
leaves a half-written figure. :func:`figures` chooses a log's figure set from what
it records: the optimiser (GA or NSGA-II) and the vehicle kind, whose plot table
(``Kind.plots``) gives one response figure per entry.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.ticker import MaxNLocator

from suspga.log.reader import RunRecord
from suspga.reference.landscape import Landscape
from suspga.roads import iso8608
from suspga.roads.iri import IriResult
from suspga.roads.profile import Profile
from suspga.roads.two_track import Coherence
from suspga.vehicles import ALL_UNITS
from suspga.vehicles.base import Plot


def save_figure(fig: plt.Figure, path: Path) -> None:
    """Writes ``fig`` to ``path`` as PNG via a temporary file in the same folder."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as handle:
            fig.savefig(handle, format="png", dpi=120)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    finally:
        plt.close(fig)


def road_figure(
    profiles: dict[str, Profile],
    roughness: dict[str, IriResult],
    title: str,
    path: Path,
    *,
    coherence: Coherence | None = None,
) -> None:
    """Profiles (with per-segment IRI) and their displacement PSDs against ISO 8608
    classes; for a two-track road, both paths and their coherence.

    Args:
        profiles: path name (``road``; ``left``, ``right``) -> constant-spacing profile, m.
        roughness: path name -> its IRI.
        title: figure title.
        path: PNG to write.
        coherence: the two paths' coherence, or None (one path).
    """
    rows = 3 if coherence is not None else 2
    fig, axes = plt.subplots(rows, 1, figsize=(9, 4 * rows), constrained_layout=True)
    top, bottom = axes[0], axes[1]
    colours = {"road": "k", "left": "tab:blue", "right": "tab:orange"}
    for name, profile in profiles.items():
        x = profile.distance_m - profile.distance_m[0]
        label = f"{name}: IRI {roughness[name].iri_m_per_km:.2f} m/km"
        top.plot(x, 1000 * (profile.elevation_m - profile.elevation_m[0]), lw=0.7,
                 color=colours.get(name, "k"), label=label)  # fmt: skip
    top.set_xlabel("distance (m)")
    top.set_ylabel("elevation (mm)")
    only = next(iter(roughness.values()))
    top.set_title(
        f"{title}: IRI {only.iri_m_per_km:.2f} m/km ({only.iri_in_per_mi:.0f} in/mi)"
        if len(profiles) == 1
        else f"{title}: two wheel paths"
    )
    if len(profiles) > 1:
        top.legend(loc="upper left")
    elif only.segments:
        seg_ax = top.twinx()
        for s in only.segments:
            seg_ax.hlines(s.iri_m_per_km, s.start_m, s.end_m, color="tab:red", lw=2)
        seg_ax.set_ylabel("segment IRI (m/km)", color="tab:red")
        seg_ax.set_ylim(bottom=0)

    lows, highs = [], []
    for name, profile in profiles.items():
        n, gd = iso8608.estimate_psd(profile)
        shown = (gd > 0) & (n >= iso8608.BAND[0] / 2) & (n <= iso8608.BAND[1])
        label = "profile (Welch)" if len(profiles) == 1 else f"{name} (Welch)"
        bottom.loglog(n[shown], gd[shown], color=colours.get(name, "k"), lw=1, label=label)
        lows.append(float(np.min(gd[shown])))
        highs.append(float(np.max(gd[shown])))
    grid = np.geomspace(iso8608.BAND[0], iso8608.BAND[1], 50)
    for name in iso8608.CLASS_CENTRES:
        low, high = iso8608.class_bounds(name)
        bottom.loglog(grid, iso8608.psd(grid, high), color="0.75", lw=0.8)
        bottom.text(
            grid[-1] * 1.05,
            float(iso8608.psd(grid[-1], np.sqrt(low * high))),
            name,
            color="0.35",
            va="center",
            fontsize=8,
        )
    bottom.loglog(grid, iso8608.psd(grid, iso8608.class_bounds("A")[0]), color="0.75", lw=0.8)
    bottom.set_xlim(iso8608.BAND[0] / 2, iso8608.BAND[1] * 1.6)
    lo = min(min(lows), float(iso8608.psd(grid[-1], iso8608.class_bounds("A")[0])))
    hi = max(max(highs), float(iso8608.psd(grid[0], iso8608.CLASS_CENTRES["C"])))
    bottom.set_ylim(lo / 3, hi * 3)
    bottom.set_xlabel("spatial frequency n (cycle/m)")
    bottom.set_ylabel("Gd(n) (m³)")
    bottom.set_title("displacement PSD against ISO 8608 class boundaries")
    bottom.legend(loc="lower left")
    if coherence is not None:
        ax = axes[2]
        ax.semilogx(coherence.n, coherence.estimate, color="k", lw=0.8, label="estimated (Welch)")
        if coherence.model is not None:
            ax.semilogx(coherence.n, coherence.model, color="tab:red", lw=1.5, label="model")
        ax.set_ylim(0, 1.05)
        ax.set_xlim(iso8608.BAND[0], iso8608.BAND[1])
        ax.set_xlabel("spatial frequency n (cycle/m)")
        ax.set_ylabel("coherence γ² (-)")
        ax.set_title("left/right coherence")
        ax.legend(loc="upper right")
    save_figure(fig, path)


def landscape_figure(
    land: Landscape, title: str, path: Path, *, ga_point: np.ndarray | None = None
) -> None:
    """Contour of a 2-gene objective with its optimum and, if given, the GA's answer.

    Args:
        land: the landscape.
        title: figure title.
        path: PNG to write.
        ga_point: (2,) the GA's best design.
    """
    fig, ax = plt.subplots(figsize=(7.5, 6), constrained_layout=True)
    x, y = land.axes
    values = np.where(np.isfinite(land.values), land.values, np.nan)
    finite = values[np.isfinite(values)]
    levels = np.geomspace(finite.min(), np.percentile(finite, 98), 25)
    contour = ax.contourf(x, y, values.T, levels=levels, cmap="viridis", extend="max")
    ax.contour(x, y, values.T, levels=levels[::3], colors="k", linewidths=0.4)
    fig.colorbar(contour, ax=ax, label="objective")
    ax.plot(
        *land.optimum,
        marker="*",
        ms=16,
        color="w",
        mec="k",
        ls="none",
        label=f"optimum {land.optimum_objective:.5g}",
    )
    if ga_point is not None:
        ax.plot(
            *ga_point, marker="o", ms=9, mfc="none", mec="r", mew=2, ls="none", label="GA answer"
        )
    ax.set_xlabel(land.names[0])
    ax.set_ylabel(land.names[1])
    ax.set_title(title)
    ax.legend(loc="upper right")
    save_figure(fig, path)


def population_figure(record: RunRecord, path: Path) -> None:
    """Fig. 5: the initial population and the final optimum in the plane of the kind's
    two population metrics (the quarter car's max|z1''| and mean|z1|)."""
    x_name, y_name = record.kind.population_axes
    initial = [i for i in record.individuals if i["generation"] == 0 and i["objective"] is not None]
    best = record.best
    fig, ax = plt.subplots(figsize=(7, 5.5), constrained_layout=True)
    ax.scatter(
        [i["metrics"][x_name] for i in initial],
        [i["metrics"][y_name] for i in initial],
        s=18,
        color="tab:blue",
        label=f"initial population ({len(initial)})",
    )
    if best is not None:
        ax.plot(
            best["metrics"][x_name],
            best["metrics"][y_name],
            marker="*",
            ms=18,
            color="tab:red",
            ls="none",
            label="final optimum",
        )
    ax.set_xlabel(f"{x_name} ({ALL_UNITS[x_name]})")
    ax.set_ylabel(f"{y_name} ({ALL_UNITS[y_name]})")
    ax.set_title(f"{record.scenario_name}: initial population and final optimum")
    ax.legend()
    save_figure(fig, path)


def convergence_figure(record: RunRecord, path: Path) -> None:
    """Figs. 6-7: per generation, the best objective on its own axis (what shows
    progress), the population's mean (log scale: penalised designs dominate it) and its
    standard deviation."""
    gens = record.generations
    g = [x["generation"] for x in gens]
    fig, (best_ax, mean_ax, std_ax) = plt.subplots(
        3, 1, figsize=(8, 8), sharex=True, constrained_layout=True
    )
    best_ax.plot(g, [_nan(x["best"]) for x in gens], marker=".", color="tab:red")
    best_ax.set_ylabel("best objective")
    best_ax.set_title(f"{record.scenario_name}: convergence")
    polish = [x["generation"] for x in gens if x.get("polish")]
    if polish:
        for k, p in enumerate(polish):
            best_ax.axvline(p, color="0.6", ls=":", label="polish" if k == 0 else None)
        best_ax.legend(loc="upper right")
    mean = np.array([_nan(x["mean"]) for x in gens])
    mean_ax.plot(g, mean, marker=".", color="tab:blue")
    if np.all(mean[np.isfinite(mean)] > 0):
        mean_ax.set_yscale("log")
    mean_ax.set_ylabel("mean objective")
    std_ax.semilogy(g, [max(x["std"] or 0.0, 1e-12) for x in gens], marker=".", color="k")
    std_ax.set_ylabel("std of objective")
    std_ax.set_xlabel("generation")
    std_ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    save_figure(fig, path)


def _nan(value: float | None) -> float:
    return float("nan") if value is None else float(value)


def response_figure(record: RunRecord, plot: Plot, path: Path) -> None:
    """One entry of the kind's plot table: the optimum's signals (Figs. 8-11 for the
    quarter car, beside the harder and softer designs when the log has them)."""
    fig, ax = plt.subplots(figsize=(9, 5), constrained_layout=True)
    styles = {
        "best": ("tab:red", "optimum"),
        "harder": ("tab:blue", "harder"),
        "softer": ("tab:green", "softer"),
        "improvement": ("tab:red", "best so far"),
    }
    labels = ("best",) if "best" in record.responses else ("improvement",)
    if plot.compared:
        labels = ("harder", "softer", *labels)
    kind = record.kind
    line_styles = ("-", "--", ":", "-.")
    for label in labels:
        series = record.responses.get(label)
        if series is None:
            continue
        color, name = styles[label]
        genes = ", ".join(
            f"{k}={v:,.0f}" if abs(v) >= 100 else f"{k}={v:.4g}"
            for k, v in _genes_of(record, label).items()
        )
        for signal_name, style in zip(plot.signals, line_styles, strict=False):
            what = "" if len(plot.signals) == 1 else f"{kind.signal(signal_name).label}, "
            ax.plot(
                series[plot.x] if plot.x else series["t"],
                series[signal_name],
                color=color,
                # against another signal (a dyno curve): points, not chords between them
                **({"ls": "none", "marker": ".", "ms": 2} if plot.x else {"ls": style}),
                lw=1.0,
                label=f"{what}{name} ({genes})",
            )
    first = kind.signal(plot.signals[0])
    if plot.x:
        x_signal = kind.signal(plot.x)
        ax.set_xlabel(f"{x_signal.label} ({x_signal.unit}; + = extension)")
        ax.axhline(0.0, color="0.8", lw=0.8)
        ax.axvline(0.0, color="0.8", lw=0.8)
    else:
        ax.set_xlabel("time (s)")
    ax.set_ylabel(f"{first.label} ({first.unit})" if len(plot.signals) == 1 else f"({first.unit})")
    sign = " (+ = extension)" if plot.x else ""
    ax.set_title(f"{record.scenario_name}: {plot.title}{sign}")
    # under the axes, never over a trace, and the axes keep the figure's width
    fig.legend(loc="outside lower center", fontsize=8)
    save_figure(fig, path)


def _genes_of(record: RunRecord, label: str) -> dict[str, float]:
    return record.response_genes.get(label, {})


def pareto_figure(record: RunRecord, units: dict[str, str], path: Path) -> None:
    """The NSGA-II front: every feasible design evaluated, the fronts of the first,
    middle and last generations, and the single-objective (weighted-sum) optimum."""
    final = record.final_front or record.fronts[-1]
    x_name, y_name = final["objectives"][:2]
    fig, ax = plt.subplots(figsize=(7.5, 5.5), constrained_layout=True)
    evaluated = [i for i in record.individuals if i["objective"] is not None]
    constraints = final.get("constraints", [])

    def feasible(metrics: dict) -> bool:
        return all(
            (c["min"] is None or metrics[c["metric"]] >= c["min"])
            and (c["max"] is None or metrics[c["metric"]] <= c["max"])
            for c in constraints
        )

    for ok, colour, name in ((False, "#f3d3d3", "infeasible"), (True, "0.75", "feasible")):
        group = [i for i in evaluated if feasible(i["metrics"]) == ok]
        ax.scatter(
            [i["metrics"][x_name] for i in group],
            [i["metrics"][y_name] for i in group],
            s=6,
            color=colour,
            label=f"{name} designs evaluated ({len(group)})",
        )
    picks = sorted({0, len(record.fronts) // 2, len(record.fronts) - 1})
    colours = plt.cm.viridis(np.linspace(0.0, 0.85, len(picks)))
    for colour, k in zip(colours, picks, strict=True):
        front = record.fronts[k]
        points = sorted(front["points"], key=lambda p: p["objectives"][x_name])
        ax.plot(
            [p["objectives"][x_name] for p in points],
            [p["objectives"][y_name] for p in points],
            marker="o",
            ms=3.5,
            lw=1.0,
            color=colour,
            label=f"front, generation {front['generation']} (HV {front['hypervolume']:.4g})",
        )
    weighted = final.get("weighted_optimum")
    if weighted:
        ax.plot(
            weighted["objectives"][x_name],
            weighted["objectives"][y_name],
            marker="*",
            ms=16,
            color="tab:red",
            ls="none",
            label="single-objective (weighted-sum) optimum",
        )
    ax.set_xlabel(f"{x_name} ({units.get(x_name, '-')})")
    ax.set_ylabel(f"{y_name} ({units.get(y_name, '-')})")
    ax.set_title(f"{record.scenario_name}: Pareto front (NSGA-II)")
    ax.legend(fontsize=8)
    save_figure(fig, path)


def hypervolume_figure(record: RunRecord, path: Path) -> None:
    """Hypervolume of each generation's front, to the run's reference point."""
    g = [f["generation"] for f in record.fronts]
    fig, ax = plt.subplots(figsize=(7, 4.5), constrained_layout=True)
    ax.plot(g, [f["hypervolume"] for f in record.fronts], marker=".", color="k")
    reference = (record.final_front or {}).get("reference")
    note = f" (reference {', '.join(f'{v:.4g}' for v in reference)})" if reference else ""
    ax.set_xlabel("generation")
    ax.set_ylabel("hypervolume")
    ax.set_title(f"{record.scenario_name}: hypervolume per generation{note}", fontsize=10)
    save_figure(fig, path)


def kinematics_figure(k: Any, title: str, path: Path) -> None:
    """A corner's kinematic curves over its travel: camber and toe, caster and kingpin
    inclination, spring length and motion ratio (``suspga.linkage.kinematics``), and
    with a tyre radius the roll centre's height and the scrub radius."""
    pairs = [
        (("camber_deg", "camber"), ("toe_deg", "toe (+ in)"), "angle (deg)"),
        (("caster_deg", "caster"), ("kingpin_deg", "kingpin inclination"), "angle (deg)"),
        (("spring_length_m", "spring length (m)"), ("motion_ratio", "motion ratio (-)"), None),
    ]
    if k.tyre_radius_m is not None:
        pairs.append(
            (("roll_centre_height_m", "roll centre height (m)"),
             ("scrub_radius_m", "scrub radius (m)"), None)
        )  # fmt: skip
    fig, axes = plt.subplots(
        1, len(pairs), figsize=(4.4 * len(pairs), 4.2), constrained_layout=True
    )
    mm = k.travel_m * 1e3
    for ax, (first, second, unit) in zip(axes, pairs, strict=True):
        ax.plot(mm, getattr(k, first[0]), label=first[1])
        if unit is None:  # length and ratio: two axes
            ax.set_ylabel(first[1])
            twin = ax.twinx()
            twin.plot(mm, getattr(k, second[0]), color="tab:orange", label=second[1])
            twin.set_ylabel(second[1])
        else:
            ax.plot(mm, getattr(k, second[0]), label=second[1])
            ax.set_ylabel(unit)
            ax.legend(fontsize=8)
        ax.set_xlabel("wheel travel (mm, + up)")
        ax.grid(alpha=0.3)
    fig.suptitle(
        f"{title}: camber gain {k.camber_gain_deg_per_m:.2f} deg/m, "
        f"bump steer {k.bump_steer_deg_per_m:.2f} deg/m at design"
    )
    save_figure(fig, path)


COMFORT = "wk_rms_body_accel"  # the trade-off figure's axes: ISO 2631 comfort
TRADE_AGAINST = ("rms_susp_travel", "rms_dynamic_tire_load_ratio")  # travel, road holding


def suspension_label(record: RunRecord) -> str:
    """What suspends a log's car: ``passive`` or its control law, with the scenario."""
    raw = _resolved(record)
    law = (raw.get("vehicle") or {}).get("control", {}).get("law")
    return f"{law or 'passive'} ({record.scenario_name})"


def _resolved(record: RunRecord) -> dict:
    import json

    try:
        return json.loads(record.metadata.get("scenario_resolved", "{}"))
    except ValueError:
        return {}


def feasible_designs(record: RunRecord) -> list[dict]:
    """The log's evaluated designs (finite objective) that meet its constraints (an
    NSGA-II run's, or a GA objective's), each once."""
    raw = _resolved(record)
    limits = dict(raw.get("constraints") or {})
    objective = raw.get("objective")
    if isinstance(objective, dict):
        limits.update(objective.get("constraints") or {})
    seen, out = set(), []
    for i in record.individuals:
        key = tuple(sorted(i["genes"].items()))
        if i["objective"] is None or key in seen:
            continue
        m = i["metrics"]
        ok = all(
            m.get(name) is not None
            and (bound.get("min") is None or m[name] >= bound["min"])
            and (bound.get("max") is None or m[name] <= bound["max"])
            for name, bound in limits.items()
        )
        if ok:
            seen.add(key)
            out.append(i)
    return out


def non_dominated(points: np.ndarray) -> np.ndarray:
    """The indices of the points (n, 2) no other point beats in both coordinates (both
    minimised), in order of the first coordinate."""
    order = np.lexsort((points[:, 1], points[:, 0]))
    kept, best = [], np.inf
    for i in order:
        if points[i, 1] < best:
            kept.append(i)
            best = points[i, 1]
    return np.array(kept, dtype=int)


def tradeoff_figure(records: list[RunRecord], units: dict[str, str], path: Path) -> None:
    """The classic trade-off (Hrovat 1997): comfort (ISO 2631 Wk r.m.s. body
    acceleration) against travel and against the dynamic tyre load, for every log's
    feasible designs, each log's non-dominated designs joined: passive, semi-active and
    active suspensions on one figure."""
    fig, axes = plt.subplots(1, 2, figsize=(12, 5.2), constrained_layout=True)
    colours = plt.cm.tab10(np.arange(len(records)) % 10)
    for record, colour in zip(records, colours, strict=True):
        designs = feasible_designs(record)
        label = suspension_label(record)
        for ax, x_name in zip(axes, TRADE_AGAINST, strict=True):
            pts = np.array([[d["metrics"][x_name], d["metrics"][COMFORT]] for d in designs])
            if not len(pts):
                continue
            ax.scatter(pts[:, 0], pts[:, 1], s=5, color=colour, alpha=0.25)
            front = pts[non_dominated(pts)]
            ax.plot(front[:, 0], front[:, 1], marker="o", ms=3.5, lw=1.4, color=colour,
                    label=f"{label}: {len(designs)} feasible designs")  # fmt: skip
    for ax, x_name in zip(axes, TRADE_AGAINST, strict=True):
        ax.set_xlabel(f"{x_name} ({units.get(x_name, '-')})")
        ax.set_ylabel(f"{COMFORT} ({units.get(COMFORT, '-')})")
        ax.grid(alpha=0.3)
    axes[0].set_title("comfort against suspension travel", fontsize=10)
    axes[1].set_title("comfort against road holding", fontsize=10)
    axes[1].legend(fontsize=8, loc="upper right")
    fig.suptitle("Ride trade-off: points are feasible designs, lines their non-dominated set")
    save_figure(fig, path)


def figures(record: RunRecord) -> dict[str, Callable[[Path], None]]:
    """File name -> drawer of each figure a log supports: NSGA-II's front and
    hypervolume or the GA's population and convergence, then one figure per entry of
    the kind's plot table when the log has responses."""
    kind = record.kind
    drawers: dict[str, Callable[[Path], None]] = {}
    if record.fronts:
        drawers["pareto_front.png"] = lambda p: pareto_figure(record, ALL_UNITS, p)
        drawers["hypervolume.png"] = lambda p: hypervolume_figure(record, p)
    else:
        if kind.population_axes is not None:
            drawers["fig5_population.png"] = lambda p: population_figure(record, p)
        drawers["fig6_7_convergence.png"] = lambda p: convergence_figure(record, p)
    if record.responses:
        for plot in kind.plots:
            drawers[f"{plot.key}.png"] = lambda p, plot=plot: response_figure(record, plot, p)
    return drawers
