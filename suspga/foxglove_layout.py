"""Foxglove layouts for suspga logs, built for what a log holds (an edge helper).

One builder makes the layout of every kind of run: the 3D replay (following the
body), the optimiser's progress (GA: best, mean and spread per generation; NSGA-II:
hypervolume and the best scalar objective per generation) and the responses of the
final design (quarter car: displacement, acceleration, travel and tyre force, beside
the harder and softer designs after a GA; half car: heave and pitch, seat and CG
acceleration, front and rear travel). Import it once in Foxglove (Layouts > Import
from file), then open the log.
"""

from __future__ import annotations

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


def _responses(kind: str, compared: bool) -> dict[str, dict]:
    best = f"{RESPONSE}/best"
    if kind == "half_car":
        return {
            "Plot!body": _plot(
                "Heave (m) and pitch (rad, nose down) of the design",
                [(f"{best}.heave", "heave"), (f"{best}.pitch", "pitch"), (f"{best}.road", "road")],
            ),
            "Plot!acceleration": _plot(
                "Seat and CG vertical acceleration (m/s^2)",
                [(f"{best}.seat_acc", "seat"), (f"{best}.heave_acc", "CG")],
            ),
            "Plot!travel": _plot(
                "Suspension travel (m), front and rear",
                [(f"{best}.front_travel", "front"), (f"{best}.rear_travel", "rear")],
            ),
        }
    others = [("harder", "harder"), ("softer", "softer")] if compared else []
    suffix = ": optimum, harder, softer" if compared else " of the design"
    return {
        "Plot!displacement": _plot(
            f"Body displacement z1 (m){suffix}",
            [(f"{best}.z1", "optimum")]
            + [(f"{RESPONSE}/{o}.z1", label) for o, label in others]
            + [(f"{best}.road", "road")],
        ),
        "Plot!acceleration": _plot(
            f"Body acceleration (m/s^2){suffix}",
            [(f"{best}.z1_acc", "optimum")]
            + [(f"{RESPONSE}/{o}.z1_acc", label) for o, label in others],
        ),
        "Plot!travel": _plot(
            "Suspension travel (m) and tyre force change (N) of the optimum",
            [(f"{best}.travel", "travel"), (f"{best}.tire_force", "tyre force")],
        ),
    }


def build_layout(kind: str = "quarter_car", algorithm: str = "ga") -> dict:
    """The Foxglove layout for a run of ``kind`` (``quarter_car``, ``half_car``) with
    ``algorithm`` (``ga``, ``nsga2``): a JSON-able dict."""
    progress = _progress(algorithm)
    responses = _responses(kind, compared=kind == "quarter_car" and algorithm == "ga")
    p1, p2 = progress
    r1, r2, r3 = responses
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
            "second": {
                "direction": "column",
                "first": r1,
                "second": {"direction": "column", "first": r2, "second": r3},
                "splitPercentage": 34,
            },
            "splitPercentage": 50,
        },
    }
