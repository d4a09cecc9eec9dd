"""Exceptions raised by softlub.

Every error of the library maps to one of these classes; the message is the
command-line tool's message for the same input.
"""

from typing import Optional


class SoftlubError(Exception):
    """Base class of every softlub exception."""


class ParameterError(SoftlubError, ValueError):
    """A parameter or initial value outside its allowed range.

    Attributes:
        field: the name of the parameter as written in run configs
            (``"xi"``, ``"delta0"``, ...).
        value: the offending value (a float; may be nan or inf).
        allowed: the allowed range in words, e.g. ``"(0, inf)"``.
    """

    def __init__(self, message: str, field: str = "", value: float = float("nan"),
                 allowed: str = "") -> None:
        super().__init__(message)
        self.field = field
        self.value = value
        self.allowed = allowed


class InputError(SoftlubError, ValueError):
    """Input that cannot be used: inconsistent or missing keys, an unknown
    preset or model name, a malformed TOML document or sweep definition.

    Attributes:
        field: the key concerned when one is named, else None.
    """

    def __init__(self, message: str, field: Optional[str] = None) -> None:
        super().__init__(message)
        self.field = field


class FileError(SoftlubError, OSError):
    """A file could not be read or written.

    Attributes:
        path: the path concerned.
    """

    def __init__(self, message: str, path: str = "") -> None:
        super().__init__(message)
        self.path = path


class SolverError(SoftlubError, RuntimeError):
    """The integrator or a Newton iteration could not continue (step size
    below round-off, step limit reached, no convergence).

    A trajectory that *stops* (singularity, contact, lift-off, blow-up) is not
    an error: see ``Solution.stop``.

    Attributes:
        t: the time reached, when known, else None.
    """

    def __init__(self, message: str, t: Optional[float] = None) -> None:
        super().__init__(message)
        self.t = t


class InternalError(SoftlubError, RuntimeError):
    """A bug inside softlub (a caught Rust panic). Python keeps running."""


