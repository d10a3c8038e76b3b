"""
A study file: which parameters spread how, where to run, what to measure (YAML, SI units).

.. code-block:: yaml

    preset: pmn_pt
    samples: 200                # Monte Carlo samples
    seed: 1
    frequencies_hz: [600]
    loads_kg: [0, 2]            # two or more loads give the blocked force (load line)
    metrics: [mean_velocity, blocked_force]
    parameters:                 # any numeric physical parameter, or the drive amplitude
      bulk_modulus: {distribution: normal, mean: 3.45e8, stddev: 3.0e7}
      dynamic_friction: {distribution: uniform, low: 3.0, high: 6.0}
      reed_thickness: {distribution: lognormal, median: 1.27e-4, sigma: 0.05, low: 1e-4}

Optional: ``set`` (overrides of the preset before sampling), ``method`` (default
``staggered``), ``step_s`` (default: the method's own, per sample), ``lumps``, ``cycles``
(default 30) and ``amplitude`` (default 1). ``lumps: realtime`` (the default) runs the
staggered method as the node runs each unit, with the line lumps its step affords; these
follow the wave speed, so a spread of ``bulk_modulus`` also steps the lump count.
``lumps: preset`` holds the set's own (give them in ``set``); a sample they are unstable
for is recorded as invalid. A draw outside ``low``/``high`` or outside the parameter's
allowed range is drawn again (a truncated distribution).

Sample i is drawn from its own generator, seeded with (seed, i): a sample's values do not
depend on how many samples there are or in which order they run, so a study can be resumed
or extended. Every error names the file, the line and the allowed values.
"""

from dataclasses import dataclass
import hashlib
import json
import math

import numpy as np

from .. import __version__
from ..integrators import METHODS
from ..model.commands import input_range_reason
from ..model.derived import derive
from ..model.parameters import load_preset, parameter_info

__all__ = ['AMPLITUDE', 'METRICS', 'Distribution', 'Study', 'load_study']

#: The command that can spread like a parameter: the drive amplitude (supply voltage).
AMPLITUDE = 'amplitude'

#: Metric name -> (table column, unit, scale to the printed unit, printed unit).
METRICS = {
    'mean_velocity': ('mean_velocity_m_s', 'm/s', 1e3, 'mm/s'),
    'steady_velocity': ('steady_velocity_m_s', 'm/s', 1e3, 'mm/s'),
    'peak_chamber_pressure': ('peak_chamber_pressure_pa', 'Pa', 1e-6, 'MPa'),
    'steady_peak_chamber_pressure': ('steady_peak_chamber_pressure_pa', 'Pa', 1e-6, 'MPa'),
    'peak_manifold_pressure': ('peak_manifold_pressure_pa', 'Pa', 1e-6, 'MPa'),
    'blocked_force': ('blocked_force_n', 'N', 1.0, 'N'),
}

_FIELDS = {  # distribution -> (required, optional) fields besides 'distribution'
    'normal': (('mean', 'stddev'), ('low', 'high')),
    'uniform': (('low', 'high'), ()),
    'lognormal': (('median', 'sigma'), ('low', 'high')),
}
_TOP = {'preset', 'set', 'samples', 'seed', 'method', 'step_s', 'lumps', 'cycles', 'amplitude',
        'frequencies_hz', 'loads_kg', 'metrics', 'parameters'}
_MIN_ACCEPTANCE = 1e-3  # truncation bounds must keep at least this share of the draws


@dataclass(frozen=True)
class Distribution:
    """
    A truncated distribution of one parameter.

    ``kind`` 'normal' (``loc`` mean, ``scale`` standard deviation), 'lognormal' (``loc``
    median, ``scale`` standard deviation of its logarithm) or 'uniform' (on [low, high]).
    Draws outside [low, high] are drawn again; ``low_open`` excludes ``low`` itself.
    """

    kind: str
    loc: float
    scale: float
    low: float
    high: float
    low_open: bool = False

    def _raw(self, rng):
        if self.kind == 'uniform':
            return float(rng.uniform(self.low, self.high))
        z = float(rng.standard_normal())
        if self.kind == 'normal':
            return self.loc + self.scale * z
        return self.loc * math.exp(self.scale * z)

    def _inside(self, x):
        return (x > self.low if self.low_open else x >= self.low) and x <= self.high

    def draw(self, rng):
        """Return one draw from ``rng`` inside the bounds."""
        while True:  # acceptance >= _MIN_ACCEPTANCE, checked when the study was read
            x = self._raw(rng)
            if self._inside(x):
                return x

    def acceptance(self):
        """Return the probability that a raw draw lies inside the bounds."""
        if self.kind == 'uniform':
            return 1.0
        from scipy.stats import norm

        if self.kind == 'normal':
            if self.scale == 0:
                return float(self._inside(self.loc))
            lo, hi = ((b - self.loc) / self.scale for b in (self.low, self.high))
        else:
            if self.scale == 0:
                return float(self._inside(self.loc))
            lo = -math.inf if self.low <= 0 else math.log(self.low / self.loc) / self.scale
            hi = math.inf if math.isinf(self.high) else \
                math.log(self.high / self.loc) / self.scale
        return float(norm.cdf(hi) - norm.cdf(lo))


@dataclass(frozen=True)
class Study:
    """A validated study (see the module docstring); ``parameters`` keep the file's order."""

    path: str
    preset: str
    overrides: dict
    samples: int
    seed: int
    method: str
    step_s: object  # float [s] or None: the method's default per sample
    lumps: str  # 'realtime' or 'preset'
    cycles: float
    amplitude: float
    frequencies_hz: tuple
    loads_kg: tuple
    metrics: tuple
    parameters: dict  # name -> Distribution

    def base_params(self):
        """Return the preset with the study's overrides."""
        return load_preset(self.preset, **self.overrides)

    def draw(self, index):
        """Return sample ``index`` as {parameter: value}, from its own seeded generator."""
        rng = np.random.default_rng([self.seed, index])
        return {name: dist.draw(rng) for name, dist in self.parameters.items()}

    def fingerprint(self):
        """Return a hash of everything that sets a sample's results (not the sample count)."""
        doc = {'version': __version__, 'preset': self.preset, 'set': self.overrides,
               'seed': self.seed, 'method': self.method, 'step_s': self.step_s,
               'lumps': self.lumps,
               'cycles': self.cycles, 'amplitude': self.amplitude,
               'frequencies_hz': self.frequencies_hz, 'loads_kg': self.loads_kg,
               'parameters': {k: vars(v) for k, v in self.parameters.items()},
               'params': self.base_params().as_dict()}
        text = json.dumps(doc, sort_keys=True, default=repr)
        return hashlib.sha256(text.encode()).hexdigest()[:16]


class _Lines:
    """Line numbers (1-based) of the values in a YAML document, by key path."""

    def __init__(self, text):
        import yaml

        self.lines = {}
        root = yaml.compose(text, Loader=yaml.SafeLoader)
        if root is not None:
            self._walk(root, ())

    def _walk(self, node, path):
        self.lines[path] = node.start_mark.line + 1
        if hasattr(node, 'value') and isinstance(node.value, list):
            for i, item in enumerate(node.value):
                if isinstance(item, tuple):
                    key, value = item
                    self.lines[path + (key.value, 'key')] = key.start_mark.line + 1
                    self._walk(value, path + (key.value,))
                else:
                    self._walk(item, path + (i,))

    def at(self, *path):
        """Return the line of ``path``, or of its nearest parent that has one."""
        while path not in self.lines and path:
            path = path[:-1]
        return self.lines.get(path, 1)


class _Reader:
    """Checks values of a study file; every error names the file, line and key."""

    def __init__(self, path, lines):
        self.path = path
        self.lines = lines

    def error(self, path, message, key_line=False):
        line = self.lines.at(*(path + ('key',) if key_line else path))
        name = '.'.join(str(p) for p in path)
        return ValueError(f'{self.path} line {line}: {name}{": " if name else ""}{message}')

    def number(self, value, path, low=-math.inf, high=math.inf, low_open=False,
               integer=False, why=''):
        kind = 'an integer' if integer else 'a number'
        if isinstance(value, bool) or not isinstance(value, (int, float)) or \
                (integer and not float(value).is_integer()):
            raise self.error(path, f'{value!r} is not {kind}')
        value = int(value) if integer else float(value)
        ok = math.isfinite(value) and value <= high and (value > low if low_open
                                                         else value >= low)
        if not ok:
            lo = '(' if low_open else '['
            raise self.error(path, f'{value!r}: allowed range {lo}{low:g}, {high:g}]{why}')
        return value

    def numbers(self, value, path, **limits):
        if not isinstance(value, list) or not value:
            raise self.error(path, f'{value!r}: expected a non-empty list of numbers')
        return tuple(self.number(v, path + (i,), **limits) for i, v in enumerate(value))


def _input_range(params):
    """Return the frequency bound of the set's input model, as ``number``'s limits."""
    top = derive(params).f_input_max
    return {'high': top, 'why': f' ({input_range_reason(top)}; past it the fit runs away)'} \
        if math.isfinite(top) else {}


def _distribution(reader, name, spec, meta):
    """Return the Distribution of parameter ``name`` from its mapping ``spec``."""
    path = ('parameters', name)
    if not isinstance(spec, dict) or 'distribution' not in spec:
        raise reader.error(path, 'expected a mapping with distribution: '
                                 f'{" | ".join(_FIELDS)} and its fields')
    kind = spec['distribution']
    if kind not in _FIELDS:
        raise reader.error(path + ('distribution',),
                           f'{kind!r}: allowed {", ".join(_FIELDS)}')
    required, optional = _FIELDS[kind]
    for key in spec:
        if key != 'distribution' and key not in required + optional:
            raise reader.error(path + (key,), f'unknown field for a {kind} distribution; '
                               f'allowed: {", ".join(required + optional)}', key_line=True)
    for key in required:
        if key not in spec:
            raise reader.error(path, f'a {kind} distribution needs {" and ".join(required)}')
    v = {k: reader.number(spec[k], path + (k,)) for k in required + optional if k in spec}
    low, high = v.get('low', meta['low']), v.get('high', meta['high'])
    for key in ('stddev', 'sigma'):
        if key in v and v[key] < 0:
            raise reader.error(path + (key,), f'{v[key]:g}: must be >= 0')
    if 'median' in v and not v['median'] > 0:
        raise reader.error(path + ('median',), f'{v["median"]:g}: must be > 0')
    if not low < high:
        raise reader.error(path + ('high' if 'high' in v else 'low',),
                           f'bounds reversed or empty: low {low:g} >= high {high:g}')
    for key, bound in (('low', low), ('high', high)):
        if key in v and not meta['low'] <= bound <= meta['high']:
            lo = '(' if meta['low_open'] else '['
            raise reader.error(path + (key,), f'{bound:g} leaves the allowed range of {name}, '
                               f"{lo}{meta['low']:g}, {meta['high']:g}] {meta['unit']}")
    low_open = meta['low_open'] and low == meta['low']
    if kind == 'uniform':
        dist = Distribution(kind, low, high - low, low, high, low_open)
    else:
        loc, scale = (v['mean'], v['stddev']) if kind == 'normal' else (v['median'], v['sigma'])
        dist = Distribution(kind, loc, scale, low, high, low_open)
    if dist.acceptance() < _MIN_ACCEPTANCE:
        raise reader.error(path, f'the bounds [{low:g}, {high:g}] keep fewer than '
                           f'{_MIN_ACCEPTANCE:g} of the draws of this {kind} distribution')
    return dist


def load_study(path, samples=None):
    """
    Read and validate a study file; return a :class:`Study`.

    ``samples`` overrides the file's sample count. Raises ``ValueError`` naming the file,
    the line and the allowed values, or ``OSError`` if the file cannot be read.
    """
    import yaml

    with open(path, encoding='utf-8') as fh:
        text = fh.read()
    try:
        doc = yaml.safe_load(text)
        lines = _Lines(text)
    except yaml.YAMLError as exc:
        raise ValueError(f'{path}: not valid YAML ({exc})') from None
    r = _Reader(path, lines)
    if not isinstance(doc, dict):
        raise r.error((), 'expected a mapping of study settings')
    for key in doc:
        if key not in _TOP:
            raise r.error((key,), f'unknown setting; allowed: {", ".join(sorted(_TOP))}',
                          key_line=True)
    for key in ('preset', 'samples', 'frequencies_hz', 'parameters'):
        if key not in doc:
            raise r.error((), f'missing setting {key!r}')
    overrides = doc.get('set') or {}
    if not isinstance(overrides, dict):
        raise r.error(('set',), 'expected a mapping of parameter: value')
    try:
        base = load_preset(doc['preset'], **overrides)
    except (ValueError, FileNotFoundError) as exc:
        raise r.error(('set',) if overrides else ('preset',), str(exc)) from None
    method = doc.get('method', 'staggered')
    if method not in METHODS:
        raise r.error(('method',), f'{method!r}: allowed {", ".join(sorted(METHODS))}')
    step_s = doc.get('step_s')
    if step_s is not None:
        step_s = r.number(step_s, ('step_s',), low=0.0, low_open=True)
    lumps = doc.get('lumps', 'realtime')
    if lumps not in ('realtime', 'preset'):
        raise r.error(('lumps',), f"{lumps!r}: allowed 'realtime' or 'preset'")
    loads = r.numbers(doc.get('loads_kg', [0.0]), ('loads_kg',), low=0.0)
    metrics = doc.get('metrics', ['mean_velocity'])
    if not isinstance(metrics, list) or not metrics:
        raise r.error(('metrics',), f'expected a list of {", ".join(METRICS)}')
    for i, m in enumerate(metrics):
        if m not in METRICS:
            raise r.error(('metrics', i), f'{m!r}: allowed {", ".join(METRICS)}')
    if 'blocked_force' in metrics and len(set(loads)) < 2:
        raise r.error(('metrics', metrics.index('blocked_force')),
                      'blocked_force needs two or more distinct loads_kg (a load line)')
    params = doc['parameters']
    if not isinstance(params, dict) or not params:
        raise r.error(('parameters',), 'expected a mapping of parameter: distribution')
    info = parameter_info()
    allowed = {n: m for n, m in info.items() if m['kind'] is float}
    allowed[AMPLITUDE] = dict(low=0.0, high=1.0, low_open=False, unit='1')
    dists = {}
    for name, spec in params.items():
        if name not in allowed:
            raise r.error(('parameters', name), 'unknown parameter; allowed: the numeric '
                          f'physical parameters and amplitude ({", ".join(sorted(allowed))})',
                          key_line=True)
        dists[name] = _distribution(r, name, spec, allowed[name])
    return Study(
        path=path, preset=doc['preset'],
        overrides={k: base.as_dict()[k] for k in overrides},
        samples=samples if samples is not None else r.number(
            doc['samples'], ('samples',), low=1, integer=True),
        seed=r.number(doc.get('seed', 0), ('seed',), low=0, integer=True),
        method=method, step_s=step_s, lumps=lumps,
        cycles=r.number(doc.get('cycles', 30.0), ('cycles',), low=0.0, low_open=True),
        amplitude=r.number(doc.get('amplitude', 1.0), ('amplitude',), low=0.0, high=1.0),
        frequencies_hz=r.numbers(doc['frequencies_hz'], ('frequencies_hz',), low=0.0,
                                 low_open=True, **_input_range(base)),
        loads_kg=loads, metrics=tuple(metrics), parameters=dists)
