"""Foxglove layouts for suspga logs, built for what a log holds (an edge helper).

One builder makes the layout of every kind of run: the 3D replay (following the
body), the optimiser's progress (GA: the best objective, and the population's mean and
spread; NSGA-II: the front's hypervolume and the front itself) and one plot per entry
of the vehicle kind's plot table (``Kind.plots``) in tabs by the plots' groups, with
the harder and softer designs beside the optimum after a GA where the kind has them.
Import it once in Foxglove (Layouts > Import from file), then open the log.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

from suspga.log import scene
from suspga.vehicles.base import Kind

RESPONSE = "/suspga/response"
LEGEND_ROW_PX = 30  # the viewer's legend row height (Lichtblick 1.10 PlotLegendRow)
PLOTS_PER_TAB = 3  # at 1920 x 1080, each plot of a tab is then about 280 px high
LEGEND_CHAR_PX = 6.2  # the legend's label font, per character
LEGEND_MIN_PX, LEGEND_MAX_PX = 180, 480


def _series(path: str, label: str, line: float = 1.0, *, points: bool = False) -> dict:
    series = {
        "value": path,
        "enabled": True,
        "timestampMethod": "receiveTime",
        "label": label,
        "lineSize": line,
    }
    if points:
        series["showLine"] = False
    return series


COMPARED_LINE = 2.5  # the comparison designs' lines, wider: one near the optimum shows


def legend_width_px(labels: list[str]) -> int:
    """The side legend's width for ``labels``: the longest whole, within limits. The
    viewer splits a legend row between the label and the value at the replay's time
    (equal columns), beside a colour swatch and a menu."""
    longest = max((len(label) for label in labels), default=0)
    return int(min(max(80 + 2 * LEGEND_CHAR_PX * longest, LEGEND_MIN_PX), LEGEND_MAX_PX))


def _plot(
    title: str,
    series: list[tuple],
    x_path: str | None = None,
    *,
    points: bool = False,
    current: bool = False,
    legend: str = "left",
) -> dict:
    """A Plot panel: ``series`` of (message path, label[, line width]), against
    ``x_path`` (a field of the same messages) or, by default, the log time (synced with
    the replay). The legend stands beside the plot (a floating one covers the traces),
    wide enough for its longest label, one row per series (``legend="top"``: above it,
    as tall as its rows, for a narrow panel). ``points``: markers, no
    lines (a dyno's points in time order are not a curve); ``current``: x and y from
    the newest message's arrays (a front at the replay's time)."""
    config = {
        "foxglovePanelTitle": title,  # the key the viewer reads for a panel's header
        "paths": [_series(*item, points=points) for item in series],
        "showLegend": True,
        "showPlotValuesInLegend": True,
        "legendDisplay": legend,
        "sidebarDimension": (
            legend_width_px([item[1] for item in series])
            if legend == "left"
            else LEGEND_ROW_PX * len(series) + 8
        ),
        "showXAxisLabels": True,
        "showYAxisLabels": True,
    }
    if x_path is None:
        config |= {"xAxisVal": "timestamp", "isSynced": True}
    else:
        config |= {
            "xAxisVal": "currentCustom" if current else "custom",
            "xAxisPath": {"value": x_path, "enabled": True},
            "isSynced": False,
        }
    return config


REPLAY = {
    "foxglovePanelTitle": "3D replay of the design (three-quarter view, following the body)",
    "followMode": "follow-position",
    "followTf": "body",
    # frames without labels or parent lines (the world origin is far behind the car)
    "scene": {
        "enableStats": False,
        "transforms": {"showLabel": False, "axisScale": 0.5, "lineWidth": 0},
    },
    # a three-quarter view from the front left: the camera looks across the road at the
    # body, wheels and springs, turned enough to show a full car's roll and both tracks
    "cameraState": {
        "distance": 7,
        "perspective": True,
        "phi": 75,
        "thetaOffset": 30,
        "targetOffset": [0, 0, 0],
    },
    "transforms": {},
    "topics": {scene.STATIC: {"visible": True}, scene.MOVING: {"visible": True}},
    "layers": {
        "grid": {  # on the ground frame, which drives along under the car
            "visible": True,
            "layerId": "foxglove.Grid",
            "frameId": scene.GROUND_FRAME,
            "size": 20,
            "divisions": 20,
        }
    },
}


# a car on linkage corners: its front (left) corner from ahead and a little outboard,
# following its wheel (the body's frame is at the CG, between the axles), so that its
# arms, upright and tie rod are seen swinging between the body and the wheel
LINKAGE_PAIR_REPLAY = {
    **REPLAY,
    "foxglovePanelTitle": "3D replay of the design (the front corner from ahead, following it)",
    "followTf": "front_wheel",
    "cameraState": {
        "distance": 2.8,
        "perspective": True,
        "phi": 72,
        "thetaOffset": 110,
        "targetOffset": [0, -0.1, 0.05],
    },
}


# a linkage quarter car's ride: closer, from ahead of the wheel and a little outboard, so
# that the arms, upright and tie rod are seen swinging between the body and the wheel
LINKAGE_REPLAY = {
    **REPLAY,
    "foxglovePanelTitle": "3D replay of the design (the corner from ahead, following the body)",
    "cameraState": {
        "distance": 2.4,
        "perspective": True,
        "phi": 68,
        "thetaOffset": 110,
        "targetOffset": [0, 0.4, -0.25],
    },
}


def _replay(kind: Kind) -> dict:
    """The 3D panel for a kind: a linkage corner's closer views, else the car's."""
    if not kind.linkage:
        return REPLAY
    if kind.corner_mounts == ("",):
        return LINKAGE_REPLAY
    return LINKAGE_PAIR_REPLAY | {"followTf": f"{kind.corner_mounts[0]}wheel"}


def _progress(algorithm: str, objectives: Sequence[str]) -> dict[str, dict]:
    """The optimiser's two panels, against the simulations run (whole numbers: a
    generation axis of a short run ticks by halves): GA: the best objective on its own
    axis (a mean dominated by penalised designs flattens it), and the population's mean
    and spread; NSGA-II: the hypervolume as a percentage of the reference box, and the
    front at the replay's time, one objective against the other."""
    gen = "/suspga/generation"
    if algorithm == "nsga2":
        front = "/suspga/pareto/front"
        panels = {
            "Plot!hypervolume": _plot(
                "NSGA-II: hypervolume (% of the reference box) against simulations run",
                [(f"{front}.hypervolume_percent", "hypervolume, %")],
                f"{front}.simulations",
                legend="top",
            )
        }
        if len(objectives) >= 2:
            x, y = objectives[:2]
            # a current-custom plot draws the newest message's arrays: the front as the
            # run stood at the replay's time
            panels["Plot!front"] = _plot(
                f"NSGA-II front: {y} against {x}",
                [(f"{front}.points[:].objectives.{y}", y)],
                f"{front}.points[:].objectives.{x}",
                points=True,
                current=True,
                legend="top",
            )
        else:
            panels["Plot!cost"] = _plot(
                "NSGA-II: designs simulated so far, per generation",
                [(f"{front}.simulations", "simulations")],
                f"{front}.generation",
                legend="top",
            )
        return panels
    return {
        "Plot!convergence": _plot(
            "GA: best objective against simulations run",
            [(f"{gen}.best", "best objective")],
            f"{gen}.simulations",
            legend="top",
        ),
        "Plot!spread": _plot(
            "GA: population mean and standard deviation against simulations run",
            [(f"{gen}.mean", "mean objective"), (f"{gen}.std", "standard deviation")],
            f"{gen}.simulations",
            legend="top",
        ),
    }


def _design_label(label: str, genes: Mapping[str, Mapping[str, float]]) -> str:
    """``softer (ks 40,000, cs 10,000)`` when the log's genes are known (the genes in
    which it differs from the best design), else ``softer``."""
    best = genes.get("best", {})
    values = {k: v for k, v in (genes.get(label) or {}).items() if best.get(k) != v}
    if not values:
        return label
    text = ", ".join(
        f"{k} {v:,.0f}" if abs(v) >= 100 else f"{k} {v:.4g}" for k, v in values.items()
    )
    return f"{label} ({text})"


def _road_label(kind: Kind) -> str:
    """What the logged ``road`` is: the centreline under the front axle on a car with
    two wheel paths, the front wheel's road on a car with a rear wheel."""
    if any(t.track for t in kind.tyres):
        return "road, mean of both wheel paths"
    return "road, front wheel" if len(kind.tyres) > 1 else "road"


def _responses(
    kind: Kind, compared: bool, genes: Mapping[str, Mapping[str, float]]
) -> dict[str, dict]:
    """One Plot panel per entry of the kind's plot table: the road behind, then the
    optimum, then the comparison designs on top of it, each named with its genes (a
    comparison design clipped to the bounds can lie close to the optimum)."""
    best = f"{RESPONSE}/best"
    panels = {}
    for plot in kind.plots:
        labels = {name: kind.signal(name).label for name in plot.signals}
        series = [(f"{best}.road", _road_label(kind))] if plot.road else []
        # beside comparison designs, a one-signal plot (its title says which) names
        # the designs only
        short = compared and plot.compared and len(labels) == 1
        series += [
            (f"{best}.{name}", "best design" if short else label) for name, label in labels.items()
        ]
        if compared and plot.compared:
            series += [
                (
                    f"{RESPONSE}/{other}.{name}",
                    _design_label(other, genes) if short else f"{label}, {other}",
                    COMPARED_LINE,
                )
                for other in ("harder", "softer")
                for name, label in labels.items()
            ]
        x_path = f"{best}.{plot.x}" if plot.x else None
        if plot.x:  # a dyno: points, the sign convention in the title
            title = f"{plot.title}; + = extension"
            panels[f"Plot!{plot.key}"] = _plot(title, series, x_path, points=True)
        else:
            panels[f"Plot!{plot.key}"] = _plot(plot.title, series)
    return panels


def _stack(panels: list[str], direction: str = "column") -> str | dict:
    """Panels one above the other (``row``: side by side), equal sizes."""
    if len(panels) == 1:
        return panels[0]
    return {
        "direction": direction,
        "first": panels[0],
        "second": _stack(panels[1:], direction),
        "splitPercentage": 100 / len(panels),
    }


def tabs(kind: Kind) -> list[tuple[str, list[str]]]:
    """The response tabs: (title, the ``Plot!`` ids it stacks), one per plot group in
    the kind's order (the ride, the wheels or axles, each corner's components), at most
    :data:`PLOTS_PER_TAB` plots each (a larger group is split, numbered)."""
    groups: dict[str, list[str]] = {}
    for plot in kind.plots:
        groups.setdefault(plot.group, []).append(f"Plot!{plot.key}")
    out = []
    for title, ids in groups.items():
        parts = [ids[i : i + PLOTS_PER_TAB] for i in range(0, len(ids), PLOTS_PER_TAB)]
        for n, part in enumerate(parts, 1):
            out.append((title if len(parts) == 1 else f"{title} {n}", part))
    return out


def build_layout(
    kind: Kind,
    algorithm: str = "ga",
    genes: Mapping[str, Mapping[str, float]] | None = None,
    objectives: Sequence[str] = (),
) -> dict:
    """The Foxglove layout for a run of ``kind`` with ``algorithm`` (``ga``,
    ``nsga2``): a JSON-able dict. ``genes``: response label (``harder``...) -> the
    design's genes, as a log records them, to name the comparison designs;
    ``objectives``: an NSGA-II run's objectives (the front's axes).

    At 1920 x 1080: the 3D replay over the optimiser's two panels on the left, the
    responses on the right in tabs (the ride, the wheels, each corner), at most three
    plots a tab, every legend beside its plot."""
    progress = _progress(algorithm, objectives)
    compared = kind.comparison is not None and algorithm == "ga"
    responses = _responses(kind, compared, genes or {})
    groups = tabs(kind)
    tab_panel = {
        "activeTabIdx": 0,
        "tabs": [{"title": title, "layout": _stack(ids)} for title, ids in groups],
    }
    return {
        "configById": {
            "3D!replay": _replay(kind),
            **progress,
            **responses,
            "Tab!responses": tab_panel,
        },
        "globalVariables": {},
        "userNodes": {},
        "playbackConfig": {"speed": 1.0},
        "layout": {
            "direction": "row",
            "first": {
                "direction": "column",
                "first": "3D!replay",
                "second": _stack(list(progress), "row"),
                "splitPercentage": 58,
            },
            "second": "Tab!responses",
            "splitPercentage": 40,
        },
    }


# a kinematics log's plots: (title, [(field, label)]), the ground ones where it has them
KINEMATICS_PLOTS = (
    ("camber and toe against travel, deg (camber + top out, toe + in)",
     [("camber_deg", "camber"), ("toe_deg", "toe")]),
    ("caster and kingpin inclination against travel, deg",
     [("caster_deg", "caster"), ("kingpin_deg", "kingpin")]),
    ("motion ratio against travel (spring per wheel travel)", [("motion_ratio", "motion ratio")]),
    ("roll centre height, scrub radius, trail against travel, m",
     [("roll_centre_height_m", "roll centre"), ("scrub_radius_m", "scrub radius"),
      ("trail_m", "trail")]),
)  # fmt: skip


KINEMATICS_LEGEND_PX = 300


def kinematics_layout(row: Mapping[str, object], metadata: Mapping[str, str]) -> dict:
    """The Foxglove layout for a kinematics log (:mod:`suspga.log.linkage`): the linkage
    in 3D (the corner seen from the front, slightly above) beside its K&C curves
    against travel, each curve whole (x: the travel field), the replay's travel where
    Play has it. ``row``: one of its ``/suspga/kinematics`` messages (which fields it
    has); ``metadata``: its ``suspga`` metadata."""
    from suspga.log.linkage import CHASSIS_FRAME, TOPIC

    plots = {}
    for n, (title, series) in enumerate(KINEMATICS_PLOTS):
        present = [(f"{TOPIC}.{key}", label) for key, label in series if row.get(key) is not None]
        if present:
            plot = _plot(title, present, f"{TOPIC}.travel_m")
            # room in the legend for a value's digits beside its short label
            plot["sidebarDimension"] = max(plot["sidebarDimension"], KINEMATICS_LEGEND_PX)
            plots[f"Plot!kinematics{n}"] = plot
    side = float(metadata.get("side", "1"))
    view = {
        "foxglovePanelTitle": f"{Path(metadata.get('file', '')).name} "
        f"({metadata.get('template', '')}): the corner over its travel",
        "followMode": "follow-none",
        "followTf": CHASSIS_FRAME,
        "scene": {"enableStats": False, "transforms": {"showLabel": False, "lineWidth": 0}},
        "cameraState": {
            # the front view (the K&C rig's), a little above the wheel centre's height
            "distance": 2.0, "perspective": True, "phi": 80, "thetaOffset": -90,
            "targetOffset": [0.0, 0.6 * side, 0.1],
        },
        "transforms": {},
        "topics": {scene.STATIC: {"visible": True}, scene.MOVING: {"visible": True}},
        "layers": {"grid": {"visible": True, "layerId": "foxglove.Grid", "frameId": "world",
                            "size": 4, "divisions": 40}},
    }  # fmt: skip
    return {
        "configById": {"3D!linkage": view, **plots},
        "globalVariables": {},
        "userNodes": {},
        "playbackConfig": {"speed": 0.5},
        "layout": {
            "direction": "row",
            "first": "3D!linkage",
            "second": _stack(list(plots)),
            "splitPercentage": 50,
        },
    }
