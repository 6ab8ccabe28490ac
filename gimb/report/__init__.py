"""Reports: the paper's tables and figures regenerated from runs, beside the published values.

- :mod:`gimb.report.values`: the published values (``gimb/data/paper_values.yaml``).
- :mod:`gimb.report.studies`: reading study folders and single result files.
- :mod:`gimb.report.extract`: reproduced numbers from a run's summary and histories.
- :mod:`gimb.report.tables`: cells, deviations, ensemble distributions.
- :mod:`gimb.report.render`: Markdown, CSV and LaTeX.
- :mod:`gimb.report.figures`: the paper's figures (matplotlib, Agg).
- :mod:`gimb.report.document`: REPORT.md and the generated part of REPRODUCTION.md.

A report reads runs that exist; it never runs a simulation.
"""
