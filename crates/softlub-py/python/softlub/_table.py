"""Column tables returned by :func:`softlub.sweep` and :meth:`Solution.columns`.

A :class:`Table` is a dict from column name to a one-dimensional NumPy array,
all of the same length, in the column order of the command line's CSV files.
It converts to pandas or polars when those are installed (neither is
required).
"""

from typing import Any, Dict, Iterator, List

import numpy as np


class Table(Dict[str, np.ndarray]):
    """Named columns of equal length (a dict of NumPy arrays).

    Missing values are ``nan`` in float columns and ``""`` in text columns,
    where the CSV file has an empty field.
    """

    @property
    def columns(self) -> List[str]:
        """Column names, in order."""
        return list(self.keys())

    @property
    def num_rows(self) -> int:
        """Number of rows (``len(table)`` is the number of columns, as for any dict)."""
        for v in self.values():
            return int(v.shape[0])
        return 0

    @property
    def num_columns(self) -> int:
        """Number of columns."""
        return len(self)

    def rows(self) -> Iterator[Dict[str, Any]]:
        """Iterate over rows as dicts of Python scalars."""
        names = self.columns
        cols = [self[n].tolist() for n in names]
        for values in zip(*cols):
            yield dict(zip(names, values))

    def to_pandas(self):
        """The table as a ``pandas.DataFrame`` (needs pandas)."""
        try:
            import pandas as pd
        except ImportError as e:  # pragma: no cover - depends on the machine
            raise ImportError("Table.to_pandas() needs pandas: pip install pandas") from e
        return pd.DataFrame({k: v for k, v in self.items()}, columns=self.columns)

    def to_polars(self):
        """The table as a ``polars.DataFrame`` (needs polars)."""
        try:
            import polars as pl
        except ImportError as e:  # pragma: no cover - depends on the machine
            raise ImportError("Table.to_polars() needs polars: pip install polars") from e
        return pl.DataFrame({k: v for k, v in self.items()})

    def to_arrow(self):
        """The table as a ``pyarrow.Table`` (needs pyarrow)."""
        try:
            import pyarrow as pa
        except ImportError as e:  # pragma: no cover - depends on the machine
            raise ImportError("Table.to_arrow() needs pyarrow: pip install pyarrow") from e

        return pa.table({k: v for k, v in self.items()})

    def __repr__(self) -> str:
        return f"softlub.Table({self.num_rows} rows x {self.num_columns} columns: {', '.join(self.columns)})"
