"""Type stubs of softlub (see the module docstring for units and equations)."""

import os
from typing import Any, Callable, Dict, Iterator, List, Literal, Mapping, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

from ._errors import (
    FileError as FileError,
    InputError as InputError,
    InternalError as InternalError,
    ParameterError as ParameterError,
    SoftlubError as SoftlubError,
    SolverError as SolverError,
)
from ._table import Table as Table

__version__: str

FloatArray = npt.NDArray[np.float64]
Model = Literal["asymptotic", "rigid", "order-reduced", "order_reduced", "full"]
Method = Literal["auto", "dop853", "radau5"]
InitialPressure = Literal["zero", "quasi-static"]
StopReason = Literal[
    "end_time", "singularity", "contact", "lubrication_lost", "blow_up", "deflection_front"
]
TomlSource = Union[str, "os.PathLike[str]"]

def presets() -> List[str]:
    """Names of the paper's cases: fig2, fig3, fig3-nospin, fig4, fig4-rigid,
    fig5-slow, fig5-fast, fig6, fig7 (as ``softlub run --preset``)."""

class Problem:
    """A validated run: model, parameters, initial state, solver options and
    output sampling. Keyword names are the run-config TOML keys; every key is
    optional (the preset, default ``fig7``, gives the rest).

    Parameters (dimensionless, section II of the paper):
        preset: one of :func:`presets`.
        model: ``asymptotic`` (Eq. (tdirect), default), ``rigid`` (Appendix
            A, the default for ``fig4-rigid``), ``order-reduced``, ``full``
            (the thin-film model without expansion in ``kappa``).
        alpha: incline angle in radians, [0, pi/2]; or ``alpha_deg`` in
            degrees, [0, 90] (not both).
        xi: damping ratio, > 0.
        kappa: wall compliance, >= 0 (0 is a rigid wall).
        epsilon: lubrication parameter ``delta_0 / r``, in (0, 1).
        delta0, delta_dot0: initial gap ``Delta(0)`` (> 0, default 1) and
            ``Delta'(0)``.
        x_g0, x_dot0: initial ``X_G(0)`` and ``X_G'(0)``.
        theta0, theta_dot0: initial ``Theta(0)`` and ``Theta'(0)``.
        t_end: end time ``T_end`` > 0.
        rtol, atol: integrator tolerances (defaults 1e-10, 1e-12).
        contact_floor: stop when ``Delta`` reaches it (default 0).
        samples: number of equally spaced output samples (default 1001), or
        times: increasing output times within [0, t_end] (not both).
        method: ``auto`` (DOP853, switching to RADAU5 when stiff), ``dop853``,
            ``radau5``.
        n_grid, half_width, initial_pressure: full model only: grid nodes
            (default 201), domain half-width ``L`` in ``s = X - X_G``
            (default 20), initial pressure ``zero`` or ``quasi-static``.
        physical: a dict of SI inputs (the ``[physical]`` table, as
            :func:`units` takes them) replacing the dimensionless
            parameters and initial velocities.

    Raises:
        ParameterError: a value out of range (``.field``, ``.value``,
            ``.allowed``).
        InputError: inconsistent keys, an unknown preset or model name.
        TypeError: an unknown keyword or a value of the wrong type.
    """

    def __init__(
        self,
        preset: Optional[str] = None,
        model: Optional[Model] = None,
        *,
        alpha: Optional[float] = None,
        alpha_deg: Optional[float] = None,
        xi: Optional[float] = None,
        kappa: Optional[float] = None,
        epsilon: Optional[float] = None,
        delta0: Optional[float] = None,
        delta_dot0: Optional[float] = None,
        x_g0: Optional[float] = None,
        x_dot0: Optional[float] = None,
        theta0: Optional[float] = None,
        theta_dot0: Optional[float] = None,
        t_end: Optional[float] = None,
        rtol: Optional[float] = None,
        atol: Optional[float] = None,
        contact_floor: Optional[float] = None,
        samples: Optional[int] = None,
        times: Optional[Sequence[float]] = None,
        method: Optional[Method] = None,
        n_grid: Optional[int] = None,
        half_width: Optional[float] = None,
        initial_pressure: Optional[InitialPressure] = None,
        physical: Optional[Mapping[str, Any]] = None,
    ) -> None: ...
    @staticmethod
    def from_toml(text_or_path: TomlSource) -> "Problem":
        """Parse a run config: a path (str or os.PathLike) to a TOML file, or
        the TOML text itself (a str containing a newline or ``=``)."""
    def to_toml(self) -> str:
        """The problem as run-config TOML, every key explicit."""
    def to_dict(self) -> Dict[str, Any]:
        """The problem as a dict of run-config keys, every key explicit
        (``Problem(**p.to_dict()) == p``)."""
    def replace(self, **changes: Any) -> "Problem":
        """A new problem with some keys changed."""
    def solve(self, snapshots: Optional[Sequence[float]] = None) -> "Solution":
        """Integrate (the GIL is released meanwhile). ``snapshots``: full
        model only, times at which to keep ``P(s)`` and ``H(s)``."""
    def predict(self) -> Dict[str, Any]:
        """The paper's closed forms at these parameters (as :func:`predict`)."""
    @property
    def preset(self) -> Optional[str]: ...
    @property
    def model(self) -> str:
        """``asymptotic``, ``rigid``, ``order_reduced`` or ``full``."""
    @property
    def params(self) -> Dict[str, float]:
        """``alpha`` (rad), ``xi``, ``kappa``, ``epsilon``."""
    def __eq__(self, other: object) -> bool: ...

class Stop:
    """Why and when a run stopped (data, never an error).

    ``reason``: ``end_time``, ``singularity`` (a zero of det M, Eq. (crit)),
    ``contact`` (``Delta`` reached ``contact_floor``), ``lubrication_lost``
    (``Delta > 1/epsilon``), ``blow_up`` (velocities diverging away from any
    singular height), ``deflection_front`` (full model: the wall deflection
    steepened below the grid spacing at ``position``). Fields that do not
    apply are None.
    """

    reason: StopReason
    t: Optional[float]
    """Stop time ``T``."""
    block: Optional[Literal["normal", "tangential"]]
    """Singularity: the block of the mass matrix that is singular."""
    height: Optional[float]
    """Singularity: the singular gap ``Delta``."""
    kind: Optional[Literal["crash", "while_sliding"]]
    """Singularity: velocity diverging (crash) or reached gently while sliding."""
    floor: Optional[float]
    threshold: Optional[float]
    speed: Optional[float]
    def to_dict(self) -> Dict[str, Any]:
        """The ``stop`` object of ``softlub run --json``."""

class RunWarning:
    """A validity warning: ``code`` (``negative_mass``, ``large_deflection``,
    ...), ``message``, first time ``t``, ``worst`` value and its time."""

    code: str
    message: str
    t: Optional[float]
    worst: Optional[float]
    worst_t: Optional[float]

class Snapshot:
    """Full model: profiles at time ``t`` on the grid ``s = X - X_G``:
    pressure ``p = P(s)`` and gap ``h = H(s) = Delta + s^2 + kappa P``
    (Eq. (gap)). Unpacks as ``s, p, h``."""

    t: float
    s: FloatArray
    p: FloatArray
    h: FloatArray
    def __iter__(self) -> Iterator[FloatArray]: ...
    def __len__(self) -> int: ...

class Solution:
    """A solved trajectory: NumPy float64 columns, one value per sample, the
    last one at the stop. Each access returns the same read-only array."""

    t: FloatArray
    """Sample times ``T`` (units of ``r sqrt(2 epsilon) / c``)."""
    delta: FloatArray
    """Gap ``Delta(T)`` (units of the initial gap ``delta_0``)."""
    x_g: FloatArray
    """Tangential position ``X_G(T)`` (units of ``sqrt(2 r delta_0)``)."""
    theta: FloatArray
    """Angle ``Theta(T)`` (units of ``sqrt(2 delta_0 / r)``)."""
    delta_dot: FloatArray
    """``Delta'(T)``."""
    x_g_dot: FloatArray
    """``X_G'(T)``."""
    theta_dot: FloatArray
    """``Theta'(T)``."""
    m_z: FloatArray
    """Asymptotic and order-reduced models: effective normal mass
    ``1 - 15 kappa xi / (8 Delta^(7/2))`` (first line of Eq. (tdirect))."""
    one_minus_3a: FloatArray
    """Asymptotic and order-reduced models: determinant ``1 - 3a`` of the
    tangential block, ``a = kappa epsilon xi / (12 Delta^(5/2))``."""
    deflection_ratio: FloatArray
    """Asymptotic and order-reduced models: ``kappa max_X |P0(X, T)| / Delta``,
    the wall deflection over the gap with P0 of Eq. (tiltpres)."""
    h_min: FloatArray
    """Full model: the true smallest gap ``H_min = min_s H(s, T)``."""
    deflection_to_gap: FloatArray
    """Full model: ``kappa max_s |P| / H_min``."""
    volume_defect: FloatArray
    """Full model: relative defect of fluid-volume conservation (the change of
    ``int (H - s^2) ds`` minus the inflow through the ends, over ``1 +
    |V(0)|``; round-off when all is well)."""
    @property
    def model(self) -> str: ...
    @property
    def column_names(self) -> List[str]:
        """Columns in the order of ``softlub run --out`` CSV files."""
    @property
    def diagnostics(self) -> List[str]:
        """The model's diagnostic column names."""
    @property
    def stop(self) -> Stop: ...
    @property
    def final(self) -> Dict[str, Optional[float]]:
        """State at the stop (``t``, ``delta``, ..., ``theta_dot``)."""
    @property
    def warnings(self) -> List[RunWarning]: ...
    @property
    def stats(self) -> Dict[str, int]:
        """``steps``, ``rejected``, ``rhs_evals``, ``jac_evals``."""
    @property
    def snapshots(self) -> List[Snapshot]: ...
    def snapshot(self, t: float) -> Snapshot:
        """Full model: the profiles at ``t``, one of the ``snapshots=`` times."""
    def summary(self) -> Dict[str, Any]:
        """The ``softlub run --json`` document of this run."""
    def table(self) -> Table:
        """Every column as a :class:`Table`."""
    def to_pandas(self) -> Any:
        """The columns as a pandas DataFrame (needs pandas)."""
    def to_polars(self) -> Any:
        """The columns as a polars DataFrame (needs polars)."""
    def __getitem__(self, name: str) -> FloatArray: ...
    def __len__(self) -> int: ...

def run(
    preset: Optional[str] = None,
    model: Optional[Model] = None,
    snapshots: Optional[Sequence[float]] = None,
    **params: Any,
) -> Solution:
    """``Problem(preset, model, **params).solve(snapshots)`` in one call."""

def predict(preset: Optional[str] = None, model: Optional[Model] = None, **params: Any) -> Dict[str, Any]:
    """Every closed form of the paper (the ``softlub predict --json`` dict):
    ``delta_eq`` (Eq. (splan) at ``x_dot0``), ``u_c`` (Eq. (tresh)),
    ``u_inf`` (Eq. (ssv)), ``delta_inf`` (Eq. (ssh)), ``delta_c1..3``
    (Eq. (crit) as printed), ``singular_heights`` (zeros of det M),
    ``decay_time``, oscillation periods, and ``params``."""

def figures(
    out_dir: Union[str, "os.PathLike[str]"],
    *,
    full: bool = True,
    formats: Sequence[Literal["png", "svg", "pdf"]] = ("png", "svg"),
    dpi: float = 200.0,
) -> List["os.PathLike[str]"]:
    """Write the paper's Figs. 2-7 into ``out_dir`` as ``softlub figures``
    does: ``figN.png``/``.svg``/``.pdf`` per ``formats``, the data
    ``figN.csv`` (figure, panel, series, model, t, value), the caption
    ``figN.json`` and ``report.md`` (the paper's numbers beside softlub's).
    ``full`` draws the full thin-film model beside the asymptotic curves;
    ``dpi`` is the PNG resolution (36 to 1200). Returns the paths written,
    ``report.md`` last."""

def forces(
    delta: float = 1.0,
    x_dot: float = 1.0,
    theta_dot: float = 0.0,
    kappa: float = 0.1,
    epsilon: float = 0.1,
    n_grid: Optional[int] = None,
    half_width: Optional[float] = None,
    wall: Optional[str] = None,
    tau: Optional[float] = None,
    tau_p: Optional[float] = None,
    phi: Optional[float] = None,
    beta_m: Optional[float] = None,
    thickness: Optional[float] = None,
    poisson: Optional[float] = None,
    torque_free: bool = False,
) -> Dict[str, Any]:
    """Steady drags from the full thin-film equation beside the first-order
    Eq. (3drag) (the ``softlub forces --json`` dict): ``d_perp``,
    ``d_p_par`` (Eq. (dragp)), ``d_sigma_par`` (Eq. (drags)),
    ``asymptotic``, ``deflection_ratio``, ``input``. ``wall`` and its
    parameters choose the wall law (docs/wall-laws.md); ``torque_free``
    solves for the spin at which the torque vanishes (key ``theta_dot``)."""

def units(**physical: Any) -> Dict[str, Any]:
    """SI inputs to the dimensionless groups (the ``softlub units --json``
    dict). Keys (SI units): ``r`` (m), ``rho``, ``rho_fluid`` (kg/m^3),
    ``eta`` (Pa s), ``g`` (m/s^2), ``h_s`` (m), ``mu`` and ``lambda`` or
    ``young`` and ``poisson`` (Pa), ``delta0`` (m), ``alpha`` (rad) or
    ``alpha_deg``, ``delta_dot0_si``, ``x_dot0_si`` (m/s), ``theta_dot0_si``
    (rad/s), and for poroelastic walls ``phi``, ``beta`` (1/Pa),
    ``permeability`` (m^2), ``poro_regime``."""

def sweep(
    config: Union[Mapping[str, Any], TomlSource],
    out: Optional[Union[str, "os.PathLike[str]"]] = None,
    threads: Optional[int] = None,
    progress: bool = True,
    *,
    force: bool = False,
    chunk_size: Optional[int] = None,
) -> Table:
    """Run a sweep (a dict with ``base`` and ``axes``, TOML text or a path);
    the rows equal ``softlub sweep``'s ``results.csv``. With ``out``, writes
    the same resumable folder. Ctrl-C stops it and keeps finished chunks."""

def threshold(
    axis: Optional[str] = None,
    values: Optional[Sequence[float]] = None,
    *,
    tol: float = 1e-6,
    lo: float = 0.0,
    hi: Optional[float] = None,
    threads: Optional[int] = None,
    progress: bool = True,
    preset: Optional[str] = None,
    model: Optional[Model] = None,
    **params: Any,
) -> List[Dict[str, Any]]:
    """Bisected sedimentation-sliding threshold against Eq. (tresh), one dict
    per value (the ``softlub threshold --json`` list)."""
