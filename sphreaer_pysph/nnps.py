"""The scenes' neighbour search: PySPH's linked list with 2-D shortcuts.

A spillway step at dp = 0.008 (10,000 particles in seven arrays) spends
about half its time in ``LinkedListNNPS.find_nearest_neighbors``
(py-spy, docs/performance.md "The 2-D linked list (stop 33)"): it visits
27 cells per query in 2-D too, and every fluid particle queries the four
small buffer arrays as often as the water and the air.
``linked_list_2d.pyx`` (this package) subclasses it, skipping the other
layers' cells and the arrays with no particle near the query, and finds
the same neighbours in the same order.

PySPH lacks such a search and offers no hook to add one that works under
MPI (``Application.create_nnps`` is called before the initial load
balancing, which replaces the particles), so :class:`Search2D` puts it
in after that step. The module is compiled once, like PySPH's generated
code, into PySPH's cache (``~/.pysph/source``), always at PySPH's own
flags: it is the loop the steps spend their time in.
"""
from os.path import dirname, expanduser, join, realpath
import types

_MODULE = None


def _compiled():
    global _MODULE
    if _MODULE is None:
        import pysph
        from compyle.ext_module import ExtModule, get_platform_dir
        from sphreaer_pysph import compile_level
        with open(join(dirname(__file__), 'linked_list_2d.pyx')) as f:
            code = f.read()
        pysph_root = dirname(dirname(realpath(pysph.__file__)))
        mod = ExtModule.__new__(ExtModule)
        init, extra_args = compile_level.unpatched(ExtModule)
        init(mod, code,
             root=expanduser(join('~', '.pysph', 'source',
                                  get_platform_dir())),
             depends=['pysph.base.nnps_base', 'pysph.base.linked_list_nnps'],
             cython_inc_dirs=[pysph_root])
        mod._get_extra_args = types.MethodType(extra_args, mod)
        _MODULE = mod.load()
    return _MODULE


def linked_list_2d(dim, particles, radius_scale=2.0, domain=None,
                   fixed_h=False, cache=False, sort_gids=False):
    """A ``LinkedListNNPS2D`` (the arguments of PySPH's
    ``LinkedListNNPS``)."""
    return _compiled().LinkedListNNPS2D(
        dim=dim, particles=particles, radius_scale=radius_scale,
        domain=domain, fixed_h=fixed_h, cache=cache, sort_gids=sort_gids)


def wanted(options, dim):
    """Whether a run with PySPH's parsed ``options`` gets the 2-D search:
    PySPH's linked list on the Cython backend, in 2-D, unless the user
    asked for PySPH's own (``--pysph-search``)."""
    return (dim == 2 and options.nnps == 'll'
            and not (options.with_opencl or options.with_cuda)
            and not getattr(options, 'pysph_search', False))


class Search2D:
    """Mixin for an ``Application``: the 2-D linked list in place of
    PySPH's (see the module docstring); ``--pysph-search`` keeps PySPH's.
    Call :meth:`add_search_option` from ``add_user_options``."""

    @staticmethod
    def add_search_option(group):
        group.add_argument(
            '--pysph-search', dest='pysph_search', action='store_true',
            default=False,
            help='Use PySPH\'s own linked-list neighbour search instead of '
            'this package\'s 2-D one (the same neighbours, slower; '
            'docs/performance.md).')

    def _setup_parallel_manager_and_initial_load_balance(self):
        # PySPH's Application._configure_solver calls this right before it
        # creates the search (when self.nnps is None), with the particles
        # this rank will own
        super()._setup_parallel_manager_and_initial_load_balance()
        solver, options = self.solver, self.options
        if self.nnps is None and wanted(options, solver.dim):
            self.nnps = linked_list_2d(
                dim=solver.dim, particles=self.particles,
                radius_scale=solver.kernel.radius_scale, domain=self.domain,
                fixed_h=solver.fixed_h or options.fixed_h,
                cache=options.cache_nnps, sort_gids=options.sort_gids)
