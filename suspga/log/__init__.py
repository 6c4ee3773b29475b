"""Run logs: one MCAP file per run, for Foxglove and for the report.

- :mod:`~suspga.log.schema`: topics, JSON schemas, the log's version;
- :mod:`~suspga.log.writer`: the writer, an optimiser callback that flushes every
  generation (a killed run leaves a readable log);
- :mod:`~suspga.log.scene`: the 3D replay drawn from a kind's rig;
- :mod:`~suspga.log.reader`: reading a log back, CRCs checked;
- :mod:`~suspga.log.layout`: the Foxglove layout fitted to what a log holds.
"""
