"""suspga: MuJoCo-backed vehicle suspension design study.

The Python front door (:mod:`suspga.api`)::

    import suspga

    scenario = suspga.load("scenarios/paper_pa42.yaml")
    result = suspga.optimize(scenario, seed=3)
    print(result.best, result.objective)

The folders are the data flow: ``config`` (scenario YAML -> Scenario) -> ``roads`` +
``vehicles`` (one module per kind) -> ``sim`` (model builder, rollout, evaluation) ->
``ride`` (comfort, statistics, objectives) -> ``optim`` (GA, NSGA-II) -> ``study`` ->
``log`` (MCAP, Foxglove) -> ``report`` (figures); ``reference`` holds the independent
references the numbers are checked against. ``api`` is the front door; ``cli`` is the
terminal edge over it.
"""

__version__ = "0.1.0"

from typing import TYPE_CHECKING

from suspga.errors import InputError

__all__ = [
    "InputError",
    "Result",
    "Simulation",
    "__version__",
    "edit",
    "load",
    "optimize",
    "read_log",
    "resume",
    "simulate",
]

if TYPE_CHECKING:
    from suspga.api import Result, Simulation, edit, load, optimize, read_log, resume, simulate


def __getattr__(name: str) -> object:
    """The front door's names, imported on first use: ``import suspga.config`` (or any
    one room) loads no simulator or optimiser it does not need."""
    if name in __all__:
        from suspga import api

        return getattr(api, name)
    raise AttributeError(f"module 'suspga' has no attribute {name!r}")
