"""
Physical parameters of the actuator (MODEL.md §4), validated on construction.

One frozen dataclass holds every physical constant of a parameter set, in SI units. Each
field carries its MODEL.md symbol, unit, description and allowed range as metadata, so the
validation, the YAML loader, the CLI's ``--set key=value`` and the node's parameter
descriptors all read the same table. Presets live as YAML under ``config/presets/``.
"""

from dataclasses import dataclass, field, fields, replace
import functools
import math
import os

__all__ = [
    'ActuatorParameters',
    'INCH',
    'INPUT_FIELDS',
    'PSI',
    'LBF',
    'parameter_info',
    'preset_names',
    'preset_path',
    'load_preset',
    'read_preset',
    'preset_text',
    'parse_override',
    'amplifier_overrides',
]

INCH = 0.0254  # m, as in the original code
PSI = 6895.0  # Pa, as in the original code
LBF = 0.454 * 9.81  # N, as in the original code

_INF = math.inf


def _p(default, unit, symbol, description, low=0.0, high=_INF, low_open=True, kind=float,
       choices=()):
    """
    Declare a parameter field with its unit, symbol and allowed range [low, high].

    A string field lists its allowed values in ``choices`` (empty: any string).
    """
    return field(default=default, metadata={
        'unit': unit, 'symbol': symbol, 'description': description,
        'low': low, 'high': high, 'low_open': low_open, 'kind': kind, 'choices': choices})


@dataclass(frozen=True)
class ActuatorParameters:
    """
    All physical constants of one actuator, SI units (MODEL.md §4).

    Defaults are the validated PMN-32%PT reference set (``pmn_pt``, 400 V input). Every
    field is checked on construction; a value outside its range raises ``ValueError``
    naming the parameter, the value and the allowed range.
    """

    # §3.1 drive and input circuit
    rated_voltage: float = _p(400.0, 'V', 'V_rated', 'rated peak drive voltage')
    free_strain: float = _p(1200e-6, '1', 'eps_free', 'free strain at the rated drive')
    input_lag: float = _p(10e-6, 's', 'tau', 'time constant of the input first-order lag')
    input_model: str = _p('polynomial', '', 'G', "input response: 'polynomial' or "
                          "'second_order'", kind=str,
                          choices=('polynomial', 'second_order'))
    input_polynomial: tuple = _p(
        (7.831e-13, -1.179e-9, 4.972e-7, 4.297e-5, 0.9877), '1', 'G(f)',
        'input gain polynomial in f [Hz], highest power first (G_ac = G_dc)', kind=tuple)
    input_polynomial_max_frequency: float = _p(
        1000.0, 'Hz', 'f_G', 'polynomial input: the highest frequency G(f) was measured at '
        '(the PMN tests ran 100 Hz - 1 kHz); past it the fit runs away (G 37 at 3 kHz), so '
        'a device refuses a drive above it')
    input_gain: float = _p(1.0, '1', 'K', 'second-order input: static gain of G_ac')
    input_gain_dc: float = _p(1.0, '1', 'G_dc', 'second-order input: constant dc gain')
    input_c2: float = _p(0.0, 's^2', 'c2', 'second-order input: c2 = 1/omega_n^2',
                         low_open=False)
    input_c1: float = _p(0.0, 's', 'c1', 'second-order input: c1 = 2 zeta/omega_n',
                         low_open=False)
    # §3.2 active material and pumping piston
    active_length: float = _p(0.060, 'm', 'L_a', 'length of the active rod or stack')
    active_diameter: float = _p(0.012, 'm', 'D_a', 'diameter of the active rod or stack')
    active_modulus: float = _p(15e9, 'Pa', 'E_a', "Young's modulus of the active material")
    active_density: float = _p(7900.0, 'kg/m^3', 'rho_a', 'density of the active material')
    piston_mass: float = _p(0.1044, 'kg', 'm_p', 'pumping piston mass')
    preload_stiffness: float = _p(1.6e6, 'N/m', 'K_s', 'preload disc-spring stiffness',
                                  low_open=False)
    pump_damping_ratio: float = _p(0.01, '1', 'zeta_p', 'damping ratio of the pump mode',
                                   low_open=False)
    diaphragm_modulus: float = _p(180e9, 'Pa', 'E', "diaphragm Young's modulus")
    diaphragm_thickness: float = _p(2e-3 * INCH, 'm', 't', 'diaphragm plate thickness')
    diaphragm_outer_radius: float = _p(0.65 * INCH, 'm', 'r_o', 'diaphragm outer radius')
    diaphragm_poisson: float = _p(0.3, '1', 'nu_d', "diaphragm Poisson's ratio", high=0.5)
    # §3.3 pumping chamber
    chamber_diameter: float = _p(1.25 * INCH, 'm', 'D_ch', 'pumping chamber diameter')
    chamber_length: float = _p(0.100 * INCH, 'm', 'L_ch', 'pumping chamber height')
    # §3.4-3.5 output cylinder and shaft
    cylinder_bore: float = _p(9 / 16 * INCH, 'm', 'D_o', 'output cylinder bore')
    rod_diameter: float = _p(0.25 * INCH, 'm', 'D_i', 'output rod diameter', low_open=False)
    cylinder_length: float = _p(2.8 * INCH, 'm', 'L_o', 'output cylinder stroke length')
    dead_length: float = _p(5e-3, 'm', 'x_L0', 'dead-volume length at each end stop')
    shaft_mass: float = _p(0.07, 'kg', 'm_L0', 'output piston and rod mass')
    static_friction: float = _p(3 * LBF, 'N', 'F_s', 'static (stiction) friction force',
                                low_open=False)
    dynamic_friction: float = _p(1 * LBF, 'N', 'F_d', 'dynamic (Coulomb) friction force',
                                 low_open=False)
    stiction_velocity: float = _p(1e-3, 'm/s', 'v_min', 'Karnopp stick velocity band')
    viscous_friction: float = _p(0.0, 'N s/m', 'c_L', 'viscous friction coefficient',
                                 low_open=False)
    stick_model: str = _p('original', '', 'stick', "the Karnopp band (MODEL.md §3.5): "
                          "'original' keeps a stuck shaft's velocity, as the original code "
                          "(below v_min it creeps on with no friction); 'hold' holds a stuck "
                          'shaft at rest, v_L = 0', kind=str, choices=('original', 'hold'))
    seal_friction_coefficient: float = _p(
        0.0, '1', 'mu_seal', 'share of the hydraulic force across the piston seal that it '
        'adds to F_s and F_d (MODEL.md §7.3 candidate; 0: none)', high=0.9, low_open=False)
    piston_bypass_diameter: float = _p(
        0.0, 'm', 'D_bp', 'orifice-equivalent diameter of the leakage past the output '
        'piston, driving side to driven side (MODEL.md §7.3 candidate: seat leakage, at the '
        'piston; docs/HARDWARE.md, "The Terfenol-D stall"; 0: none)', high=2e-3,
        low_open=False)
    # §3.7-3.9 lines, ports, accumulator
    port_diameter: float = _p(0.15 * INCH, 'm', 'D_port', 'reed port diameter')
    port_length: float = _p(0.5 * INCH, 'm', 'L_port', 'reed port length')
    discharge_inertance_length: float = _p(0.1 * INCH, 'm', 'L_port,out',
                                           'discharge port inertance length')
    tube_diameter: float = _p(0.2 * INCH, 'm', 'D_t', 'manifold tube diameter')
    tube_length: float = _p(1.4 * INCH, 'm', 'L_t', 'manifold tube length')
    exit_diameter: float = _p(0.2 * INCH, 'm', 'D_te', 'tube exit diameter')
    exit_length: float = _p(0.5 * INCH, 'm', 'L_te', 'tube exit length')
    accumulator_diameter: float = _p(0.5 * INCH, 'm', 'D_acc', 'accumulator diameter')
    accumulator_length: float = _p(0.5 * INCH, 'm', 'L_acc', 'accumulator length')
    # oil
    oil_density: float = _p(871.0, 'kg/m^3', 'rho0', 'oil density at the bias pressure')
    viscosity: float = _p(31.5e-6, 'm^2/s', 'nu', 'oil kinematic viscosity')
    bulk_modulus: float = _p(50e3 * PSI, 'Pa', 'beta', 'oil bulk modulus: the effective '
                             'one, constant, with air_fraction 0 (MODEL.md §3); the '
                             "liquid's beta_l with entrained air (§7.3, model/oil.py)")
    air_fraction: float = _p(0.0, '1', 'alpha', 'entrained air volume fraction at the '
                             'atmosphere (MODEL.md §7.3): 0 is the reference model, constant '
                             'beta; above 0, beta_eff follows the local pressure and P_b is '
                             'the real gauge bias', low_open=False, high=0.5)
    wall_compliance: float = _p(
        0.0, '1/Pa', 'c_w', "volume compliance of the oil's walls, per unit volume: the pump "
        "body's internal parts, O-rings and lines (beyond MODEL.md §7.3's list; docs/HARDWARE.md, "
        '"The walls\' compliance"). It acts in series with the oil, 1/beta = 1/beta_oil + c_w '
        "(Merritt's effective bulk modulus), pressure-independent where the air is not; "
        '0: rigid walls', low_open=False, high=1e-8)
    bias_pressure: float = _p(0.0, 'Pa', 'P_b', 'bias (pre-charge) pressure, gauge: the rest '
                              'pressure of every volume and the accumulator',
                              low_open=False, high=20e6)
    cavitation_pressure: float = _p(
        3e3 - 101325.0 - 300 * PSI, 'Pa', 'P_cav', 'lowest pressure the oil sustains, in the '
        "model's pressure datum: vapour pressure (3 kPa absolute) less the atmosphere and the "
        'bias the set stands for (300 psi for the PMN sets, 50 psi for the Terfenol-D sets, '
        'whose bias is folded into beta); with air_fraction > 0 pressures are gauge against '
        'the atmosphere, so 3e3 - 101325', low=-_INF, high=0.0, low_open=False)
    pressure_rating: float = _p(1000 * PSI, 'Pa', 'P_rated', 'rated pressure of the '
                                'hydraulics (manifold, cylinder): a pressure above it is '
                                'reported (assumed 1000 psi)')
    gas_stiffness_ratio: float = _p(1e-3, '1', 'beta_gas/beta',
                                    'accumulator gas stiffness relative to the oil')
    # §3.6 reed valves
    reed_modulus: float = _p(200e9, 'Pa', 'E_r', "reed Young's modulus")
    reed_density: float = _p(7800.0, 'kg/m^3', 'rho_r', 'reed density')
    reed_length: float = _p(0.30 * INCH, 'm', 'L_r', 'reed free length')
    reed_width: float = _p(0.28 * INCH, 'm', 'b', 'reed width')
    reed_thickness: float = _p(5e-3 * INCH, 'm', 't_r', 'reed thickness')
    reed_damping: float = _p(4.0, '1', 'zeta_r', 'reed damping ratio', low_open=False)
    reed_min_opening: float = _p(1e-4, '1', 'r_min', 'opening at or below which a reed is '
                                 'shut', high=1.0)
    reed_open_pressure: float = _p(5 * PSI, 'Pa', 'P_open', 'pressure difference that '
                                   'opens a reed fully')
    # minor losses
    discharge_loss: float = _p(15.0, '1', 'K_v,out', 'discharge reed loss coefficient',
                               low_open=False)
    intake_loss: float = _p(10.0, '1', 'K_v,in', 'intake reed loss coefficient',
                            low_open=False)
    bend_loss: float = _p(0.75, '1', 'K_bend', 'bend loss coefficient', low_open=False)
    entry_loss: float = _p(0.75, '1', 'K_entry', 'cylinder entry loss coefficient',
                           low_open=False)
    # §7.1 return (bypass) valve, driving side -> accumulator; closed unless commanded
    return_valve_diameter: float = _p(1.0e-3, 'm', 'D_rv', 'return valve full-open orifice '
                                      'diameter (0: no valve)', low_open=False, high=0.05)
    return_valve_cd: float = _p(0.64, '1', 'C_d', 'return valve discharge coefficient',
                                high=1.0)
    return_valve_lag: float = _p(5e-3, 's', 'tau_v', 'return valve opening time constant')
    return_valve_transition_pressure: float = _p(5e3, 'Pa', 'p_cr', 'laminar-turbulent '
                                                 'transition pressure of the orifice law')
    # §7.2 directional (4/2) valve between manifold and cylinder; absent unless sized
    directional_valve_diameter: float = _p(0.0, 'm', 'D_dv', 'directional valve orifice '
                                           'diameter per path, fully open (0: no valve)',
                                           low_open=False, high=0.05)
    directional_valve_cd: float = _p(0.64, '1', 'C_d,dv', 'directional valve discharge '
                                     'coefficient', high=1.0)
    directional_valve_switch_time: float = _p(5e-3, 's', 'T_sw', 'directional valve '
                                              'switch-over (cross-fade) time', high=1.0)
    directional_valve_port_volume: float = _p(4e-6, 'm^3', 'V_port', 'oil volume of each '
                                              'directional valve port (P and B)')
    directional_valve_transition_pressure: float = _p(1e4, 'Pa', 'p_cr,dv', 'laminar-'
                                                      'turbulent transition pressure of the '
                                                      'directional valve orifices')
    # §3.8 lump counts
    lumps_port: int = _p(2, '1', 'N_port', 'lumps of the discharge port', low=1,
                         low_open=False, high=64, kind=int)
    lumps_tube: int = _p(8, '1', 'N_tube', 'lumps of the manifold tube', low=1,
                         low_open=False, high=64, kind=int)
    lumps_exit: int = _p(2, '1', 'N_exit', 'lumps of the tube exit', low=1,
                         low_open=False, high=64, kind=int)
    lumps_return: int = _p(2, '1', 'N_return', 'lumps of the cylinder driven side', low=1,
                           low_open=False, high=64, kind=int)
    # MODEL.md §5 numerics of the real-time method
    realtime_step: float = _p(0.0, 's', 'h_rt', 'largest step of the staggered method for '
                              'this set: validated against RK4 at 1 us (reference sets, '
                              'benchmarks/realtime.py) or the step a fit was made at '
                              '(calibrated sets); 0: the stability limit alone',
                              low_open=False, high=20e-6)

    def __post_init__(self):
        for f in fields(self):
            _validate(f, getattr(self, f.name))
        if self.rod_diameter >= self.cylinder_bore:
            raise ValueError(f'rod_diameter = {self.rod_diameter} m: must be below '
                             f'cylinder_bore = {self.cylinder_bore} m')
        if 2 * self.dead_length >= self.cylinder_length:
            raise ValueError(f'dead_length = {self.dead_length} m: must be below half of '
                             f'cylinder_length = {self.cylinder_length} m')
        if self.chamber_diameter / 2 >= self.diaphragm_outer_radius:
            raise ValueError(f'diaphragm_outer_radius = {self.diaphragm_outer_radius} m: '
                             f'must exceed chamber_diameter/2 = {self.chamber_diameter / 2} m')

    def with_overrides(self, **overrides):
        """Return a copy with the named fields replaced (validated like construction)."""
        names = {f.name for f in fields(self)}
        unknown = sorted(set(overrides) - names)
        if unknown:
            raise ValueError(f'unknown parameter(s) {", ".join(unknown)}; allowed: '
                             f'{", ".join(sorted(names))}')
        return replace(self, **{k: _coerce(k, v) for k, v in overrides.items()})

    def as_dict(self):
        """Return the parameters as a plain dict (tuples stay tuples)."""
        return {f.name: getattr(self, f.name) for f in fields(self)}


def parameter_info():
    """Return ``{name: metadata}`` for every parameter: unit, symbol, description, range."""
    return {f.name: dict(f.metadata, default=f.default)
            for f in fields(ActuatorParameters)}


def _range_text(meta):
    lo = '(' if meta['low_open'] else '['
    return f"{lo}{meta['low']:g}, {meta['high']:g}]"


def _validate(f, value):
    meta = f.metadata
    kind = meta['kind']
    if kind is str:
        if not isinstance(value, str):
            raise ValueError(f'{f.name} = {value!r}: must be a string')
        if meta['choices'] and value not in meta['choices']:
            raise ValueError(f'{f.name} = {value!r}: allowed '
                             f"{' or '.join(repr(c) for c in meta['choices'])}")
        return
    if kind is tuple:
        if (not isinstance(value, tuple) or not value
                or not all(isinstance(c, (int, float)) and math.isfinite(c) for c in value)):
            raise ValueError(f'{f.name} = {value!r}: must be a non-empty list of finite '
                             'numbers')
        return
    if kind is int and (isinstance(value, bool) or not isinstance(value, int)):
        raise ValueError(f'{f.name} = {value!r}: must be an integer in {_range_text(meta)}')
    if kind is float and (isinstance(value, bool) or not isinstance(value, (int, float))):
        raise ValueError(f'{f.name} = {value!r}: must be a number in {_range_text(meta)} '
                         f"{meta['unit']}")
    low, high = meta['low'], meta['high']
    ok = math.isfinite(value) and value <= high and (
        value > low if meta['low_open'] else value >= low)
    if not ok:
        raise ValueError(f"{f.name} = {value!r} {meta['unit']}: allowed range "
                         f"{_range_text(meta)} ({meta['description']})")


def _coerce(name, value):
    """Convert a YAML or command-line value to the field's type (no range check here)."""
    kind = parameter_info()[name]['kind']
    if kind is tuple and isinstance(value, (list, tuple)):
        return tuple(float(c) if not isinstance(c, bool) and isinstance(c, (int, float))
                     else c for c in value)
    if kind is float and isinstance(value, int) and not isinstance(value, bool):
        return float(value)
    if kind is int and isinstance(value, float) and value.is_integer():
        return int(value)
    return value


def parse_override(text):
    """
    Parse ``key=value`` into ``(key, value)``, with the value typed as the field is.

    Raises ``ValueError`` naming the key when it is unknown or the value does not parse.
    """
    key, sep, raw = text.partition('=')
    key = key.strip()
    info = parameter_info()
    if not sep or not key:
        raise ValueError(f'{text!r}: expected key=value')
    if key not in info:
        raise ValueError(f'unknown parameter {key!r}; allowed: {", ".join(sorted(info))}')
    kind = info[key]['kind']
    raw = raw.strip()
    try:
        if kind is str:
            value = raw
        elif kind is tuple:
            value = tuple(float(c) for c in raw.strip('[]()').split(','))
        elif kind is int:
            value = int(raw)
        else:
            value = float(raw)
    except ValueError:
        raise ValueError(f'{key} = {raw!r}: not a valid {kind.__name__}') from None
    return key, value


def _presets_dir():
    """
    Return the folder holding the preset YAML: the source tree or an installed share.

    Installed copies are looked up under the prefix this module lives in
    (``<prefix>/lib/pythonX.Y/site-packages/...``: pip and colcon alike), every
    ``AMENT_PREFIX_PATH`` entry and the interpreter's prefix.
    """
    import sys

    here = os.path.dirname(os.path.abspath(__file__))
    share = os.path.join('share', 'hybrid_actuator_sim', 'config', 'presets')
    prefixes = [os.path.join(here, *[os.pardir] * 5)]
    prefixes += [p for p in os.environ.get('AMENT_PREFIX_PATH', '').split(os.pathsep) if p]
    prefixes.append(sys.prefix)
    candidates = [os.path.join(here, os.pardir, os.pardir, 'config', 'presets')]
    candidates += [os.path.join(p, share) for p in prefixes]
    for c in candidates:
        if os.path.isdir(c):
            return os.path.normpath(c)
    raise FileNotFoundError('preset folder config/presets not found; looked in '
                            + ', '.join(os.path.normpath(c) for c in candidates))


def preset_names():
    """Return the names of the shipped presets, sorted."""
    return sorted(f[:-5] for f in os.listdir(_presets_dir()) if f.endswith('.yaml'))


def preset_path(name_or_path):
    """Return the YAML path of a preset given by name or by path."""
    if os.path.sep in name_or_path or name_or_path.endswith(('.yaml', '.yml')) or \
            os.path.isdir(name_or_path):
        if os.path.isdir(name_or_path):
            raise ValueError(f'preset {name_or_path!r} is a directory: give a preset name '
                             f'({", ".join(preset_names())}) or a YAML file')
        if not os.path.isfile(name_or_path):
            raise ValueError(f'preset file {name_or_path!r} does not exist')
        return name_or_path
    path = os.path.join(_presets_dir(), name_or_path + '.yaml')
    if not os.path.isfile(path):
        raise ValueError(f'unknown preset {name_or_path!r}; allowed: '
                         f'{", ".join(preset_names())} or a path to a YAML file')
    return path


_PRESET_KEYS = ('name', 'description', 'source', 'base', 'parameters', 'provenance')


def read_preset(name_or_path, _chain=()):
    """
    Return ``(document, values)`` of a preset: its YAML mapping, and its parameters resolved.

    A preset may name a ``base:`` (a preset name, or a YAML path relative to its own
    folder) and give only the ``parameters`` that differ; ``values`` are the base's with
    this file's on top, the base resolved the same way. A base chain that loops is an error.
    """
    import yaml

    path = preset_path(name_or_path)
    chain = _chain + (os.path.abspath(path),)
    if os.path.abspath(path) in _chain:
        raise ValueError('preset base chain loops: ' + ' -> '.join(chain))
    with open(path, encoding='utf-8') as fh:
        try:
            doc = yaml.safe_load(fh)
        except yaml.YAMLError as exc:
            raise ValueError(f'preset {path}: not valid YAML ({exc})') from None
    if not isinstance(doc, dict) or not isinstance(doc.get('parameters', {}), dict):
        raise ValueError(f'preset {path}: expected a mapping with a "parameters" mapping')
    extra = sorted(set(doc) - set(_PRESET_KEYS))
    if extra:
        raise ValueError(f'preset {path}: unknown top-level key(s) {", ".join(extra)}; '
                         f'allowed: {", ".join(_PRESET_KEYS)}')
    if 'parameters' not in doc and 'base' not in doc:
        raise ValueError(f'preset {path}: expected a mapping with a "parameters" mapping')
    values = {}
    if doc.get('base') is not None:
        base = str(doc['base'])
        if base.endswith(('.yaml', '.yml')) and not os.path.isabs(base):
            base = os.path.join(os.path.dirname(path), base)
        try:
            values = read_preset(base, chain)[1]
        except ValueError as exc:
            raise ValueError(f'preset {path}: base {doc["base"]!r}: {exc}') from None
    values.update(doc.get('parameters') or {})
    return doc, values


def load_preset(name_or_path, **overrides):
    """
    Load a preset YAML by name (``config/presets/NAME.yaml``) or path.

    The file holds ``parameters:`` (a mapping of field names to SI values), optionally a
    ``base:`` preset they override (:func:`read_preset`), and free-text ``description``
    and ``source``; an unknown key is an error. ``overrides`` replace individual fields
    after loading.

    Returns
    -------
    ActuatorParameters

    """
    doc, values = read_preset(name_or_path)
    values.update(overrides)
    try:
        return ActuatorParameters().with_overrides(**values)
    except ValueError as exc:
        raise ValueError(f'preset {preset_path(name_or_path)}: {exc}') from None


#: The input model's fields (amplifier and coil, MODEL.md §3.1): what swapping the
#: amplifier of a prototype changes, and nothing else.
INPUT_FIELDS = ('input_model', 'input_polynomial', 'input_polynomial_max_frequency',
                'input_gain', 'input_gain_dc', 'input_c2', 'input_c1')


def amplifier_overrides(name_or_path):
    """Return the input model of a preset (``INPUT_FIELDS``): its amplifier, to swap in."""
    return dict(_input_model(name_or_path))


@functools.lru_cache(maxsize=None)
def _input_model(name_or_path):
    # A fit runs every point with its amplifier: read each preset once, not once per run.
    p = load_preset(name_or_path)
    return tuple((k, getattr(p, k)) for k in INPUT_FIELDS)


def preset_text(name, parameters, description='', source='', provenance=None, writer='',
                base=None):
    """
    Return a preset file's YAML text, as :func:`load_preset` reads it back.

    ``parameters`` maps field names to SI values (tuples become lists): all of them, or
    with ``base`` (a preset name or path) only those that differ from it. ``provenance``
    is free-form data (a fit's record, say); ``writer`` names the tool in a header comment.
    Every value is validated first: a preset that would not load is never written.
    """
    import yaml

    values = {k: list(v) if isinstance(v, tuple) else v for k, v in parameters.items()}
    resolved = dict(read_preset(base)[1]) if base is not None else {}
    resolved.update(values)
    ActuatorParameters().with_overrides(**resolved)  # refuses what load_preset would
    doc = {'name': name, 'description': description, 'source': source}
    if base is not None:
        doc['base'] = base
    if provenance is not None:
        doc['provenance'] = provenance
    doc['parameters'] = values
    head = f'# Written by {writer}; SI units.\n' if writer else ''
    return head + yaml.safe_dump(doc, sort_keys=False, width=95, allow_unicode=True)
