"""All benchmarks (``make bench``): each module under benchmarks/ named bench_*.py with a ``main()``."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent


def main() -> None:
    for path in sorted(HERE.glob("bench_*.py")):
        spec = importlib.util.spec_from_file_location(path.stem, path)
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        print(f"== {path.stem} ==")
        sys.stdout.flush()
        module.main()
        print()


if __name__ == "__main__":
    main()
