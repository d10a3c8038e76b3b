"""The real-time method: a staggered semi-implicit step in straight-line scalar Python.

One case at a time, every state a Python float local, one pass per step (no stages):

- input lag (§3.1): exact exponential update for the held drive u;
- reeds (§3.6): exact 2x2 transition of the linear reed oscillator for the held r_c,
  then the clamps of MODEL.md §5;
- "kick": the flow-like states (pump and shaft velocity, port mass flows, lump volume flows)
  from the current pressures. Every loss is implicit, in closed form: the quadratic
  ``alpha m + beta |m| m = b`` has the root ``m = 2 b / (alpha + sqrt(alpha^2 + 4 beta |b|))``,
  which is stable however stiff K_v/r becomes as a reed closes, and never flips the sign of
  the flow (the explicit flip is what lets RK4 pump energy into a blocked line);
- stick/slip (§3.5): Karnopp evaluated on the step's state; a velocity that would cross zero
  under Coulomb friction while the force is within +-F_s sticks instead of chattering;
- "drift": positions and pressures from the new flows (symplectic Euler, stable for
  h omega < 2 on the acoustic modes).

The density in the lump inertances uses rho(P) to second order in (P - P_b)/beta
(relative error below 1e-5 at the pressures here). Fewer lumps than the reference is the
speed/fidelity setting (MODEL.md §5); ``benchmarks/realtime.py`` measures both.
"""

import math

import numpy as np
from scipy.linalg import expm

from ..model.derived import input_gains
from ..model.dynamics import Commands
from ..model.state import SCALAR_STATES, initial_state
from .base import MIN_STEPS_PER_CYCLE, _as_samples

__all__ = ['Staggered', 'check_lump_stability', 'realtime_lumps']

_TWO_PI = 2.0 * math.pi
_N_SCALAR = len(SCALAR_STATES)


def realtime_lumps(params, step_s):
    """Return the lump counts the staggered method can afford at ``step_s`` (a dict).

    The symplectic drift/kick of a lump ladder is stable while h omega < 2, and the
    highest mode of a lump of length L/N is omega ~ 2 c N / L (c = sqrt(beta/rho0)), so each
    fixed segment gets ``N = floor(L / (2 c h))`` lumps, at least 1 and at most the preset's
    own. The driven side gets one lump: its length shrinks to x_L0 at the far stop, where
    even two lumps would be unstable at 10 us. MODEL.md §5: fewer lumps move the PMN mean
    velocity little, but the softer Terfenol-D fluid needs its lumps - which this rule keeps,
    since its lower wave speed allows them.
    """
    c = math.sqrt(params.bulk_modulus / params.oil_density)
    lengths = {'lumps_port': params.port_length, 'lumps_tube': params.tube_length,
               'lumps_exit': params.exit_length}
    out = {name: max(1, min(getattr(params, name), int(length / (2.0 * c * step_s))))
           for name, length in lengths.items()}
    out['lumps_return'] = 1
    return out


def check_lump_stability(params, step_s):
    """Raise ``ValueError`` if a segment's lumps are too short for the step to be stable.

    Estimated highest mode: omega = 2 c N / L for N > 1 lumps, c / L for a single lump;
    the drift/kick pair needs h omega < 2. The driven side is taken at its shortest, x_L0.
    """
    c = math.sqrt(params.bulk_modulus / params.oil_density)
    segments = (('lumps_port', params.port_length), ('lumps_tube', params.tube_length),
                ('lumps_exit', params.exit_length), ('lumps_return', params.dead_length))
    for name, length in segments:
        n = getattr(params, name)
        omega = c / length if n == 1 else 2.0 * c * n / length
        if omega * step_s >= 2.0:
            allowed = realtime_lumps(params, step_s)[name]
            raise ValueError(f'{name} = {n}: at a step of {step_s:g} s the staggered method '
                             f'is stable with at most {allowed} lump(s) here (h omega = '
                             f'{omega * step_s:.2f} >= 2); use realtime_lumps() or a smaller '
                             'step')


def _reed_transition(omega_r, zeta_r, h):
    """Return the 2x2 transition of [r - r_c, dr/dt] over h (MODEL.md §3.6, exact)."""
    A = np.array([[0.0, 1.0], [-omega_r ** 2, -2.0 * zeta_r * omega_r]])
    return tuple(float(v) for v in expm(A * h).ravel())


class Staggered:
    """Staggered semi-implicit fixed-step integrator of one case (see module docstring).

    Same interface as :class:`~hybrid_actuator_sim.integrators.base.FixedStepIntegrator`
    for one case: ``t``, ``y`` (shape (1, n_states)), ``phase``, ``status``, ``message``,
    ``failed``, ``nstep``, ``nfev``, ``set_commands``, ``step``, ``advance``.
    """

    name = 'staggered'
    order = 1
    n_stages = 1
    batched = False
    max_step_s = 20e-6
    default_step_s = 10e-6

    def __init__(self, derived, commands, step_s, y0=None):
        if not (isinstance(step_s, (int, float)) and math.isfinite(step_s) and step_s > 0):
            raise ValueError(f'step_s = {step_s!r}: must be a positive number of seconds')
        if step_s > self.max_step_s:
            raise ValueError(f'step_s = {step_s:g} s: {self.name} is stable up to '
                             f'{self.max_step_s:g} s on the reference sets')
        if np.size(commands.frequency_hz) != 1:
            raise ValueError(f'{self.name} integrates one case; got '
                             f'{np.size(commands.frequency_hz)} (use rk4 for a batch)')
        check_lump_stability(derived.params, step_s)
        self.d = derived
        self.h = float(step_s)
        self.t = 0.0
        n = derived.layout.n_states
        y = initial_state(derived) if y0 is None else np.asarray(y0, dtype=float).reshape(-1)
        if y.shape != (n,) or not np.all(np.isfinite(y)):
            raise ValueError(f'y0 must be finite with {n} states')
        self._s = [float(v) for v in y]
        self.phase = np.zeros(1)
        self.status = 'running'
        self.message = ''
        self.failed = np.zeros(1, dtype=bool)
        self.nstep = 0
        self.nfev = 0
        self._constants = self._precompute()
        self.set_commands(commands)

    n_cases = 1

    @property
    def y(self):
        """Return the state, shape (1, n_states)."""
        return np.array(self._s)[None, :]

    def steps_for(self, duration_s):
        """Return the whole number of steps nearest to ``duration_s`` seconds."""
        return int(round(duration_s / self.h))

    def set_commands(self, commands):
        """Take new commands from the next step on; the drive phase stays continuous."""
        c = Commands.make(commands.frequency_hz, commands.amplitude, commands.load_mass_kg,
                          commands.external_force_n, n_cases=1)
        f_max = 1.0 / (MIN_STEPS_PER_CYCLE * self.h)
        if c.frequency_hz[0] > f_max:
            raise ValueError(f'frequency_hz = {c.frequency_hz[0]:g} Hz: a step of {self.h:g} s '
                             f'resolves at most {f_max:g} Hz ({MIN_STEPS_PER_CYCLE} steps per '
                             'cycle)')
        self.commands = c
        G_ac, G_dc = input_gains(self.d.params, c.frequency_hz)
        half_V = 0.5 * self.d.V_rated * float(c.amplitude[0])
        self._drive = (half_V * float(G_dc[0]), half_V * float(G_ac[0]),
                       _TWO_PI * float(c.frequency_hz[0]) * self.h)
        self._load = (float(c.force()[0]), self.d.m_L0 + float(c.load_mass_kg[0]))

    def select(self, keep):
        """Keep the single case (``keep`` must select it)."""
        if not np.asarray(keep).any():
            raise ValueError('cannot remove the only case of a single-case integrator')

    def _precompute(self):
        d, h = self.d, self.h
        first, last = d.segment_first, d.segment_last
        n_lumps = len(d.lump_area)
        area = [float(a) for a in d.lump_area]
        length = [float(x) for x in d.lump_length]
        # Per lump (fixed segments): drift gain h beta / V_k, kick gain h A / (rho0 L_k),
        # implicit laminar 1 + h R A, implicit end loss h K / (2 A L_k).
        drift = [h * d.beta / (a * x) for a, x in zip(area, length)]
        kick = [h * a / (d.rho0 * x) for a, x in zip(area, length)]
        lam = [1.0 + h * float(r) for r in d.lump_laminar]
        end = [h * 0.5 * float(k) / (a * x) for a, x, k in zip(area, length, d.lump_end_loss)]
        # Downstream pressure of lump j in the list P + [P_h, P_acc]; upstream flow of lump
        # j in Q + [port inflow, driven-side inflow] (segments are concatenated in order).
        nxt = list(range(1, n_lumps + 1))
        nxt[last[2]], nxt[last[3]] = n_lumps, n_lumps + 1
        up = list(range(-1, n_lumps - 1))
        up[first[0]], up[first[3]] = n_lumps, n_lumps + 1
        return dict(nxt=nxt, up=up,
            n_lumps=n_lumps, first=first, last=last, drift=drift, kick=kick, lam=lam, end=end,
            e_lag=math.exp(-h / d.tau), reed=_reed_transition(d.omega_r, d.zeta_r, h),
        )

    def step(self):
        """Take one step."""
        self.advance(self.h)

    def advance(self, duration_s, record_every=0):
        """Integrate ``duration_s`` seconds (whole steps); return recorded samples.

        Returns ``(t, y)`` with shapes (n_samples,) and (n_samples, 1, n_states), every
        ``record_every``-th step (0: none), as the batch integrators do.
        """
        n_steps = self.steps_for(duration_s)
        ts, ys = self._run(n_steps, record_every)
        return _as_samples(ts, ys, 1, self.d.layout.n_states)

    def _run(self, n_steps, record_every):  # noqa: C901 - one straight-line hot loop
        d, c = self.d, self._constants
        h = self.h
        # --- constants into locals (the hot loop reads only locals) ---
        beta, rho0, P_b = d.beta, d.rho0, d.P_b
        inv_beta = 1.0 / beta
        e_lag = c['e_lag']
        R00, R01, R10, R11 = c['reed']
        r_min = d.r_min
        inv_P_open = 1.0 / d.P_open
        dAL = d.d_A * d.L_a
        K_a, A_ch, K_s, L_ch = d.K_a, d.A_ch, d.K_s, d.L_ch
        pump_kick = h / d.m_eff
        pump_damp = 1.0 / (1.0 + h * d.c_p / d.m_eff)
        out_kick = h * d.A_port / d.L_port_out
        out_loss = d.K_v_out * 0.5 / (d.A_port * d.A_port)  # times 1/(rho_bar r)
        in_kick = h / d.intake_inertance
        in_alpha = 1.0 + h * d.intake_laminar / d.intake_inertance
        in_loss_fixed = d.K_ec * (d.A_port / d.A_t) ** 2 + d.K_bend
        in_loss_scale = in_kick * 0.5 / (rho0 * d.A_port * d.A_port)
        K_v_in = d.K_v_in
        A_o = d.A_o
        x_lo, x_hi = d.x_L0, d.L_o - d.x_L0
        L_o = d.L_o
        F_s, F_d, v_min, c_L = d.F_s, d.F_d, d.v_min, d.c_L
        acc_gain = h * d.K_acc / (d.A_acc * d.A_acc)
        drift, kick, lam, end = c['drift'], c['kick'], c['lam'], c['end']
        n_lumps = c['n_lumps']
        p0, p1, p2, p3 = c['first']
        l0, l1, l2, l3 = c['last']
        n_ret = d.n_return
        A_ret = A_o
        ret_lam = lam[p3]
        ret_end = d.lump_end_loss[l3] * 0.5 * h / A_ret
        ret_kick = h * A_ret / rho0
        nxt, up = c['nxt'], c['up']
        fixed = range(0, p3)
        ret = range(p3, n_lumps)
        u_dc, u_ac, dphase = self._drive
        F_ext, mass = self._load
        inv_mass = h / mass
        # --- state into locals ---
        s = self._s
        (V, x_p, v_p, x_L, v_L, P_acc, P_ch, P_h, m_out, m_in,
         r_out, rdot_out, r_in, rdot_in) = s[:_N_SCALAR]
        P = s[_N_SCALAR:_N_SCALAR + n_lumps]
        Q = s[_N_SCALAR + n_lumps:]
        phase = float(self.phase[0])
        k0 = self.nstep
        exp, sqrt, cos = math.exp, math.sqrt, math.cos
        ts, ys = [], []
        k = 0
        overflow = False
        try:
            for k in range(1, n_steps + 1):
                # Held through the step (MODEL.md §5): reed commands from the start state,
                # drive u at the step's end.
                dP = (P_ch - P[p0]) * inv_P_open
                rc_out = 1.0 if dP > 1.0 else (-1.0 if dP < -1.0 else dP)
                dP = (P_acc - P_ch) * inv_P_open
                rc_in = 1.0 if dP > 1.0 else (-1.0 if dP < -1.0 else dP)
                phase += dphase
                u = u_dc - u_ac * cos(phase)
                if u < 0.0:
                    u = -u
                # §3.1 input lag, exact for constant u.
                V = u + (V - u) * e_lag
                # §3.6 reeds, exact for constant r_c, then the §5 clamps.
                e = r_out - rc_out
                r_out, rdot_out = rc_out + R00 * e + R01 * rdot_out, R10 * e + R11 * rdot_out
                if r_out <= 0.0:
                    r_out = 0.0
                    if rdot_out < 0.0:
                        rdot_out = 0.0
                elif r_out >= 1.0:
                    r_out = 1.0
                    if rdot_out > 0.0:
                        rdot_out = 0.0
                e = r_in - rc_in
                r_in, rdot_in = rc_in + R00 * e + R01 * rdot_in, R10 * e + R11 * rdot_in
                if r_in <= 0.0:
                    r_in = 0.0
                    if rdot_in < 0.0:
                        rdot_in = 0.0
                elif r_in >= 1.0:
                    r_in = 1.0
                    if rdot_in > 0.0:
                        rdot_in = 0.0
                # --- kick: flows and velocities from the current pressures ---
                # §3.2 pump piston, damping implicit.
                v_p = (v_p + pump_kick * (K_a * (dAL * V - x_p) - P_ch * A_ch - K_s * x_p)) \
                    * pump_damp
                # §3.7 discharge port: implicit K_v/r loss in closed form; shut reed: no flow.
                P_port1 = P[p0]
                if r_out > r_min:
                    rho_bar = rho0 * exp((0.5 * (P_ch + P_port1) - P_b) * inv_beta)
                    b = m_out + out_kick * (P_ch - P_port1)
                    q = out_kick * out_loss / (rho_bar * r_out) * (b if b > 0.0 else -b)
                    m_out = 2.0 * b / (1.0 + sqrt(1.0 + 4.0 * q))
                else:
                    m_out = 0.0
                # §3.7 intake path: implicit laminar and quadratic losses.
                if r_in > r_min:
                    b = m_in + in_kick * (P_acc - P_ch)
                    q = in_loss_scale * (in_loss_fixed + K_v_in / r_in) * (b if b > 0.0 else -b)
                    m_in = 2.0 * b / (in_alpha + sqrt(in_alpha * in_alpha + 4.0 * q))
                else:
                    m_in = 0.0
                # §3.8 lump flows, laminar loss implicit, end losses implicit in closed form.
                Pe = P + [P_h, P_acc]
                for j in fixed:
                    p = P[j]
                    x = (p - P_b) * inv_beta
                    b = Q[j] + kick[j] * (1.0 - x + 0.5 * x * x) * (p - Pe[nxt[j]])
                    ke = end[j]
                    if ke:
                        q = ke * (b if b > 0.0 else -b)
                        al = lam[j]
                        Q[j] = 2.0 * b / (al + sqrt(al * al + 4.0 * q))
                    else:
                        Q[j] = b / lam[j]
                # Driven side: lump length (L_o - x_L)/N changes with the shaft.
                L_ret = (L_o - x_L) / n_ret
                g_ret = ret_kick / L_ret
                for j in ret:
                    p = P[j]
                    x = (p - P_b) * inv_beta
                    b = Q[j] + g_ret * (1.0 - x + 0.5 * x * x) * (p - Pe[nxt[j]])
                    if j == l3:
                        q = ret_end / L_ret * (b if b > 0.0 else -b)
                        Q[j] = 2.0 * b / (ret_lam + sqrt(ret_lam * ret_lam + 4.0 * q))
                    else:
                        Q[j] = b / ret_lam
                # §3.5 shaft with Karnopp stiction.
                F = (P_h - P[p3]) * A_o - F_ext
                if -v_min < v_L < v_min:
                    if F > F_s:
                        v_L += inv_mass * (F - F_s - c_L * v_L)
                    elif F < -F_s:
                        v_L += inv_mass * (F + F_s - c_L * v_L)
                else:
                    F_f = F_d if v_L > 0.0 else -F_d
                    v_new = v_L + inv_mass * (F - F_f - c_L * v_L)
                    # Coulomb friction cannot reverse the motion: stop in the band and stick.
                    if (v_new > 0.0) != (v_L > 0.0) and -F_s <= F <= F_s:
                        v_new = 0.0
                    v_L = v_new
                # --- drift: positions and pressures from the new flows ---
                x_p += h * v_p
                x_L += h * v_L
                if x_L <= x_lo:
                    x_L = x_lo
                    v_L = 0.0
                elif x_L >= x_hi:
                    x_L = x_hi
                    v_L = 0.0
                rho_ch = rho0 * exp((P_ch - P_b) * inv_beta)
                P_ch += h * beta * (rho_ch * A_ch * v_p - m_out + m_in) / (rho_ch * A_ch * (L_ch - x_p))
                P_h += h * beta * (Q[l2] - A_o * v_L) / (A_o * x_L)
                x = (P_port1 - P_b) * inv_beta
                Qe = Q + [m_out * (1.0 - x + 0.5 * x * x) / rho0, A_o * v_L]
                for j in fixed:
                    P[j] += drift[j] * (Qe[up[j]] - Q[j])
                ret_drift = h * beta * n_ret / (A_ret * (L_o - x_L))
                for j in ret:
                    P[j] += ret_drift * (Qe[up[j]] - Q[j])
                P_acc += acc_gain * (Q[l3] - m_in / rho0)
                if record_every and k % record_every == 0:
                    ts.append((k0 + k) * h)
                    ys.append([V, x_p, v_p, x_L, v_L, P_acc, P_ch, P_h, m_out, m_in,
                               r_out, rdot_out, r_in, rdot_in] + P + Q)
        except (OverflowError, ZeroDivisionError):
            overflow = True  # a diverging state; reported as non-finite below
        state = [V, x_p, v_p, x_L, v_L, P_acc, P_ch, P_h, m_out, m_in,
                 r_out, rdot_out, r_in, rdot_in] + P + Q
        self._s = state
        self.nstep = k0 + k
        self.nfev += k
        self.t = self.nstep * h
        self.phase = np.array([math.fmod(phase, _TWO_PI)])
        if overflow:
            state[_N_SCALAR - 1] = math.nan
        if not all(map(math.isfinite, state)):
            self._fail(state)
        return ts, ys

    def _fail(self, state):
        comp = next(i for i, v in enumerate(state) if not math.isfinite(v))
        self.failed[:] = True
        self.status = 'failed'
        self.message = (f'non-finite state {self.d.layout.names()[comp]} at t = {self.t:.6g} s '
                        f'(step {self.h:g} s, method {self.name})')
