"""Built tables as Markdown, CSV (one line per cell) and LaTeX.

Values are shown in the paper's display units (durations in 10^-4 s, ...), with
one digit more than the paper prints, so that a reader sees at once whether
gimb's number rounds to the printed one.
"""

from __future__ import annotations

import csv
import io
import re

from gimb.report.tables import (DIFFERS, IN_RANGE, LAST_DIGIT, OUT_OF_RANGE, ROUNDS, BuiltTable, Cell)
from gimb.report.values import last_digit_unit

MARKS = {ROUNDS: "✓", LAST_DIGIT: "≈", DIFFERS: "✗", IN_RANGE: "✓", OUT_OF_RANGE: "✗", None: ""}
TEX_MARKS = {ROUNDS: r"\checkmark", LAST_DIGIT: r"$\approx$", DIFFERS: r"$\times$", IN_RANGE: r"\checkmark",
             OUT_OF_RANGE: r"$\times$", None: ""}
LEGEND = ("Each cell: gimb / paper, then the deviation Δ = gimb − paper in the column's unit and relative to "
          "the paper. ✓ gimb rounds to the printed value (ensembles: the printed value lies within the "
          "ensemble's range), ≈ within one unit of the last printed digit, ✗ further apart. Ensembles show "
          "mean ± standard deviation [min, max] over n runs and how many standard deviations (σ) the paper's "
          "value lies above (+) or below (−) the mean. ⚑ marks a printed value the analysis shows inconsistent.")


def _decimals(printed: str) -> tuple[int, int | None]:
    """(digits after the point, exponent or None) of a printed number."""
    m = re.match(r"^\s*[-+]?\d*(?:\.(\d*))?(?:[eE]([-+]?\d+))?", printed)
    return len(m.group(1) or ""), (int(m.group(2)) if m.group(2) else None)


def _sci(x: float, digits: int) -> str:
    mant, exp = f"{x:.{digits}e}".split("e")
    return f"{mant}e{int(exp)}"


def fmt(x: float | None, cell: Cell, extra: int = 1) -> str:
    """``x`` (SI) in the column's display unit, one digit finer than the paper prints."""
    if x is None:
        return "—"
    col = cell.column
    v = x / col.scale
    if col.kind == "count" and cell.distribution is None:
        return f"{round(v):d}"
    if col.kind == "ratio":
        return f"{v:.4f}"
    if cell.paper is None:
        return f"{v:.4g}"
    decimals, exponent = _decimals(cell.paper.printed)
    if exponent is not None:
        return _sci(v, decimals + extra)
    return f"{v:.{decimals + extra}f}"


def fmt_deviation(cell: Cell) -> str:
    d = cell.deviation
    if d is None:
        return ""
    col = cell.column
    unit = last_digit_unit(cell.paper.printed)
    v = d / col.scale
    if col.kind == "count" and cell.distribution is None:
        text = f"{round(v):+d}"
    elif col.kind == "ratio":
        text = f"{v:+.4f}"
    else:
        text = f"{v:+.{max(0, -_exponent10(unit) + 1)}f}"
    rel = cell.relative_deviation
    parts = [text] + ([f"{100 * rel:+.2f} %"] if rel is not None else [])
    if cell.sigmas is not None:
        parts.append(f"{cell.sigmas:+.1f} σ")
    return "Δ " + ", ".join(parts)


def _exponent10(x: float) -> int:
    import math

    return int(math.floor(math.log10(x) + 1e-9))


def reproduced_text(cell: Cell) -> str:
    dist = cell.distribution
    if dist is None:
        return fmt(cell.reproduced, cell)
    return (f"{fmt(dist.mean, cell)} ± {fmt(dist.std, cell)} "
            f"[{fmt(dist.min, cell)}, {fmt(dist.max, cell)}] n={dist.n}")


def flag_labels(built: BuiltTable) -> dict[int, str]:
    """Footnote letter of each flagged cell (by ``id``), one letter per distinct reason."""
    letters: dict[str, str] = {}
    out = {}
    for _, cell in built.cells():
        if cell.flag is not None:
            if cell.flag.reason not in letters:
                letters[cell.flag.reason] = "abcdefghijklmnopqrstuvwxyz"[len(letters)]
            out[id(cell)] = letters[cell.flag.reason]
    return out


def cell_text(cell: Cell, label: str | None, marks=MARKS) -> str:
    if cell.paper is None and cell.reproduced is None:
        return ""
    if cell.paper is None:
        return reproduced_text(cell)
    text = f"{reproduced_text(cell)} / {cell.paper.printed}"
    if cell.reproduced is not None:
        mark = marks[cell.agreement]
        text += f" {mark} ({fmt_deviation(cell)})" if mark else f" ({fmt_deviation(cell)})"
    if label:
        text += f" ⚑{label}"
    return text


def _flag_notes(built: BuiltTable) -> list[tuple[str, str, str]]:
    labels = flag_labels(built)
    seen, notes = set(), []
    for row, cell in built.cells():
        label = labels.get(id(cell))
        if label and label not in seen:
            seen.add(label)
            notes.append((label, cell.flag.reason, cell.flag.evidence))
    return notes


def to_markdown(built: BuiltTable, level: int = 3) -> str:
    t = built.table
    out = [f"{'#' * level} {t.name}: {t.title}", ""]
    for s in built.sources:
        out.append(f"From {s}.")
    for m in built.missing:
        note = f" ({m.note})" if m.note else ""
        out.append(f"**Missing:** {m.what} (`{m.path}`){note}; produce it with `{m.command}`.")
    if built.sources or built.missing:
        out.append("")
    labels = flag_labels(built)
    header = [t.row_header or " "] + [c.heading for c in t.columns]
    out.append("| " + " | ".join(header) + " |")
    out.append("|" + "|".join(["---"] * len(header)) + "|")
    for row in built.rows:
        cells = [cell_text(c, labels.get(id(c))) for c in row.cells]
        out.append("| " + " | ".join([row.label] + cells) + " |")
    notes = _flag_notes(built)
    if notes:
        out.append("")
        for label, reason, evidence in notes:
            out.append(f"- ⚑{label} {reason} (evidence: {evidence})")
    for n in built.notes:
        out.append(f"- {n}")
    out.append("")
    return "\n".join(out)


CSV_FIELDS = ["table", "row", "column", "unit", "reproduced", "paper", "printed", "deviation",
              "relative_deviation", "agreement", "n_runs", "mean", "std", "min", "max", "sigmas", "flag",
              "evidence"]


def csv_rows(built: BuiltTable):
    for row in built.rows:
        for cell in row.cells:
            if cell.paper is None and cell.reproduced is None:
                continue
            d = cell.distribution
            yield {
                "table": built.table.key, "row": row.label, "column": cell.column.label,
                "unit": cell.column.unit, "reproduced": cell.reproduced,
                "paper": cell.paper.value if cell.paper else None,
                "printed": cell.paper.printed if cell.paper else None,
                "deviation": cell.deviation, "relative_deviation": cell.relative_deviation,
                "agreement": cell.agreement, "n_runs": row.n_runs,
                "mean": d.mean if d else None, "std": d.std if d else None,
                "min": d.min if d else None, "max": d.max if d else None, "sigmas": cell.sigmas,
                "flag": cell.flag.reason if cell.flag else None,
                "evidence": cell.flag.evidence if cell.flag else None,
            }


def to_csv(builts: list[BuiltTable]) -> str:
    """One line per cell, SI units, every table in one file."""
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=CSV_FIELDS, lineterminator="\n")
    w.writeheader()
    for b in builts:
        for r in csv_rows(b):
            w.writerow({k: ("" if v is None else (repr(v) if isinstance(v, float) else v)) for k, v in r.items()})
    return buf.getvalue()


_TEX_ESCAPE = {"&": r"\&", "%": r"\%", "#": r"\#", "_": r"\_", "^": r"\^{}", "±": r"$\pm$", "Δ": r"$\Delta$",
               "σ": r"$\sigma$", "—": "--", "−": "-", "⚑": ""}


def _tex(s: str) -> str:
    s = "".join(_TEX_ESCAPE.get(ch, ch) for ch in s)
    return s.replace("×10⁻⁴", r"$\times 10^{-4}$")


def to_latex(built: BuiltTable) -> str:
    """A ``table`` environment (booktabs) with footnotes for the flags."""
    t = built.table
    labels = flag_labels(built)
    cols = "l" + "l" * len(t.columns)
    out = [r"\begin{table}", r"\centering", f"\\caption{{{_tex(t.name)}: {_tex(t.title)}}}",
           f"\\begin{{tabular}}{{{cols}}}", r"\toprule",
           " & ".join([_tex(t.row_header)] + [_tex(c.heading) for c in t.columns]) + r" \\", r"\midrule"]
    for row in built.rows:
        cells = []
        for c in row.cells:
            label = labels.get(id(c))
            text = cell_text(c, None, TEX_MARKS)
            text = _tex(text)
            if label:
                text += f"\\textsuperscript{{{label}}}"
            cells.append(text)
        out.append(" & ".join([_tex(row.label)] + cells) + r" \\")
    out += [r"\bottomrule", r"\end{tabular}"]
    for label, reason, evidence in _flag_notes(built):
        out.append(f"\\par\\footnotesize\\textsuperscript{{{label}}} {_tex(reason)} (evidence: {_tex(evidence)})")
    out += [r"\end{table}", ""]
    return "\n".join(out)
