"""The paper's published values (``gimb/data/paper_values.yaml``) as frozen objects.

A :class:`PaperTable` knows its columns (label, SI unit, display scale, where gimb's
value comes from), its rows (which runs they describe and the printed cells), the
study and single runs it is reproduced from, and the unstated choices gimb makes.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

import yaml


@dataclass(frozen=True)
class Flag:
    """Why a printed value is inconsistent, and where the evidence is."""

    reason: str
    evidence: str


@dataclass(frozen=True)
class PaperCell:
    """One printed number: SI ``value`` and the ``printed`` string as the paper shows it."""

    value: float
    printed: str
    flag: Flag | None = None
    compare: str = "signed"  # or "magnitude"

    def resolution(self, scale: float) -> float:
        """One unit of the last printed digit, in SI units (``scale`` is the column's)."""
        return last_digit_unit(self.printed) * scale


@dataclass(frozen=True)
class Column:
    key: str
    label: str
    unit: str
    scale: float = 1.0
    unit_label: str | None = None
    source: str | None = None
    kind: str = "real"  # real | count | ratio

    @property
    def heading(self) -> str:
        unit = self.unit_label or self.unit
        return self.label if unit in ("1", "") else f"{self.label} ({unit})"


@dataclass(frozen=True)
class Row:
    key: str
    label: str
    match: dict
    cells: dict[str, PaperCell]
    source: str | None = None
    sources: dict[str, str] = field(default_factory=dict)
    per: str | None = None

    def source_for(self, column: Column) -> str | None:
        return self.sources.get(column.key) or self.source or column.source


@dataclass(frozen=True)
class PaperTable:
    key: str
    title: str
    columns: tuple[Column, ...]
    rows: tuple[Row, ...]
    row_header: str = ""
    study: str | None = None
    runs: tuple[str, ...] = ()
    row_key: str | None = None
    ensemble: str | None = None
    choices: tuple[str, ...] = ()

    @property
    def name(self) -> str:
        return f"Table {self.key}" if self.key.isdigit() else self.key.replace("section", "Section ")

    def column(self, key: str) -> Column:
        return next(c for c in self.columns if c.key == key)

    def flags(self) -> list[tuple[Row, Column, Flag]]:
        return [(r, c, r.cells[c.key].flag) for r in self.rows for c in self.columns
                if c.key in r.cells and r.cells[c.key].flag is not None]


_NUMBER = re.compile(r"^\s*([-+]?)(\d*)(?:\.(\d*))?(?:[eE]([-+]?\d+))?\s*%?\s*$")


def last_digit_unit(printed: str) -> float:
    """One unit of the last digit of a printed number: ``"-0.695"`` -> 0.001, ``"2.2e-3"`` -> 1e-4."""
    m = _NUMBER.match(printed)
    if not m:
        raise ValueError(f"not a printed number: {printed!r}")
    decimals = len(m.group(3) or "")
    exponent = int(m.group(4) or 0)
    return 10.0 ** (exponent - decimals)


def _cell(raw: dict) -> PaperCell:
    flag = raw.get("flag")
    value = float(raw["value"])
    if not math.isfinite(value):
        raise ValueError(f"paper value {raw!r} is not finite")
    last_digit_unit(str(raw["printed"]))
    return PaperCell(value=value, printed=str(raw["printed"]),
                     flag=Flag(" ".join(flag["reason"].split()), flag["evidence"]) if flag else None,
                     compare=raw.get("compare", "signed"))


def _table(key: str, raw: dict) -> PaperTable:
    columns = tuple(Column(key=k, label=c["label"], unit=str(c.get("unit", "1")), scale=float(c.get("scale", 1.0)),
                           unit_label=c.get("unit_label"), source=c.get("source"), kind=c.get("kind", "real"))
                    for k, c in raw["columns"].items())
    known = {c.key for c in columns}
    rows = []
    for r in raw["rows"]:
        cells = {k: _cell(v) for k, v in (r.get("cells") or {}).items()}
        unknown = set(cells) - known
        if unknown:
            raise ValueError(f"table {key}, row {r['key']}: unknown columns {sorted(unknown)}")
        rows.append(Row(key=str(r["key"]), label=str(r["label"]), match=dict(r.get("match") or {}), cells=cells,
                        source=r.get("source"), sources=dict(r.get("sources") or {}), per=r.get("per")))
    return PaperTable(key=key, title=raw["title"], columns=columns, rows=tuple(rows),
                      row_header=raw.get("row_header", ""), study=raw.get("study"),
                      runs=tuple(raw.get("runs") or ()), row_key=raw.get("row_key"),
                      ensemble=raw.get("ensemble"), choices=tuple(raw.get("choices") or ()))


def load_paper_values(path: str | Path | None = None) -> dict[str, PaperTable]:
    """All tables of the paper, keyed ``"1"`` ... ``"6"`` and ``"section3"``, in file order."""
    if path is None:
        text = resources.files("gimb").joinpath("data/paper_values.yaml").read_text()
    else:
        text = Path(path).read_text()
    raw = yaml.safe_load(text)
    return {str(k): _table(str(k), v) for k, v in raw["tables"].items()}


def table_order(tables: dict[str, PaperTable]) -> list[str]:
    """Tables 1-6 first, then the section-3 figures."""
    digits = sorted((k for k in tables if k.isdigit()), key=int)
    return digits + [k for k in tables if not k.isdigit()]
