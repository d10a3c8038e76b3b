"""Parameter sets: presets, validation, overrides, derived quantities (MODEL.md §3-4)."""

import math

import pytest

from hybrid_actuator_sim.model import (ActuatorParameters, derive, input_gains, load_preset,
                                       parse_override, preset_names)
from hybrid_actuator_sim.model.parameters import preset_text, read_preset

PRESETS = ['pmn_pt', 'pmn_pt_300v', 'terfenol_51mm_lvc623', 'terfenol_51mm_lvc5050',
           'terfenol_102mm_lvc623', 'terfenol_102mm_lvc5050']


def test_every_preset_of_model_md_ships_and_loads():
    assert set(PRESETS) <= set(preset_names())
    for name in PRESETS:
        assert isinstance(load_preset(name), ActuatorParameters)


@pytest.mark.parametrize('name, reed_hz, slow_pole_rad_s', [
    ('pmn_pt',               736.0, 590.0),
    ('terfenol_51mm_lvc623', 261.0, 210.0),
])
def test_reed_frequency_and_slow_pole_match_model_md(name, reed_hz, slow_pole_rad_s):
    d = derive(load_preset(name))
    assert d.omega_r / (2 * math.pi) == pytest.approx(reed_hz, rel=5e-3)
    slow = d.omega_r * (d.zeta_r - math.sqrt(d.zeta_r ** 2 - 1))
    assert slow == pytest.approx(slow_pole_rad_s, rel=0.02)


@pytest.mark.parametrize('name, omega_n, zeta', [
    ('terfenol_51mm_lvc623',   2016, 1.01),
    ('terfenol_51mm_lvc5050',  2032, 0.82),
    ('terfenol_102mm_lvc623',  2959, 0.99),
    ('terfenol_102mm_lvc5050', 4401, 0.80),
])
def test_terfenol_input_fits_match_their_table(name, omega_n, zeta):
    p = load_preset(name)
    assert 1 / math.sqrt(p.input_c2) == pytest.approx(omega_n, rel=2e-3)
    assert p.input_c1 / math.sqrt(p.input_c2) / 2 == pytest.approx(zeta, abs=6e-3)
    g_ac, g_dc = input_gains(p, 0.0)
    assert g_ac == pytest.approx(p.input_gain) and g_dc == pytest.approx(p.input_gain_dc)


@pytest.mark.parametrize('name, omega_n, zeta, zeta_digit', [
    ('terfenol_51mm_lvc5050_load',  2.6e3, 1.0, 0.1),
    ('terfenol_102mm_lvc5050_load', 2.0e3, 0.47, 0.01),
])
def test_the_load_tests_input_fits_match_the_dissertations_table(
        name, omega_n, zeta, zeta_digit):
    """
    The load tests' input models are the dissertation's Table 3.1 (LVC5050), to its digits.

    Its code keeps them beside the no-load fits ('load, 2" 5050', 'load, 4" 5050'), and its
    table gives omega_n to two digits (2.6e3 and 2.0e3 rad/s) and zeta as 1.0 and 0.47: each
    holds to half a unit of its last digit.
    """
    p = load_preset(name)
    assert 1 / math.sqrt(p.input_c2) == pytest.approx(omega_n, abs=50.0)
    assert p.input_c1 / math.sqrt(p.input_c2) / 2 == pytest.approx(zeta, abs=zeta_digit / 2)
    changed = {k for k, v in p.as_dict().items()
               if v != load_preset(name[:-len('_load')]).as_dict()[k]}
    assert changed <= {'input_gain', 'input_gain_dc', 'input_c2', 'input_c1'}


def test_pmn_input_polynomial_and_unit_conversions():
    p = load_preset('pmn_pt')
    assert input_gains(p, 0.0)[0] == pytest.approx(0.9877)
    assert input_gains(p, 600.0)[0] == pytest.approx(
        (((7.831e-13 * 600 - 1.179e-9) * 600 + 4.972e-7) * 600 + 4.297e-5) * 600 + 0.9877)
    assert p.static_friction == pytest.approx(13.36, abs=0.01)  # 3 lbf
    assert p.bulk_modulus == pytest.approx(344.75e6)  # 50 ksi
    d = derive(p)
    assert math.sqrt(d.beta / d.rho0) == pytest.approx(630, rel=0.01)  # MODEL.md §5
    assert d.layout.n_states == 42


@pytest.mark.parametrize('key, value, match', [
    ('active_length',    0.0,    r'active_length = 0.0 m: allowed range \(0, inf\]'),
    ('tube_length',      -1.0,   r'tube_length = -1.0 m: allowed range'),
    ('lumps_tube',       0,      r'lumps_tube = 0 1: allowed range \[1, 64\]'),
    ('reed_damping',     -0.1,   r'reed_damping = -0.1 1: allowed range \[0, inf\]'),
    ('bulk_modulus',     math.nan, r'bulk_modulus = nan Pa'),
    ('lumps_port',       1.5,    r'lumps_port = 1.5: must be an integer'),
    ('input_model',      'cubic', r"input_model = 'cubic'"),
    ('rod_diameter',     0.02,   r'rod_diameter = 0.02 m: must be below cylinder_bore'),
])
def test_bad_parameter_is_refused_naming_it_and_its_range(key, value, match):
    with pytest.raises(ValueError, match=match):
        ActuatorParameters().with_overrides(**{key: value})


def test_unknown_override_is_refused():
    with pytest.raises(ValueError, match='unknown parameter.*bulk_modulos'):
        ActuatorParameters().with_overrides(bulk_modulos=1e9)


@pytest.mark.parametrize('text, match', [
    ('parameters:\n  beta: 1.0\n',                    'unknown parameter.*beta'),
    ('parameters:\n  lumps_tube: 0\n',                r'lumps_tube = 0 1: allowed range'),
    ('parameters: [1, 2]\n',                          'expected a mapping'),
    ('colour: blue\nparameters: {}\n',                'unknown top-level key.*colour'),
    ('parameters: {bulk_modulus: 1e9\n',              'not valid YAML'),
    ('parameters:\n  bulk_modulus: fast\n',           'bulk_modulus = .fast.: must be a number'),
])
def test_bad_yaml_is_refused_naming_the_file_and_key(tmp_path, text, match):
    path = tmp_path / 'bad.yaml'
    path.write_text(text)
    with pytest.raises(ValueError, match=match) as info:
        load_preset(str(path))
    assert 'bad.yaml' in str(info.value)


def test_a_directory_as_preset_says_so(tmp_path):
    with pytest.raises(ValueError, match=r"is a directory: give a preset name \(pmn_pt"):
        load_preset(str(tmp_path))


def test_unknown_preset_lists_the_allowed_ones():
    with pytest.raises(ValueError, match="unknown preset 'pmn'.*pmn_pt_300v"):
        load_preset('pmn')


def test_override_by_name_keeps_everything_else():
    base = load_preset('pmn_pt')
    p = load_preset('pmn_pt', reed_damping=0.71)
    assert p.reed_damping == 0.71
    assert p.with_overrides(reed_damping=base.reed_damping) == base


@pytest.mark.parametrize('text, expected', [
    ('reed_damping=0.71',    ('reed_damping', 0.71)),
    ('lumps_tube = 4',       ('lumps_tube', 4)),
    ('input_model=polynomial', ('input_model', 'polynomial')),
    ('input_polynomial=1,0.5', ('input_polynomial', (1.0, 0.5))),
])
def test_parse_override(text, expected):
    assert parse_override(text) == expected


@pytest.mark.parametrize('text, match', [
    ('reed_damping',        'expected key=value'),
    ('nope=1',              "unknown parameter 'nope'"),
    ('lumps_tube=two',      "lumps_tube = 'two': not a valid int"),
])
def test_parse_override_refuses(text, match):
    with pytest.raises(ValueError, match=match):
        parse_override(text)


def test_a_variant_preset_is_its_base_with_what_it_gives():
    """pmn_pt_bidirectional names base: pmn_pt and gives only its directional valve."""
    doc, _ = read_preset('pmn_pt_bidirectional')
    assert doc['base'] == 'pmn_pt'
    assert set(doc['parameters']) == {f'directional_valve_{k}' for k in (
        'diameter', 'cd', 'switch_time', 'port_volume', 'transition_pressure')}
    valve = load_preset('pmn_pt_bidirectional')
    assert valve.directional_valve_diameter == 4e-3
    assert valve.with_overrides(directional_valve_diameter=0.0) == load_preset('pmn_pt')


def test_a_base_chain_resolves_through_files_and_refuses_a_loop(tmp_path):
    (tmp_path / 'a.yaml').write_text('base: pmn_pt\nparameters:\n  bulk_modulus: 1.0e+9\n')
    (tmp_path / 'b.yaml').write_text('base: a.yaml\nparameters:\n  reed_damping: 0.9\n')
    b = load_preset(str(tmp_path / 'b.yaml'))
    assert b == load_preset('pmn_pt', bulk_modulus=1e9, reed_damping=0.9)
    (tmp_path / 'a.yaml').write_text('base: b.yaml\nparameters: {}\n')
    with pytest.raises(ValueError, match=r'base chain loops: .*b.yaml -> .*a.yaml -> .*b.yaml'):
        load_preset(str(tmp_path / 'b.yaml'))
    (tmp_path / 'c.yaml').write_text('base: nope\n')
    with pytest.raises(ValueError, match=r"c.yaml: base 'nope': unknown preset 'nope'"):
        load_preset(str(tmp_path / 'c.yaml'))


def test_preset_text_with_a_base_writes_only_the_differences_and_reads_back(tmp_path):
    path = tmp_path / 'v.yaml'
    path.write_text(preset_text('v', {'reed_damping': 0.9}, base='pmn_pt'))
    doc, _ = read_preset(str(path))
    assert doc['parameters'] == {'reed_damping': 0.9}
    assert load_preset(str(path)) == load_preset('pmn_pt', reed_damping=0.9)
    with pytest.raises(ValueError, match='lumps_tube = 0 1: allowed range'):
        preset_text('v', {'lumps_tube': 0}, base='pmn_pt')  # never writes what won't load
