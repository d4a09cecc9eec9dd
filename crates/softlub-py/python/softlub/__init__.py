"""softlub: soft-lubrication dynamics of a heavy cylinder near a compliant wall.

After T. Salez & L. Mahadevan, *Elastohydrodynamics of a sliding, spinning
and sedimenting cylinder near a soft wall*, J. Fluid Mech. 779, 181-196
(2015). Equation names in the docs (tdirect, tresh, crit, ...) are the
paper's labels.

Units. Every quantity is the paper's dimensionless one (section II) unless
its name ends in ``_si`` or it comes from :func:`units`: the gap ``Delta`` in
units of the initial gap ``delta_0``; the tangential position ``X_G`` in
``sqrt(2 r delta_0)``; the angle ``Theta`` in ``sqrt(2 delta_0 / r)``; time
``T`` in ``r sqrt(2 epsilon) / c`` with ``epsilon = delta_0 / r`` and ``c =
sqrt(2 g r rho* / rho)``. The control parameters are the incline angle
``alpha`` (radians; ``alpha_deg`` in degrees), the damping ratio ``xi``, the
wall compliance ``kappa`` and the lubrication parameter ``epsilon``.

Quick start::

    import softlub
    sol = softlub.run(preset="fig4")          # Fig. 4: enhanced sedimentation
    sol.stop.reason, sol.stop.t               # ('singularity', 0.818...)
    sol.t, sol.delta                          # NumPy float64 arrays
    table = softlub.sweep({"base": {"preset": "fig5-slow", "t_end": 20},
                           "axes": {"x_dot0": {"linspace": [1.5, 3.0, 16]}}})
    table.to_pandas()

The package is a thin layer over the Rust library: every number is computed
there, exactly as the ``softlub`` command line computes it, and the dicts
returned here are the command line's ``--json`` documents.
"""

from . import _core
from ._core import (
    Problem,
    RunWarning,
    Snapshot,
    Solution,
    Stop,
    figures,
    forces,
    predict,
    presets,
    run,
    units,
)
from ._errors import (
    FileError,
    InputError,
    InternalError,
    ParameterError,
    SoftlubError,
    SolverError,
)
from ._progress import Progress as _Progress
from ._table import Table

__version__: str = _core.__version__


def sweep(config, out=None, threads=None, progress=True, *, force=False, chunk_size=None):
    """Run a parameter sweep and return its results table.

    Args:
        config: the sweep definition (docs/sweeps.md): a dict with ``base``
            (run-config keys, as for :class:`Problem`) and ``axes`` (``name:
            [values]`` or ``{"linspace": [a, b, n]}``, ``{"logspace": ...}``,
            ``{"random": {"low", "high", "n", "seed"}}``; the last axis varies
            fastest), optionally ``sample``, ``classify``, ``solver``; or the
            same as TOML text, or a path to a TOML file.
        out: a folder to write as ``softlub sweep --out`` does
            (``manifest.json``, ``chunks/``, ``results.csv``). Running again
            into the same folder resumes an interrupted sweep. Without it the
            sweep runs in a temporary folder that is removed.
        threads: worker threads, 1 to 256 (default: all cores).
        progress: show a tqdm bar when tqdm is installed and stderr is a
            terminal or the call runs in Jupyter.
        force: discard a different sweep found in ``out``.
        chunk_size: rows per chunk file (default 4096, or the value recorded
            when resuming).

    Returns:
        A :class:`Table` (dict of NumPy arrays) whose rows equal the
        ``results.csv`` of ``softlub sweep`` for the same definition, in the
        same order: the axis columns, then ``outcome`` (``singular_crash``,
        ``singular_while_sliding``, ``steady_sliding``, ``lift_off``,
        ``contact``, ``blow_up``, ``deflection_front``, ``reversal``, ``still_running``,
        ``solver_failure``), ``singular_block``, ``singular_height``,
        ``t_stop``, the final state, ``delta_extrema``, ``reversed``,
        ``reversal_t``, ``warnings``, ``steps``, ``rhs_evals``, ``error``.
        Empty CSV fields are ``nan`` (numbers) and ``""`` (text).

    Ctrl-C stops the workers at the next row and raises KeyboardInterrupt;
    the finished chunks stay in ``out``, so the same call resumes. The GIL is
    released while the sweep runs.
    """
    with _Progress(progress, "sweep", "run") as bar:
        return _core.sweep(
            config, out=out, threads=threads, progress=bar.callback, force=force,
            chunk_size=chunk_size,
        )


def threshold(axis=None, values=None, *, tol=1e-6, lo=0.0, hi=None, threads=None,
              progress=True, preset=None, model=None, **params):
    """Bisect the critical initial speed ``X_G'(0)`` of the
    sedimentation-sliding transition and compare it with Eq. (tresh),
    ``U_c = sqrt(15/2) sqrt(cos alpha)``.

    Args:
        axis, values: scan this sweep axis (``alpha_deg``, ``alpha``, ``xi``,
            ``kappa``, ``epsilon``, ``theta_dot0``, ...) over these values;
            default one line at the base's incline angle.
        tol: absolute tolerance on the threshold speed (final bracket width).
        lo, hi: the speed bracket (``lo`` must crash; ``hi`` defaults to
            ``max(2 U_c, 1)``, doubled until it does not crash).
        threads: worker threads, 1 to 256 (default: all cores).
        progress: a tqdm bar as for :func:`sweep`.
        preset, model, **params: the base run, as for :class:`Problem`.

    Returns:
        A list of dicts, one per value: the ``softlub threshold --json``
        document.
    """
    with _Progress(progress, "threshold", "line") as bar:
        return _core.threshold(
            axis=axis, values=values, tol=tol, lo=lo, hi=hi, threads=threads,
            progress=bar.callback, preset=preset, model=model, **params,
        )

__all__ = [
    "FileError",
    "InputError",
    "InternalError",
    "ParameterError",
    "Problem",
    "RunWarning",
    "Snapshot",
    "SoftlubError",
    "Solution",
    "SolverError",
    "Stop",
    "Table",
    "figures",
    "forces",
    "predict",
    "presets",
    "run",
    "sweep",
    "threshold",
    "units",
]
