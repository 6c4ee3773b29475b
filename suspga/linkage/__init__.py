"""Linkage corners: a double wishbone or a MacPherson strut built from hardpoints
(:mod:`.hardpoints`: Chrono::Vehicle JSON or YAML); their geometric kinematics is
``suspga.reference.linkage``."""
