"""suspga: MuJoCo-backed vehicle suspension design study.

The folders are the data flow: ``config`` (scenario YAML -> Scenario) -> ``roads`` +
``vehicles`` (one module per kind) -> ``sim`` (model builder, rollout, evaluation) ->
``ride`` (comfort, statistics, objectives) -> ``optim`` (GA, NSGA-II) -> ``study`` ->
``log`` (MCAP, Foxglove) -> ``report`` (figures). ``cli`` is the terminal edge.
"""

__version__ = "0.1.0"
