# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Fixed-step integrators: coefficient tables and one stepping routine that knows nothing of attitude.

A model is any object with ``size`` (the number of floats in its state), ``derivative(t, state,
inputs)`` (a tuple of ``size`` floats: the time derivative at ``t``, s) and ``manifold`` (a
:class:`UnitQuaternionBlock` saying which four components are a quaternion, or None for a state
in plain coordinates). :mod:`attitude_sim.core.dynamics` builds the attitude model; nothing here
refers to its physics. ``inputs`` is passed through to every derivative evaluation untouched:
whatever it holds is held constant over the step (zero-order hold).

Methods (:data:`INTEGRATORS`)
-----------------------------
=========  =====  ===========  ===============================================================
name       order  evaluations  what it is
=========  =====  ===========  ===============================================================
``rk4``    4      4            classic Runge-Kutta; the quaternion renormalised after the step
``cf4``    4      4            commutator-free Lie-group RK4 (Celledoni, Marthinsen & Owren
                               2003): the quaternion advanced by products of five unit-
                               quaternion exponentials, ``|q| = 1`` by construction; the other
                               components as RK4
``rk8``    8      12           Dormand-Prince 8th order (DOP853's propagating tableau at a
                               fixed step)
``gbs14``  14     50           Gragg-Bulirsch-Stoer: explicit midpoint with 2, 4, ..., 14
                               substeps extrapolated to order 14, for long steps (1-2.5 s)
=========  =====  ===========  ===============================================================

``bench/bench_dynamics.py`` prints the cost of each (microseconds per step and per evaluation)
and its accuracy against the closed-form torque-free truth.

Limits of a step (:meth:`IntegratorMethod.stability_limit`, :meth:`IntegratorMethod.accurate_rate`)
--------------------------------------------------------------------------------------------------
The linearised attitude motion oscillates at most as fast as the body turns: the kinematics at
``|w| / 2`` and the torque-free rates, for any tensor that satisfies the triangle inequality, at
most at ``|w|`` rad/s. So ``|w| dt`` is the ``|lambda dt|`` of the linear test equation on the
imaginary axis, and a step is

- *unstable* (errors grow from step to step without bound) once ``|w| dt`` passes the method's
  imaginary-axis stability limit, the largest ``y`` with ``|R(i y')| <= 1`` for all ``y' <= y``
  (``R`` the stability function of the table, computed from it: 2.83 for ``rk4`` and ``cf4``);
- *inaccurate* (worse than the promise below) at lower rates: over a time ``T`` the attitude
  error grows as ``C |w| T (|w| dt)^p`` (``p`` the order; truncation per radian turned times the
  radians turned), with the constant ``C`` measured per method on the torque-free tumble of
  ``I = diag(4, 7, 9)`` kg m^2 (``IntegratorMethod.error_constant``). The promise: at most
  1e-9 rad over 10 minutes, which holds for ``|w|`` up to
  ``(1e-9 / (C 600 dt^p))^(1 / (p + 1))`` rad/s: for ``rk4`` at the default 1 ms, 4.1 rad/s.

The stepping routine
--------------------
A method (:class:`IntegratorMethod`) is a list of :class:`Value` rows in increment (Shu-Osher)
form: each value's increment over the step's start is a combination of earlier increments and
of the scaled derivatives ``dt f(Y_j)``. A Butcher tableau is the special case with no earlier
increments; the extrapolated midpoint rule builds each substep on the one before last; a
commutator-free method's quaternion is a product of exponentials of its rows instead. Combining
increments rather than values keeps the extrapolation's alternating weights from amplifying
rounding (tested: 1e-12 rad floors over 600 s).

From a table and the state size, :func:`step_source` writes the straight-line Python of one step:
the stage values as plain linear combinations of the state's floats (coefficients times ``dt``
computed once per step, zero terms dropped, equal coefficients factored), the calls of the
model's derivative, and for a commutator-free method the calls of the manifold's
:meth:`~UnitQuaternionBlock.algebra` and :meth:`~UnitQuaternionBlock.exponential`. It holds no
physics: the model's ``derivative`` is the only code that knows the equations. Per-call
overhead, not arithmetic, dominates a 7-float step in CPython, and written out the combination
costs about half as much as the same table run by a loop (``bench/bench_dynamics.py`` measures
both), so the hot path is the written-out combination.

After each step the quaternion block is renormalised; ``Stepper.norm_error`` reports
``| |q| - 1 |`` of the last step before that renormalisation (what the method itself lost:
~1e-16 for ``cf4``, O(dt^5) for the others). Pass Python floats: numpy scalars work but make a
step several times slower.
"""

from dataclasses import dataclass
from fractions import Fraction
import functools
import math

from attitude_sim.core.rotations._dispatch import MATH
from attitude_sim.core.rotations.quaternion import multiply_kernel
from attitude_sim.core.rotations.rotation_vector import _rotation_vector_quaternion_kernel
import numpy as np

#: Name of the method the simulator uses unless told otherwise.
DEFAULT_INTEGRATOR = 'rk4'

#: Default fixed integration step, s (1 kHz).
DEFAULT_INTEGRATION_STEP = 0.001

_INFINITY = math.inf

#: The accuracy promise behind :meth:`IntegratorMethod.accurate_rate`: attitude error, rad, ...
PROMISED_ERROR = 1e-9
#: ... over this time, s.
PROMISED_DURATION = 600.0


@dataclass(frozen=True)
class Value:
    """
    One value computed inside a step, in increment (Shu-Osher) form.

    With ``D_j = Y_j - y0`` the increment of value ``j`` (``D_0 = 0``: value 0 is the state at the
    start of the step) and ``K_j = dt f(Y_j)`` the scaled derivative at an evaluated value::

        D_i = sum(coefficient * D_index for index, coefficient in base)
              + sum(rows)[j] * K_j  (summed over evaluated j < i)

    For a commutator-free method the quaternion of value ``i`` is instead
    ``q_base ⊗ exp(rows[0] · F) ⊗ exp(rows[1] · F) ⊗ ...`` with ``F_j = dt w_j / 2`` (a single
    base value with coefficient 1, or the initial state), while the rates follow the formula above.

    Attributes
    ----------
    base : tuple of (int, float)
        Earlier values the increment builds on; empty = the initial state.
    rows : tuple of tuple of float
        Coefficient rows over all values of the step (zero for values not evaluated).
    evaluate : bool
        Whether the derivative is evaluated at this value (a stage).

    """

    base: tuple = ()
    rows: tuple = ()
    evaluate: bool = True


@dataclass(frozen=True)
class IntegratorMethod:
    """
    A fixed-step method as data: the values of one step and the update.

    Attributes
    ----------
    name : str
        Registry key.
    order : int
        Classical order of convergence (global error ~ dt^order).
    kind : str
        ``'runge_kutta'`` (every component, the quaternion too, combined linearly) or
        ``'commutator_free'`` (the quaternion advanced on the unit sphere by exponentials).
    values : tuple of Value
        ``values[0]`` is the initial state (always evaluated); then the values in order.
    output : Value
        The update ``y0 + D_out`` (never evaluated within the step).
    description : str
        One line for documentation and error messages.
    error_constant : float
        ``C`` of the attitude error ``C |w| T (|w| dt)^order`` after a time ``T`` (see the
        module docstring), measured on torque-free tumbles; used by :meth:`accurate_rate`.

    """

    name: str
    order: int
    kind: str
    values: tuple
    output: Value
    description: str
    error_constant: float

    @property
    def evaluations(self):
        """Count the derivative evaluations per step."""
        return sum(1 for value in self.values if value.evaluate)

    @functools.cached_property
    def stability_limit(self):
        """
        Return the imaginary-axis stability limit of the table (oscillation: ``|w| dt``).

        The largest ``y`` (to 1e-3) such that ``|R(i y')| <= 1 + 1e-9`` for every ``y' <= y``,
        with ``R(z) = 1 + z b^T (I - z A)^-1 1`` the stability function of the Butcher tableau
        (for a commutator-free method, that of its linear components). The slack forgives the
        extrapolation's ``|R| - 1`` of a few 1e-9 near ``y = 1``: below 1e-9 per step an error
        grows by less than 1e-3 over a million steps.
        """
        return self._stability_bound(1j)

    @functools.cached_property
    def real_stability_limit(self):
        """Return the same bound on the negative real axis (decay, e.g. friction: ``c dt / J``)."""
        return self._stability_bound(-1.0)

    def _stability_bound(self, direction):
        a, b, _ = (np.array(part) for part in self.butcher_tableau())
        z = direction * np.arange(1, 40001) * 1e-3
        stages = []
        for row in a:
            stages.append(1.0 + z * sum(coefficient * stage for coefficient, stage
                                        in zip(row, stages) if coefficient))
        growth = np.abs(1.0 + z * sum(weight * stage for weight, stage in zip(b, stages)))
        unstable = np.flatnonzero(growth > 1.0 + 1e-9)
        if not unstable.size:
            return float(abs(z[-1]))
        return float(abs(z[unstable[0] - 1])) if unstable[0] else 0.0

    def accurate_rate(self, dt):
        """
        Return the largest ``|w|`` (rad/s) at which a step ``dt`` (s) keeps the promise.

        The promise: attitude error at most :data:`PROMISED_ERROR` rad over
        :data:`PROMISED_DURATION` s, from ``C |w| T (|w| dt)^p <= error``.
        """
        p = self.order
        return (PROMISED_ERROR / (self.error_constant * PROMISED_DURATION * abs(dt) ** p)) ** (
            1.0 / (p + 1))

    def butcher_tableau(self):
        """
        Expand into the equivalent Butcher tableau over the evaluated values.

        Returns
        -------
        a : list of list of float
            ``Y_i = y0 + sum_j a[i][j] K_j`` (rates; for a Runge-Kutta method also q).
        b : list of float
            ``y1 = y0 + sum_j b[j] K_j``.
        c : list of float
            Stage times as fractions of the step, ``c_i = sum_j a[i][j]``.

        """
        *expanded, b_full = self.expanded_rows()
        stages = [i for i, value in enumerate(self.values) if value.evaluate]
        a = [[expanded[i][j] for j in stages] for i in stages]
        return a, [b_full[j] for j in stages], [math.fsum(row) for row in a]

    def expanded_rows(self):
        """
        Return each value's increment (and last the update's) as one row over all values.

        ``D_i = sum_j row_i[j] K_j``: the bases expanded into their own rows. ``fsum(row_i)``
        is the value's time within the step, as a fraction of ``dt``.
        """
        n = len(self.values)
        expanded = []
        for value in self.values + (self.output,):
            row = [0.0] * n
            for index, coefficient in value.base:
                for j in range(n):
                    row[j] += coefficient * expanded[index][j]
            for extra in value.rows:
                for j in range(n):
                    row[j] += extra[j]
            expanded.append(row)
        return expanded


def _runge_kutta(name, order, rows, weights, description, error_constant):
    """Build a method from its Butcher tableau (``rows[i]``: the stage's row, zero-padded)."""
    n = len(weights)

    def padded(row):
        return (tuple(float(v) for v in row) + (0.0,) * (n - len(row)),)

    values = (Value(),) + tuple(Value(rows=padded(row)) for row in rows[1:])
    return IntegratorMethod(name, order, 'runge_kutta', values, Value(rows=padded(weights)),
                            description, error_constant)


def _extrapolated_midpoint(name, sequence, description, error_constant):
    """
    Gragg-Bulirsch-Stoer: explicit midpoint rule with ``n_j`` substeps, extrapolated to 0.

    For each ``n`` of the (even) ``sequence``: ``Y_1 = y0 + K_0 / n``,
    ``Y_{k+1} = Y_{k-1} + 2 K(Y_k) / n``, ``T = Y_n`` (no smoothing step); Gragg's expansion of
    ``T`` is in even powers of ``dt / n``, so extrapolating the polynomial in ``(1 / n)^2`` to 0
    with the Lagrange weights ``w_j = prod_{i != j} n_j^2 / (n_j^2 - n_i^2)`` (exact rationals)
    has order ``2 len(sequence)``. The result is an explicit Runge-Kutta method with
    ``1 + sum(n - 1)`` stages; written in increment form every stage costs one derivative and
    14 multiply-adds, and the increments (not the values) are combined, which keeps the
    alternating large weights from amplifying rounding.
    """
    values = [Value()]
    finals = []
    total = 1 + sum(sequence)

    def row(index, coefficient):
        entries = [0.0] * total
        entries[index] = coefficient
        return (tuple(entries),)

    for n in sequence:
        previous, current = None, len(values)
        values.append(Value(rows=row(0, 1.0 / n)))
        for k in range(1, n):
            base = () if previous is None else ((previous, 1.0),)
            values.append(Value(base=base, rows=row(current, 2.0 / n), evaluate=k < n - 1))
            previous, current = current, len(values) - 1
        finals.append(current)
    weights = []
    for j, nj in enumerate(sequence):
        weight = Fraction(1)
        for i, ni in enumerate(sequence):
            if i != j:
                weight *= Fraction(nj * nj, nj * nj - ni * ni)
        weights.append(float(weight))
    output = Value(base=tuple(zip(finals, weights)))
    return IntegratorMethod(name, 2 * len(sequence), 'runge_kutta', tuple(values), output,
                            description, error_constant)


# Dormand & Prince (1980) / Hairer, Norsett & Wanner, Solving ODEs I, DOP853: the 12-stage
# 8th-order propagating tableau (the embedded estimators are not needed at a fixed step).
_DOP853_ROWS = (
    (),
    (5.26001519587677318785587544488e-2,),
    (1.97250569845378994544595329183e-2, 5.91751709536136983633785987549e-2),
    (2.95875854768068491816892993775e-2, 0.0, 8.87627564304205475450678981324e-2),
    (2.41365134159266685502369798665e-1, 0.0, -8.84549479328286085344864962717e-1,
     9.24834003261792003115737966543e-1),
    (3.7037037037037037037037037037e-2, 0.0, 0.0, 1.70828608729473871279604482173e-1,
     1.25467687566822425016691814123e-1),
    (3.7109375e-2, 0.0, 0.0, 1.70252211019544039314978060272e-1,
     6.02165389804559606850219397283e-2, -1.7578125e-2),
    (3.70920001185047927108779319836e-2, 0.0, 0.0, 1.70383925712239993810214054705e-1,
     1.07262030446373284651809199168e-1, -1.53194377486244017527936158236e-2,
     8.27378916381402288758473766002e-3),
    (6.24110958716075717114429577812e-1, 0.0, 0.0, -3.36089262944694129406857109825,
     -8.68219346841726006818189891453e-1, 2.75920996994467083049415600797e1,
     2.01540675504778934086186788979e1, -4.34898841810699588477366255144e1),
    (4.77662536438264365890433908527e-1, 0.0, 0.0, -2.48811461997166764192642586468,
     -5.90290826836842996371446475743e-1, 2.12300514481811942347288949897e1,
     1.52792336328824235832596922938e1, -3.32882109689848629194453265587e1,
     -2.03312017085086261358222928593e-2),
    (-9.3714243008598732571704021658e-1, 0.0, 0.0, 5.18637242884406370830023853209,
     1.09143734899672957818500254654, -8.14978701074692612513997267357,
     -1.85200656599969598641566180701e1, 2.27394870993505042818970056734e1,
     2.49360555267965238987089396762, -3.0467644718982195003823669022),
    (2.27331014751653820792359768449, 0.0, 0.0, -1.05344954667372501984066689879e1,
     -2.00087205822486249909675718444, -1.79589318631187989172765950534e1,
     2.79488845294199600508499808837e1, -2.85899827713502369474065508674,
     -8.87285693353062954433549289258, 1.23605671757943030647266201528e1,
     6.43392746015763530355970484046e-1),
)
_DOP853_WEIGHTS = (
    5.42937341165687622380535766363e-2, 0.0, 0.0, 0.0, 0.0, 4.45031289275240888144113950566,
    1.89151789931450038304281599044, -5.8012039600105847814672114227,
    3.1116436695781989440891606237e-1, -1.52160949662516078556178806805e-1,
    2.01365400804030348374776537501e-1, 4.47106157277725905176885569043e-2)

# Error constants C (module docstring): the largest values measured over 600 s of torque-free
# tumbles (truth: the Jacobi-elliptic solution) of five bodies, diag(4, 7, 9), (0.061, 0.144,
# 0.185), (1, 2, 2.9), (1, 1.5, 2.4) and (2, 2.2, 3) kg m^2, two random rate directions each, in
# the truncation-dominated range (|w| dt = 0.008 for rk4 and cf4, 0.5 for rk8, 1.8 for gbs14),
# times 1.1-1.5. They spread with the inertia ratios (rk4 5e-4 to 1.35e-3, cf4 7e-6 to 1.4e-3,
# rk8 3e-10 to 3.5e-7, gbs14 4e-17 to 3e-12): the bound is for the worst of these bodies.
_RK4_ERROR_CONSTANT = 1.5e-3
_CF4_ERROR_CONSTANT = 1.5e-3
_RK8_ERROR_CONSTANT = 5e-7
_GBS14_ERROR_CONSTANT = 5e-12

# Celledoni, Marthinsen & Owren (2003), "Commutator-free Lie group methods", the 4th-order
# method on the classic RK4 stages. Rows are listed in order of application: the body rates act
# on the right of q (dq/dt = q ⊗ w/2), so q_i = q_base ⊗ exp(first) ⊗ exp(second).
_CF4 = IntegratorMethod(
    'cf4', 4, 'commutator_free',
    (Value(),
     Value(rows=((0.5, 0.0, 0.0, 0.0),)),
     Value(rows=((0.0, 0.5, 0.0, 0.0),)),
     Value(base=((1, 1.0),), rows=((-0.5, 0.0, 1.0, 0.0),))),
    Value(rows=((0.25, 1 / 6, 1 / 6, -1 / 12), (-1 / 12, 1 / 6, 1 / 6, 0.25))),
    'commutator-free Lie-group RK4 (Celledoni-Marthinsen-Owren): 4 evaluations and 5 unit-'
    'quaternion exponentials per step, |q| = 1 by construction',
    error_constant=_CF4_ERROR_CONSTANT)

#: The registry: name -> :class:`IntegratorMethod`.
INTEGRATORS = {
    method.name: method for method in (
        _runge_kutta(
            'rk4', 4, ((), (0.5,), (0.0, 0.5), (0.0, 0.0, 1.0)), (1 / 6, 1 / 3, 1 / 3, 1 / 6),
            'classic 4th-order Runge-Kutta: 4 evaluations per step, q renormalised',
            _RK4_ERROR_CONSTANT),
        _runge_kutta(
            'rk8', 8, _DOP853_ROWS, _DOP853_WEIGHTS,
            'Dormand-Prince 8th-order Runge-Kutta (DOP853 tableau, fixed step): 12 evaluations '
            'per step, q renormalised', _RK8_ERROR_CONSTANT),
        _CF4,
        _extrapolated_midpoint(
            'gbs14', (2, 4, 6, 8, 10, 12, 14),
            'Gragg-Bulirsch-Stoer extrapolated midpoint, fixed sequence 2, 4, ..., 14, order 14: '
            '50 evaluations per step, for long steps (seconds); q renormalised',
            _GBS14_ERROR_CONSTANT),
    )
}


def _check_table(method):
    """Refuse a malformed table at import: explicit, sized rows, valid bases, weights sum to 1."""
    size = len(method.values)
    if method.values[0] != Value():
        raise ValueError('%s: value 0 must be the initial state' % method.name)
    for i, value in enumerate(method.values + (method.output,)):
        for row in value.rows:
            if len(row) != size or any(
                    row[j] != 0.0 and (j >= i or not method.values[j].evaluate)
                    for j in range(size)):
                raise ValueError('%s: value %d has a row that is not explicit' % (method.name, i))
        if any(not 0 <= index < min(i, size) for index, _ in value.base):
            raise ValueError('%s: value %d builds on a later value' % (method.name, i))
        if method.kind == 'commutator_free' and (
                len(value.base) > 1 or any(c != 1.0 for _, c in value.base)):
            raise ValueError('%s: value %d: a group base is one value of weight 1'
                             % (method.name, i))
    _, weights, _ = method.butcher_tableau()
    if abs(math.fsum(weights) - 1.0) > 1e-13:
        raise ValueError('%s: weights sum to %r, not 1' % (method.name, math.fsum(weights)))


for _method in INTEGRATORS.values():
    _check_table(_method)


# ---------------------------------------------------------------------------------------------
# The manifold of the attitude-like states, and the one stepping routine.

class UnitQuaternionBlock:
    """
    Four components of a state that are a quaternion ``(x, y, z, w)`` moved from the right.

    The block's motion is ``dq/dt = 1/2 q ⊗ (v, 0)`` for some vector ``v`` (rad/s; for an
    attitude, the body rates): the group of unit quaternions acting on itself by right
    multiplication, whose Lie algebra is the rotation-vector rates. The stepping routine uses
    it for commutator-free methods (:meth:`algebra`, :meth:`exponential`) and, after every
    step of any method, to put the quaternion back on the unit sphere (:meth:`project`).

    Parameters
    ----------
    offset : int
        Index of the block's ``x`` component in the state.

    """

    def __init__(self, offset):
        self.offset = int(offset)

    @staticmethod
    def algebra(x, y, z, w, dx, dy, dz, dw):
        """
        Return the ``v`` (rad/s) of a derivative: the vector part of ``2 q^-1 ⊗ dq/dt``.

        ``q^-1 = conj(q) / |q|^2``; the scalar part of ``conj(q) ⊗ dq/dt`` vanishes for a
        derivative tangent to the sphere and is dropped.
        """
        scale = 2.0 / (x * x + y * y + z * z + w * w)
        vx, vy, vz, _ = multiply_kernel(MATH, -x, -y, -z, w, dx, dy, dz, dw)
        return vx * scale, vy * scale, vz * scale

    @staticmethod
    def exponential(x, y, z, w, vx, vy, vz):
        """Return ``q ⊗ exp(v)``: ``q`` turned about its own axes by the rotation vector ``v``."""
        return multiply_kernel(MATH, x, y, z, w,
                               *_rotation_vector_quaternion_kernel(MATH, vx, vy, vz))

    def project(self, state):
        """
        Return ``(state with the block divided by its norm, |q|^2 before)``.

        A zero or non-finite block gives NaN components (the caller checks the squared norm).
        """
        start = self.offset
        x, y, z, w = state[start:start + 4]
        norm_square = x * x + y * y + z * z + w * w
        scale = 1.0 / math.sqrt(norm_square) if 0.0 < norm_square < _INFINITY else math.nan
        return (state[:start] + (x * scale, y * scale, z * scale, w * scale) +
                state[start + 4:]), norm_square


class _Source:
    """Accumulates the indented lines of a step and names its dt-scaled coefficients."""

    def __init__(self):
        self.lines = []
        self.scaled = {}

    def __call__(self, line, indent=2):
        self.lines.append('    ' * indent + line)

    def times_dt(self, coefficient):
        """Name of the local ``coefficient * dt`` (declared at the top of the step)."""
        if coefficient == 1.0:
            return 'dt'
        if coefficient not in self.scaled:
            self.scaled[coefficient] = 'h%d' % len(self.scaled)
        return self.scaled[coefficient]


def _combination(source, terms):
    """
    Source of ``sum(coefficient * name)`` over ``(coefficient, scaled, name)`` terms.

    ``scaled`` terms are multiplied by ``dt`` too; zero terms are dropped and the names that
    share a coefficient are added before the one multiplication. Empty: ``''``.
    """
    groups = {}
    for coefficient, scaled, name in terms:
        if coefficient != 0.0:
            groups.setdefault((coefficient, scaled), []).append(name)
    parts = []
    for (coefficient, scaled), names in groups.items():
        operand = names[0] if len(names) == 1 else '(%s)' % ' + '.join(names)
        if scaled:
            parts.append('+ %s * %s' % (source.times_dt(coefficient), operand))
        elif coefficient == 1.0:
            parts.append('+ ' + operand)
        else:
            parts.append('+ %r * %s' % (coefficient, operand))
    return ' '.join(parts)[2:]


def _increment_terms(value, component, evaluated):
    """Terms of one component's increment: earlier increments, then summed rows times K."""
    terms = [(coefficient, False, 'd%d_%d' % (index, component))
             for index, coefficient in value.base if index != 0]
    summed = [math.fsum(column) for column in zip(*value.rows)]
    return terms + [(summed[j], True, 'k%d_%d' % (j, component)) for j in evaluated
                    if j < len(summed)]


def step_source(method, size, manifold_offset=None):
    """
    Write the Python source of one step of ``method`` for a state of ``size`` floats.

    Parameters
    ----------
    method : IntegratorMethod or str
        The table, or its name in :data:`INTEGRATORS`.
    size : int
        Number of floats in the state.
    manifold_offset : int, optional
        Index of the quaternion block (required for a commutator-free method).

    Returns
    -------
    str
        ``def factory(f, algebra, exponential): def step(t, y, dt, u): ...; return step``:
        ``step`` returns the state after ``dt`` (the quaternion block not yet renormalised).

    """
    if isinstance(method, str):
        method = INTEGRATORS[method]
    group = method.kind == 'commutator_free'
    if group and manifold_offset is None:
        raise ValueError('%s needs a state with a quaternion block' % method.name)
    block = range(manifold_offset, manifold_offset + 4) if group else range(0)
    linear = [c for c in range(size) if c not in block]
    times = [math.fsum(row) for row in method.expanded_rows()]
    bases = {index for value in method.values + (method.output,) for index, _ in value.base}
    evaluated = []
    quaternions = {0: tuple('y%d' % c for c in block)}
    body = _Source()

    def exponentials(value, serial):
        names = quaternions[value.base[0][0]] if value.base else quaternions[0]
        for number, row in enumerate(value.rows):
            rotation = [_combination(body, [(coefficient, True, 'v%d_%d' % (j, axis))
                                            for j, coefficient in enumerate(row)]) or '0.0'
                        for axis in range(3)]
            new = tuple('q%s_%d_%d' % (serial, number, axis) for axis in range(4))
            body('%s = exponential(%s, %s)' % (', '.join(new), ', '.join(names),
                                               ', '.join(rotation)))
            names = new
        return names

    for i, value in enumerate(method.values):
        components = ['y%d' % c for c in range(size)]
        if i:
            for c in linear:
                expression = _combination(body, _increment_terms(value, c, evaluated))
                if i in bases:
                    body('d%d_%d = %s' % (i, c, expression or '0.0'))
                    components[c] = 'y%d + d%d_%d' % (c, i, c)
                elif expression:
                    components[c] = 'y%d + %s' % (c, expression)
            if group:
                quaternions[i] = exponentials(value, i)
                for c, name in zip(block, quaternions[i]):
                    components[c] = name
        if not value.evaluate:
            continue
        stage_time = 't' if times[i] == 0.0 else 't + %s' % body.times_dt(times[i])
        state = 'y' if i == 0 else '(%s,)' % ', '.join(components)
        body('%s, = f(%s, %s, u)' % (', '.join('k%d_%d' % (i, c) for c in range(size)),
                                     stage_time, state))
        if group:
            body('v%d_0, v%d_1, v%d_2 = algebra(%s, %s)' % (
                i, i, i, ', '.join(quaternions[i]),
                ', '.join('k%d_%d' % (i, c) for c in block)))
        evaluated.append(i)
    result = ['y%d' % c for c in range(size)]
    for c in linear:
        expression = _combination(body, _increment_terms(method.output, c, evaluated))
        if expression:
            result[c] = 'y%d + %s' % (c, expression)
    if group:
        for c, name in zip(block, exponentials(method.output, 'out')):
            result[c] = name
    body('return (%s,)' % ', '.join(result))
    head = ['def factory(f, algebra, exponential):', '    def step(t, y, dt, u):',
            '        %s, = y' % ', '.join('y%d' % c for c in range(size))]
    head += ['        %s = %r * dt' % (name, coefficient)
             for coefficient, name in body.scaled.items()]
    return '\n'.join(head + body.lines + ['    return step']) + '\n'


@functools.lru_cache(maxsize=None)
def _compiled(method_name, size, manifold_offset):
    namespace = {}
    source = step_source(method_name, size, manifold_offset)
    code = compile(source, '<%s step, %d floats>' % (method_name, size), 'exec')
    exec(code, namespace)  # noqa: S102 - linear combinations written from our own tables
    return namespace['factory']


class Stepper:
    """
    One method bound to one model: :attr:`step` advances a state of floats by ``dt``.

    Attributes
    ----------
    method : IntegratorMethod
    model : object
        ``size``, ``derivative(t, state, inputs)`` and ``manifold`` (see the module docstring).
    name, order : str, int
        The method's.
    step : callable
        ``step(t, state, dt, inputs) -> state``: advance ``state`` (a tuple of ``model.size``
        floats) from ``t`` (s) by ``dt`` (s; may be negative, backwards in time) with ``inputs``
        passed to every derivative evaluation, then renormalise the quaternion block. A zero
        or non-finite quaternion comes back as NaN.

    """

    def __init__(self, method, model):
        """Bind ``method`` to ``model``; use :func:`make_stepper`."""
        self.method = method
        self.model = model
        self.name = method.name
        self.order = method.order
        manifold = model.manifold
        offset = None if manifold is None else manifold.offset
        advance = _compiled(method.name, model.size, offset)(
            model.derivative, UnitQuaternionBlock.algebra, UnitQuaternionBlock.exponential)
        self._norm_square = [1.0]
        if manifold is None:
            self.step = advance
            return
        project, norm_square = manifold.project, self._norm_square

        def step(t, state, dt, inputs):
            state, norm_square[0] = project(advance(t, state, dt, inputs))
            return state

        self.step = step

    @property
    def norm_error(self):
        """``| |q| - 1 |`` after the last step, before renormalisation (0 before any step)."""
        return abs(math.sqrt(self._norm_square[0]) - 1.0)

    def __repr__(self):
        """Return ``Stepper('rk4', model)``."""
        return 'Stepper(%r, %r)' % (self.name, self.model)


def make_stepper(name, model):
    """
    Build a stepper for the method ``name`` and ``model``.

    Parameters
    ----------
    name : str
        A key of :data:`INTEGRATORS`.
    model : object
        ``size``, ``derivative(t, state, inputs)`` and ``manifold`` (e.g. an
        :class:`~attitude_sim.core.dynamics.AttitudeModel`).

    Returns
    -------
    Stepper

    Raises
    ------
    ValueError
        For an unknown name (the message lists the valid ones).

    """
    if name not in INTEGRATORS:
        raise ValueError('unknown integrator %r; valid: %s' % (
            name, ', '.join('%r (%s)' % (k, v.description) for k, v in INTEGRATORS.items())))
    return Stepper(INTEGRATORS[name], model)
