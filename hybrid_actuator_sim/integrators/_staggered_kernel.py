"""
Source generator of the staggered method's hot loop, specialised to one parameter set.

CPython spends most of a small-float loop on name lookups, list indexing and loop
bookkeeping, not on arithmetic. So the loop is written out for the actual lump layout: every
lump pressure and flow is a local (``P3``, ``Q3``), every constant a literal. The generated
text is plain Python, compiled once per integrator with ``compile``/``exec``; it is the
scheme the module docstring of ``staggered.py`` describes, and the tests check it against
the reference RK4.

How it is written: one function per MODEL.md section (``_input_lag`` for §3.1, ``_reeds``
for §3.6, ...), each returning that section's lines of the loop, with the constants it
folds computed beside the template, by MODEL.md's names. :func:`fragment` fills a
template: a float becomes its exact literal, an int its digits, :class:`Code` (generated
text) goes in as it is, and a fragment alone on a line takes that line's indentation.
``python -m hybrid_actuator_sim.integrators.show_kernel PRESET`` prints the loop that runs.
"""

import math
import re
import textwrap

from ..model.faults import Faults, orifice_gain, LEAK_TRANSITION_PA
from ..model.state import TRACE_SIGNALS

__all__ = ['Code', 'fragment', 'generate_kernel']

# Leave the explicit driven-side pass (implicit, or sub-cycled with a valve) while h omega
# would exceed this (the explicit pass is stable below 2).
_RETURN_H_OMEGA = 1.5


class Code(str):
    """Generated Python text: :func:`fragment` inserts it as it is."""


_ALONE = re.compile(r'( *)\{(\w+)\}')


def _lit(value):
    """Return a float literal that round-trips exactly."""
    return repr(float(value))


def _text(value):
    """Return what a template value reads as: Code and names as they are, numbers exact."""
    if isinstance(value, str):
        return value
    if isinstance(value, int) and not isinstance(value, bool):
        return str(value)
    return _lit(value)


def fragment(template, acting=False, **values):
    """
    Return ``template`` (dedented) filled with ``values``, as :class:`Code`.

    ``acting``: the template's own pressure reads become acting pressures E*
    (:func:`_acting`); the values are filled in after, as they are.
    """
    text = textwrap.dedent(template).strip('\n')
    if acting:
        text = _acting(text)
    texts = {k: _text(v) for k, v in values.items()}
    out = []
    for line in text.split('\n'):
        alone = _ALONE.fullmatch(line)
        if alone and isinstance(values.get(alone.group(2)), Code):
            if values[alone.group(2)]:  # an empty fragment leaves no line
                out.append(textwrap.indent(values[alone.group(2)], alone.group(1)))
            continue
        out.append(line.format_map(texts))
    return Code('\n'.join(out))


def _lines(lines):
    """Return fragments (or lines) joined one per line, as :class:`Code`."""
    return Code('\n'.join(lines))


# --- acting pressures and oil contents (MODEL.md §5b, model/conservation.py) -----------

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


def _floored(name, floor):
    """Return the text of ``name`` held at the cavitation floor."""
    f = _lit(floor)
    return f'{name} if {name} > {f} else {f}'


def _ran_dry():
    raise OverflowError('a volume ran out of oil')


def _to_content(names, d):
    """
    Return the lines ``D3 = D(P3)`` for ``names``: the oil law's text (model/oil.py).

    D = rho/rho0 is the oil content per unit volume (model/conservation.py): contents add
    exactly, pressures follow from them.
    """
    return _lines(f'D{n[1:]} = {d.oil.content_text(n)}' for n in names)


def _from_content(names, d):
    """Return the lines ``P3 = P(D3)``: the pressures of the contents (the law's text)."""
    return _lines(line for n in names for line in d.oil.pressure_lines(n, f'D{n[1:]}'))


def _floor_content(d):
    """
    Return the text of D(P_floor): the content at and below which the floor acts (§5b).

    The law is monotonic, so comparing the content is comparing its pressure with the
    floor, and the pressure is formed only where it acts (the law's ``acting_lines``).
    """
    return _lit(float(d.oil.content(d.P_floor)))


def _acting_from_content(names, d, dry=True, moduli=False):
    """
    Return the lines ``E3 = P(D3)``, held at the cavitation floor, for pressure states ``names``.

    The step reads only acting pressures (:func:`_acting`), so it never forms P3 itself: the
    records do. ``dry``: a cavitating volume whose oil is all gone (D <= 0, a line run dry,
    far outside what the lumped model describes) stops the run as a divergence instead of
    going negative; without it the floor alone holds. ``moduli``: also ``B3``, beta_eff at
    E3 (at the floor, the floor's), from the law's own terms.
    """
    floor, at_floor = _lit(d.P_floor), _floor_content(d)
    out = []
    for n in names:
        e, content, b = f'E{n[1:]}', f'D{n[1:]}', f'B{n[1:]}'
        # The floor first: the common path then runs no jump past it.
        out += [f'if {content} <= {at_floor}:',
                f'    {e} = {floor} if {content} > 0.0 else _ran_dry()' if dry else
                f'    {e} = {floor}']
        if moduli:
            out.append(f'    {b} = {_lit(float(d.oil.modulus(d.P_floor)))}')
        out.append('else:')
        lines = (d.oil.acting_modulus_lines(e, content, b) if moduli
                 else d.oil.acting_lines(e, content))
        out += ['    ' + line for line in lines]
    return _lines(out)


def _density_gain(gain, pressure, d, bias=None, per=1.0):
    """
    Return the text of ``gain * rho0 / rho(P)`` to second order in dp = P - P_b.

    gain (1 - s1 dp + s2 dp^2) with the law's series (model/oil.py), in Horner form with
    the constants folded: no temporary, three multiplications. ``bias`` defaults to P_b;
    a sum of two pressures passes 2 P_b and ``per`` = 1/2.
    """
    bias = d.P_b if bias is None else bias
    dp = pressure if bias == 0.0 else f'({pressure} - {_lit(bias)})'
    s1, s2 = d.oil.density_series()
    return Code(f'({_lit(gain)} + ({_lit(gain * s2 * per * per)} * {dp} '
                f'- {_lit(gain * s1 * per)}) * {dp})')


def _oil_volumes(d):
    """Return the pressure states of the layout that hold oil: all but the accumulator's."""
    n = len(d.lump_area)
    return (['P_ch', 'P_h'] + [f'P{j}' for j in range(n)]
            + (['P_vp', 'P_vb'] if d.layout.has_directional_valve else []))


def _contents_to_pressures(d, h, faults):
    """
    Start a step: the acting pressures E* (§5b) from the contents, and the accumulator's.

    Those the piston leak carries over from the step before (:func:`_leak_carried`) are
    not formed again.
    """
    skip = [f'P{j}' for j in range(d.pump_lumps.stop)] + _leak_carried(d, faults)
    return fragment(
        '''
        # Pressures from the contents. Below the cavitation floor a content is short of
        # filling its volume (a vapour cavity): the floor acts, E* (conservation.py).
        {effective}
        E_acc = {acc}
        {fixed_lumps}
        ''', effective=_acting_from_content([n for n in _oil_volumes(d) if n not in skip], d),
        acc=Code(_floored('P_acc', d.P_floor)),  # gas, not oil: it cannot run dry
        fixed_lumps=_lines(_fixed_lump_effective(d, h, j) for j in range(d.pump_lumps.stop)))


def _fixed_lump_effective(d, h, j):
    """
    Return lump j's acting pressure E*, and its column separation when it has run dry.

    A fixed lump's flows carry momentum, so a column pulled on from both ends at the floor
    (a shaft yanked out by a pull the vapour floor cannot hold) keeps flowing out of a lump
    that has nothing left: its content goes below zero. The last step then lent oil that
    was not there. It is taken back from where the lump's outflows put it, pro rata, and
    those flows are cut by as much: the column has separated, and the lump holds vapour
    only (D = 0). Contents move between volumes, so no oil is made; only the separated
    column's momentum is lost. The common path is one comparison of the content.
    """
    up = f'Q{j - 1}' if j > 0 else None  # lump 0's upstream end is the discharge reed
    if j == d.segment_last[2]:
        down_p = _exit_end(d)[0]
        down_volume = _lit(d.V_port) if down_p == 'P_vp' else f'({_lit(d.A_o)} * x_L)'
    else:
        down_p, down_volume = f'P{j + 1}', _lit(d.lump_area[j + 1] * d.lump_length[j + 1])
    volume = d.lump_area[j] * d.lump_length[j]
    floor = _lit(d.P_floor)
    take_up = Code('') if up is None else fragment(
        '''
        D{u} -= cut * out_up * {h_over_V_up}
        {up} += cut * out_up
        {acting_up}
        ''', u=j - 1, up=up, h_over_V_up=h / (d.lump_area[j - 1] * d.lump_length[j - 1]),
        acting_up=_acting_from_content([f'P{j - 1}'], d, dry=False))
    return fragment(
        '''
        if D{j} <= {at_floor}:
            E{j} = {floor}
            if D{j} <= 0.0:
                # Column separation: lump {j} has run dry (see _fixed_lump_effective).
                out_up = {out_up}
                out_down = Q{j} if Q{j} > 0.0 else 0.0
                if out_up + out_down <= 0.0:
                    _ran_dry()
                cut = -D{j} * {volume_over_h} / (out_up + out_down)
                D{dn} -= cut * out_down * {h} / {down_volume}
                Q{j} -= cut * out_down
                {acting_down}
                {take_up}
                D{j} = 0.0
        else:
            {acting_j}
        ''', j=j, floor=Code(floor), h=h, volume_over_h=volume / h,
        at_floor=Code(_floor_content(d)),
        acting_j=_lines(d.oil.acting_lines(f'E{j}', f'D{j}')),
        out_up=Code('0.0' if up is None else f'-{up} if {up} < 0.0 else 0.0'),
        dn=down_p[1:], down_volume=Code(down_volume), take_up=take_up,
        acting_down=_acting_from_content([down_p], d, dry=False))


# --- §5 held commands, §3.1 drive and input lag -----------------------------------------

def _held_commands(d, faults):
    """MODEL.md §5: the reed commands r_c from the start state, the drive u at the end."""
    amplifier = {'ok': Code(''), 'off': Code('u = 0.0  # §7.4 amplifier off'),
                 'limited': fragment(
                     '''
                     if u > {u_max}:  # §7.4 amplifier limited: the drive clipped
                         u = {u_max}
                     ''', u_max=faults.amplifier_limit * d.V_rated)}[faults.amplifier]
    return fragment(
        '''
        # Held through the step (MODEL.md §5): r_c from the start state, u at the end.
        dP = (P_ch - P{p0}) * {inv_P_open}
        rc_out = 1.0 if dP > 1.0 else (-1.0 if dP < -1.0 else dP)
        dP = (P_acc - P_ch) * {inv_P_open}
        rc_in = 1.0 if dP > 1.0 else (-1.0 if dP < -1.0 else dP)
        phase += dphase
        u = u_dc - u_ac * cos(phase)
        if u < 0.0:
            u = -u
        {amplifier}
        ''', acting=True, p0=d.segment_first[0], inv_P_open=1.0 / d.P_open, amplifier=amplifier)


def _input_lag(d, h):
    """MODEL.md §3.1: dV/dt = (u - V)/tau, exact over a step of constant u."""
    return fragment(
        '''
        # §3.1 input lag, exact for constant u.
        V = u + (V - u) * {e_lag}
        ''', e_lag=math.exp(-h / d.tau))


# --- §3.6 reeds --------------------------------------------------------------------------

#: A stuck reed's opening (§7.4).
_STUCK_AT = {'stuck_open': 1.0, 'stuck_closed': 0.0}


def _reed(r, reed_transition, mode):
    """One reed: its exact transition and clamps, or held where a §7.4 fault sticks it."""
    names = dict(r=r, rdot='rdot_' + r[2:])
    if mode in _STUCK_AT:
        return fragment(
            '''
            {r}_old = {r}  # §7.4 {mode}: held there
            {r} = {at}
            {rdot} = 0.0
            ''', mode=mode, at=_STUCK_AT[mode], **names)
    R00, R01, R10, R11 = reed_transition
    step = fragment(
        '''
        e = {r} - {rc}
        {r}, {rdot} = {rc} + {R00} * e + {R01} * {rdot}, {R10} * e + {R11} * {rdot}
        if {r} <= 0.0:
            {r} = 0.0
            if {rdot} < 0.0:
                {rdot} = 0.0
        elif {r} >= 1.0:
            {r} = 1.0
            if {rdot} > 0.0:
                {rdot} = 0.0
        ''', rc='rc_' + r[2:], R00=R00, R01=R01, R10=R10, R11=R11, **names)
    if not (0.0 <= R00 <= 1.0 and R01 >= 0.0 and R10 <= 0.0 and R11 >= 0.0):
        return fragment('{r}_old = {r}\n{step}', step=step, **names)
    # Shut (r = 0, rdot <= 0) with r_c <= 0: the transition gives r <= 0 and rdot <= 0, which
    # the clamps turn back into r = rdot = 0. Half of every cycle, so it is skipped.
    return fragment(
        '''
        {r}_old = {r}
        if {r} > 0.0 or {rdot} > 0.0 or {rc} > 0.0:
            {step}
        ''', rc='rc_' + r[2:], step=step, **names)


def _reeds(reed_transition, faults=Faults()):
    """MODEL.md §3.6: each reed's exact 2x2 transition for the held r_c, then §5's clamps."""
    return fragment(
        '''
        # §3.6 reeds: exact transition for constant r_c, then the §5 clamps.
        {reeds}
        ''', reeds=_lines([_reed('r_out', reed_transition, faults.discharge_reed),
                           _reed('r_in', reed_transition, faults.intake_reed)]))


def _open_fraction(r, d):
    """
    Return the fraction th of the step reed ``r`` is open, and the opening its loss sees.

    The §3.6 shut test resolved inside the step, linear in r; r_mid is the mid opening.
    """
    return fragment(
        '''
        if {r}_old <= {r_min}:
            th = ({r} - {r_min}) / ({r} - {r}_old)
            r_mid = 0.5 * ({r} + {r_min})
        elif {r} <= {r_min}:
            th = ({r}_old - {r_min}) / ({r}_old - {r})
            r_mid = 0.5 * ({r}_old + {r_min})
        else:
            th = 1.0
            r_mid = 0.5 * ({r} + {r}_old)
        ''', r=r, r_min=d.r_min)


def _shut_flow(m, r, d):
    """After a port flow's update: the drift moves it over its open time only, then none."""
    return fragment(
        '''
        {m}_d = th * {m} if {r} <= {r_min} else {m}
        if {r} <= {r_min}:
            {m} = 0.0
        ''', m=m, r=r, r_min=d.r_min)


# --- kick: §3.2 pump, §3.7 ports, §3.8 fixed lumps, §3.5 shaft ---------------------------

def _pump_piston(d, h):
    """MODEL.md §3.2: m_eff dv_p/dt = K_a (d_A V L_a - x_p) - P_ch A_ch - K_s x_p - c_p v_p."""
    # v_p' = (v_p + h/m_eff (K_a d_A L_a V - (K_a + K_s) x_p - A_ch P_ch)) / (1 + h c_p/m_eff)
    damp = 1.0 / (1.0 + h * d.c_p / d.m_eff)
    kick = h / d.m_eff * damp
    return fragment(
        '''
        # --- kick: flows and velocities from the current pressures ---
        # §3.2 pump piston, damping implicit.
        v_p = v_p * {damp} + {drive_gain} * V - {spring_gain} * x_p - {area_gain} * P_ch
        ''', acting=True, damp=damp, drive_gain=kick * d.K_a * d.d_A * d.L_a,
        spring_gain=kick * (d.K_a + d.K_s), area_gain=kick * d.A_ch)


def _discharge_port(d, h):
    """MODEL.md §3.7 discharge: inertance L_port,out/A_port, loss K_v,out/r, reed r_out."""
    loss_gain = h * d.A_port / d.L_port_out * d.K_v_out * 0.5 / (d.A_port * d.A_port) / d.rho0
    return fragment(
        '''
        # §3.7 discharge port: K_v/r loss implicit in closed form; shut reed, no flow.
        # The flow lives at the half step, so its loss sees the half-step opening.
        P_port1 = P{p0}
        if r_out > {r_min} or r_out_old > {r_min}:
            # Open for the fraction th of the step: opened (th from the start) or
            # closed (th up to the closing) inside it; the loss sees the mid opening.
            {open_out}
            s_P = P_ch + P_port1  # the loss's density at the mean pressure s_P / 2
            b = m_out + th * {out_kick} * (P_ch - P_port1)
            q = th * {out_loss_gain} / r_mid * (b if b > 0.0 else -b)  # 4 q, folded
            m_out = 2.0 * b / (1.0 + sqrt(1.0 + q))
            {shut_out}
        else:
            m_out = 0.0
            m_out_d = 0.0
        ''', acting=True, p0=d.segment_first[0], r_min=d.r_min,
        open_out=_open_fraction('r_out', d), shut_out=_shut_flow('m_out', 'r_out', d),
        out_kick=h * d.A_port / d.L_port_out,
        out_loss_gain=_density_gain(4.0 * loss_gain, 's_P', d, 2.0 * d.P_b, 0.5))


def _intake_path(d, h):
    """MODEL.md §3.7 intake: tube and port in series, laminar and K_ec, K_bend, K_v,in/r."""
    alpha = 1.0 + h * d.intake_laminar / d.intake_inertance
    return fragment(
        '''
        # §3.7 intake path: laminar and quadratic losses implicit.
        if r_in > {r_min} or r_in_old > {r_min}:
            {open_in}
            b = m_in + th * {in_kick} * (P_acc - P_ch)
            q = th * {in_loss_scale} * ({in_loss_fixed} + {K_v_in} / r_mid) \\
                * (b if b > 0.0 else -b)  # 4 q, folded
            al = 1.0 + th * {in_alpha_m1}
            m_in = 2.0 * b / (al + sqrt(al * al + q))
            {shut_in}
        else:
            m_in = 0.0
            m_in_d = 0.0
        ''', acting=True, r_min=d.r_min, open_in=_open_fraction('r_in', d),
        shut_in=_shut_flow('m_in', 'r_in', d), in_kick=h / d.intake_inertance,
        in_loss_scale=h / d.intake_inertance * 2.0 / (d.rho0 * d.A_port * d.A_port),
        in_loss_fixed=d.K_ec * (d.A_port / d.A_t) ** 2 + d.K_bend, K_v_in=d.K_v_in,
        in_alpha_m1=alpha - 1.0)


def _exit_end(d):
    """Return where the tube exit and the driven side end: P_h, P_acc or the valve ports."""
    return ('P_vp', 'P_vb') if d.layout.has_directional_valve else ('P_h', 'P_acc')


def _fixed_lump_flows(d, h):
    """
    MODEL.md §3.8, the fixed segments (port, tube, exit): each lump's flow from its ends.

    Segments are concatenated, so the downstream pressure of lump j is P(j+1), except at
    the tube-exit end (P_h, or the valve's P port). A flow is content flow (mass flow /
    rho0): its inertance rho0 L / A is density-free.
    """
    exit_end = _exit_end(d)[0]
    l2, p3 = d.segment_last[2], d.segment_first[3]
    lines = []
    for j in range(p3):
        a, length = float(d.lump_area[j]), float(d.lump_length[j])
        lam = 1.0 + h * float(d.lump_laminar[j])
        k_end = float(d.lump_end_loss[j])
        kick = h * a / (d.rho0 * length)
        values = dict(j=j, j_next=exit_end if j == l2 else f'P{j + 1}', kick=kick)
        if k_end:  # Q = 2b / (lam + sqrt(lam^2 + 4 q)), the 4 folded into q
            lines.append(fragment(
                '''
                b = Q{j} + {kick} * (P{j} - {j_next})
                q = {end4} * (b if b > 0.0 else -b)
                Q{j} = 2.0 * b / ({lam} + sqrt({lam_sq} + q))
                ''', end4=2.0 * h * k_end / (a * length), lam=lam, lam_sq=lam * lam, **values))
        elif lam != 1.0:  # Q = (Q + kick dP) / lam, the division folded
            lines.append(fragment('Q{j} = Q{j} * {inv_lam} + {kick_lam} * (P{j} - {j_next})',
                                  inv_lam=1.0 / lam, kick_lam=kick / lam, **values))
        else:
            lines.append(fragment('Q{j} += {kick} * (P{j} - {j_next})', **values))
    return fragment(
        '''
        # §3.8 lump flows of the fixed segments; rho(P) to second order.
        {flows}
        ''', flows=Code(_acting(_lines(lines))))


def _leak(q, gain, step_stiffness):
    """
    Return one leak orifice's flow ``q`` [m^3/s] at the local dP, implicit in its ends.

    A §7.4 fault's or the piston bypass's (``gain``: C_d A sqrt(2/rho0)). Backward Euler in
    the flow's own pressure change: q = f(dP - h k q), with f the §7.1 orifice law and
    k = k1 + k2 the dP/dV of the two end volumes (``step_stiffness``: h k, a number or the
    text of one), so a leak into a small volume (a port lump) stays stable at h. A bypass of a
    millimetre halves the difference across the piston in a step (h k G up to 1.2 on the
    51 mm hardware set at 6.25 us), so it runs on the balance with the step's other flows:
    at a steady inflow, backward Euler leaves just the difference that passes it,
    q = f(dP_end), as the hardware does. Only if it is solved on f: the tangent at dP
    (slope G) over-passes, f being concave (on a square-root law at h k G = 1, by 21 %;
    on the 51 mm hardware set, 1.55 % slow at 100 Hz).

    So it starts from the smaller of two roots of that equation: for the law's square-root
    part K sqrt|dP| (a quadratic in q), and for its laminar slope at zero, K / sqrt(p_cr).
    f lies below both, so both roots over-pass, and the smaller is exact in each limit.
    Put the laminar root q_l = G0 |dP| / u, u = 1 + h k G0, G0 = K / sqrt(p_cr), into the
    quadratic q^2 + K^2 h k q - K^2 |dP| (K^2 = G0^2 p_cr): it is below zero, so q_l is
    the smaller root, exactly when |dP| < p_cr u. One comparison picks it, and one root is
    formed.
    One Newton step on f from there leaves, settled on a steady inflow, 3e-5 of f at 20 kPa
    (where the tangent's solution and a Newton step left 0.65 %, ``test_kernel``), at most
    0.33 % at p_cr, and costs a root and a division less.
    (The exact solution of the leak alone over the step, sub-cycled, passes more still:
    -5.11 % on that set. README, "Real-time integration".)
    """
    return fragment(
        '''
        a_s = {step_stiffness}
        abs_dP = dP if dP > 0.0 else -dP
        u_lam = 1.0 + a_s * {G_lam}
        if abs_dP < {p_cr} * u_lam:  # the laminar root is the smaller one
            {q} = {G_lam} * abs_dP / u_lam
        else:
            s_q = {gain_sq} * a_s
            {q} = {two_gain_sq} * abs_dP / (s_q + sqrt(s_q * s_q + {four_gain_sq} * abs_dP))
        if dP < 0.0:
            {q} = -{q}
        dP -= a_s * {q}  # the difference that flow leaves at the step's end
        {orifice_end}
        {q} -= ({q} - q_end) / (1.0 + a_s * G_end)
        ''', q=q, step_stiffness=step_stiffness, gain_sq=gain * gain,
        two_gain_sq=2.0 * gain * gain, four_gain_sq=4.0 * gain * gain,
        G_lam=gain / math.sqrt(LEAK_TRANSITION_PA), p_cr=LEAK_TRANSITION_PA,
        orifice_end=_orifice('q_end', 'G_end', Code('1.0'), gain, LEAK_TRANSITION_PA))


def _piston_leak_gain(d, faults):
    """
    Return the orifice gain past the output piston: its bypass and a worn seal together.

    The set's ``piston_bypass_diameter`` (a §7.3 candidate) and the §7.4 fault's orifice
    lie in parallel between the same two volumes: their areas add.
    """
    worn = faults.piston_leak_diameter
    return d.bp_gain + (orifice_gain(worn, d.rho0) if worn else 0.0)


def _leaks(d, h, faults):
    """
    §7.4 leaks (docs/FAULTS.md): past a chipped reed, or past the output piston.

    A reed leak adds its mass flow to the reed's (m_out_d, m_in_d: what the drift moves),
    so the chamber, the port and the accumulator see it as they see the reed's. The piston
    leak (the set's bypass, a worn seal, or both) runs at the step's end instead
    (:func:`_piston_leak_drift`).
    """
    lines = []
    p0 = d.segment_first[0]
    k_ch = d.beta / d.V_ch
    if faults.discharge_reed == 'leaky':
        k_port = d.beta / (d.A_port * float(d.lump_length[p0]))
        lines += [fragment('dP = P_ch - P{p0}', acting=True, p0=p0),
                  _leak('q_lo', orifice_gain(faults.reed_leak_diameter, d.rho0),
                        h * (k_ch + k_port)),
                  fragment('m_out_d += {rho0} * q_lo  # §7.4 past the leaky discharge reed',
                           rho0=d.rho0)]
    if faults.intake_reed == 'leaky':
        k_acc = d.K_acc / (d.A_acc * d.A_acc)
        lines += [fragment('dP = P_acc - P_ch', acting=True),
                  _leak('q_li', orifice_gain(faults.reed_leak_diameter, d.rho0),
                        h * (k_ch + k_acc)),
                  fragment('m_in_d += {rho0} * q_li  # §7.4 past the leaky intake reed',
                           rho0=d.rho0)]
    return _lines(lines)


def _leak_carried(d, faults):
    """
    Return the pressure states whose acting pressure the piston leak hands to the next step.

    The leak forms them from the contents at the step's end (:func:`_piston_leak_drift`),
    so the next step's start does not form them again (4 % of the 51 mm hardware set's
    tick, docs/REALTIME.md "Slow hours").
    """
    return ['P_h', f'P{d.segment_first[3]}'] if _piston_leak_gain(d, faults) else []


def _piston_leak_drift(d, h, faults):
    """
    Take the leak past the output piston at the step's end, after every other flow.

    A bypass of a millimetre halves the difference between the driving side and the first
    driven-side lump in a step (``_leak``). Taken from the step's start pressures, it would see
    the pump's inflow, the displacement and the driven-side lump flow only one step late:
    that lag stands across the piston as a pressure about h beta Q/V, as large as the
    leak's own drop, and the shaft's force is wrong at first order. So the two pressures
    are formed again from the contents those flows left, and the leak (implicit in its own
    flow, ``_leak``) moves content between them: the shaft's next step sees the evened-out
    difference. Near the far stop (no directional valve) the driven side's implicit pass
    solves the leak with its lumps instead (:func:`_driven_lumps_implicit`).

    The next step reads the two pressures from here (:func:`_leak_carried`): each moved
    by its modulus times the content the leak moved, the difference the leak's own solve
    left (dP - h k q). That is first order in the move; the step after forms them exactly
    again, so the second-order rest never adds up, and the contents stay exact.
    """
    gain = _piston_leak_gain(d, faults)
    if not gain:
        return Code('')
    # The two ends' stiffness dP/dV at their own pressures: with entrained air beta_eff is
    # several times lower near the bias than at the rating, and a stiff leak passes
    # dP / (h k) a step, so the rating's value would throttle it.
    p3 = d.segment_first[3]
    carried = _leak_carried(d, faults)
    # h k from h over the driving side's volume A_o x_L (h_V, formed by _driving_side, or
    # here where the valve's sub-cycles solve that side) and the driven side's 1 / L_ret
    # of this step (inv_L).
    step_stiffness = Code(f'B_h * h_V + B{p3} * inv_L * {_lit(h / d.A_o)}')
    floor = _lit(d.P_floor)
    leak = fragment(
        '''
        {end_pressures}
        dP = E_h - E{p3}
        {h_V}
        {leak}
        dD = q_pl * h_V
        D_h -= dD  # out of the driving side ...
        E_h -= B_h * dD
        if E_h < {floor}:
            E_h = {floor}
        dD = {h_A_o} * q_pl * inv_L
        D{p3} += dD  # ... into the first driven-side lump
        E{p3} += B{p3} * dD
        if E{p3} < {floor}:
            E{p3} = {floor}
        ''', end_pressures=_acting_from_content(carried, d, moduli=True), p3=p3,
        h_V=Code(f'h_V = {_lit(h)} / ({_lit(d.A_o)} * x_L)' if d.layout.has_directional_valve
                 else ''),
        leak=_leak('q_pl', gain, step_stiffness), h_A_o=h / d.A_o, floor=Code(floor))
    if d.layout.has_directional_valve:
        return fragment(
            '''
            # Past the output piston (the set's bypass, a worn seal), at the step's end.
            {leak}
            ''', leak=leak)
    return fragment(
        '''
        # Past the output piston (the set's bypass, a worn seal), at the step's end; near
        # the far stop the implicit pass of the driven side took it with its lumps, and the
        # next step's two pressures are formed here.
        if L_ret >= {L_crit}:
            {leak}
        else:
            {end_pressures}
        ''', leak=leak, L_crit=_return_lump_critical(d, h),
        end_pressures=_acting_from_content(carried, d))


def _shaft(d, h):
    """
    MODEL.md §3.5: the shaft with Karnopp stiction, then the end stops.

    m dv_L/dt = (P_h - P_l1) A_o - F_ext - F_f - c_L v_L; the stops act before any volume
    sees the motion, so the displacement flow q_in is exact.
    """
    damping = Code(f' - {_lit(d.c_L)} * v_L' if d.c_L else '')  # c_L v_L, when there is one
    F_s, F_d, seal = d.F_s, d.F_d, Code('')
    hold = fragment(
        '''
        else:  # stuck, and stick_model 'hold': the shaft is held at rest
            v_L = 0.0
        ''') if d.stick_hold else Code('')
    if d.mu_seal:  # §7.3 candidate: the seal's friction grows with the force across it
        F_s, F_d = Code(f'({_lit(d.F_s)} + F_seal)'), Code(f'({_lit(d.F_d)} + F_seal)')
        seal = fragment('F_seal = {mu} * abs(F_p)', mu=d.mu_seal)
    return fragment(
        '''
        # §3.5 shaft with Karnopp stiction, on the step's state.
        F_p = (P_h - P{p3}) * {A_o}
        F = F_p - F_ext
        {seal}
        if -{v_min} < v_L < {v_min}:
            if F > {F_s}:
                v_L += inv_mass * (F - {F_s}{damping})
            elif F < -{F_s}:
                v_L += inv_mass * (F + {F_s}{damping})
            {hold}
        else:
            F_f = {F_d} if v_L > 0.0 else -{F_d}
            v_new = v_L + inv_mass * (F - F_f{damping})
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
        q_in = {A_o_over_h} * (x_new - x_L)  # the displacement flow of this step
        ''', acting=True, p3=d.segment_first[3], A_o=d.A_o, v_min=d.v_min, F_s=F_s,
        F_d=F_d, seal=seal, hold=hold, damping=damping, h=h, x_hi=d.L_o - d.x_L0, x_lo=d.x_L0,
        A_o_over_h=d.A_o / h)


# --- §3.8 driven side, §7.1 return valve, §7.2 directional valve --------------------------

def _orifice(q, G, c, gain, p_cr):
    """
    §7.1's regularised orifice law for opening ``c``: flow ``q`` and slope dQ/d(dP) ``G``.

    q = K c dP / den^(1/4) with den = dP^2 + p_cr^2, so G = K c (den - dP^2 / 2) / den^(5/4),
    and den - dP^2 / 2 = (den + p_cr^2) / 2: two operations fewer.
    """
    return fragment(
        '''
        den = dP * dP + {p_cr_sq}
        root = sqrt(sqrt(den))
        {q} = {gain} * {c} * dP / root
        {G} = {half_gain} * {c} * (den + {p_cr_sq}) / (den * root)
        ''', q=q, G=G, c=c, gain=gain, half_gain=0.5 * gain, p_cr_sq=p_cr * p_cr)


def _return_valve_orifice(d):
    return _orifice('Q_rv', 'G_rv', 'c_v', d.rv_gain, d.rv_p_cr)


def _valve_network(d):
    """
    MODEL.md §7.2: the P port (P_vp), driving side (P_h) and B port (P_vb) through 4 orifices.

    Their laminar slope is far too stiff for an explicit step in these small volumes. Each
    flow is linearised about the (sub-)step's pressures and the three pressure changes
    solved implicitly: P_h and P_vb couple only through P_vp (an arrowhead system), so the
    solve is closed form. The soft accumulator stays explicit. It runs inside the driven
    side's sub-cycles (step hs, hsb = hs beta): a B port held while the short lumps next to
    it sub-cycle sets up a growing three-step oscillation.
    """
    def orifice(q, G, c):
        return _orifice(q, G, c, d.dv_gain, d.dv_p_cr)

    return fragment(
        '''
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
        a_A = {A_o} * x_L + hsb * (G_PA + G_AT)
        a_B = {V_port} + hsb * (G_PB + G_BT)
        r_A = hsb * (q_PA - q_AT - q_in * D_h0)
        r_B = hsb * (Q{l3} + q_PB - q_BT)
        o_A = hsb * G_PA / a_A
        o_B = hsb * G_PB / a_B
        dP_m = (hsb * (Q{l2} - q_PA - q_PB) + o_A * r_A + o_B * r_B) / (
            {V_port} + hsb * (G_PA * (1.0 - o_A) + G_PB * (1.0 - o_B)))
        dP_A = (r_A + hsb * G_PA * dP_m) / a_A
        dP_B = (r_B + hsb * G_PB * dP_m) / a_B
        # The linearised pressure changes give the flows; the contents move by them.
        q_PA += G_PA * (dP_m - dP_A)
        q_PB += G_PB * (dP_m - dP_B)
        q_AT += G_AT * dP_A
        q_BT += G_BT * dP_B
        Q_T += q_AT + q_BT
        D_vp += hs * (Q{l2} - q_PA - q_PB) * {inv_V_port}
        D_h += hs * (q_PA - q_AT - q_in * D_h0) / ({A_o} * x_new)
        D_vb += hs * (Q{l3} + q_PB - q_BT) * {inv_V_port}
        ''', acting=True, pa=orifice('q_PA', 'G_PA', 'w'), bt=orifice('q_BT', 'G_BT', 'w'),
        pb=orifice('q_PB', 'G_PB', 'c_r'), at=orifice('q_AT', 'G_AT', 'c_r'),
        rv_orifice=_return_valve_orifice(d), A_o=d.A_o, V_port=d.V_port,
        l2=d.segment_last[2], l3=d.segment_last[3], inv_V_port=1.0 / d.V_port)


def _driven_lumps_explicit(d, al=None):
    """
    One explicit kick/drift pass of the driven-side lumps (g, drc, ke given).

    ``al``: the laminar factor 1 + h R/L of a whole step, folded in as literals; None reads
    the name ``al`` (the sub-cycles scale it).
    """
    p3, l3, n = d.segment_first[3], d.segment_last[3], len(d.lump_area)
    return_end = _exit_end(d)[1]
    if al is None:
        al_text, al_sq, over_al = 'al', 'al * al', ' / al'
    else:
        al_text, al_sq, over_al = _lit(al), _lit(al * al), f' * {_lit(1.0 / al)}'
    lines = []
    for j in range(p3, n):
        j_next = return_end if j == l3 else f'P{j + 1}'
        lines.append(f'b = Q{j} + g * (P{j} - {j_next})')
        if j == l3:
            lines += ['q = ke * (b if b > 0.0 else -b)',
                      f'Q{j} = 2.0 * b / ({al_text} + sqrt({al_sq} + 4.0 * q))']
        else:
            lines.append(f'Q{j} = b{over_al}')
    for j in range(p3, n):
        q_up = 'q_ret' if j == p3 else f'Q{j - 1}'
        lines.append(f'D{j} += drc * ({q_up} - Q{j})')
    if d.layout.has_directional_valve:
        lines.append(_valve_network(d))
    else:
        lines.append(f'Q_l += Q{l3}')  # the driven side's mean outflow, to P_acc
    return Code(_acting(_lines(lines)))


def _driven_lumps_implicit(d, h, faults):
    """
    Return a backward-Euler step of the driven-side lumps (no directional valve).

    Unconditionally stable, so no sub-cycling near the far stop. With the new pressures
    P_j + dr (Q_j-1 - Q_j) in the kicks, the new flows solve a tridiagonal system (Thomas
    algorithm, written out); q_in and P_acc are the known ends, the end loss ke|Q|Q is
    linearised about the old flow. It damps only the lumps' own acoustic modes (above
    1e5 rad/s here), which no pumping frequency reaches.

    A leak past the output piston (:func:`_piston_leak_gain`) is the system's first
    unknown here, its orifice law linearised about the step's dP: near the far stop the
    first lump is a few millimetres long, and the leak's flow fills it within the step
    while the lumps drain it. Taken apart (the leak at the step's end), each step the
    leak raised that lump by h beta q / V and the next drained it from there: the lumps
    worked against that sawtooth's top, and the pressure the pump held on the far stop
    stood 8-17 % high on the Terfenol-D hardware sets at 5 us (first order in h).
    """
    lumps = list(range(d.segment_first[3], len(d.lump_area)))
    last = lumps[-1]
    gain = _piston_leak_gain(d, faults)
    out = []
    if gain:
        l2 = d.segment_last[2]
        out.append(fragment(
            '''
            # Past the output piston, in the same solve: its flow q_pl into the first lump
            # (sub-diagonal -w0 there), out of the driving side, whose pressure has the
            # exit's inflow of this step in it (h beta / V_h: dr's counterpart).
            dr_h = {h_beta} / ({A_o} * x_L)
            dP = P_h + dr_h * (Q{l2} - q_in * D_h) - P{p3}
            {orifice}
            den = 1.0 + G_pl * (dr_h + dr)
            c_pl = -G_pl * dr / den
            d_pl = (q_pl - G_pl * dr * q_ret) / den
            ''', h_beta=h * d.beta, A_o=d.A_o, l2=l2, p3=lumps[0],
            orifice=_orifice('q_pl', 'G_pl', Code('1.0'), gain, LEAK_TRANSITION_PA)))
    for i, j in enumerate(lumps):
        p_next = 'P_acc' if j == last else f'P{j + 1}'
        out.append(f'G{i} = g')
        out.append(f'w{i} = G{i} * dr')
        al = 'al + ke * (Q{0} if Q{0} > 0.0 else -Q{0})'.format(j) if j == last else 'al'
        diag = f'{al} + w{i}' if j == last else f'{al} + 2.0 * w{i}'
        rhs = f'Q{j} + G{i} * (P{j} - {p_next})' + (' + w0 * q_ret' if i == 0 else '')
        if i == 0 and not gain:
            out.append(f'den = {diag}')
            out.append(f'c{i} = -w{i} / den')
            out.append(f'd{i} = ({rhs}) / den')
        else:
            # Forward sweep: eliminate the unknown before (sub-diagonal -w_i).
            before = ('c_pl', 'd_pl') if i == 0 else (f'c{i - 1}', f'd{i - 1}')
            out.append(f'den = {diag} + w{i} * {before[0]}')
            if j != last:
                out.append(f'c{i} = -w{i} / den')
            out.append(f'd{i} = ({rhs} + w{i} * {before[1]}) / den')
    n = len(lumps)
    out.append(f'Q{last} = d{n - 1}')
    for i in range(n - 2, -1, -1):
        out.append(f'Q{lumps[i]} = d{i} - c{i} * Q{lumps[i + 1]}')
    if gain:
        out.append(f'q_pl = d_pl - c_pl * Q{lumps[0]}')
        # Out of the driving side's volume before the shaft's drift (A_o x_L): the drift
        # then moves the content that is left into the new volume.
        out.append(f'D_h -= {_lit(h / d.A_o)} * q_pl / x_L')
    for i, j in enumerate(lumps):
        q_up = ('q_ret + q_pl' if gain else 'q_ret') if i == 0 else f'Q{j - 1}'
        out.append(f'D{j} += drc * ({q_up} - Q{j})')
    out.append(f'Q_l = Q{last}')
    return Code(_acting(_lines(out)))


def _valve_step_setup(d, h, sub_cycled):
    """§7.2: the spool's path weights and the step the valve network's pressures take."""
    return fragment(
        '''
        w = 0.5 * (1.0 + spool)
        c_r = 1.0 - w
        hs = {hs}
        hsb = {hs_beta}
        Q_T = 0.0
        ''', hs=Code(f'{_lit(h)} * inv_n') if sub_cycled else h,
        hs_beta=Code(f'{_lit(h * d.beta)} * inv_n') if sub_cycled else h * d.beta)


def _driven_lumps_sub_cycled(d, h, L_crit):
    """
    Return the driven-side lumps, too short for h, sub-cycled with the valve network.

    With a directional valve: at hs = h / n_sub, together with the network, which couples
    to the last lump (see :func:`_valve_network`).
    """
    sub_pressures = ([f'P{j}' for j in range(d.segment_first[3], len(d.lump_area))]
                     + ['P_h', 'P_vp', 'P_vb'])
    return fragment(
        '''
        n_sub = int({L_crit} / L_ret) + 1
        # g, dr, ke and al - 1 are proportional to the step: scale them to hs.
        inv_n = 1.0 / n_sub
        g *= inv_n
        dr *= inv_n
        drc *= inv_n
        ke *= inv_n
        al = 1.0 + (al - 1.0) * inv_n
        {setup}
        for _ in range(n_sub):
            {effective}
            {lumps}
        Q_T /= n_sub
        ''', L_crit=L_crit, setup=_valve_step_setup(d, h, sub_cycled=True),
        effective=_acting_from_content(sub_pressures, d), lumps=_driven_lumps_explicit(d))


def _return_lump_critical(d, h):
    """
    Return the driven-side lump length [m] below which its explicit pass is unstable at h.

    Highest driven-side mode: about 2c/L per lump for a ladder, c/L for a single lump.
    """
    return (d.c_wave if d.n_return == 1 else 2.0 * d.c_wave) * h / _RETURN_H_OMEGA


def _driven_side(d, h, faults):
    """
    MODEL.md §3.8, the driven side: N lumps of length (L_o - x_L)/N that follow the shaft.

    Explicit while the lumps are long enough for h; near the far stop implicit (no valve)
    or sub-cycled (with the directional valve's network).
    """
    valve = d.layout.has_directional_valve
    p3, l3, n_ret = d.segment_first[3], d.segment_last[3], d.n_return
    L_crit = _return_lump_critical(d, h)
    al = 1.0 + h * float(d.lump_laminar[p3])  # the driven lumps' laminar factor
    return fragment(
        '''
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
        drc = {drc_h} * inv_L
        ke = {ke_h} * inv_L
        if L_ret >= {L_crit}:
            # One explicit pass (most steps): the step's constants folded in.
            {setup}
            {explicit}
        else:
            dr = {dr_h} * inv_L
            al = {al_h}
            {short}
        ''', acting=True,
        return_density=Code(f'({" + ".join(f"D{j}" for j in range(p3, len(d.lump_area)))}) '
                            f'* {_lit(1.0 / n_ret)}'),
        L_o=d.L_o, inv_n_ret=1.0 / n_ret, g_h=h * d.A_o / d.rho0, dr_h=h * d.beta / d.A_o,
        drc_h=h / d.A_o, al_h=al,
        ke_h=h * 0.5 * float(d.lump_end_loss[l3]) / d.A_o, L_crit=L_crit,
        setup=_valve_step_setup(d, h, sub_cycled=False) if valve else Code('Q_l = 0.0'),
        explicit=_driven_lumps_explicit(d, al),
        short=(_driven_lumps_sub_cycled(d, h, L_crit) if valve
               else _driven_lumps_implicit(d, h, faults)))


# --- drift: §3.2-3.4 positions and volumes, §7 valves, §3.8 fixed lumps, §3.9 -------------

def _piston_and_chamber(d, h):
    """MODEL.md §3.2 piston position and §3.3 chamber content in its new volume."""
    return fragment(
        '''
        # --- drift: positions and pressures from the new flows ---
        x_p += {h} * v_p
        x_L = x_new
        # §3.3 chamber: its oil, less what the reeds passed, in the new volume.
        D_ch += {h} * (D_ch * v_p + (m_in_d - m_out_d) * {inv_rho0_A_ch}) / ({L_ch} - x_p)
        ''', h=h, inv_rho0_A_ch=1.0 / (d.rho0 * d.A_ch), L_ch=d.L_ch)


def _driving_side(d, h):
    """
    MODEL.md §3.4 driving side (volume A_o x_L), with §7.1's return valve to P_acc.

    With a directional valve (§7.2) its pressure was solved in the sub-cycles instead.
    """
    if d.layout.has_directional_valve:
        return Code('# §7.2 P_vp, P_h, P_vb: solved in the sub-cycles above.')
    # h_V is read by the piston leak too (_piston_leak_drift).
    return fragment(
        '''
        h_V = {h} / ({A_o} * x_L)  # h over its new volume
        if c_v > 0.0:
            # §7.1 return valve: the orifice law linearised about P_h, implicit in the
            # small driving-side volume (explicit it is marginal at 10 us).
            dP = E_h - E_acc
            {rv_orifice}
            g = {beta} * h_V
            q = Q{l2} - q_in * D_h
            Q_rv += G_rv * g * (q - Q_rv) / (1.0 + g * G_rv)
            D_h += (q - Q_rv) * h_V
        else:
            Q_rv = 0.0
            D_h += (Q{l2} - q_in * D_h) * h_V
        ''', rv_orifice=_return_valve_orifice(d), A_o=d.A_o, beta=d.beta, h=h,
        l2=d.segment_last[2])


def _valve_motion(d, h):
    """§7.1: the return valve's first-order lag; §7.2: the spool's constant-rate travel."""
    spool = fragment(
        '''
        if spool != spool_cmd:
            if spool < spool_cmd:
                spool = min(spool + {spool_travel}, spool_cmd)
            else:
                spool = max(spool - {spool_travel}, spool_cmd)
        ''', spool_travel=2.0 * h / d.dv_switch_time)
    return fragment(
        '''
        c_v = c_cmd + (c_v - c_cmd) * {valve_decay}
        {spool}
        ''', valve_decay=math.exp(-h / d.rv_tau),
        spool=spool if d.layout.has_directional_valve else Code(''))


def _fixed_lump_contents(d, h):
    """MODEL.md §3.8: each fixed lump's content from the flows in and out of it."""
    lines = [fragment('q_up = m_out_d * {inv_rho0}', inv_rho0=1.0 / d.rho0)]
    for j in range(d.segment_first[3]):
        a, length = float(d.lump_area[j]), float(d.lump_length[j])
        lines.append(fragment('D{j} += {gain} * ({q_up} - Q{j})', j=j, gain=h / (a * length),
                              q_up='q_up' if j == d.segment_first[0] else f'Q{j - 1}'))
    return _lines(lines)


def _accumulator(d, h):
    """MODEL.md §3.9: the gas-sprung accumulator, dP_acc/dt = K_acc/A_acc^2 (inflow)."""
    return fragment(
        '''
        P_acc += {acc_gain} * ({inflow} - m_in_d * {inv_rho0})
        ''', acc_gain=h * d.K_acc / (d.A_acc * d.A_acc), inv_rho0=1.0 / d.rho0,
        inflow='Q_T' if d.layout.has_directional_valve else 'Q_l + Q_rv')


# --- recording, and the whole kernel -----------------------------------------------------

def _trace_values(d, h):
    """Return the kernel expressions of :data:`TRACE_SIGNALS` (acting pressures), joined."""
    def acting(name):
        return f'({_floored(name, d.P_floor)})'

    lumps = list(range(d.segment_first[3], len(d.lump_area)))
    P_l = f'({" + ".join(acting(f"P{j}") for j in lumps)}) * {_lit(1.0 / len(lumps))}'
    special = {'t': f'(k0 + k) * {_lit(h)}', 'P_l': P_l,
               **{name: acting(name) for name in ('P_ch', 'P_h', 'P_acc')}}
    return Code(', '.join(special.get(name, name) for name in TRACE_SIGNALS))


def _record(d, h, state):
    """
    Every ``record_every``-th step: the full state, or just the trace signals.

    A trace row forms only the pressures it carries (of the 10 or so contents, the chamber's,
    the driving side's and the return lumps'): the others wait for the end of the call,
    where every pressure is formed from its content anyway.
    """
    values = _trace_values(d, h)
    traced = [n for n in _oil_volumes(d) if re.search(rf'\b{n}\b', values)]
    return fragment(
        '''
        if k == k_record:
            k_record += record_every
            if trace is None:
                {from_content}
                ts.append((k0 + k) * {h})
                ys.append([V, x_p, v_p, x_L, v_L, P_acc, P_ch, P_h, m_out, m_in,
                           r_out, rdot_out, r_in, rdot_in, {state}])
            else:  # only the TRACE_SIGNALS, flat: what the node publishes every tick
                {traced_from_content}
                trace.extend(({trace_values}))
        ''', from_content=_from_content(_oil_volumes(d), d), h=h, state=state,
        traced_from_content=_from_content(traced, d), trace_values=values)


def generate_kernel(d, h, reed_transition, faults=Faults()):
    """
    Return ``(source, namespace)`` of the hot loop for derived quantities ``d``, step h.

    ``reed_transition`` is the 2x2 transition (R00, R01, R10, R11) of the reed oscillator;
    ``faults`` (§7.4) are compiled in where active: with none, the loop has no trace of them.
    """
    n = len(d.lump_area)
    state = Code(', '.join([f'P{j}' for j in range(n)] + [f'Q{j}' for j in range(n)]
                           + (['P_vp', 'P_vb'] if d.layout.has_directional_valve else [])))
    sections = [
        _contents_to_pressures(d, h, faults), _held_commands(d, faults), _input_lag(d, h),
        _reeds(reed_transition, faults),
        _pump_piston(d, h), _discharge_port(d, h), _intake_path(d, h),
        _fixed_lump_flows(d, h), _leaks(d, h, faults), _shaft(d, h), _driven_side(d, h, faults),
        _piston_and_chamber(d, h), _driving_side(d, h), _piston_leak_drift(d, h, faults),
        _valve_motion(d, h), _fixed_lump_contents(d, h), _accumulator(d, h),
        _record(d, h, state)]
    step = _lines([section for section in sections if section])
    source = fragment(
        '''
        def kernel(s, n_steps, record_every, k0, phase, u_dc, u_ac, dphase, F_ext, inv_mass, c_v,
                   c_cmd, spool, spool_cmd, trace=None):
            sqrt = _sqrt
            cos = _cos
            (V, x_p, v_p, x_L, v_L, P_acc, P_ch, P_h, m_out, m_in,
             r_out, rdot_out, r_in, rdot_in, {state}) = s
            ts = []
            ys = []
            k = 0
            k_record = record_every or -1  # the next step to record (none: -1)
            overflow = False
            try:
                # Each volume's oil as its density ratio D = rho/rho0 (model/conservation.py).
                {to_content}
                {carried}
                for k in range(1, n_steps + 1):
                    {step}
            except (OverflowError, ZeroDivisionError) as exc:
                overflow = str(exc) or 'a value beyond float range'  # the caller reports it
            else:
                try:
                    {from_content}
                except ZeroDivisionError:
                    overflow = 'a pressure beyond float range'
            return ([V, x_p, v_p, x_L, v_L, P_acc, P_ch, P_h, m_out, m_in,
                     r_out, rdot_out, r_in, rdot_in, {state}], phase, c_v, spool, k, ts, ys,
                    overflow)
        ''', state=state, to_content=_to_content(_oil_volumes(d), d), step=step,
        carried=_acting_from_content(_leak_carried(d, faults), d),
        from_content=_from_content(_oil_volumes(d), d)) + '\n'
    namespace = {'_sqrt': math.sqrt, '_cos': math.cos, '_ran_dry': _ran_dry}
    return source, namespace
