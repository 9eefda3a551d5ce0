# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Fixed-step integrators for the attitude state, each defined by its coefficient table.

State and conventions are those of :mod:`attitude_sim.core.dynamics`: a tuple of 7 Python floats
``(qx, qy, qz, qw, wx, wy, wz)``; quaternion ROS order, Hamilton, body in inertial
(``v_I = R(q) v_B``); body rates in body axes, rad/s; ``dq/dt = 1/2 q ⊗ (w, 0)`` and
``I dw/dt = M - w × (I w)`` with the full symmetric tensor (principal-axis form when it is
diagonal). The torque ``M`` (N m) is held constant over a step (zero-order hold), in body axes
or, with ``torque_inertial=True``, in inertial axes: then it is rotated into body axes with the
stage attitude at every derivative evaluation, not once per step.

Methods (:data:`INTEGRATORS`)
-----------------------------
Cost measured on this project's 2-core benchmark machine, CPython 3.11, one step on the float
path, I = diag(4, 7, 9), torque in body axes (``bench/bench_dynamics.py`` prints the full table,
including inertial torque and full tensors, which cost 1.3-1.6x more):

=========  =====  ==============  ========  ============================================
name       order  evaluations     µs/step   what it is
=========  =====  ==============  ========  ============================================
``rk4``    4      4               2.0       classic Runge-Kutta; q renormalised
``cf4``    4      4 + 5 exp       3.4       commutator-free Lie-group RK4 (Celledoni,
                                            Marthinsen & Owren 2003): q advanced by
                                            products of unit-quaternion exponentials,
                                            ``|q| = 1`` by construction; rates as RK4
``rk8``    8      12              10        Dormand-Prince 8th order (DOP853's
                                            propagating tableau at a fixed step)
``gbs14``  14     50              29        Gragg-Bulirsch-Stoer: explicit midpoint with
                                            2, 4, ..., 14 substeps extrapolated to order 14,
                                            for long steps (1-2.5 s)
=========  =====  ==============  ========  ============================================

Accuracy, torque-free I = diag(4, 7, 9) kg m^2 tumbling at w0 = (0.3, 0.1, 0.2) rad/s over
600 s, against the Jacobi-elliptic truth (:mod:`attitude_sim.core.analytic`):

- ``rk4`` at the default 1 ms: rates 1e-12 rad/s, attitude 5e-12 rad, T and |H_I| drift
  < 1e-13 (rounding-limited: at 10 ms, 2.6e-11 rad; truncation scales as (|w| dt)^4, so 1 ms
  keeps 1e-9 rad over 10 minutes up to |w| of about 4 rad/s).
- ``cf4``: the same rate error as ``rk4`` (its rates are RK4's) and 2-3x less attitude error at
  a given step; ``rk8``: 1.5e-12 rad at 0.5 s; ``gbs14``: 7e-13 rad at 2.5 s, 7 ms of CPU for the
  whole 600 s (the benchmark's fastest at 1e-11 rad; Basilisk's best needs 100+ ms).

``DEFAULT_INTEGRATOR = 'rk4'`` at ``DEFAULT_INTEGRATION_STEP = 0.001`` s: 2 µs per step is 2 ms of
CPU per simulated second, so a 1 kHz plant at 50x real time spends about 10 % of a core on
integration; a 1 ms step also bounds the latency of a torque command to 1 ms.

Design
------
One engine serves every table. A method (:class:`IntegratorMethod`) is a list of
:class:`Value` rows in increment (Shu-Osher) form: each value's increment over the step's start
is a combination of earlier increments and of the scaled derivatives ``K_j = dt f(Y_j)``. A
Butcher tableau is the special case with no earlier increments; the extrapolated midpoint rule
builds each substep on the one before last; a commutator-free method's quaternion is a product
of exponentials of its rows instead. From a table and the tensor form (diagonal or full) the
engine writes the straight-line Python source of one step, coefficients as literals, zero terms
dropped and equal coefficients factored, and compiles it once (:func:`step_source` shows it).
Measured on RK4, this generated step costs 2 µs against 7.7 µs for a loop over the same
coefficient table with a float derivative and about 40 µs with numpy 7-vectors (per-call
overhead, not arithmetic, dominates a 7-float step in CPython), so the hot path is the
generated code. Combining increments rather than values keeps the extrapolation's alternating
weights from amplifying rounding (tested: 1e-12 rad floors over 600 s).

After each step the quaternion is renormalised; ``Stepper.norm_error`` reports ``| |q| - 1 |``
of the last step before that renormalisation (what the method itself lost: ~1e-16 for ``cf4``,
O(dt^5) for the others). Pass Python floats: numpy scalars work but make a step ~2.5x slower.
"""

from dataclasses import dataclass
from fractions import Fraction
import math

from attitude_sim.core.dynamics import Inertia

#: Name of the method the simulator uses unless told otherwise.
DEFAULT_INTEGRATOR = 'rk4'

#: Default fixed integration step, s (1 kHz).
DEFAULT_INTEGRATION_STEP = 0.001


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

    """

    name: str
    order: int
    kind: str
    values: tuple
    output: Value
    description: str

    @property
    def evaluations(self):
        """Count the derivative evaluations per step."""
        return sum(1 for value in self.values if value.evaluate)

    @property
    def stages(self):
        """Alias of :attr:`evaluations` (stages = derivative evaluations per step)."""
        return self.evaluations

    @property
    def exponentials(self):
        """Quaternion exponentials per step (0 for a Runge-Kutta method)."""
        if self.kind != 'commutator_free':
            return 0
        return sum(len(value.rows) for value in self.values + (self.output,))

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
        n = len(self.values)
        expanded = []

        def expand(value):
            row = [0.0] * n
            for index, coefficient in value.base:
                for j in range(n):
                    row[j] += coefficient * expanded[index][j]
            for extra in value.rows:
                for j in range(n):
                    row[j] += extra[j]
            return row

        for value in self.values:
            expanded.append(expand(value))
        stages = [i for i, value in enumerate(self.values) if value.evaluate]
        a = [[expanded[i][j] for j in stages] for i in stages]
        b_full = expand(self.output)
        return a, [b_full[j] for j in stages], [math.fsum(row) for row in a]


def _runge_kutta(name, order, rows, weights, description):
    """Build a method from its Butcher tableau (``rows[i]``: the stage's row, zero-padded)."""
    n = len(weights)

    def padded(row):
        return (tuple(float(v) for v in row) + (0.0,) * (n - len(row)),)

    values = (Value(),) + tuple(Value(rows=padded(row)) for row in rows[1:])
    return IntegratorMethod(name, order, 'runge_kutta', values, Value(rows=padded(weights)),
                            description)


def _extrapolated_midpoint(name, sequence, description):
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
                            description)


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
    'quaternion exponentials per step, |q| = 1 by construction')

#: The registry: name -> :class:`IntegratorMethod`.
INTEGRATORS = {
    method.name: method for method in (
        _runge_kutta(
            'rk4', 4, ((), (0.5,), (0.0, 0.5), (0.0, 0.0, 1.0)), (1 / 6, 1 / 3, 1 / 3, 1 / 6),
            'classic 4th-order Runge-Kutta: 4 evaluations per step, q renormalised'),
        _runge_kutta(
            'rk8', 8, _DOP853_ROWS, _DOP853_WEIGHTS,
            'Dormand-Prince 8th-order Runge-Kutta (DOP853 tableau, fixed step): 12 evaluations '
            'per step, q renormalised'),
        _CF4,
        _extrapolated_midpoint(
            'gbs14', (2, 4, 6, 8, 10, 12, 14),
            'Gragg-Bulirsch-Stoer extrapolated midpoint, fixed sequence 2, 4, ..., 14, order 14: '
            '50 evaluations per step, for long steps (seconds); q renormalised'),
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
# The engine: straight-line source of one step from a table.

def _literal(value):
    return repr(float(value))


def _combination(terms):
    """Source of ``sum(c * name)`` over the non-zero terms, equal coefficients factored out."""
    groups = {}
    for coefficient, name in terms:
        if coefficient != 0.0:
            groups.setdefault(coefficient, []).append(name)
    parts = []
    for coefficient, names in groups.items():
        operand = names[0] if len(names) == 1 else '(%s)' % ' + '.join(names)
        if abs(coefficient) != 1.0:
            operand = '%s * %s' % (_literal(abs(coefficient)), operand)
        parts.append(('-' if coefficient < 0.0 else '+', operand))
    if not parts:
        return ''
    sign, first = parts[0]
    return ('-' if sign == '-' else '') + first + ''.join(' %s %s' % p for p in parts[1:])


def _shifted(base, expression):
    return '%s + (%s)' % (base, expression) if expression else base


class _Writer:
    """Accumulates indented source lines and hands out fresh temporary names."""

    def __init__(self):
        self.lines = []
        self.indent = 0
        self.serial = 0

    def __call__(self, line):
        self.lines.append('    ' * self.indent + line)

    def fresh(self, prefix):
        self.serial += 1
        return '%s%d' % (prefix, self.serial)


def _emit_body_torque(out, quaternion, diagonal, inertial):
    """Names of this evaluation's body torque terms (scaled by dt / I_i for a diagonal tensor)."""
    if not inertial:
        return ('mx', 'my', 'mz')
    x, y, z, w = quaternion
    # conj(q) ⊗ M ⊗ q = |q|^2 M - w t + u x t with t = 2 u x M (u, w: vector and scalar part of
    # q): R(q)^T M on |q| = 1. Stage quaternions of an RK method are off the sphere by O(dt^2);
    # this smooth extension keeps the method's order (the exact flow stays on the sphere), and
    # being the sandwich product it commutes with a change of body axes, so the principal and
    # the full-tensor forms give the same trajectory to rounding.
    out('ux = %s * mz2 - %s * my2' % (y, z))
    out('uy = %s * mx2 - %s * mz2' % (z, x))
    out('uz = %s * my2 - %s * mx2' % (x, y))
    out('un = %s * %s + %s * %s + %s * %s + %s * %s' % (x, x, y, y, z, z, w, w))
    out('bx = un * mx - %s * ux + %s * uz - %s * uy' % (w, y, z))
    out('by = un * my - %s * uy + %s * ux - %s * uz' % (w, z, x))
    out('bz = un * mz - %s * uz + %s * uy - %s * ux' % (w, x, y))
    if diagonal:
        return ('jx * bx', 'jy * by', 'jz * bz')
    return ('bx', 'by', 'bz')


def _emit_rates_derivative(out, index, quaternion, rates, diagonal, inertial):
    """``Kp, Kq, Kr`` of an evaluation: ``dt * dw/dt``."""
    p, q, r = rates
    tx, ty, tz = _emit_body_torque(out, quaternion, diagonal, inertial)
    if diagonal:
        # Principal-axis form, gx = dt (I2 - I3) / I1 and cyclic.
        out('Kp%d = %s + gx * %s * %s' % (index, tx, q, r))
        out('Kq%d = %s + gy * %s * %s' % (index, ty, r, p))
        out('Kr%d = %s + gz * %s * %s' % (index, tz, p, q))
        return
    # Full tensor: dt I^-1 (M - w x I w), Jab = dt (I^-1)_ab.
    out('hx = Ixx * %s + Ixy * %s + Ixz * %s' % (p, q, r))
    out('hy = Ixy * %s + Iyy * %s + Iyz * %s' % (p, q, r))
    out('hz = Ixz * %s + Iyz * %s + Izz * %s' % (p, q, r))
    out('ex = %s - %s * hz + %s * hy' % (tx, q, r))
    out('ey = %s - %s * hx + %s * hz' % (ty, r, p))
    out('ez = %s - %s * hy + %s * hx' % (tz, p, q))
    out('Kp%d = Jxx * ex + Jxy * ey + Jxz * ez' % index)
    out('Kq%d = Jxy * ex + Jyy * ey + Jyz * ez' % index)
    out('Kr%d = Jxz * ex + Jyz * ey + Jzz * ez' % index)


def _emit_quaternion_derivative(out, index, quaternion, rates):
    """``Kx, Ky, Kz, Kw`` of an evaluation: ``dt * dq/dt = q ⊗ (dt w / 2, 0)``."""
    x, y, z, w = quaternion
    p, q, r = rates
    out('ax = hdt * %s' % p)
    out('ay = hdt * %s' % q)
    out('az = hdt * %s' % r)
    out('Kx%d = %s * ax + %s * az - %s * ay' % (index, w, y, z))
    out('Ky%d = %s * ay + %s * ax - %s * az' % (index, w, z, x))
    out('Kz%d = %s * az + %s * ay - %s * ax' % (index, w, x, y))
    out('Kw%d = -(%s * ax + %s * ay + %s * az)' % (index, x, y, z))


def _emit_exponential_product(out, base, row):
    """Emit ``base ⊗ exp(sum_j row[j] F_j)`` (``F_j = dt w_j / 2``); return the result's names."""
    for axis in 'xyz':
        out('v%s = %s' % (axis, _combination(
            [(coefficient, 'F%s%d' % (axis, j)) for j, coefficient in enumerate(row)]) or '0.0'))
    out('an = sqrt(vx * vx + vy * vy + vz * vz)')
    # sin(a) / a; below 1e-4 rad its series to a^2 is exact in double precision (a^4 / 120).
    out('sa = sin(an) / an if an > 1e-4 else 1.0 - an * an / 6.0')
    out('ew = cos(an)')
    out('ex = sa * vx')
    out('ey = sa * vy')
    out('ez = sa * vz')
    bx, by, bz, bw = base
    names = tuple(out.fresh(prefix) for prefix in ('ux', 'uy', 'uz', 'uw'))
    out('%s = %s * ex + %s * ew + %s * ez - %s * ey' % (names[0], bw, bx, by, bz))
    out('%s = %s * ey - %s * ez + %s * ew + %s * ex' % (names[1], bw, bx, by, bz))
    out('%s = %s * ez + %s * ey - %s * ex + %s * ew' % (names[2], bw, bx, by, bz))
    out('%s = %s * ew - %s * ex - %s * ey - %s * ez' % (names[3], bw, bx, by, bz))
    return names


def _increment_terms(value, axis, size):
    """Terms of ``D_i`` for one component: base increments and summed rows times K."""
    summed = [math.fsum(column) for column in zip(*value.rows)] if value.rows else [0.0] * size
    terms = [(coefficient, 'd%s%d' % (axis, index)) for index, coefficient in value.base
             if index != 0]
    return terms + [(summed[j], 'K%s%d' % (axis, j)) for j in range(size)]


def _emit_step(out, method, diagonal, inertial):
    """Emit the stages and the update of ``method`` (the torque constants already set up)."""
    size = len(method.values)
    group = method.kind == 'commutator_free'
    linear = 'pqr' if group else 'xyzwpqr'
    bases = {index for value in method.values + (method.output,) for index, _ in value.base}
    quaternions = {0: ('x0', 'y0', 'z0', 'w0')}
    for i, value in enumerate(method.values):
        if i:
            for axis in linear:
                expression = _combination(_increment_terms(value, axis, size))
                if i in bases:
                    out('d%s%d = %s' % (axis, i, expression or '0.0'))
                    if value.evaluate:
                        out('%s%d = %s0 + d%s%d' % (axis, i, axis, axis, i))
                elif value.evaluate:
                    out('%s%d = %s' % (axis, i, _shifted(axis + '0', expression)))
            if group:
                names = quaternions[value.base[0][0]] if value.base else quaternions[0]
                for row in value.rows:
                    names = _emit_exponential_product(out, names, row)
                quaternions[i] = names
            else:
                quaternions[i] = tuple('%s%d' % (axis, i) for axis in 'xyzw')
        if not value.evaluate:
            continue
        rates = tuple('%s%d' % (axis, i) for axis in 'pqr')
        _emit_rates_derivative(out, i, quaternions[i], rates, diagonal, inertial)
        if group:
            for axis, rate in zip('xyz', rates):
                out('F%s%d = hdt * %s' % (axis, i, rate))
        else:
            _emit_quaternion_derivative(out, i, quaternions[i], rates)
    for axis in linear:
        out('%s = %s' % (axis, _shifted(
            axis + '0', _combination(_increment_terms(method.output, axis, size)))))
    if group:
        names = quaternions[method.output.base[0][0]] if method.output.base else quaternions[0]
        for row in method.output.rows:
            names = _emit_exponential_product(out, names, row)
        for axis, name in zip('xyzw', names):
            out('%s = %s' % (axis, name))


def step_source(method, diagonal):
    """
    Write the Python source of the factory whose closure is one step of ``method``.

    Parameters
    ----------
    method : IntegratorMethod or str
        The table, or its name in :data:`INTEGRATORS`.
    diagonal : bool
        Principal-axis (diagonal tensor) or full-tensor form of Euler's equations.

    Returns
    -------
    str
        ``def factory(<inertia constants>, norm, sqrt, sin, cos): def step(...): ...``.

    """
    if isinstance(method, str):
        method = INTEGRATORS[method]
    out = _Writer()
    constants = ('GX, GY, GZ, JX, JY, JZ' if diagonal else
                 'Ixx, Ixy, Ixz, Iyy, Iyz, Izz, NXX, NXY, NXZ, NYY, NYZ, NZZ')
    out('def factory(%s, norm, sqrt, sin, cos):' % constants)
    out.indent = 1
    out('def step(state, dt, torque, torque_inertial=False):')
    out.indent = 2
    out('x0, y0, z0, w0, p0, q0, r0 = state')
    out('mx, my, mz = torque')
    out('hdt = 0.5 * dt')
    if diagonal:
        out('gx = dt * GX')
        out('gy = dt * GY')
        out('gz = dt * GZ')
    else:
        for name in ('xx', 'xy', 'xz', 'yy', 'yz', 'zz'):
            out('J%s = dt * N%s' % (name, name.upper()))
    out('if torque_inertial:')
    out.indent = 3
    # The sandwich product scales with |q|^2: divide by the start's, so a caller's non-unit q
    # rotates the torque as its unit direction would.
    out('n0 = 1.0 / (x0 * x0 + y0 * y0 + z0 * z0 + w0 * w0)')
    out('mx = n0 * mx')
    out('my = n0 * my')
    out('mz = n0 * mz')
    out('mx2 = mx + mx')
    out('my2 = my + my')
    out('mz2 = mz + mz')
    if diagonal:
        out('jx = dt * JX')
        out('jy = dt * JY')
        out('jz = dt * JZ')
    _emit_step(out, method, diagonal, True)
    out.indent = 2
    out('else:')
    out.indent = 3
    if diagonal:
        out('mx = dt * JX * mx')
        out('my = dt * JY * my')
        out('mz = dt * JZ * mz')
    _emit_step(out, method, diagonal, False)
    out.indent = 2
    out('n = x * x + y * y + z * z + w * w')
    out('norm[0] = n')
    out('n = 1.0 / sqrt(n)')
    out('return (x * n, y * n, z * n, w * n, p, q, r)')
    out.indent = 1
    out('return step')
    return '\n'.join(out.lines) + '\n'


_FACTORIES = {}


def _factory(method, diagonal):
    key = (method, diagonal)
    if key not in _FACTORIES:
        namespace = {}
        code = compile(step_source(method, diagonal), '<%s step, %s tensor>'
                       % (method.name, 'diagonal' if diagonal else 'full'), 'exec')
        exec(code, namespace)  # noqa: S102 - our own generated source, from our own tables
        _FACTORIES[key] = namespace['factory']
    return _FACTORIES[key]


class Stepper:
    """
    One method bound to one inertia tensor: ``step`` advances a float state by ``dt``.

    Attributes
    ----------
    name : str
    order : int
    method : IntegratorMethod
    inertia : Inertia
    step : callable
        ``step(state, dt, torque, torque_inertial=False) -> state``: ``state`` a sequence of 7
        floats ``(qx, qy, qz, qw, wx, wy, wz)``, ``dt`` in s, ``torque`` 3 floats in N m held
        constant over the step (body axes, or inertial axes when ``torque_inertial``). Returns a
        new tuple of 7 floats with ``|q| = 1``. ``dt`` may be negative (backwards in time).

    """

    def __init__(self, method, inertia):
        """Compile (once per method and tensor form) and bind the step: use make_stepper."""
        self.method = method
        self.name = method.name
        self.order = method.order
        self.inertia = inertia
        self._norm = [1.0]
        if inertia.is_diagonal:
            i1, i2, i3 = (float(v) for v in inertia.tensor.diagonal())
            constants = ((i2 - i3) / i1, (i3 - i1) / i2, (i1 - i2) / i3, 1.0 / i1, 1.0 / i2,
                         1.0 / i3)
        else:
            t = inertia.tensor
            n = inertia.inverse
            constants = tuple(float(v) for v in (
                t[0, 0], t[0, 1], t[0, 2], t[1, 1], t[1, 2], t[2, 2],
                n[0, 0], n[0, 1], n[0, 2], n[1, 1], n[1, 2], n[2, 2]))
        self.step = _factory(method, inertia.is_diagonal)(
            *constants, self._norm, math.sqrt, math.sin, math.cos)

    @property
    def norm_error(self):
        """``| |q| - 1 |`` after the last step, before renormalisation (0 before any step)."""
        return abs(math.sqrt(self._norm[0]) - 1.0)

    def propagate(self, state, dt, steps, torque=(0.0, 0.0, 0.0), torque_inertial=False):
        """
        Take ``steps`` steps of ``dt`` with one held torque; return the final state.

        Parameters
        ----------
        state : sequence of 7 float
            ``(qx, qy, qz, qw, wx, wy, wz)``, rad/s for the rates.
        dt : float
            Step, s.
        steps : int
            Number of steps.
        torque : sequence of 3 float, optional
            N m, held over all the steps.
        torque_inertial : bool, optional
            The torque is in inertial axes (rotated at every stage), else body axes.

        Returns
        -------
        tuple of 7 float
            The state after ``steps * dt`` s.

        """
        step = self.step
        state = tuple(float(v) for v in state)
        torque = tuple(float(v) for v in torque)
        for _ in range(steps):
            state = step(state, dt, torque, torque_inertial)
        return state

    def __repr__(self):
        """Return ``Stepper('rk4', Inertia...)``."""
        return 'Stepper(%r, %r)' % (self.name, self.inertia)


def make_stepper(name, inertia):
    """
    Build a stepper for the method ``name`` and the given inertia tensor.

    Parameters
    ----------
    name : str
        A key of :data:`INTEGRATORS`.
    inertia : Inertia or sequence of float
        An :class:`~attitude_sim.core.dynamics.Inertia` or values for ``Inertia.from_values``.

    Returns
    -------
    Stepper

    Raises
    ------
    ValueError
        For an unknown name (the message lists the valid ones) or invalid inertia
        (:class:`~attitude_sim.core.dynamics.InertiaError`).

    """
    if name not in INTEGRATORS:
        raise ValueError('unknown integrator %r; valid: %s' % (
            name, ', '.join('%r (%s)' % (k, v.description) for k, v in INTEGRATORS.items())))
    if not isinstance(inertia, Inertia):
        inertia = Inertia.from_values(inertia)
    return Stepper(INTEGRATORS[name], inertia)
