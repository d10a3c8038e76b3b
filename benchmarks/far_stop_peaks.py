"""
Where a fast-reed fit's far-stop peak comes from: the landing, or the held state.

For every preset given (default: the two fits whose far-stop peak passes their
sealed-chamber bound in ``benchmarks/soak_results.txt``), two runs of the real-time method
(the preset's real-time step and lumps, every step recorded), full drive:

- **Landing**: from rest at 600 Hz until the shaft has been on the far stop for 25 ms. For
  the landing before the highest driving-side pressure after the first landing (the
  start-up spike may be higher) it prints the shaft's speed, P_h then, the peak and how
  long after the landing it came, and ``analysis.soak.landing_peak``, the lossless
  estimate of the discharge line's oil running on into the trapped driving side while the
  pump delivers at its sealed-chamber pressure: from the line's lump flows then, and from
  the displacement flow A_o v_L alone, as the soak takes it (its trace has no lump flows).
- **Held**: started on the far stop (no landing) at each frequency given, 0.6 s; over the
  last half, the highest chamber pressure and the mean and highest P_h, against
  ``sealed_chamber_pressure``. With the pump's own mode (MODEL.md §3.2:
  sqrt((K_a + K_s + K_ch)/m_eff), K_ch the chamber oil's stiffness at the rest pressure)
  and its quasi-static magnification at the drive.

Usage::

    python benchmarks/far_stop_peaks.py [PRESET ...] [--held-hz 300,600,1000]
"""

import argparse
import math

import numpy as np

from hybrid_actuator_sim.analysis.soak import landing_peak, sealed_chamber_pressure
from hybrid_actuator_sim.integrators import RunSpec
from hybrid_actuator_sim.model import load_preset
from hybrid_actuator_sim.model.commands import Commands
from hybrid_actuator_sim.model.state import initial_state

#: The fits whose far-stop peak passes their sealed-chamber bound (the soak's far_stop).
FAST_REED_FITS = ('pmn_pt_calibrated', 'pmn_pt_300v_calibrated')
LANDING_HZ = 600.0
ON_STOP_S = 0.025  # how long the landing run goes on after the first landing [s]


def _run(run, frequency_hz, duration_s, on_stop):
    d = run.derived
    y0 = initial_state(d)
    if on_stop:
        y0[d.layout.x_L] = d.x_L0 + d.stroke
    integ = run.integrator(Commands.make(frequency_hz, 1.0), y0=y0[None, :])
    t, y = integ.advance(duration_s, record_every=1)
    return t, y[:, 0, :]


def landing(name, run):
    """Print the landing before the run's highest P_h (see the module text)."""
    d, lay = run.derived, run.derived.layout
    x_far = d.x_L0 + d.stroke
    t, y = _run(run, LANDING_HZ, 2.0, on_stop=False)  # 2 s: long enough to land
    on = y[:, lay.x_L] >= x_far - 1e-12
    lands = np.nonzero(on[1:] & ~on[:-1])[0] + 1
    if not len(lands):
        print(f'{name}: no landing within 2 s')
        return
    end = min(len(t), lands[0] + int(round(ON_STOP_S / run.step_s)))
    # After the first landing: before it the start-up spike may be higher.
    peak = lands[0] + int(np.argmax(y[lands[0]:end, lay.P_h]))
    i = lands[lands <= peak][-1]
    before = y[i - 1]
    sealed = sealed_chamber_pressure(d, LANDING_HZ, 1.0, d.P_b)
    lumps = before[lay.Q_lines][:d.segment_first[3]]  # the line: port, tube and exit lumps
    from_lumps = landing_peak(d, before[lay.P_h], lumps, sealed)
    from_shaft = landing_peak(d, before[lay.P_h], d.A_o * before[lay.v_L], sealed)
    print(f'{name}: landing at {t[i] * 1e3:.3f} ms at {before[lay.v_L]:.3f} m/s, '
          f'P_h {before[lay.P_h] / 1e6:.3f} MPa; peak {y[peak, lay.P_h] / 1e6:.3f} MPa '
          f'{(t[peak] - t[i]) * 1e3:.2f} ms after it (sealed bound {sealed / 1e6:.3f}); '
          f'landing_peak {from_lumps / 1e6:.3f} MPa from the lump flows, '
          f'{from_shaft / 1e6:.3f} from A_o v_L')


def held(name, run, frequencies):
    """Print the held far-stop state at each frequency (see the module text)."""
    d, lay = run.derived, run.derived.layout
    f_pump = math.sqrt((d.K_a + d.K_s + d.K_ch) / d.m_eff) / (2.0 * math.pi)
    print(f'{name}: held on the far stop; pump mode {f_pump:.0f} Hz')
    for f in frequencies:
        t, y = _run(run, f, 0.6, on_stop=True)
        last = y[len(t) // 2:]
        sealed = sealed_chamber_pressure(d, f, 1.0, d.P_b)
        P_h = last[:, lay.P_h]
        print(f'  {f:6.0f} Hz: sealed {sealed / 1e6:.3f} MPa, P_ch max '
              f'{last[:, lay.P_ch].max() / 1e6:.3f}, P_h mean {P_h.mean() / 1e6:.3f} max '
              f'{P_h.max() / 1e6:.3f} ({P_h.max() / sealed:.2f} of sealed); magnification '
              f'{1.0 / abs(1.0 - (f / f_pump) ** 2):.3f}')


def main(argv=None):
    """Run the presets (module text)."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('presets', nargs='*', default=list(FAST_REED_FITS))
    parser.add_argument('--held-hz', default='300,600,1000',
                        help='comma-separated drive frequencies of the held runs [Hz]')
    args = parser.parse_args(argv)
    frequencies = [float(v) for v in args.held_hz.split(',')]
    for name in args.presets:
        run = RunSpec.of(load_preset(name), 'staggered')
        landing(name, run)
        held(name, run, frequencies)


if __name__ == '__main__':
    main()
