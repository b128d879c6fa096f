"""The scheme builds only what its switches call for (no compiling here)."""
import argparse

import pytest
from pysph.base.utils import get_particle_array

from sphreaer_pysph import ReaerationScheme
from sphreaer_pysph.scheme import DO_PROPS, OPTION_NAMES, option_name


def make_scheme(**kw):
    return ReaerationScheme(water='water', air='air', solids=['wall'], dim=2,
                            dp=0.01, **kw)


def equations_by_dest(scheme):
    """{dest: [class names]} over all groups."""
    out = {}
    for group in scheme.get_equations():
        for eq in group.equations:
            out.setdefault(eq.dest, []).append(type(eq).__name__)
    return out


def arrays():
    return [get_particle_array(name=n, x=[0.0], y=[0.0])
            for n in ('water', 'air', 'wall')]


DO_CLASSES = {'DOAdvection', 'DODiffusion', 'FluidNeighbourCount',
              'InterfacialSource'}
MOMENTUM_CLASSES = {'BodyForce', 'ContinuityEquation',
                    'PressureGradientTwoPhase', 'MonaghanArtificialViscosity',
                    'XSPHCorrection', 'XSPHCorrectionForLeapFrog',
                    'TimeStepCriteria', 'Cohesion'}


def test_full_model():
    eqs = equations_by_dest(make_scheme())
    assert eqs['water'] == [
        'TaitEOSBackground', 'BodyForce', 'ContinuityEquation',
        'PressureGradientTwoPhase', 'MonaghanArtificialViscosity',
        'XSPHCorrectionForLeapFrog', 'DOAdvection', 'DODiffusion',
        'FluidNeighbourCount', 'InterfacialSource', 'TimeStepCriteria']
    assert eqs['air'] == [
        'TaitEOSBackground', 'BodyForce', 'ContinuityEquation',
        'PressureGradientTwoPhase', 'MonaghanArtificialViscosity',
        'Cohesion', 'XSPHCorrectionForLeapFrog', 'TimeStepCriteria']
    assert eqs['wall'] == ['WallTaitEOS', 'ContinuityEquation']
    # Two groups: the EOS (no neighbours) and one pass with every pair term.
    assert len(make_scheme().get_equations()) == 2
    pas = arrays()
    make_scheme().setup_properties(pas)
    water, air, wall = pas
    assert set(DO_PROPS) <= set(water.properties)
    assert 'C' in water.output_property_arrays
    assert not set(DO_PROPS) & set(air.properties)
    assert not set(DO_PROPS) & set(wall.properties)


def test_hydrodynamics_only_has_no_oxygen():
    scheme = make_scheme(oxygen=False)
    names = {n for v in equations_by_dest(scheme).values() for n in v}
    assert not names & DO_CLASSES
    pas = arrays()
    scheme.setup_properties(pas)
    for pa in pas:
        assert not set(DO_PROPS) & set(pa.properties), pa.name


def test_frozen_flow_has_no_momentum_and_moves_nothing():
    scheme = make_scheme(hydrodynamics=False)
    eqs = equations_by_dest(scheme)
    assert set(eqs) == {'water'}
    assert set(eqs['water']) - {'TaitEOSBackground'} == {
        'DODiffusion', 'FluidNeighbourCount', 'InterfacialSource'}
    assert not set(eqs['water']) & MOMENTUM_CLASSES
    scheme.configure_solver(tf=1.0)
    steppers = scheme.solver.integrator.steppers
    assert list(steppers) == ['water']
    assert type(steppers['water']).__name__ == 'FrozenDOStep'


def test_air_phase_off():
    scheme = make_scheme(air_phase=False)
    eqs = equations_by_dest(scheme)
    assert 'air' not in eqs
    assert scheme.fluids == ['water']
    assert 'InterfacialSource' not in eqs['water']
    for eq in scheme.get_equations()[1].equations:
        assert 'air' not in (eq.sources or [])
    assert scheme.background_pressure == 0.0


def test_no_air_array():
    scheme = ReaerationScheme(water='water', air=None, solids=['wall'], dim=2,
                              dp=0.01)
    assert not scheme.air_phase and scheme.fluids == ['water']


def test_single_phase_pressure_form():
    eqs = equations_by_dest(make_scheme(pressure_form='single-phase'))
    assert 'PressureGradientSinglePhase' in eqs['water']
    assert 'PressureGradientTwoPhase' not in eqs['water']


def test_paper_sound_speeds():
    # Table 3: c0 = 35.0 (water) gives 474.1 m/s in the air with B_a = B_w.
    scheme = make_scheme(c0_water=35.0)
    assert scheme.c_air == pytest.approx(474.1, abs=0.1)
    scheme = make_scheme(c0_water=28.0)  # Table 1
    assert scheme.c_air == pytest.approx(379.3, abs=0.1)
    assert make_scheme(c0_air=50.0).c_air == pytest.approx(50.0)


@pytest.mark.parametrize('kw, word', [
    (dict(dp=0.0), 'dp'), (dict(dp=-1.0), 'dp'), (dict(alpha=-0.1), 'alpha'),
    (dict(c0_water=0.0), 'c0_water'), (dict(theta=-1.0), 'theta'),
    (dict(pressure_form='foo'), 'pressure_form'), (dict(dim=3), 'dim'),
    (dict(cfl=0.0), 'cfl'), (dict(c0_air=0.0), 'c0_air'),
    (dict(hydrodynamics=False, oxygen=False), 'nothing to simulate'),
    # infinite or NaN values pass a bare "> 0" but are no parameter
    (dict(c0_water=float('inf')), 'c0_water'),
    (dict(D_mol=float('inf')), 'D_mol'), (dict(p_b=float('inf')), 'p_b'),
    (dict(alpha=float('nan')), 'alpha'), (dict(c0_air=float('inf')), 'c0_air'),
    (dict(cfl=1.5), r'cfl \(--cfl\) must be <= 1'),
    # stop 46
    (dict(xsph_eps=1.5), r'xsph_eps \(--xsph-eps\) must be <= 1'),
    (dict(wall_relaxation=float('inf')), 'wall_relaxation'),
    (dict(beta=-1.0), 'beta'), (dict(sigma_K=0.0), 'sigma_K'),
    (dict(alpha_c=-1.0), 'alpha_c'), (dict(p_b=-1.0), 'p_b'),
    (dict(D_mol=-1.0), 'D_mol'), (dict(Cs=-1.0), 'Cs'),
    (dict(water_continuity='x'), 'water_continuity'),
    (dict(wall_pressure='x'), 'wall_pressure'),
    (dict(cohesion_form='x'), r'cohesion_form \(--cohesion-form\)'),
])
def test_bad_parameters_rejected(kw, word):
    params = dict(water='water', air='air', solids=['wall'], dim=2, dp=0.01)
    params.update(kw)
    with pytest.raises(ValueError, match=word):
        ReaerationScheme(**params)


def test_errors_name_the_flags_the_command_line_has():
    """An error names a parameter with its flag: each flag that
    option_name writes is one that add_user_options defines for that
    parameter (cfl's is PySPH's own --cfl)."""
    parser = argparse.ArgumentParser()
    make_scheme().add_user_options(parser.add_argument_group('scheme'))
    flags = {}
    for action in parser._actions:
        flags.setdefault(action.dest, set()).update(action.option_strings)
    for name in OPTION_NAMES:
        written = option_name(name)
        assert written.startswith(name + ' (--') and written.endswith(')')
        assert written[len(name) + 2:-1] in flags[name], (name, written)
    assert option_name('cfl') == 'cfl (--cfl)'
    assert option_name('rho0_water') == 'rho0_water'      # no flag
    with pytest.raises(ValueError, match=r'c0_air \(--c0-air\)'):
        make_scheme(c0_air=-1.0)


def test_bad_option_rejected_by_configure():
    scheme = make_scheme()
    with pytest.raises(ValueError, match='theta'):
        scheme.configure(theta=-0.5)


def _equation(scheme, cls, dest):
    for group in scheme.get_equations():
        for eq in group.equations:
            if type(eq).__name__ == cls and eq.dest == dest:
                return eq
    raise LookupError(cls)


def test_cohesion_form_picks_the_class():
    """'paper' (the default) builds eq. (12)'s Cohesion on the air,
    'symmetric' CohesionSymmetric in its place, with the same coefficient
    and sources; neither acts on the water."""
    names = {}
    for form in (None, 'paper', 'symmetric'):
        kw = {} if form is None else dict(cohesion_form=form)
        s = make_scheme(**kw)
        found = [eq for g in s.get_equations() for eq in g.equations
                 if type(eq).__name__.startswith('Cohesion')]
        assert [eq.dest for eq in found] == ['air']
        assert found[0].alpha_c == s.cohesion > 0
        assert found[0].sources == ['air']
        names[form] = type(found[0]).__name__
    assert names == {None: 'Cohesion', 'paper': 'Cohesion',
                     'symmetric': 'CohesionSymmetric'}


def test_water_continuity_sources():
    """'all': the water's density follows every neighbour; 'water-walls':
    its own phase (with its buffers) and the walls only. The air's always
    follows everything."""
    s = ReaerationScheme(water='water', air='air', solids=['wall'], dim=2,
                         dp=0.01, water_buffers=['inlet'],
                         air_buffers=['air_inlet'])
    assert set(_equation(s, 'ContinuityEquation', 'water').sources) == \
        {'water', 'inlet', 'air', 'air_inlet', 'wall'}
    s.configure(water_continuity='water-walls')
    assert set(_equation(s, 'ContinuityEquation', 'water').sources) == \
        {'water', 'inlet', 'wall'}
    assert set(_equation(s, 'ContinuityEquation', 'air').sources) == \
        {'water', 'inlet', 'air', 'air_inlet', 'wall'}
    # the air buffers are air: cohesion, XSPH and the source see them
    assert set(_equation(s, 'Cohesion', 'air').sources) == \
        {'air', 'air_inlet'}
    assert set(_equation(s, 'InterfacialSource', 'water').sources) == \
        {'air', 'air_inlet'}


def test_sigma_of_eq20():
    s = make_scheme()
    assert _equation(s, 'InterfacialSource', 'water').sigma_t == 1.0
    s.configure(sigma_K=500.0)
    assert _equation(s, 'InterfacialSource', 'water').sigma_t == 500.0
    # eq. (14)'s sigma_t is untouched
    assert _equation(s, 'DODiffusion', 'water').nu_t_coeff == \
        pytest.approx(0.1/8.0)


def test_background_pressure_scales_with_the_air():
    paper = make_scheme()
    assert paper.background_pressure == pytest.approx(0.02*paper.B)
    soft = make_scheme(c0_air=40.0)
    assert soft.background_pressure == pytest.approx(
        0.02*1.09*40.0**2/1.4)


@pytest.mark.parametrize('alpha_air, expected', [(None, 0.1), (0.05, 0.05)])
def test_alpha_per_phase(alpha_air, expected):
    """alpha_air sets the artificial viscosity of the air among the air
    and against the walls; a water-air pair uses the mean of the two from
    both sides (momentum, tests/test_equations.py); unset, one alpha."""
    scheme = make_scheme(alpha=0.1, alpha_air=alpha_air)
    av = {}
    for group in scheme.get_equations():
        for eq in group.equations:
            if type(eq).__name__ == 'MonaghanArtificialViscosity':
                for src in eq.sources:
                    assert (eq.dest, src) not in av
                    av[(eq.dest, src)] = eq.alpha
    waters, airs = scheme.waters, scheme.airs
    everything = waters + airs + scheme.solids
    assert set(av) == set((d, s) for d in ('water', 'air')
                          for s in everything)
    pair = 0.5*(0.1 + expected)
    for (dest, src), alpha in av.items():
        if (dest in waters) != (src in waters) and src not in scheme.solids:
            assert alpha == pytest.approx(pair), (dest, src)
        else:
            assert alpha == (0.1 if dest == 'water' else expected), \
                (dest, src)


def test_alpha_air_without_the_air_adds_no_equation():
    """Without the air phase alpha_air has no pair to damp: the water's
    artificial viscosity is one equation over its own sources (not a
    second one with none)."""
    scheme = make_scheme(air_phase=False, alpha_air=0.05)
    av = [eq for group in scheme.get_equations() for eq in group.equations
          if type(eq).__name__ == 'MonaghanArtificialViscosity']
    assert [(eq.dest, sorted(eq.sources), eq.alpha) for eq in av] == [
        ('water', ['wall', 'water'], 0.1)]


def test_negative_alpha_air_is_refused():
    from sphreaer_pysph.errors import InputError
    with pytest.raises(InputError, match='alpha_air'):
        make_scheme(alpha_air=-0.1)


def test_background_pressure_the_air_cannot_hold_is_refused():
    """p_b above rho0_air c_air^2 (docs/theory.md, reading 3: with c_air
    = 40 m/s, p_b = 3,500 Pa blew up in 5 steps); below it, or
    without the air, p_b is the user's."""
    from sphreaer_pysph.errors import InputError
    # 1.09*40^2 = 1,744 Pa
    assert make_scheme(c0_air=40.0, p_b=1740.0).background_pressure == 1740.0
    with pytest.raises(InputError, match=r'p_b \(--p-b\) = 1750 Pa is above'):
        make_scheme(c0_air=40.0, p_b=1750.0)
    assert make_scheme(air_phase=False, p_b=1e6).background_pressure == 1e6
