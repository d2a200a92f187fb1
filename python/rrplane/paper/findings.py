"""What the conclusions sweep found, as data: :class:`AmplitudeStat` and :class:`RateStat`
(how the peaks change with the amplitudes and the rate), :class:`Threshold` (the rate where a
peak first changes by a given fraction) and :class:`Findings` (all of it, with the grid), which
conclusions.md is written from.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray


@dataclass
class AmplitudeStat:
    """Decreases of one peak torque as one amplitude grows by a grid step, in one regime.

    Parameters
    ----------
    torque : str
        ``"M1"`` or ``"M2"``.
    along : str
        The amplitude that grows, ``"A1"`` or ``"A2"``.
    regime : str
        ``"fixed"`` (omega = 0), ``"co"`` (omega > 0) or ``"counter"`` (omega < 0).
    steps : int
        Grid steps counted.
    drops : int
        Steps whose peak decreases.
    closer : int
        Drops whose step brings A1 and A2 closer together.
    worst : float
        Most negative relative change of a step.
    A1_range, A2_range : tuple of two float or None
        Ranges (rad) of the amplitudes where drops happen (None: no drop).
    min_ratio : float or None
        Smallest ``|omega|/omega0`` with a drop.
    new_min_ratio : float or None
        The same, for steps that do not drop on the fixed platform.
    """

    torque: str
    along: str
    regime: str
    steps: int
    drops: int
    closer: int  # drops whose step brings A1 and A2 closer together
    worst: float  # most negative relative change of a step
    A1_range: tuple[float, float] | None
    A2_range: tuple[float, float] | None
    min_ratio: float | None  # smallest |omega|/omega0 with a drop
    new_min_ratio: float | None  # the same, for steps that do not drop on the fixed platform

    @property
    def fraction(self) -> float:
        """Share of the steps that decrease."""
        return self.drops / self.steps if self.steps else 0.0


@dataclass
class RateStat:
    """How one peak torque changes as ``|omega|`` grows from 0, for one sense of rotation.

    Over the (omega0, A1, A2) combinations off the diagonal A1 = A2 (where the platform has no
    effect).

    Parameters
    ----------
    torque : str
        ``"M1"`` or ``"M2"``.
    sense : str
        ``"co"`` (omega > 0) or ``"counter"`` (omega < 0).
    combos : int
        Combinations counted.
    monotone : int
        Combinations that never decrease as ``|omega|`` grows.
    dipping : int
        Combinations that fall below the fixed-platform value somewhere.
    worst : float
        Most negative ``peak/peak(0) - 1``.
    worst_at : dict of str to float
        The grid point of ``worst``.
    recover : tuple of three float or None
        Min, median, max ``|omega|/omega0`` ending the dips.
    unrecovered : int
        Dipping combinations still below the fixed value at the grid's largest ``|omega|``.
    dip_ratio : tuple of two float or None
        Range of A2/A1 of the dipping combinations.
    calm_ratio : tuple of two float or None
        Range of A2/A1 of the others.
    end_change : dict of float to tuple of two float
        For each omega0, the range of the change at the largest ``|omega|``.
    """

    torque: str
    sense: str  # "co" (omega > 0) or "counter" (omega < 0)
    combos: int
    monotone: int  # combos that never decrease as |omega| grows
    dipping: int  # combos that fall below the fixed-platform value somewhere
    worst: float  # most negative peak/peak(0) - 1
    worst_at: dict[str, float]
    recover: tuple[float, float, float] | None  # min, median, max |omega|/omega0 ending the dips
    unrecovered: int  # dipping combos still below the fixed value at the grid's largest |omega|
    dip_ratio: tuple[float, float] | None  # range of A2/A1 of the dipping combos
    calm_ratio: tuple[float, float] | None  # range of A2/A1 of the others
    end_change: dict[float, tuple[float, float]]  # omega0 -> change range at the largest |omega|


@dataclass
class Threshold:
    """Where a peak torque sits below its fixed-platform value, at the paper's amplitudes.

    On a fine grid of rates (:func:`paper_thresholds`).

    Parameters
    ----------
    torque : str
        ``"M1"`` or ``"M2"``.
    sense : str
        ``"co"`` or ``"counter"``.
    worst : float
        Most negative relative change (0 if none).
    worst_omega : float
        Its rate (rad/s).
    end_omega : float or None
        ``|omega|`` (rad/s) beyond which the peak stays above the fixed value.
    step : float, optional
        The step of the grid of rates (rad/s).
    """

    torque: str
    sense: str
    worst: float  # most negative change (0 if none)
    worst_omega: float
    end_omega: float | None  # |omega| beyond which the peak stays above the fixed value
    step: float = 0.0  # the step of the grid of rates (rad/s)


@dataclass
class Findings:
    """Numbers of conclusions.md.

    Parameters
    ----------
    grid : dict of str to numpy.ndarray
        The sweep's coordinates (omega0, A1, A2, omega).
    samples : int
        Time samples per period.
    designs : int
        Designs of the sweep.
    scaling_error : float
        Largest departure from the omega0-scaling of the peaks.
    amplitude : list of AmplitudeStat, optional
        The amplitude conclusion's statistics.
    ratio_path : dict of str to tuple, optional
        Steps, drops and worst change along the paper's amplitude ratio, per torque.
    paper_steps : dict of str to list of tuple, optional
        The changes at the paper's amplitude steps, per torque.
    rate : list of RateStat, optional
        The rate conclusion's statistics.
    paper_table : list of dict of str to float, optional
        The peaks at the paper's rates.
    thresholds : list of Threshold, optional
        From :func:`paper_thresholds`.
    small_rate : dict of str to tuple of three float, optional
        ``|change|`` of the peaks for ``|omega|/omega0 <= SMALL_RATE``: median, 90th
        percentile, max.
    small_rate_ratio : dict of str to float, optional
        A2/A1 of the design with the largest of those changes.
    diagonal_change : float or None, optional
        Largest ``|peak / peak(omega = 0) - 1|`` on the diagonal A1 = A2 (None: no diagonal).
    sampling_error : float or None, optional
        From :func:`sampling_error` (None: not computed).
    """

    grid: dict[str, NDArray[np.float64]]
    samples: int
    designs: int
    scaling_error: float
    amplitude: list[AmplitudeStat] = field(default_factory=list)
    ratio_path: dict[str, tuple[int, int, float]] = field(default_factory=dict)
    paper_steps: dict[str, list[tuple[float, float, str]]] = field(default_factory=dict)
    rate: list[RateStat] = field(default_factory=list)
    paper_table: list[dict[str, float]] = field(default_factory=list)
    thresholds: list[Threshold] = field(default_factory=list)
    # |change| of the peaks for |omega|/omega0 <= SMALL_RATE: median, 90th percentile, max
    small_rate: dict[str, tuple[float, float, float]] = field(default_factory=dict)
    # A2/A1 of the design with the largest of those changes
    small_rate_ratio: dict[str, float] = field(default_factory=dict)
    # largest |peak / peak(omega = 0) - 1| on the grid's diagonal A1 = A2 (None: no diagonal)
    diagonal_change: float | None = None
    # largest relative change of a peak at the paper's amplitudes when sampled SAMPLING_FACTOR
    # times finer (None: not computed), see sampling_error
    sampling_error: float | None = None
