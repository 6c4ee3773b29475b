"""The Foxglove layout at the screen size users open it on (1920 x 1080), panel by
panel, as the viewer (Lichtblick 1.10.8) lays it out: mosaic splits by percentage, a
tab bar above a tab's panels, a toolbar above each panel, a side legend of one 30 px
row per series. Every plot must show its whole legend beside (not over) its traces
and be tall enough to read."""

from __future__ import annotations

import pytest

from suspga.control import ControlSpec
from suspga.control import compose as control
from suspga.log import layout as foxglove_layout
from suspga.vehicles import KINDS
from suspga.vehicles.components import CornerSpec, compose

SCREEN = (1920, 1080)
SIDEBAR_PX = 320  # the viewer's left sidebar, open when it first starts
APP_BAR_PX = 44  # the viewer's top bar
PLAYBACK_PX = 72  # the playback bar under the panels
TAB_BAR_PX = 36  # a Tab panel's tab strip
TOOLBAR_PX = 30  # a panel's title bar
READABLE_PX = 200  # the least plot height (title bar excluded) that reads: 5+ ticks
LEGEND_ROW_PX = 30  # one series' legend row


def rectangles(node, x, y, w, h, configs, out):
    """Panel id -> (x, y, width, height) in px, tabs' contents included (each tab
    laid out in the tab panel's area below its tab strip)."""
    if isinstance(node, str):
        out[node] = (x, y, w, h)
        if node.startswith("Tab!"):
            for tab in configs[node]["tabs"]:
                rectangles(tab["layout"], x, y + TAB_BAR_PX, w, h - TAB_BAR_PX, configs, out)
        return out
    share = node.get("splitPercentage", 50) / 100
    if node["direction"] == "row":
        rectangles(node["first"], x, y, w * share, h, configs, out)
        rectangles(node["second"], x + w * share, y, w * (1 - share), h, configs, out)
    else:
        rectangles(node["first"], x, y, w, h * share, configs, out)
        rectangles(node["second"], x, y + h * share, w, h * (1 - share), configs, out)
    return out


def screen(layout: dict) -> dict[str, tuple[float, float, float, float]]:
    width, height = SCREEN
    area = height - APP_BAR_PX - PLAYBACK_PX
    return rectangles(
        layout["layout"], SIDEBAR_PX, APP_BAR_PX, width - SIDEBAR_PX, area,
        layout["configById"], {},
    )  # fmt: skip


def nonlinear(kind):
    """The kind with every corner's full set of components (most plots per corner)."""
    spec = CornerSpec(damper="bilinear", spring="progressive", bump_stop=True, lift_off=True)
    return compose(kind, tuple((c.prefix, spec) for c in kind.corners))


def controlled(kind):
    """The kind with a controller on every corner (the kinds that take one)."""
    spec = ControlSpec("skyhook", 500.0)
    return control.compose(kind, tuple((c.prefix, spec) for c in kind.corners))


CONTROLLED = ("quarter_car", "half_car", "full_car")
CASES = [
    (name, algorithm, parts)
    for name in sorted(KINDS)
    for algorithm in ("ga", "nsga2")
    for parts in ("passive", "components", *(("control",) if name in CONTROLLED else ()))
]


def kind_with(name: str, parts: str):
    kind = KINDS[name]
    return {"passive": kind, "components": nonlinear(kind), "control": controlled(kind)}[parts]


@pytest.mark.parametrize(("name", "algorithm", "parts"), CASES)
def test_every_plot_shows_its_whole_legend_beside_its_traces(name, algorithm, parts):
    kind = kind_with(name, parts)
    genes = {"harder": {"ks": 120000.0, "cs": 80000.0}, "softer": {"ks": 40000.0, "cs": 5000.0}}
    layout = foxglove_layout.build_layout(kind, algorithm, genes, ("wk_rms_seat_accel", "x"))
    placed = screen(layout)
    plots = {k: v for k, v in layout["configById"].items() if k.startswith("Plot!")}
    assert plots and set(plots) <= set(placed), "every plot is placed"
    for panel_id, config in plots.items():
        _, _, width, height = placed[panel_id]
        inner = height - TOOLBAR_PX
        series = config["paths"]
        assert config["legendDisplay"] in ("left", "top"), f"{panel_id}: a floating legend"
        assert config["showLegend"], panel_id
        assert inner >= READABLE_PX, f"{panel_id}: {inner:.0f} px high"
        legend = config["sidebarDimension"]
        if config["legendDisplay"] == "left":
            rows = inner // LEGEND_ROW_PX
            longest = max(len(s["label"]) for s in series)
            # label and value columns share the row: twice the label (6 px a character)
            assert legend >= min(80 + 2 * 6 * longest, foxglove_layout.LEGEND_MAX_PX), panel_id
            assert width - legend >= 0.5 * width, f"{panel_id}: the legend takes half the plot"
        else:  # above the plot, one row per series
            rows = legend // LEGEND_ROW_PX
            assert inner - legend >= READABLE_PX - 40, f"{panel_id}: {inner - legend:.0f} px"
        assert rows >= len(series), f"{panel_id}: legend shows {rows} of {len(series)}"


@pytest.mark.parametrize(
    ("name", "parts"),
    [(n, "components") for n in sorted(KINDS)] + [(n, "control") for n in CONTROLLED],
)
def test_tabs_group_the_plots_and_hold_every_one_once(name, parts):
    kind = kind_with(name, parts)
    layout = foxglove_layout.build_layout(kind, "ga")
    tabs = layout["configById"]["Tab!responses"]["tabs"]
    held = []
    for tab in tabs:
        ids = list(rectangles(tab["layout"], 0, 0, 1, 1, {}, {}))
        assert ids, f"{tab['title']}: an empty tab"
        assert len(ids) <= foxglove_layout.PLOTS_PER_TAB, (tab["title"], len(ids))
        if tab["title"].lower().endswith("control"):  # a corner's control tab: its own plots
            prefix = tab["title"].lower()[: -len("control")].strip().replace(" ", "_")
            expected = f"Plot!{prefix + '_' if prefix else ''}control_"
            assert all(i.startswith(expected) for i in ids), (tab["title"], ids)
        held += ids
    assert sorted(held) == sorted(f"Plot!{p.key}" for p in kind.plots)
    titles = [t["title"] for t in tabs]
    assert len(set(titles)) == len(titles)
    # the corners' components get a tab each, named after the corner
    for corner in kind.corners:
        if corner.prefix:
            name = corner.prefix.rstrip("_").replace("_", " ")
            assert any(t.lower().startswith(name) for t in titles), (name, titles)


def test_a_dyno_draws_points_and_says_its_sign_convention():
    kind = nonlinear(KINDS["quarter_car"])
    dyno = foxglove_layout.build_layout(kind, "ga")["configById"]["Plot!dyno"]
    assert all(p.get("showLine") is False for p in dyno["paths"])
    assert "+ = extension" in dyno["foxglovePanelTitle"]


def test_the_progress_panels_read_whole_numbers_and_progress():
    ga = foxglove_layout.build_layout(KINDS["quarter_car"], "ga")["configById"]
    # the best on its own axis, not under a mean of penalised designs
    assert [p["value"] for p in ga["Plot!convergence"]["paths"]] == ["/suspga/generation.best"]
    for key in ("Plot!convergence", "Plot!spread"):
        assert ga[key]["xAxisPath"]["value"] == "/suspga/generation.simulations"
    nsga = foxglove_layout.build_layout(KINDS["half_car"], "nsga2", {}, ("a", "b"))["configById"]
    assert nsga["Plot!hypervolume"]["paths"][0]["value"].endswith(".hypervolume_percent")
    front = nsga["Plot!front"]
    assert front["xAxisVal"] == "currentCustom"
    assert front["xAxisPath"]["value"].endswith("points[:].objectives.a")


def test_a_two_track_road_trace_says_which_road_it_is():
    layout = foxglove_layout.build_layout(KINDS["full_car"], "nsga2")["configById"]
    labels = [p["label"] for p in layout["Plot!heave"]["paths"]]
    assert labels[0] == "road, mean of both wheel paths"
    half = foxglove_layout.build_layout(KINDS["half_car"], "nsga2")["configById"]
    assert half["Plot!heave"]["paths"][0]["label"] == "road, front wheel"
