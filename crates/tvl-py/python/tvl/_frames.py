"""The tidy tables of ``Result.to_pandas``: columns of numpy arrays, pandas
DataFrames when pandas is installed."""

from __future__ import annotations

from typing import Any, Dict, List

import numpy as np


class _Columns:
    """Tidy tables built column-wise from numpy arrays."""

    def __init__(self) -> None:
        self._t: Dict[str, Dict[str, List[np.ndarray]]] = {}

    def add(self, table: str, like: np.ndarray, **columns: Any) -> None:
        n = len(like)
        t = self._t.setdefault(table, {})
        for k, v in columns.items():
            arr = np.asarray(v) if isinstance(v, np.ndarray) else np.full(n, v, dtype=object if isinstance(v, str) else None)
            t.setdefault(k, []).append(arr)

    def frames(self) -> Dict[str, Any]:
        out: Dict[str, Any] = {}
        for name, cols in self._t.items():
            d = {k: np.concatenate(v) if len(v) > 1 else np.array(v[0]) for k, v in cols.items()}
            out[name] = d
        try:
            import pandas as pd
        except ImportError:
            return out
        return {k: pd.DataFrame(v) for k, v in out.items()}
