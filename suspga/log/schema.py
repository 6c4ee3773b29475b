"""What a run log holds: its topics, their JSON schemas and the log's version.

Every schema is one the Foxglove/Lichtblick viewer parses (its
``packages/mcap-support/src/parseJsonSchema.ts``): one ``type`` string per property,
``items`` on every array, no arrays of arrays. A value that may be missing (a failed
design's objective) is left out of the message rather than written as null.

Versions: 3 (this one) as above; 2 recorded the vehicle kind and the version in the
``suspga`` metadata record and shaped the response schema after the kind's signal
table (``Kind.signals``), with nullable types and nested arrays; 1 (no
``schema_version``) recorded no kind. All three are read.
"""

from __future__ import annotations

from suspga.vehicles.base import Kind

SCHEMA_VERSION = 3
METADATA = "suspga"  # the metadata record's name

_NUMBER = {"type": "number"}
_GENES = {"type": "object", "additionalProperties": {"type": "number"}}
SCHEMAS: dict[str, dict] = {
    "suspga.Generation": {
        "title": "suspga.Generation",
        "description": "Statistics of one GA generation (objective over finite values).",
        "type": "object",
        "properties": {
            "generation": {"type": "integer"},
            "best": _NUMBER,
            "mean": _NUMBER,
            "std": _NUMBER,
            "evaluations": {"type": "integer", "description": "requested, cumulative"},
            "simulations": {"type": "integer", "description": "rollouts run, cumulative"},
            "elapsed_s": _NUMBER,
            "rounds": {
                "type": "integer",
                "description": "sequential evaluation rounds, cumulative (absent in older logs)",
            },
            "polish": {
                "type": "boolean",
                "description": (
                    "a polish round's generation: the final polish, or a wide run's"
                    " check of a stall (absent in older logs)"
                ),
            },
            "best_genes": _GENES,
        },
    },
    "suspga.Individual": {
        "title": "suspga.Individual",
        "description": "One evaluated design. Metrics in SI units; a failed design has no "
        "objective and null metrics.",
        "type": "object",
        "properties": {
            "generation": {"type": "integer"},
            "index": {"type": "integer"},
            "genes": _GENES,
            "objective": {"type": "number", "description": "absent when the design failed"},
            "metrics": {"type": "object", "additionalProperties": {"type": "number"}},
            "cached": {"type": "boolean"},
            "failure": {"type": "string", "description": "why it failed; absent if it did not"},
        },
    },
}
SCHEMAS["suspga.GAState"] = {
    "title": "suspga.GAState",
    "description": "The GA's state after a generation, to resume the run from the log.",
    "type": "object",
    "properties": {
        "generation": {"type": "integer"},
        "population": {
            "type": "array",
            "items": {
                "type": "object",
                "properties": {
                    "genes": {"type": "array", "items": _NUMBER},
                    "objective": {"type": "number", "description": "absent when not finite"},
                },
            },
        },
        "rng_state": {"type": "string", "description": "JSON of numpy bit_generator.state"},
    },
}
_POINT = {
    "type": "object",
    "properties": {"genes": _GENES, "objectives": _GENES},
}
SCHEMAS["suspga.Front"] = {
    "title": "suspga.Front",
    "description": "An NSGA-II generation's Pareto front (feasible, non-dominated), SI units.",
    "type": "object",
    "properties": {
        "generation": {"type": "integer"},
        "objectives": {"type": "array", "items": {"type": "string"}},
        "hypervolume": _NUMBER,
        "hypervolume_percent": {
            **_NUMBER,
            "description": "the hypervolume as % of the box from the origin to the reference",
        },
        "reference": {"type": "array", "items": _NUMBER},
        "evaluations": {"type": "integer"},
        "simulations": {"type": "integer"},
        "elapsed_s": _NUMBER,
        "points": {"type": "array", "items": _POINT},
        "weighted_optimum": {
            "type": "object",
            "description": "final front only, when the polish ran",
            "properties": {
                "design": _GENES,
                "objectives": _GENES,
                "objective": _NUMBER,
                "simulations": {"type": "integer"},
            },
        },
        "constraints": {
            "type": "array",
            "description": "final front only",
            "items": {
                "type": "object",
                "properties": {
                    "metric": {"type": "string"},
                    "min": {"type": "number", "description": "absent: no lower bound"},
                    "max": {"type": "number", "description": "absent: no upper bound"},
                },
            },
        },
    },
}
TOPICS = {
    "/suspga/generation": "suspga.Generation",
    "/suspga/pareto/front": "suspga.Front",
    "/suspga/pareto/final": "suspga.Front",
    "/suspga/state": "suspga.GAState",
    "/suspga/individual": "suspga.Individual",
    "/suspga/response/improvement": "suspga.Response",
    "/suspga/response/best": "suspga.Response",
    "/suspga/response/harder": "suspga.Response",
    "/suspga/response/softer": "suspga.Response",
}


def response_schema(kind: Kind) -> dict:
    """The ``suspga.Response`` schema of a kind: one sample of a design's response."""
    return {
        "title": "suspga.Response",
        "description": f"One sample of a {kind.name} design's response, from static "
        "equilibrium (SI units).",
        "type": "object",
        "properties": {
            "label": {"type": "string"},
            "generation": {"type": "integer"},
            "genes": _GENES,
            "t": {"type": "number", "description": "simulation time, s"},
            **{
                s.name: {"type": "number", "description": f"{s.label}, {s.unit}"}
                for s in kind.signals
            },
            "road": {"type": "number", "description": "road elevation under the front tyre, m"},
        },
    }


# the non-signal fields of a response sample
RESPONSE_LABELS = ("label", "generation", "genes")
