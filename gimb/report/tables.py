"""Tables of reproduced values beside the paper's: cells, deviations, distributions.

:func:`build_table` groups the runs of a study into the rows of a paper table
(the rows whose ``match`` a run satisfies; runs that match no printed row get a
row of their own, labelled by the table's row key), and fills every column with
the reproduced value, the paper's value, the deviation and the paper's flag.
A row made of several runs (an ensemble, as Table 6 needs) is a distribution:
mean, standard deviation, range, and how many standard deviations the paper's
value lies from the mean.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from gimb.report.extract import extract
from gimb.report.studies import MissingSource, Record, Study, load_run, load_study, matches
from gimb.report.values import Column, PaperCell, PaperTable

#: Agreement of a reproduced value with the printed one.
ROUNDS = "rounds"            # rounds to the printed value
LAST_DIGIT = "last digit"    # within one unit of the last printed digit
DIFFERS = "differs"
IN_RANGE = "in range"        # ensembles: the printed value lies within the ensemble's range
OUT_OF_RANGE = "out of range"


@dataclass(frozen=True)
class Distribution:
    """Ensemble statistics of one cell (``std`` is the sample standard deviation)."""

    n: int
    mean: float
    std: float
    min: float
    max: float

    @classmethod
    def of(cls, values) -> "Distribution":
        a = np.asarray(values, dtype=float)
        return cls(n=len(a), mean=float(a.mean()), std=float(a.std(ddof=1)) if len(a) > 1 else 0.0,
                   min=float(a.min()), max=float(a.max()))


@dataclass(frozen=True)
class Cell:
    """One cell: gimb's value (SI units), the paper's, and how they compare."""

    column: Column
    reproduced: float | None
    paper: PaperCell | None = None
    distribution: Distribution | None = None

    @property
    def compared(self) -> float | None:
        """The reproduced value as the paper's number is to be read (its magnitude, if so flagged)."""
        if self.reproduced is None:
            return None
        if self.paper is not None and self.paper.compare == "magnitude":
            return abs(self.reproduced)
        return self.reproduced

    @property
    def deviation(self) -> float | None:
        """Reproduced minus paper, SI units."""
        if self.compared is None or self.paper is None:
            return None
        return self.compared - self.paper.value

    @property
    def relative_deviation(self) -> float | None:
        """Deviation over the paper's magnitude (``None`` when the paper prints 0)."""
        d = self.deviation
        if d is None or self.paper.value == 0:
            return None
        return d / abs(self.paper.value)

    @property
    def spread(self) -> bool:
        """Whether the ensemble varies beyond round-off (a 5-mode Table 6 ensemble need not)."""
        d = self.distribution
        return d is not None and d.n > 1 and d.std > 1e-8 * max(abs(d.mean), 1e-300)

    @property
    def sigmas(self) -> float | None:
        """Paper minus ensemble mean, in ensemble standard deviations (``None`` without spread)."""
        if not self.spread or self.paper is None:
            return None
        return -self.deviation / self.distribution.std

    @property
    def agreement(self) -> str | None:
        if self.deviation is None:
            return None
        unit = self.paper.resolution(self.column.scale)
        slack = 1e-9 * max(unit, abs(self.paper.value))
        if self.spread:
            lo, hi = sorted((self.distribution.min, self.distribution.max))
            if self.paper.compare == "magnitude":
                lo, hi = sorted((abs(lo), abs(hi))) if lo * hi > 0 else (0.0, max(abs(lo), abs(hi)))
            inside = lo - unit / 2 - slack <= self.paper.value <= hi + unit / 2 + slack
            return IN_RANGE if inside else OUT_OF_RANGE
        if self.column.kind == "count":
            return ROUNDS if round(self.compared) == round(self.paper.value) else DIFFERS
        d = abs(self.deviation)
        if d <= unit / 2 + slack:
            return ROUNDS
        if d <= unit + slack:
            return LAST_DIGIT
        return DIFFERS

    @property
    def flag(self):
        return self.paper.flag if self.paper is not None else None


@dataclass(frozen=True)
class TableRow:
    key: str
    label: str
    cells: tuple[Cell, ...]
    n_runs: int


@dataclass(frozen=True)
class BuiltTable:
    """A paper table filled from runs: rows, and what it was built from or missed."""

    table: PaperTable
    rows: tuple[TableRow, ...]
    sources: tuple[str, ...] = ()
    missing: tuple[MissingSource, ...] = ()
    notes: tuple[str, ...] = field(default_factory=tuple)

    def cells(self):
        for row in self.rows:
            for cell in row.cells:
                yield row, cell


def _label(value) -> str:
    if isinstance(value, float):
        return f"{value:g}"
    return str(value)


def _extra_row_key(table: PaperTable, r: Record, group_by: tuple[str, ...] | None) -> tuple[str, str]:
    # Runs are pooled only over the table's ensemble axis: two runs that differ in
    # any other swept value are different rows, not members of one distribution.
    keys = group_by or tuple(k for k in sorted(r.params) if k != table.ensemble) or \
        ((table.row_key,) if table.row_key else ())
    parts = [(k, r.value(k)) for k in keys]
    if len(parts) == 1:
        return f"{parts[0][0]}={parts[0][1]!r}", _label(parts[0][1])
    return repr(parts), ", ".join(f"{k.split('.')[-1]}={_label(v)}" for k, v in parts)


def _cell(table: PaperTable, column: Column, row_source, per, paper: PaperCell | None,
          group: list[Record]) -> Cell:
    values = [v for v in (extract(r, row_source, per) for r in group) if v is not None and math.isfinite(v)]
    if not values:
        return Cell(column, None, paper)
    if len(values) == 1 and not (table.ensemble and len(group) > 1):
        return Cell(column, values[0], paper)
    dist = Distribution.of(values)
    return Cell(column, dist.mean, paper, dist)


def build_table(table: PaperTable, records: list[Record], *, sources=(), missing=(),
                group_by: tuple[str, ...] | None = None, notes=()) -> BuiltTable:
    """Fill ``table`` from ``records`` (the runs of its study and its single runs).

    Parameters
    ----------
    table : PaperTable
        Columns, printed rows and their ``match`` rules.
    records : list of Record
        Done runs; each goes to the first printed row it matches (a row without
        ``match`` takes every run), or to a row of its own keyed by
        ``group_by`` (default: the swept parameters other than the table's
        ensemble axis, else the table's row key).
    """
    groups: dict[str, list[Record]] = {r.key: [] for r in table.rows}
    extra: dict[str, tuple[str, list[Record]]] = {}
    for rec in records:
        placed = False
        for row in table.rows:
            if not row.match or matches(rec, row.match):
                groups[row.key].append(rec)
                placed = True
                if row.match:
                    break
        if not placed:
            key, label = _extra_row_key(table, rec, group_by)
            extra.setdefault(key, (label, []))[1].append(rec)

    rows = []
    for row in table.rows:
        group = groups[row.key]
        cells = tuple(_cell(table, c, row.source_for(c), row.per, row.cells.get(c.key), group)
                      for c in table.columns)
        rows.append(TableRow(row.key, row.label, cells, len(group)))
    for key, (label, group) in extra.items():
        cells = tuple(_cell(table, c, c.source, None, None, group) for c in table.columns)
        rows.append(TableRow(key, label, cells, len(group)))
    return BuiltTable(table, tuple(rows), tuple(sources), tuple(missing), tuple(notes))


def gather(table: PaperTable, runs_dir="runs", study_path=None, group_by=None) -> BuiltTable:
    """Read the study and single runs ``table`` needs and build it; what is missing is listed.

    ``study_path`` reports the table from any study with the same columns
    (the table's own single runs are then left out).
    """
    from pathlib import Path

    records: list[Record] = []
    sources, missing, notes = [], [], []
    study_name = table.study
    if study_path is not None:
        study_name = Path(study_path).name
    if study_name is not None:
        path = Path(study_path) if study_path is not None else Path(runs_dir) / study_name
        try:
            study: Study = load_study(path, study_name)
        except MissingSource as exc:
            missing.append(exc)
        else:
            records += study.records
            sources.append(f"study {path} ({len(study.records)} runs done"
                           + (f", {study.n_failed} failed" if study.n_failed else "")
                           + (f", {study.n_pending} pending" if study.n_pending else "") + ")")
    if study_path is None:
        for name in table.runs:
            try:
                rec = load_run(name, runs_dir)
            except MissingSource as exc:
                missing.append(exc)
            else:
                records.append(rec)
                sources.append(f"run {rec.result}")
    return build_table(table, records, sources=sources, missing=missing, notes=notes,
                       group_by=tuple(group_by) if group_by else None)
