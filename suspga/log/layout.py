"""Foxglove layouts for suspga logs, built for what a log holds (an edge helper).

One builder makes the layout of every kind of run: the 3D replay (following the
body), the optimiser's progress (GA: best, mean and spread per generation; NSGA-II:
hypervolume and the best scalar objective per generation) and one plot per entry of
the vehicle kind's plot table (``Kind.plots``), with the harder and softer designs
beside the optimum after a GA where the kind has them. Import it once in Foxglove
(Layouts > Import from file), then open the log.
"""

from __future__ import annotations

from suspga.vehicles.base import Kind

RESPONSE = "/suspga/response"


def _series(path: str, label: str) -> dict:
    return {"value": path, "enabled": True, "timestampMethod": "receiveTime", "label": label}


def _plot(title: str, series: list[tuple[str, str]], x_path: str | None = None) -> dict:
    """A Plot panel: ``series`` of (message path, label), against ``x_path`` (a field
    of the same messages) or, by default, the log time (synced with the replay)."""
    config = {
        "title": title,
        "paths": [_series(p, label) for p, label in series],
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
    "followMode": "follow-position",
    "followTf": "body",
    "scene": {"enableStats": False},
    "cameraState": {
        "distance": 8,
        "perspective": True,
        "phi": 70,
        "thetaOffset": 90,
        "targetOffset": [0, 0, 0],
    },
    "transforms": {},
    "topics": {"/scene": {"visible": True}},
    "layers": {
        "grid": {
            "visible": True,
            "layerId": "foxglove.Grid",
            "frameId": "world",
            "size": 50,
            "divisions": 50,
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
            "Plot!convergence": _plot(
                "Best and mean single objective per generation",
                [(f"{gen}.best", "best"), (f"{gen}.mean", "mean")],
                f"{gen}.generation",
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


def _responses(kind: Kind, compared: bool) -> dict[str, dict]:
    """One Plot panel per entry of the kind's plot table."""
    best = f"{RESPONSE}/best"
    panels = {}
    for plot in kind.plots:
        labels = {name: kind.signal(name).label for name in plot.signals}
        series = [(f"{best}.{name}", label) for name, label in labels.items()]
        if compared and plot.compared:
            series += [
                (f"{RESPONSE}/{other}.{name}", f"{label}, {other}")
                for other in ("harder", "softer")
                for name, label in labels.items()
            ]
        if plot.road:
            series.append((f"{best}.road", "road"))
        panels[f"Plot!{plot.key}"] = _plot(plot.title, series)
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


def build_layout(kind: Kind, algorithm: str = "ga") -> dict:
    """The Foxglove layout for a run of ``kind`` with ``algorithm`` (``ga``,
    ``nsga2``): a JSON-able dict."""
    progress = _progress(algorithm)
    responses = _responses(kind, compared=kind.comparison is not None and algorithm == "ga")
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
