"""
Source generator of the staggered method's hot loop, specialised to one parameter set.

CPython spends most of a small-float loop on name lookups, list indexing and loop
bookkeeping, not on arithmetic. So the loop is written out for the actual lump layout: every
lump pressure and flow is a local (``P3``, ``Q3``), every constant a literal. The generated
text is plain Python, compiled once per integrator with ``compile``/``exec``; it is the
same scheme, line by line, as the module docstring of ``staggered.py`` describes, and the
tests check it against the reference RK4.
"""

import math
import re
import textwrap

from ..model.state import TRACE_SIGNALS

__all__ = ['generate_kernel']

# Leave the explicit driven-side pass (implicit, or sub-cycled with a valve) while h omega
# would exceed this (the explicit pass is stable below 2).
_RETURN_H_OMEGA = 1.5

_HEAD = '''\
def kernel(s, n_steps, record_every, k0, phase, u_dc, u_ac, dphase, F_ext, inv_mass, c_v,
           c_cmd, spool, spool_cmd, trace=None):
    sqrt = _sqrt
    cos = _cos
    (V, x_p, v_p, x_L, v_L, P_acc, P_ch, P_h, m_out, m_in,
     r_out, rdot_out, r_in, rdot_in, {lump_names}) = s
    ts = []
    ys = []
    k = 0
    overflow = False
    try:
        # Each volume's oil as its density ratio D = rho/rho0 (model/conservation.py).
{to_content}
        for k in range(1, n_steps + 1):
            # Pressures from the contents. Below the cavitation floor a content is short of
            # filling its volume (a vapour cavity): the floor acts, E* (conservation.py).
{from_content}
{effective}
            # Held through the step (MODEL.md §5): r_c from the start state, u at the end.
            dP = (P_ch - P{p0}) * {inv_P_open}
            rc_out = 1.0 if dP > 1.0 else (-1.0 if dP < -1.0 else dP)
            dP = (P_acc - P_ch) * {inv_P_open}
            rc_in = 1.0 if dP > 1.0 else (-1.0 if dP < -1.0 else dP)
            phase += dphase
            u = u_dc - u_ac * cos(phase)
            if u < 0.0:
                u = -u
            # §3.1 input lag, exact for constant u.
            V = u + (V - u) * {e_lag}
            # §3.6 reeds: exact transition for constant r_c, then the §5 clamps.
{reeds}
            # --- kick: flows and velocities from the current pressures ---
            # §3.2 pump piston, damping implicit.
            v_p = (v_p + {pump_kick} * ({K_a} * ({dAL} * V - x_p) - P_ch * {A_ch}
                                         - {K_s} * x_p)) * {pump_damp}
            # §3.7 discharge port: K_v/r loss implicit in closed form; shut reed, no flow.
            # The flow lives at the half step, so its loss sees the half-step opening.
            P_port1 = P{p0}
            if r_out > {r_min} or r_out_old > {r_min}:
                # Open for the fraction th of the step: opened (th from the start) or
                # closed (th up to the closing) inside it; the loss sees the mid opening.
{open_out}
                s_P = P_ch + P_port1  # the loss's density at the mean pressure s_P / 2
                b = m_out + th * {out_kick} * (P_ch - P_port1)
                q = th * {out_loss_gain} / r_mid * (b if b > 0.0 else -b)
                m_out = 2.0 * b / (1.0 + sqrt(1.0 + 4.0 * q))
{shut_out}
            # §3.7 intake path: laminar and quadratic losses implicit.
            if r_in > {r_min} or r_in_old > {r_min}:
{open_in}
                b = m_in + th * {in_kick} * (P_acc - P_ch)
                q = th * {in_loss_scale} * ({in_loss_fixed} + {K_v_in} / r_mid) \\
                    * (b if b > 0.0 else -b)
                al = 1.0 + th * {in_alpha_m1}
                m_in = 2.0 * b / (al + sqrt(al * al + 4.0 * q))
{shut_in}
            # §3.8 lump flows of the fixed segments; rho(P) to second order.
{fixed_kick}
            # §3.5 shaft with Karnopp stiction, on the step's state.
            F = (P_h - P{p3}) * {A_o} - F_ext
            if -{v_min} < v_L < {v_min}:
                if F > {F_s}:
                    v_L += inv_mass * (F - {F_s} - {c_L} * v_L)
                elif F < -{F_s}:
                    v_L += inv_mass * (F + {F_s} - {c_L} * v_L)
            else:
                F_f = {F_d} if v_L > 0.0 else -{F_d}
                v_new = v_L + inv_mass * (F - F_f - {c_L} * v_L)
                # Coulomb friction cannot reverse the motion: stop in the band and stick.
                if (v_new > 0.0) != (v_L > 0.0) and -{F_s} <= F <= {F_s}:
                    v_new = 0.0
                v_L = v_new
            # §3.5 end stops, before any volume sees the motion: a step that would carry
            # the shaft past a stop moves it exactly onto it. The driving side, the
            # driven-side lumps and x_L then all see one displacement, so no oil is made.
            x_new = x_L + {h} * v_L
            if x_new >= {x_hi}:
                x_new = {x_hi}
                v_L = 0.0
            elif x_new <= {x_lo}:
                x_new = {x_lo}
                v_L = 0.0
            q_in = {A_o} * (x_new - x_L) * {inv_h}  # the displacement flow of this step
            # Flows are oil content per second (mass flow / rho0). The displacement moves
            # the driven side's oil at its density D into its first lump (§3.8's Q_0), and
            # the driving side's volume grows by q_in at D_h: the contents stay exact.
            q_ret = q_in * {return_density}
            D_h0 = D_h
            # §3.8 driven side: lump length (L_o - x_L)/N follows the shaft, at the step's
            # end. Near the far stop the lumps get too short for an explicit step at h.
            L_ret = ({L_o} - x_new) * {inv_n_ret}
            inv_L = 1.0 / L_ret
            g = {g_h} * inv_L
            dr = {dr_h} * inv_L
            drc = {drc_h} * inv_L
            al = {al_h}
            ke = {ke_h} * inv_L
            if L_ret >= {L_crit}:
                # One explicit pass (most steps): the step's constants folded in.
{sub_setup_once}{return_once}
            else:
{short_lumps}
            # --- drift: positions and pressures from the new flows ---
            x_p += {h} * v_p
            x_L = x_new
            # §3.3 chamber: its oil, less what the reeds passed, in the new volume.
            D_ch += {h} * (D_ch * v_p + (m_in_d - m_out_d) * {inv_rho0_A_ch}) / ({L_ch} - x_p)
{pressure_drift}
            c_v = c_cmd + (c_v - c_cmd) * {valve_decay}
{spool_move}            q_up = m_out_d * {inv_rho0}
{fixed_drift}
            P_acc += {acc_gain} * ({acc_inflow} - m_in_d * {inv_rho0})
            if record_every and k % record_every == 0:
{from_content_record}
                if trace is None:
                    ts.append((k0 + k) * {h})
                    ys.append([V, x_p, v_p, x_L, v_L, P_acc, P_ch, P_h, m_out, m_in,
                               r_out, rdot_out, r_in, rdot_in, {lump_names}])
                else:  # only the TRACE_SIGNALS, flat: what the node publishes every tick
                    trace.extend(({trace_values}))
    except (OverflowError, ZeroDivisionError) as exc:
        overflow = str(exc) or 'a value beyond float range'  # the caller reports it
    else:
        try:
{from_content_exit}
        except ZeroDivisionError:
            overflow = 'a pressure beyond float range'
    return ([V, x_p, v_p, x_L, v_L, P_acc, P_ch, P_h, m_out, m_in,
             r_out, rdot_out, r_in, rdot_in, {lump_names}], phase, c_v, spool, k, ts, ys,
            overflow)
'''


# One reed (§3.6): exact transition for the held r_c, then the §5 clamps; written out
# once per reed by generate_kernel (format with r, rdot, rc and the transition literals).
_REED = '''\
            {r}_old = {r}
            e = {r} - {rc}
            {r}, {rdot} = {rc} + {R00} * e + {R01} * {rdot}, {R10} * e + {R11} * {rdot}
            if {r} <= 0.0:
                {r} = 0.0
                if {rdot} < 0.0:
                    {rdot} = 0.0
            elif {r} >= 1.0:
                {r} = 1.0
                if {rdot} > 0.0:
                    {rdot} = 0.0'''


# The fraction th of the step a reed is open (MODEL.md §3.6 shut test resolved inside the
# step, linear in r) and the opening its loss sees; formatted once per reed.
_OPEN_FRACTION = '''\
                if {r}_old <= {r_min}:
                    th = ({r} - {r_min}) / ({r} - {r}_old)
                    r_mid = 0.5 * ({r} + {r_min})
                elif {r} <= {r_min}:
                    th = ({r}_old - {r_min}) / ({r}_old - {r})
                    r_mid = 0.5 * ({r}_old + {r_min})
                else:
                    th = 1.0
                    r_mid = 0.5 * ({r} + {r}_old)'''


# After the flow update: what the drift moves (the flow over its open time only) and, if
# the reed shut inside the step, no flow after it; formatted once per port flow.
_SHUT = '''\
                {m}_d = th * {m} if {r} <= {r_min} else {m}
                if {r} <= {r_min}:
                    {m} = 0.0
            else:
                {m} = 0.0
                {m}_d = 0.0'''


# Driven-side lumps too short for h, with a directional valve: sub-cycled at hs = h/n_sub
# together with the valve network, which couples to the last lump (see _VALVE_NETWORK).
_SUB_CYCLED = '''\
                n_sub = int({L_crit} / L_ret) + 1
                # g, dr, ke and al - 1 are proportional to the step: scale them to hs.
                inv_n = 1.0 / n_sub
                g *= inv_n
                dr *= inv_n
                drc *= inv_n
                ke *= inv_n
                al = 1.0 + (al - 1.0) * inv_n
{sub_setup}                for _ in range(n_sub):
{return_sub}
{sub_average}'''


# Driving side without a directional valve: the tube exit ends at P_h (§3.4, §3.8).
_DRIVING_SIDE = '''\
            if c_v > 0.0:
                # §7.1 return valve: the orifice law linearised about P_h, implicit in the
                # small driving-side volume (explicit it is marginal at 10 us).
                dP = E_h - E_acc
{rv_orifice}
                inv_V = 1.0 / ({A_o} * x_L)
                g = {h_beta} * inv_V
                q = Q{l2} - q_in * D_h
                Q_rv += G_rv * g * (q - Q_rv) / (1.0 + g * G_rv)
                D_h += {h} * (q - Q_rv) * inv_V
            else:
                Q_rv = 0.0
                D_h += {h} * (Q{l2} - q_in * D_h) / ({A_o} * x_L)'''


# With a directional valve (§7.2): the P port (P_vp), driving side (P_h) and B port (P_vb)
# exchange oil through four orifices whose laminar slope is far too stiff for an explicit
# step in these small volumes. Each flow is linearised about the (sub-)step's pressures and
# the three pressure changes solved implicitly: P_h and P_vb couple only through P_vp (an
# arrowhead system), so the solve is closed form. The soft accumulator stays explicit. It
# runs inside the driven side's sub-cycles (step hs, hsb = hs beta): a B port held while
# the short lumps next to it sub-cycle sets up a growing three-step oscillation.
_VALVE_NETWORK = '''\
            dP = P_vp - P_h
{pa}
            dP = P_vb - P_acc
{bt}
            if c_r > 0.0:
                dP = P_vp - P_vb
{pb}
                dP = P_h - P_acc
{at}
            else:
                q_PB = G_PB = q_AT = G_AT = 0.0
            if c_v > 0.0:
                dP = P_h - P_acc
{rv_orifice}
                q_AT += Q_rv
                G_AT += G_rv
            a_A = {A_o} * x_L + {h_beta} * (G_PA + G_AT)
            a_B = {V_port} + {h_beta} * (G_PB + G_BT)
            r_A = {h_beta} * (q_PA - q_AT - q_in * D_h0)
            r_B = {h_beta} * (Q{l3} + q_PB - q_BT)
            o_A = {h_beta} * G_PA / a_A
            o_B = {h_beta} * G_PB / a_B
            dP_m = ({h_beta} * (Q{l2} - q_PA - q_PB) + o_A * r_A + o_B * r_B) / (
                {V_port} + {h_beta} * (G_PA * (1.0 - o_A) + G_PB * (1.0 - o_B)))
            dP_A = (r_A + {h_beta} * G_PA * dP_m) / a_A
            dP_B = (r_B + {h_beta} * G_PB * dP_m) / a_B
            # The linearised pressure changes give the flows; the contents move by them.
            q_PA += G_PA * (dP_m - dP_A)
            q_PB += G_PB * (dP_m - dP_B)
            q_AT += G_AT * dP_A
            q_BT += G_BT * dP_B
            Q_T += q_AT + q_BT
            D_vp += hs * (Q{l2} - q_PA - q_PB) * {inv_V_port}
            D_h += hs * (q_PA - q_AT - q_in * D_h0) / ({A_o} * x_new)
            D_vb += hs * (Q{l3} + q_PB - q_BT) * {inv_V_port}'''


# The spool travels at constant speed towards the commanded side (§7.2 cross-fade).
_SPOOL_MOVE = '''\
            if spool != spool_cmd:
                if spool < spool_cmd:
                    spool = min(spool + {spool_travel}, spool_cmd)
                else:
                    spool = max(spool - {spool_travel}, spool_cmd)'''


# The regularised orifice law (§7.1) and its slope dQ/d(dP) at dP, for opening {c}.
_ORIFICE = '''\
{ind}den = dP * dP + {p_cr_sq}
{ind}root = sqrt(sqrt(den))
{ind}{q} = {gain} * {c} * dP / root
{ind}{G} = {gain} * {c} * (den - 0.5 * dP * dP) / (den * root)'''


# A pressure read: a state (P_ch, P_h, P_acc, P_vp, P_vb, lump P3) or a template slot (P{p0}).
_PRESSURE_READ = re.compile(r'\bP(_ch|_h|_acc|_vp|_vb|\d+|\{[pl]\d\})(?![\w{])')
_PRESSURE_WRITE = re.compile(r'^(\s*P(?:_ch|_h|_acc|_vp|_vb|\d+|\{[pl]\d\})\s*\+?=)(.*)$')


def _acting(text):
    """
    Return ``text`` with every pressure it reads replaced by the acting pressure E*.

    A pressure state below the cavitation floor holds the content of a volume with a
    vapour cavity in it; flows and forces see the floor (:func:`_effective`). Assignments
    to pressure states (the drifts) keep their targets.
    """
    out = []
    for line in text.split('\n'):
        m = _PRESSURE_WRITE.match(line)
        head, body = (m.group(1), m.group(2)) if m else ('', line)
        out.append(head + _PRESSURE_READ.sub(r'E\1', body))
    return '\n'.join(out)


def _effective(names, floor, indent):
    """
    Return the lines ``E3 = P3 if P3 > floor else floor`` for pressure states ``names``.

    A cavitating volume whose oil is all gone (D <= 0: a line run dry, far outside what the
    lumped model describes) stops the run as a divergence instead of going negative.
    """
    def dry(n):  # the accumulator holds gas, not oil: it cannot run dry
        return None if n == 'P_acc' else f'({_lit(floor)} if D{n[1:]} > 0.0 else _ran_dry())'

    return '\n'.join(f'{" " * indent}E{n[1:]} = {_floored(n, floor, dry(n))}' for n in names)


def _floored(name, floor, below=None):
    """Return the text of ``name`` held at the cavitation floor (``below`` under it)."""
    f = _lit(floor)
    return f'{name} if {name} > {f} else {below or f}'


def _ran_dry():
    raise OverflowError('a volume ran out of oil')


def _implicit_return(lumps):
    """
    Return the text of a backward-Euler step of the driven-side lumps (indent 16).

    Unconditionally stable, so no sub-cycling near the far stop. With the new pressures
    P_j + dr (Q_j-1 - Q_j) in the kicks, the new flows solve a tridiagonal system (Thomas
    algorithm, written out); q_in and P_acc are the known ends, the end loss ke|Q|Q is
    linearised about the old flow. It damps only the lumps' own acoustic modes (above
    1e5 rad/s here), which no pumping frequency reaches.
    """
    ind = ' ' * 16
    last = lumps[-1]
    out = []
    for i, j in enumerate(lumps):
        p_next = 'P_acc' if j == last else f'P{j + 1}'
        out.append(f'{ind}G{i} = g')
        out.append(f'{ind}w{i} = G{i} * dr')
        al = 'al + ke * (Q{0} if Q{0} > 0.0 else -Q{0})'.format(j) if j == last else 'al'
        diag = f'{al} + w{i}' if j == last else f'{al} + 2.0 * w{i}'
        rhs = f'Q{j} + G{i} * (P{j} - {p_next})' + (' + w0 * q_ret' if i == 0 else '')
        if i == 0:
            out.append(f'{ind}den = {diag}')
            out.append(f'{ind}c{i} = -w{i} / den')
            out.append(f'{ind}d{i} = ({rhs}) / den')
        else:
            # Forward sweep: eliminate Q_{i-1} (sub-diagonal -w_i).
            out.append(f'{ind}den = {diag} + w{i} * c{i - 1}')
            if j != last:
                out.append(f'{ind}c{i} = -w{i} / den')
            out.append(f'{ind}d{i} = ({rhs} + w{i} * d{i - 1}) / den')
    n = len(lumps)
    out.append(f'{ind}Q{last} = d{n - 1}')
    for i in range(n - 2, -1, -1):
        out.append(f'{ind}Q{lumps[i]} = d{i} - c{i} * Q{lumps[i + 1]}')
    for i, j in enumerate(lumps):
        q_up = 'q_ret' if i == 0 else f'Q{j - 1}'
        out.append(f'{ind}D{j} += drc * ({q_up} - Q{j})')
    out.append(f'{ind}Q_l = Q{last}')
    return '\n'.join(out)


def _to_content(names, P_b, beta, indent):
    """
    Return the lines ``D3 = (2 beta + p) / (2 beta - p)``, p = P3 - P_b, for ``names``.

    D = rho/rho0 is the oil content per unit volume, the Pade form of exp(p/beta)
    (model/conservation.py): contents add exactly, pressures follow from them.
    """
    out = []
    for n in names:
        p = n if P_b == 0.0 else f'({n} - {_lit(P_b)})'
        out.append(f'{" " * indent}D{n[1:]} = ({_lit(2.0 * beta)} + {p}) / '
                   f'({_lit(2.0 * beta)} - {p})')
    return '\n'.join(out)


def _from_content(names, P_b, beta, indent):
    """Return the lines ``P3 = P_b + 2 beta (D3 - 1) / (D3 + 1)``: pressures of contents."""
    base = '' if P_b == 0.0 else f'{_lit(P_b)} + '
    return '\n'.join(f'{" " * indent}{n} = {base}{_lit(2.0 * beta)} * (D{n[1:]} - 1.0) / '
                     f'(D{n[1:]} + 1.0)' for n in names)


def _orifice(q, G, c, gain, p_cr, indent):
    """Return the text of one linearised orifice flow (q, slope G) at the local dP."""
    return _ORIFICE.format(ind=' ' * indent, q=q, G=G, c=c, gain=_lit(gain),
                           p_cr_sq=_lit(p_cr * p_cr))


def _density_gain(gain, pressure, P_b, inv_beta):
    """
    Return the text of ``gain * rho0 / rho(P)`` to second order in x = (P - P_b)/beta.

    gain (1 - x + x^2/2), in Horner form with the constants folded: no temporary, three
    multiplications (the lump kicks are most of the loop's arithmetic).
    """
    dp = pressure if P_b == 0.0 else f'({pressure} - {_lit(P_b)})'
    return (f'({_lit(gain)} + ({_lit(0.5 * gain * inv_beta * inv_beta)} * {dp} '
            f'- {_lit(gain * inv_beta)}) * {dp})')


def _trace_values(h, return_lumps, floor):
    """Return the kernel expressions of :data:`TRACE_SIGNALS` (acting pressures), joined."""
    def acting(name):
        return f'({_floored(name, floor)})'

    lumps = list(return_lumps)
    P_l = f'({" + ".join(acting(f"P{j}") for j in lumps)}) * {_lit(1.0 / len(lumps))}'
    special = {'t': f'(k0 + k) * {_lit(h)}', 'P_l': P_l,
               **{name: acting(name) for name in ('P_ch', 'P_h', 'P_acc')}}
    return ', '.join(special.get(name, name) for name in TRACE_SIGNALS)


def _lit(value):
    """Return a float literal that round-trips exactly."""
    return repr(float(value))


def generate_kernel(d, h, reed_transition):
    """
    Return ``(source, namespace)`` of the hot loop for derived quantities ``d``, step h.

    ``reed_transition`` is the 2x2 transition (R00, R01, R10, R11) of the reed oscillator.
    """
    first, last = d.segment_first, d.segment_last
    n = len(d.lump_area)
    p0, p3 = first[0], first[3]
    l2, l3 = last[2], last[3]
    beta, rho0, P_b = d.beta, d.rho0, d.P_b
    inv_beta = 1.0 / beta
    valve = d.layout.has_directional_valve
    # §7.2: with a directional valve the tube exit and the driven side end in its ports.
    exit_end, return_end = ('P_vp', 'P_vb') if valve else ('P_h', 'P_acc')
    lines = []
    # Fixed-segment lump kicks: segments are concatenated, so the downstream pressure of
    # lump j is P(j+1), except at the tube-exit end (P_h, or the valve's P port).
    for j in range(p3):
        a, length = float(d.lump_area[j]), float(d.lump_length[j])
        p_next = (exit_end if j == l2 else f'P{j + 1}')
        lam = 1.0 + h * float(d.lump_laminar[j])
        k_end = float(d.lump_end_loss[j])
        # Content flow (mass flow / rho0): its inertance is rho0 L / A, density-free.
        lines.append(f'            b = Q{j} + {_lit(h * a / (rho0 * length))} * (P{j} - {p_next})')
        if k_end:
            end = h * 0.5 * k_end / (a * length)
            lines.append(f'            q = {_lit(end)} * (b if b > 0.0 else -b)')
            lines.append(f'            Q{j} = 2.0 * b / ({_lit(lam)} + sqrt({_lit(lam * lam)}'
                         ' + 4.0 * q))')
        else:
            lines.append(f'            Q{j} = b * {_lit(1.0 / lam)}')
    fixed_kick = _acting('\n'.join(lines))
    lines = []
    for j in range(p3):
        a, length = float(d.lump_area[j]), float(d.lump_length[j])
        q_up = 'q_up' if j == p0 else f'Q{j - 1}'
        lines.append(f'            D{j} += {_lit(h / (a * length))} * ({q_up} - Q{j})')
    fixed_drift = '\n'.join(lines)
    lines = []
    ind = '                '
    for j in range(p3, n):
        p_next = return_end if j == l3 else f'P{j + 1}'
        lines.append(f'{ind}b = Q{j} + g * (P{j} - {p_next})')
        if j == l3:
            lines.append(f'{ind}q = ke * (b if b > 0.0 else -b)')
            lines.append(f'{ind}Q{j} = 2.0 * b / (al + sqrt(al * al + 4.0 * q))')
        else:
            lines.append(f'{ind}Q{j} = b / al')
    for j in range(p3, n):
        q_up = 'q_ret' if j == p3 else f'Q{j - 1}'
        lines.append(f'{ind}D{j} += drc * ({q_up} - Q{j})')
    if valve:
        dv = dict(gain=d.dv_gain, p_cr=d.dv_p_cr)
        network = _acting(_VALVE_NETWORK).format(
            pa=_orifice('q_PA', 'G_PA', 'w', indent=12, **dv),
            bt=_orifice('q_BT', 'G_BT', 'w', indent=12, **dv),
            pb=_orifice('q_PB', 'G_PB', 'c_r', indent=16, **dv),
            at=_orifice('q_AT', 'G_AT', 'c_r', indent=16, **dv),
            rv_orifice=_orifice('Q_rv', 'G_rv', 'c_v', d.rv_gain, d.rv_p_cr, 16),
            A_o=_lit(d.A_o), h_beta='hsb', V_port=_lit(d.V_port), l2=l2, l3=l3,
            inv_V_port=_lit(1.0 / d.V_port))
        lines.append(textwrap.indent(network, '    '))
    else:
        lines.append(f'{ind}Q_l += Q{l3}')  # the driven side's mean outflow, to P_acc
    # The same text serves the single pass (indent 16) and the sub-cycle loop (20).
    return_once = _acting('\n'.join(lines))
    # Sub-cycles move the driven side's pressures (and the valve's): refresh their E*.
    sub_pressures = [f'P{j}' for j in range(p3, n)] + (['P_h', 'P_vp', 'P_vb'] if valve else [])
    return_sub = (_from_content(sub_pressures, P_b, beta, 20) + '\n'
                  + _effective(sub_pressures, d.P_floor, 20) + '\n'
                  + textwrap.indent(return_once, '    '))
    n_ret = d.n_return
    c = math.sqrt(beta / rho0)
    # Highest driven-side mode: about 2c/L per lump for a ladder, c/L for a single lump.
    L_crit = (c if n_ret == 1 else 2.0 * c) * h / _RETURN_H_OMEGA
    R00, R01, R10, R11 = reed_transition
    transition = dict(R00=_lit(R00), R01=_lit(R01), R10=_lit(R10), R11=_lit(R11))
    open_out, open_in = (_OPEN_FRACTION.format(r=r, r_min=_lit(d.r_min))
                         for r in ('r_out', 'r_in'))
    shut_out, shut_in = (_SHUT.format(m=m, r=r, r_min=_lit(d.r_min))
                         for m, r in (('m_out', 'r_out'), ('m_in', 'r_in')))
    reeds = '\n'.join(
        _REED.format(r=r, rdot='rdot_' + r[2:], rc='rc_' + r[2:], **transition)
        for r in ('r_out', 'r_in'))
    lump_names = ', '.join([f'P{j}' for j in range(n)] + [f'Q{j}' for j in range(n)]
                           + (['P_vp', 'P_vb'] if valve else []))
    if valve:
        pressure_drift = '            # §7.2 P_vp, P_h, P_vb: solved in the sub-cycles above.'
        # hsb = hs beta: the step the valve network's pressures take (one pass or a sub-cycle).
        sub_setup = ('w = 0.5 * (1.0 + spool)\nc_r = 1.0 - w\n'
                     'hs = {hs}\nhsb = {hs_beta}\nQ_T = 0.0\n')
        sub_setup_once = sub_setup.format(hs=_lit(h), hs_beta=_lit(h * beta))
        sub_setup = sub_setup.format(hs=f'{_lit(h)} * inv_n', hs_beta=f'{_lit(h * beta)} * inv_n')
        sub_average = 'Q_T /= n_sub\n'
        spool_move = _SPOOL_MOVE.format(spool_travel=_lit(2.0 * h / d.dv_switch_time)) + '\n'
        short_lumps = _SUB_CYCLED.format(
            L_crit=_lit(L_crit), sub_setup=textwrap.indent(sub_setup, ' ' * 16),
            return_sub=return_sub,
            sub_average=textwrap.indent(sub_average, ' ' * 16))
    else:
        pressure_drift = _DRIVING_SIDE.format(
            rv_orifice=_orifice('Q_rv', 'G_rv', 'c_v', d.rv_gain, d.rv_p_cr, 16),
            A_o=_lit(d.A_o), h_beta=_lit(h * beta), h=_lit(h), l2=l2)
        spool_move = ''
        sub_setup_once = 'Q_l = 0.0\n'
        short_lumps = _acting(_implicit_return(list(range(p3, n))))
    in_alpha = 1.0 + h * d.intake_laminar / d.intake_inertance
    values = dict(
        lump_names=lump_names, pressure_drift=pressure_drift, spool_move=spool_move,
        acc_inflow='Q_T' if valve else 'Q_l + Q_rv',
        sub_setup_once=textwrap.indent(sub_setup_once, ' ' * 16), short_lumps=short_lumps,
        p0=p0, p3=p3, l2=l2, l3=l3, fixed_kick=fixed_kick, fixed_drift=fixed_drift,
        return_once=return_once, reeds=reeds,
        g_h=h * d.A_o / rho0, dr_h=h * beta / d.A_o, drc_h=h / d.A_o,
        al_h=1.0 + h * float(d.lump_laminar[p3]),
        ke_h=h * 0.5 * float(d.lump_end_loss[l3]) / d.A_o,
        open_out=open_out, open_in=open_in, shut_out=shut_out, shut_in=shut_in,
        inv_P_open=1.0 / d.P_open, e_lag=math.exp(-h / d.tau),
        pump_kick=h / d.m_eff, K_a=d.K_a, dAL=d.d_A * d.L_a, A_ch=d.A_ch, K_s=d.K_s,
        pump_damp=1.0 / (1.0 + h * d.c_p / d.m_eff), r_min=d.r_min, P_b=P_b,
        inv_beta=inv_beta, out_kick=h * d.A_port / d.L_port_out,
        out_loss_gain=_density_gain(
            h * d.A_port / d.L_port_out * d.K_v_out * 0.5 / (d.A_port * d.A_port) / rho0,
            's_P', 2.0 * P_b, 0.5 * inv_beta),
        return_density=f'({" + ".join(f"D{j}" for j in range(p3, n))}) * {_lit(1.0 / n_ret)}',
        inv_rho0_A_ch=1.0 / (rho0 * d.A_ch),
        rho0=rho0, inv_rho0=1.0 / rho0, in_kick=h / d.intake_inertance,
        in_loss_scale=h / d.intake_inertance * 0.5 / (rho0 * d.A_port * d.A_port),
        in_loss_fixed=d.K_ec * (d.A_port / d.A_t) ** 2 + d.K_bend, K_v_in=d.K_v_in,
        in_alpha_m1=in_alpha - 1.0,
        A_o=d.A_o, v_min=d.v_min, F_s=d.F_s, F_d=d.F_d, c_L=d.c_L,
        L_o=d.L_o, inv_n_ret=1.0 / n_ret, L_crit=L_crit, h=h, beta=beta,
        x_lo=d.x_L0, x_hi=d.L_o - d.x_L0, inv_h=1.0 / h, h_beta=h * beta, L_ch=d.L_ch,
        acc_gain=h * d.K_acc / (d.A_acc * d.A_acc),
        valve_decay=math.exp(-h / d.rv_tau),
    )
    text_keys = ('lump_names', 'pressure_drift', 'spool_move', 'acc_inflow',
                 'sub_setup_once', 'short_lumps', 'return_once', 'out_loss_gain',
                 'return_density', 'fixed_kick', 'fixed_drift', 'reeds', 'effective',
                 'to_content', 'from_content', 'from_content_record', 'from_content_exit',
                 'open_out', 'open_in', 'shut_out', 'shut_in', 'p0', 'p3', 'l2', 'l3')
    pressures = (['P_ch', 'P_h', 'P_acc'] + [f'P{j}' for j in range(n)]
                 + (['P_vp', 'P_vb'] if valve else []))
    pressures_d = [name for name in pressures if name != 'P_acc']  # the oil volumes
    values['effective'] = _effective(pressures, d.P_floor, 12)
    values['to_content'] = _to_content(pressures_d, P_b, beta, 8)
    values['from_content'] = _from_content(pressures_d, P_b, beta, 12)
    values['from_content_record'] = _from_content(pressures_d, P_b, beta, 16)
    values['from_content_exit'] = _from_content(pressures_d, P_b, beta, 12)
    # The kick reads acting pressures only; the drift moves the contents.
    start, end = _HEAD.index('# Held through the step'), _HEAD.index('# --- drift')
    head = _HEAD[:start] + _acting(_HEAD[start:end]) + _HEAD[end:]
    source = head.format(**{k: (v if k in text_keys else _lit(v)) for k, v in values.items()},
                         trace_values=_trace_values(h, range(p3, n), d.P_floor))
    namespace = {'_sqrt': math.sqrt, '_cos': math.cos, '_ran_dry': _ran_dry}
    return source, namespace
