"""The 2-D linked list (sphreaer_pysph/linked_list_2d.pyx) finds PySPH's
neighbours in PySPH's order, and the scenes that use it give PySPH's
results to the bit."""
import numpy as np
import pytest
from cyarray.carray import UIntArray
from pysph.base.nnps import LinkedListNNPS
from pysph.base.utils import get_particle_array
from pysph.solver.utils import get_files, load

from sphreaer_pysph.nnps import linked_list_2d

DX = 0.01


def arrays(dim, rng):
    """A jittered block, a small array beside it, one far off (with a
    larger h: the search also takes neighbours within the source's h), an
    empty one."""
    x, y = np.mgrid[0:0.3:DX, 0:0.2:DX]
    x, y = x.ravel() + rng.uniform(-0.3, 0.3, x.size)*DX, y.ravel()
    z = rng.uniform(-0.1, 0.1, x.size) if dim == 3 else 0*x
    h = np.full(x.size, 1.2*DX)
    block = get_particle_array(name='block', x=x, y=y, z=z, h=h)
    bx, by = np.mgrid[0.3:0.34:DX, 0:0.05:DX]
    beside = get_particle_array(name='beside', x=bx.ravel(), y=by.ravel(),
                                h=np.full(bx.size, 1.2*DX))
    far = get_particle_array(name='far', x=[1.0, 1.01, 1.02],
                             y=[0.5, 0.5, 0.5], h=[3*DX]*3)
    empty = get_particle_array(name='empty')
    return [block, beside, far, empty]


def neighbours(nnps, narrays, nps):
    nbrs = UIntArray()
    found = {}
    for dst in range(narrays):
        for src in range(narrays):
            for i in range(nps[dst]):
                nnps.get_nearest_particles(src, dst, i, nbrs)
                found[dst, src, i] = nbrs.get_npy_array().copy()
    return found


@pytest.mark.parametrize('dim', [2, 3])
def test_same_neighbours_in_the_same_order(dim):
    """In 3-D (four layers of cells) the class is PySPH's. (PySPH's
    neighbour cache cannot be queried from Python like this: with
    ``cache=True`` its ``get_nearest_particles`` crashes for PySPH's own
    class too; the scene test below runs the cache.)"""
    rng = np.random.default_rng(7)
    pas = arrays(dim, rng)
    kw = dict(dim=dim, radius_scale=2.0)
    plain = LinkedListNNPS(particles=pas, **kw)
    fast = linked_list_2d(particles=pas, **kw)
    for moved in (False, True):
        if moved:  # the far array comes near the block, the block shifts
            pas[2].x[:] = [0.05, 0.06, 0.07]
            pas[2].y[:] = 0.1
            pas[0].x[:] += 0.004
            plain.update()
            fast.update()
        nps = [pa.get_number_of_particles() for pa in pas]
        a = neighbours(plain, len(pas), nps)
        b = neighbours(fast, len(pas), nps)
        assert a.keys() == b.keys()
        for key in a:
            assert np.array_equal(a[key], b[key]), (moved, key)
        # not a vacuous check: the block finds the far array once it moved
        far = sum(len(a[0, 2, i]) for i in range(nps[0]))
        assert (far > 0) == moved


def _tank(directory, *extra):
    from sphreaer_pysph.examples.hydrostatic_tank import HydrostaticTank
    app = HydrostaticTank(fname='tank')
    app.run(['-q', '-d', str(directory), '--dp', '0.02', '--oxygen',
             '--max-steps', '100', '--pfreq', '100'] + list(extra))
    return app, load(get_files(str(directory))[-1])


def _cheng(directory, *extra):
    from sphreaer_pysph.examples.cheng_spillway import ChengScene
    app = ChengScene(fname='cheng')
    app.run(['-q', '-d', str(directory), '--dp', '0.008', '--max-steps',
             '30', '--tf', '1', '--output-interval', '1', '--pfreq', '30']
            + list(extra))
    return app, load(get_files(str(directory))[-1])


@pytest.mark.parametrize('scene, extra', [
    (_tank, []), (_tank, ['--cache-nnps']), (_cheng, [])],
    ids=['tank', 'tank-cache', 'cheng'])
def test_scene_gives_pysph_search_bits(tmp_path, scene, extra):
    """The scene with its default search and with --pysph-search: every
    array the same to the bit after the same steps (the Cheng scene: seven
    arrays, its inflow and outlet buffers among them)."""
    app_a, a = scene(tmp_path/'2d', *extra)
    app_b, b = scene(tmp_path/'pysph', '--pysph-search', *extra)
    assert type(app_a.nnps).__name__ == 'LinkedListNNPS2D'
    assert type(app_b.nnps) is LinkedListNNPS
    assert int(a['solver_data']['count']) == int(b['solver_data']['count'])
    assert a['arrays'].keys() == b['arrays'].keys()
    for name, pa in a['arrays'].items():
        for prop in ('x', 'y', 'u', 'v', 'rho', 'p'):
            assert np.array_equal(pa.get(prop),
                                  b['arrays'][name].get(prop)), (name, prop)
