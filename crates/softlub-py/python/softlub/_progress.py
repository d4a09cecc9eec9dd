"""Progress bars for long calls: a tqdm bar when tqdm is installed and the
output is a terminal or a Jupyter notebook, nothing otherwise."""

import sys
from typing import Callable, Optional


def _in_notebook() -> bool:
    try:
        from IPython import get_ipython  # type: ignore
    except ImportError:
        return False
    shell = get_ipython()
    return shell is not None and type(shell).__name__ == "ZMQInteractiveShell"


def _stderr_is_terminal() -> bool:
    try:
        return sys.stderr is not None and sys.stderr.isatty()
    except (AttributeError, ValueError):
        return False


class Progress:
    """A callback ``(done, total)`` that drives a tqdm bar; use as a context
    manager so that the bar is closed on errors and interrupts too."""

    def __init__(self, enabled: bool, desc: str, unit: str) -> None:
        self._bar = None
        self._desc = desc
        self._unit = unit
        self._enabled = enabled and (_stderr_is_terminal() or _in_notebook())
        self._tqdm = None
        if self._enabled:
            try:
                if _in_notebook():
                    from tqdm.auto import tqdm  # type: ignore
                else:
                    from tqdm import tqdm  # type: ignore
                self._tqdm = tqdm
            except ImportError:
                self._enabled = False

    @property
    def callback(self) -> Optional[Callable[[int, int], None]]:
        return self._update if self._enabled else None

    def _update(self, done: int, total: int) -> None:
        if self._bar is None:
            self._bar = self._tqdm(total=total, desc=self._desc, unit=self._unit, leave=True)
        if self._bar.total != total:
            self._bar.total = total
        self._bar.n = done
        self._bar.refresh()

    def __enter__(self) -> "Progress":
        return self

    def __exit__(self, *exc) -> None:
        if self._bar is not None:
            self._bar.close()
