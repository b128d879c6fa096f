"""An interrupted run restarts from its last output and continues the same
run (PySPH's --restart-file with the Verlet history in every output)."""
import numpy as np
import pytest
from pysph.solver.utils import get_files, load

from do_apps import TankWithDO

CASE = ['-q', '--dp', '0.01', '--oxygen', '--pfreq', '100']


def run(directory, *args):
    TankWithDO(fname='tank').run(['-d', str(directory)] + CASE +
                                      list(args))
    return get_files(str(directory))


@pytest.mark.parametrize('walls', ['dynamic', 'fluid'])
def test_restart_continues_the_same_run(tmp_path, walls):
    """Bitwise, with either wall pressure (the walls from the fluid carry
    no density history: nothing of theirs needs to be in the file)."""
    opt = ['--wall-pressure', walls]
    straight = run(tmp_path/'straight', '--max-steps', '200', *opt)
    # "Interrupted" after 150 steps: its last regular output is step 100.
    broken = run(tmp_path/'broken', '--max-steps', '150', *opt)
    at_100 = [f for f in broken if f.endswith('_00100.hdf5')][0]
    resumed = run(tmp_path/'resumed', '--max-steps', '200',
                  '--restart-file', at_100, *opt)
    a, b = load(straight[-1]), load(resumed[-1])
    assert int(a['solver_data']['count']) == 200
    assert int(b['solver_data']['count']) == 200
    assert a['solver_data']['t'] == b['solver_data']['t']
    for name in ('water', 'air', 'wall'):
        for prop in ('x', 'y', 'u', 'v', 'rho', 'rho0', 'p'):
            if prop not in a['arrays'][name].properties:
                assert walls == 'fluid' and (name, prop) == ('wall', 'rho0')
                continue
            assert np.array_equal(a['arrays'][name].get(prop),
                                  b['arrays'][name].get(prop)), (name, prop)
    assert np.array_equal(a['arrays']['water'].C, b['arrays']['water'].C)
