"""Foxglove layouts for suspga logs, built for what a log holds (an edge helper).

One builder makes the layout of every kind of run: the 3D replay (following the
body), the optimiser's progress (GA: best, mean and spread per generation; NSGA-II:
the front's hypervolume and the simulations run, per generation) and one plot per entry of
the vehicle kind's plot table (``Kind.plots``), with the harder and softer designs
beside the optimum after a GA where the kind has them. Import it once in Foxglove
(Layouts > Import from file), then open the log.
"""

from __future__ import annotations

from collections.abc import Mapping

from suspga.log import scene
from suspga.vehicles.base import Kind

RESPONSE = "/suspga/response"


def _series(path: str, label: str, line: float = 1.0) -> dict:
    return {
        "value": path,
        "enabled": True,
        "timestampMethod": "receiveTime",
        "label": label,
        "lineSize": line,
    }


COMPARED_LINE = 2.5  # the comparison designs' lines, wider: one near the optimum shows


def _plot(title: str, series: list[tuple], x_path: str | None = None) -> dict:
    """A Plot panel: ``series`` of (message path, label[, line width]), against
    ``x_path`` (a field of the same messages) or, by default, the log time (synced with
    the replay)."""
    config = {
        "foxglovePanelTitle": title,  # the key the viewer reads for a panel's header
        "paths": [_series(*item) for item in series],
        "showLegend": True,
    }
    if x_path is None:
        config |= {"xAxisVal": "timestamp", "isSynced": True}
    else:
        config |= {
            "xAxisVal": "custom",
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


def _progress(algorithm: str) -> dict[str, dict]:
    gen = "/suspga/generation"
    if algorithm == "nsga2":
        front = "/suspga/pareto/front"
        return {
            "Plot!hypervolume": _plot(
                "NSGA-II: hypervolume of the front per generation",
                [(f"{front}.hypervolume", "hypervolume")],
                f"{front}.generation",
            ),
            # no "best" single objective here: NSGA-II does not minimise it, and the
            # population's lowest one rises when the front spreads
            "Plot!cost": _plot(
                "NSGA-II: designs simulated so far, per generation",
                [(f"{front}.simulations", "simulations")],
                f"{front}.generation",
            ),
        }
    return {
        "Plot!convergence": _plot(
            "GA convergence: best and mean objective per generation",
            [(f"{gen}.best", "best"), (f"{gen}.mean", "mean")],
            f"{gen}.generation",
        ),
        "Plot!spread": _plot(
            "GA convergence: standard deviation per generation",
            [(f"{gen}.std", "std")],
            f"{gen}.generation",
        ),
    }


def _design_label(label: str, genes: Mapping[str, Mapping[str, float]]) -> str:
    """``softer (ks 40,000, cs 10,000)`` when the log's genes are known, else ``softer``."""
    values = genes.get(label)
    if not values:
        return label
    text = ", ".join(
        f"{k} {v:,.0f}" if abs(v) >= 100 else f"{k} {v:.4g}" for k, v in values.items()
    )
    return f"{label} ({text})"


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
        series = [(f"{best}.road", "road")] if plot.road else []
        series += [(f"{best}.{name}", label) for name, label in labels.items()]
        if compared and plot.compared:
            series += [
                (
                    f"{RESPONSE}/{other}.{name}",
                    f"{label}, {_design_label(other, genes)}",
                    COMPARED_LINE,
                )
                for other in ("harder", "softer")
                for name, label in labels.items()
            ]
        x_path = f"{best}.{plot.x}" if plot.x else None
        panels[f"Plot!{plot.key}"] = _plot(plot.title, series, x_path)
    return panels


def _stack(panels: list[str]) -> str | dict:
    """Panels one above the other, equal heights."""
    if len(panels) == 1:
        return panels[0]
    return {
        "direction": "column",
        "first": panels[0],
        "second": _stack(panels[1:]),
        "splitPercentage": 100 / len(panels),
    }


def build_layout(
    kind: Kind,
    algorithm: str = "ga",
    genes: Mapping[str, Mapping[str, float]] | None = None,
) -> dict:
    """The Foxglove layout for a run of ``kind`` with ``algorithm`` (``ga``,
    ``nsga2``): a JSON-able dict. ``genes``: response label (``harder``...) -> the
    design's genes, as a log records them, to name the comparison designs."""
    progress = _progress(algorithm)
    compared = kind.comparison is not None and algorithm == "ga"
    responses = _responses(kind, compared, genes or {})
    p1, p2 = progress
    return {
        "configById": {"3D!replay": REPLAY, **progress, **responses},
        "globalVariables": {},
        "userNodes": {},
        "playbackConfig": {"speed": 1.0},
        "layout": {
            "direction": "row",
            "first": {
                "direction": "column",
                "first": "3D!replay",
                "second": {"direction": "row", "first": p1, "second": p2, "splitPercentage": 60},
                "splitPercentage": 55,
            },
            "second": _stack(list(responses)),
            "splitPercentage": 50,
        },
    }
