"""The machinery both spillway scenes share: a PySPH ``Application`` that
builds a spillway of :mod:`sphreaer_pysph.geometry` with a steady two-phase
inflow, an outflow past the toe and the air in a duct over the flow.

The flow domain (docs/scenes.md):

* the **solid** of the scene (reservoir floor, crest, steps, downstream
  floor; no back wall), with three layers of dynamic wall particles;
* a **lid** over the flow (:func:`geometry.duct_lid`), horizontal over the
  reservoir and the crest, then parallel to the pseudo-bottom at a normal
  distance ``--air-band`` above it, and over the downstream floor: the air
  is held in a duct between the solid and the lid. (The paper fills a box
  with air; a duct holds the air where the water needs it, for a fraction of
  the particles: a cost lever of docs/accuracy_cost.md.) No air surface is
  free, so the background pressure p_b pushes nothing out;
* the **inflow** at the reservoir's upstream end: a buffer of water
  (depth from the reservoir floor to the pool level, velocity
  U = q / depth, DO = the case's inflow DO) under a buffer of air moving at
  the same velocity, both ``buffer_columns`` particles long;
* the **outflow** near the end of the downstream floor: water and air that
  cross ``x_out`` move into outlet buffers, where they keep their
  horizontal velocity and their density, and are removed ``outlet_length``
  further on (:class:`inflow.FlowBoundaries`);
* a warm start (``--warm-start``, the default): the reservoir at rest and
  hydrostatic, and a layer over the crest and down the chute that carries
  q (:meth:`SpillwayScene.warm_start_water`); or, with
  ``--no-warm-start``, a dry chute.

Subclasses give the geometry and the case's numbers, and their own
post-processing (:mod:`sphreaer_pysph.probes`).
"""
import json
import math
import os
import subprocess
import sys
import time

import numpy as np
from pysph.solver.application import Application
from pysph.sph.scheme import add_bool_argument
from pysph.solver.tools import Tool

from .budget import SourceIntegral
from .eos import reference_sound_speed
from .errors import InputError, check_solver_options, require_positive
from .geometry import cell_lattice, duct_lid
from .guard import BlowUpGuard, read_blow_up
from .inflow import FlowBoundaries
from .nnps import Search2D, wanted as search_2d_wanted
from .particles import hydrostatic_water_density, make_phase
from .scheme import ReaerationScheme

#: particles across the critical depth dc = (q^2/g)^(1/3) at the coarsest
#: dp: 3.5 admits the study's coarsest Cheng resolution, dp = 0.008
#: (dc = 0.0307 m); the clear-water depth on the chute, about 0.35 dc, then
#: has a bare 1.3 particles, so coarser makes no sense.
MIN_PARTICLES_PER_DC = 3.5

BUDGET_FILE = 'flow_budget.json'


class RunRecord(Tool):
    """Writes, every ``every`` steps, at every output step and at the last
    step, what the output files do not hold: the open boundaries' mass and
    DO budgets, the step count, the particle-steps and the wall time, as
    ``flow_budget.json`` in the output folder (docs/results.md). Beside
    the wall time it keeps the processor time of the run's processes
    (``time.process_time``, summed over threads and ranks): the cost of a
    run that shared the machine or was paused, which its wall time
    overstates.

    A run restarted from one of its output files (``--restart-file``)
    continues its budgets: ``resume`` is the record of the restart file's
    step, from the ``flow_budget.json`` beside that file
    (:func:`restart_record`); the counters go on from it and the history
    before it is kept, so that the restarted run reports what an
    uninterrupted run would (tests/test_scenes.py)."""

    def __init__(self, app, flow, every=200, resume=None):
        self.app = app
        self.flow = flow
        self.every = int(every)
        self.particle_steps = 0
        self.start = time.time()
        self.cpu_start = time.process_time()
        #: the processor time of earlier segments (rank 0 carries it) and
        #: the step it is counted from: a segment resumed from a record
        #: written before the count existed counts from its own start
        self.cpu_before = 0.0
        self.cpu_from_step = 0
        self.history = []
        #: the history's records already encoded as JSON (:meth:`_encoded`)
        self._history_text = []
        #: fluid mass and DO content at t = 0 (for the stored change)
        self.initial = None
        #: the code that runs (a report made later may run other code),
        #: per segment of a restarted run
        self.segments = [dict(from_step=0, commit=START_COMMIT,
                              command=app._command(),
                              parameters=app.physics())]
        self.source = SourceIntegral(flow.water)
        if resume is not None:
            self._resume(resume)

    def _resume(self, saved):
        record = saved['record']
        self.history = [r for r in saved['history']
                        if r['step'] <= record['step']]
        self.initial = saved.get('initial')
        self.segments = saved.get('segments') or [
            dict(from_step=0, commit=saved.get('commit'), command=None)]
        self.segments.append(dict(from_step=record['step'],
                                  commit=START_COMMIT,
                                  command=self.app._command(),
                                  parameters=self.app.physics()))
        self.start = time.time() - record['wall_time']
        if record.get('cpu_time') is None:
            self.cpu_from_step = record['step']
        else:
            self.cpu_from_step = record.get('cpu_from_step', 0)
            if self.app.rank == 0:
                self.cpu_before = record['cpu_time']
        # The counters are sums over the ranks: rank 0 carries the totals
        # of the first segment, the other ranks start from zero.
        if self.app.rank == 0:
            self.particle_steps = record['particle_steps']
            self.source.total = record.get('do_source') or 0.0
            self.source.exchange = record.get('do_exchange') or 0.0
            self.flow.resume(record)

    def pre_step(self, solver):
        if self.initial is None:
            self.initial = self._contents(solver)
        self.source.pre_step(solver)

    def post_step(self, solver):
        n = sum(pa.get_number_of_particles(real=True)
                for pa in solver.particles)
        self.particle_steps += n
        # post_step runs before the solver advances t and count; a record
        # at every output step lets any output file restart the budgets
        t_next = solver.t + solver.dt
        times = np.asarray(solver.output_at_times)
        dumps = (solver.count + 1) % solver.pfreq == 0 or (
            len(times) and np.min(np.abs(times - t_next)) <
            1e-6*solver.dt)
        last = t_next + 0.5*solver.dt >= solver.tf or \
            solver.count + 1 >= solver.max_steps
        if (solver.count + 1) % self.every == 0 or dumps or last:
            self.write(solver, float(t_next), int(solver.count) + 1)

    def _total(self, solver, value):
        comm = getattr(solver, 'comm', None)
        if comm is None or comm.Get_size() == 1:
            return value
        return comm.allreduce(value)

    def _contents(self, solver):
        """Mass of each phase with open boundaries (kg/m) and DO content
        of the water (mg/m) in the domain, over all ranks (collective)."""
        b = self.flow.mass_in
        stored = dict((pa.name, self._total(solver, float(np.sum(
            pa.m[:pa.get_number_of_particles(real=True)]))))
            for pa in solver.particles if pa.name in b)
        water = [pa for pa in solver.particles if pa.name == self.flow.water]
        if water and 'C' in water[0].properties:
            w = water[0]
            n = w.get_number_of_particles(real=True)
            do_stored = self._total(solver, 1e3*float(np.sum(
                w.m[:n]*w.C[:n]/w.rho[:n])))
        else:
            do_stored = None
        return dict(stored=stored, do_stored=do_stored)

    def write(self, solver, t, step):
        # collective under MPI: every rank calls it at the same steps
        b = self.flow.budget()
        self.history.append(dict(
            t=t, step=step, wall_time=time.time() - self.start,
            cpu_time=self._total(solver, self.cpu_before +
                                 time.process_time() - self.cpu_start),
            cpu_from_step=self.cpu_from_step,
            particle_steps=self._total(solver, self.particle_steps),
            do_source=self._total(solver, self.source.total),
            do_exchange=self._total(solver, self.source.exchange),
            **self._contents(solver), **b))
        path = os.path.join(self.app.output_dir, BUDGET_FILE)
        if self.app.rank == 0:
            with open(path + '.tmp', 'w') as f:
                f.write(self._encoded())
            os.replace(path + '.tmp', path)

    def _encoded(self):
        """The file's text: ``json.dumps`` of commit, segments, initial
        and history, with each history record encoded once and kept. The
        history grows by a record every ``every`` steps and the file is
        rewritten each time; encoding all of it anew made the writes'
        cost grow with the run's length, to about 1 % of a 3 s Cheng run's
        time at t = 0.8 s and 4 % at 3 s (stop 37,
        benchmarks/tool_overhead.py)."""
        done = self._history_text
        done.extend(json.dumps(r) for r in self.history[len(done):])
        head = json.dumps(dict(commit=self.segments[0]['commit'],
                               segments=self.segments,
                               initial=self.initial))
        return '%s, "history": [%s]}' % (head[:-1], ', '.join(done))


def last_restart_file(directory, fname):
    """The last output file ``fname_*`` in ``directory`` that a run can
    continue from (readable, with its budget record), or None. (The name
    is needed: without a ``.info`` file PySPH's ``get_files`` guesses it
    from the folder's name.)"""
    return _last_restart(directory, fname)[0]


def _last_restart(directory, fname):
    """(:func:`last_restart_file`, the file as :func:`read_restart_file`
    read it), or (None, None): the caller need not read it again."""
    from pysph.solver.utils import get_files
    for path in reversed(get_files(directory, fname=fname + '_')):
        try:
            data = read_restart_file(path)
            restart_record(path, data)
        except (InputError, OSError, KeyError, ValueError):
            continue      # e.g. a file cut short when the run was killed
        return path, data
    return None, None


def later_outputs(directory, fname, step):
    """The readable output files ``fname_*`` of ``directory`` whose
    iteration count (in the name, as PySPH writes it) is above ``step``
    (a file cut short when a run was killed, which ``--continue`` skips
    too, is not one)."""
    from pysph.solver.utils import get_files, load
    if not os.path.isdir(directory):
        return []
    out = []
    for path in get_files(directory, fname=fname + '_'):
        tail = os.path.splitext(os.path.basename(path))[0].rsplit('_', 1)[-1]
        if not (tail.isdigit() and int(tail) > step):
            continue
        try:
            load(path)
        except (OSError, KeyError, ValueError):
            continue
        out.append(path)
    return out


def read_restart_file(restart_file):
    """An output file as ``pysph.solver.utils.load`` reads it (arrays and
    solver data); an InputError when there is no such file."""
    from pysph.solver.utils import load
    if not os.path.isfile(restart_file):
        raise InputError('--restart-file %s: no such file' % restart_file)
    return load(restart_file)


def restart_record(restart_file, data=None):
    """The saved budgets of a run at the step of one of its output files:
    ``flow_budget.json`` beside the file, with ``record`` its entry at the
    file's step. An InputError when there is none (the budgets could not
    continue). ``data``: the file as :func:`read_restart_file` read it,
    when the caller has it (a file of dp = 0.004 is some 6.5 MB)."""
    if data is None:
        data = read_restart_file(restart_file)
    step = int(data['solver_data']['count'])
    path = os.path.join(os.path.dirname(os.path.abspath(restart_file)),
                        BUDGET_FILE)
    if not os.path.isfile(path):
        raise InputError('--restart-file %s: no %s beside it, so the run\'s '
                         'budgets cannot continue' % (restart_file,
                                                     BUDGET_FILE))
    with open(path) as f:
        saved = json.load(f)
    at = [r for r in saved['history'] if r['step'] == step]
    if not at:
        raise InputError('--restart-file %s: %s has no record at its step '
                         '%d (written by an older version?), so the run\'s '
                         'budgets cannot continue' % (restart_file,
                                                     BUDGET_FILE, step))
    saved['record'] = at[-1]
    return saved


def git_commit():
    """The commit of the checkout the package runs from, or None."""
    here = os.path.dirname(os.path.abspath(__file__))
    try:
        out = subprocess.run(['git', 'rev-parse', 'HEAD'], cwd=here,
                             capture_output=True, text=True, timeout=10)
        dirty = subprocess.run(['git', 'status', '--porcelain',
                                '--untracked-files=no'], cwd=here,
                               capture_output=True, text=True, timeout=10)
    except (OSError, subprocess.SubprocessError):
        return None
    if out.returncode != 0:
        return None
    return out.stdout.strip() + ('-dirty' if dirty.stdout.strip() else '')


#: The checkout's commit when the package was imported, at the start of a
#: run: the one that names the run's code. Read when the budgets start,
#: after the setup and the compiling (minutes), it could name a commit made
#: meanwhile (stop 37: a run started at 18ee0c0 recorded 'fe545d8-dirty').
START_COMMIT = git_commit()


#: The most output files a spillway run may ask for (--tf over
#: --output-interval): 10^5 files of the paper's resolution would take
#: about 1.3 TB.
MAX_OUTPUTS = 100000

#: The results.json parameters that a continued run may change: how it
#: is run and written, not what it computes (the warm start acts at t = 0
#: only, --reset-wall-density at the restart itself).
RUN_CONTROL = ('output_interval', 'openmp', 'neighbour_search',
               'warm_start', 'warm_start_film', 'reset_wall_density')


def changed_parameters(before, now):
    """'name old (now new)' for each parameter that differs between two
    stored sets (:meth:`SpillwayScene.physics`). A parameter that only one
    has (added or renamed by a later commit) cannot be compared; floats
    compare to 1e-9, since derived ones (x_in, from a sine) may differ in
    the last bits between machines."""
    return ['%s %r (now %r)' % (k, before[k], now[k])
            for k in sorted(set(before) & set(now))
            if not _same_value(before[k], now[k])]


def _same_value(a, b):
    """Whether two stored parameters (JSON values) are the same: floats to
    a relative 1e-9, lists item by item, anything else by equality."""
    if isinstance(a, float) or isinstance(b, float):
        return (isinstance(a, (int, float)) and isinstance(b, (int, float))
                and not isinstance(a, bool) and not isinstance(b, bool)
                and math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-12))
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(map(_same_value, a, b))
    return a == b


#: PySPH neighbour searches that segfault on the spillway scenes (measured
#: in stop 14, Cheng at dp = 0.008, in the first steps; the others ran)
CRASHING_NNPS = ('sfc', 'strat_sfc')


class SpillwayScene(Search2D, Application):
    """A spillway with a steady two-phase inflow and an outflow (module
    docstring). Subclasses set the class attributes below and
    :meth:`make_geometry`."""

    #: the case's name in results.json
    case = None
    default_dp = None
    default_q = None
    default_tf = 2.0
    #: normal depth of the air duct above the pseudo-bottom, in dc
    default_air_band = 1.6
    #: the warm start's layer on the chute (``--warm-start-film``)
    default_warm_start_film = 'skimming'
    #: depth of the reservoir (m)
    default_tank_depth = None
    #: DO of the inflow (mg/L) and saturation (mg/L)
    Cu = 0.0
    Cs = 10.48
    c0_water = 35.0
    #: None: the paper's B_air = B_water (docs/scenes.md: a softer air is
    #: not stable yet in these scenes)
    c0_air = None
    buffer_columns = 4
    plate_columns = 6
    outlet_columns = 5
    output_interval = 0.05

    # -- options --------------------------------------------------------------
    def add_user_options(self, group):
        group.add_argument('--dp', type=float, default=self.default_dp,
                           help='Particle spacing (m).')
        group.add_argument('--q', type=float, default=self.default_q,
                           help='Discharge per unit width (m^2/s).')
        group.add_argument('--air-band', dest='air_band', type=float,
                           default=None,
                           help='Depth of the air duct normal to the '
                           'pseudo-bottom (m); default the larger of %g dc '
                           'and dc/2 + 6 dp, or the reading\'s (Cheng\'s '
                           '--reading).' % self.default_air_band)
        group.add_argument('--tank-depth', dest='tank_depth', type=float,
                           default=self.default_tank_depth,
                           help='Depth of water in the reservoir (m).')
        group.add_argument('--downstream-length', dest='downstream_length',
                           type=float, default=None,
                           help='Length of the flat floor past the toe (m), '
                           'the outflow %d dp before its end; default the '
                           'geometry\'s (docs/geometry.md).'
                           % self.outlet_columns)
        group.add_argument('--air-inflow-speed', dest='air_inflow_speed',
                           type=float, default=None,
                           help='Speed of the air buffer at the inflow '
                           '(m/s); default that of the water, q/depth.')
        group.add_argument(
            '--air-outlet', dest='air_outlet',
            choices=['pressure', 'zero-gradient'], default='pressure',
            help='The air outlet past the toe: at the background pressure '
            '(the duct open to the atmosphere) or passing on the pressure '
            'inside (default: %(default)s; docs/scenes.md).')
        group.add_argument(
            '--water-outlet', dest='water_outlet',
            choices=['overfall', 'pressure', 'zero-gradient'],
            default='overfall',
            help='The water outlet past the toe: a free overfall (at the '
            'background pressure, leaving at least at the critical '
            'velocity of its depth), at the background pressure only, or '
            'passing on the pressure inside (default: %(default)s; '
            'docs/scenes.md).')
        add_bool_argument(group, 'warm-start', dest='warm_start',
                          default=True,
                          help='Start with water on the chute (a guess of '
                          'the steady flow) instead of a dry chute.')
        group.add_argument(
            '--warm-start-film', dest='warm_start_film',
            choices=['skimming', 'viscous'],
            default=self.default_warm_start_film,
            help='Depth of the warm start\'s layer on the chute: the '
            'uniform skimming flow of a stepped chute (friction factor '
            'f = 0.2) or the laminar film that the water\'s artificial '
            'viscosity nu = alpha h c0/8 carries q in (default: '
            '%(default)s; docs/scenes.md).')
        group.add_argument('--output-interval', dest='output_interval',
                           type=float, default=self.output_interval,
                           help='Time between output files (s).')
        group.add_argument('--continue', dest='continue_run',
                           action='store_true', default=False,
                           help='Continue the run in the output folder from '
                           'its last output file (a restart that keeps the '
                           'budgets); start afresh when there is none.')
        group.add_argument('--reset-wall-density', dest='reset_wall_density',
                           action='store_true', default=False,
                           help='At a restart, set the walls\' density back '
                           'to its value at a start (to continue a run made '
                           'before the outlet buffers ran out of the walls\' '
                           'reach, docs/validation.md); a fresh start has it '
                           'so already.')
        group.add_argument('--average-from', dest='average_from', type=float,
                           default=None,
                           help='Start of the time averages of the probes '
                           '(s); default: the last 40%% of the run.')
        self.add_search_option(group)

    def consume_user_options(self):
        o = self.options
        if getattr(o, 'with_opencl', False) or getattr(o, 'with_cuda', False):
            # The equations run there (tests/test_backends.py), but the
            # inflow, the outlets and the budgets move and count particles
            # in the host arrays (sphreaer_pysph/inflow.py), which a GPU run
            # does not refresh between outputs: it would run without
            # inflow and with wrong budgets, silently.
            raise InputError(
                'the spillway scenes run on the CPU only (serial, --openmp, '
                'mpirun): their inflow, outlets and budgets are not ported '
                'to --opencl/--cuda (docs/scenes.md)')
        require_positive('--q', o.q, 'm^2/s')
        require_positive('--dp', o.dp, 'm')
        require_positive('--tank-depth', o.tank_depth, 'm')
        # the outflow (outlet_columns dp before the floor's end) at least
        # 2 dp past the toe, so that the chute and the toe's probe are in
        # the fluid, not in the outlet buffers
        least_floor = (self.outlet_columns + 2)*o.dp
        if o.downstream_length is not None and \
                not least_floor - 1e-12 <= o.downstream_length < float('inf'):
            raise InputError(
                '--downstream-length must be >= %g m at dp = %g m (the '
                'outflow, %d dp before the floor\'s end, at least 2 dp past '
                'the toe) and finite, got %r' % (
                    least_floor, o.dp, self.outlet_columns,
                    o.downstream_length))
        extra = ({} if o.downstream_length is None else
                 dict(downstream_length=o.downstream_length))
        try:
            self.geometry = self.make_geometry(o.dp, o.q, o.tank_depth,
                                               **extra)
            self._surface = None      # of the initial pool, when needed
        except ValueError as exc:
            # the pool's head over the crest is set by q (1.5 dc)
            raise InputError('--tank-depth %g m at --q %g m^2/s: %s'
                             % (o.tank_depth, o.q, exc))
        dc = self.geometry.dc
        if o.dp > dc/MIN_PARTICLES_PER_DC:
            raise InputError(
                '--dp %g m is too coarse for q = %g m^2/s: the critical depth '
                'dc = %.4f m needs dp <= dc/%g = %.4f m (several particles '
                'across the flow)' % (o.dp, o.q, dc, MIN_PARTICLES_PER_DC,
                                      dc/MIN_PARTICLES_PER_DC))
        # the chute flow is <= dc/2 deep; above it >= 3 dp (> 2h) of air
        least = 0.5*dc + 3*o.dp
        self.air_band = (max(self.default_air_band*dc, 0.5*dc + 6*o.dp)
                         if o.air_band is None else o.air_band)
        if o.warm_start and o.warm_start_film == 'viscous' and \
                not self.scheme.alpha > 0:
            raise InputError(
                '--warm-start-film viscous needs --alpha > 0: its film is '
                'the laminar film of the artificial viscosity, none at '
                'alpha = 0 (docs/scenes.md, Warm start); use '
                '--warm-start-film skimming or --no-warm-start')
        if o.warm_start and o.warm_start_film == 'viscous':
            # the viscous film is the flow's depth, not dc/2
            least = max(least, self.warm_start_depth() + 3*o.dp)
        if not self.air_band >= least:
            raise InputError('--air-band must be >= %.4f m (dc/2, or the '
                             'viscous warm start\'s film, + 3 dp), got %r'
                             % (least, self.air_band))
        require_positive('--output-interval', o.output_interval, 's')
        # PySPH's --pfreq would replace the scenes' own (no iteration-count
        # outputs: configure_scheme) and divides by it at every step
        check_solver_options(o)
        self.dp = o.dp
        self.q = o.q
        try:
            self.lid = duct_lid(self.geometry, self.air_band,
                                x_from=self.geometry.x_start -
                                self.buffer_length - 3*o.dp)
        except ValueError as exc:
            raise InputError('--air-band %g m: %s' % (self.air_band, exc))
        if o.air_inflow_speed is not None and \
                not 0 <= o.air_inflow_speed < float('inf'):
            raise InputError('--air-inflow-speed must be >= 0 and finite '
                             '(m/s), got %r' % o.air_inflow_speed)
        self.final_time = o.final_time if o.final_time is not None \
            else self.default_tf
        require_positive('--tf', self.final_time, 's')
        # configure_scheme lists every output time: refuse a list no run
        # could write (each output a file of the whole particle set)
        if self.final_time/o.output_interval > MAX_OUTPUTS:
            raise InputError(
                '--output-interval %g s gives %.3g outputs over --tf %g s '
                '(at most %d)' % (o.output_interval,
                                  self.final_time/o.output_interval,
                                  self.final_time, MAX_OUTPUTS))
        if o.average_from is not None and not \
                0 <= o.average_from < self.final_time:
            raise InputError('--average-from must be in [0, tf = %g), got %r'
                             % (self.final_time, o.average_from))
        if getattr(o, 'nnps', 'll') in CRASHING_NNPS:
            raise InputError(
                '--nnps %s: PySPH 1.0b2\'s space-filling-curve searches '
                '(%s) crash these scenes with a segmentation fault; use the '
                'default ll, or sh, esh, strat_hash, tree, comp_tree, box, ci'
                % (o.nnps, ', '.join(CRASHING_NNPS)))
        if getattr(o, 'nnps', 'll') == 'gpu_octree':
            raise InputError('--nnps gpu_octree is a search of --opencl/'
                             '--cuda runs, which the spillway scenes do not '
                             'make; use the default ll (or sh, tree, ...)')
        default = self.scheme.default_kernel(2).__class__.__name__
        if getattr(o, 'kernel', None) not in (None, default):
            # the wall's layers, the buffers' lengths and the probes'
            # reach are the support of the paper's kernel (Section 2)
            raise InputError('--kernel %s: the spillway scenes use the '
                             'paper\'s %s kernel (Section 2), for whose '
                             'support their walls, buffers and probes are '
                             'sized'
                             % (o.kernel, default))
        if o.restart_file is not None or o.continue_run:
            from .scheme import _mpi_ranks
            ranks = _mpi_ranks()
            if ranks > 1:
                # PySPH 1.0b2 restores the solver's time, step and count on
                # rank 0 only ("FIXME: not tested" in Application.
                # _create_particles): the ranks' output steps and
                # collective calls would part ways
                raise InputError('--restart-file and --continue run on one '
                                 'MPI rank only (%d ranks here)' % ranks)
        if o.reset_wall_density and self.scheme.wall_pressure != 'dynamic':
            raise InputError('--reset-wall-density resets the continuity '
                             'density of --wall-pressure dynamic; walls '
                             'extrapolated from the fluid have none')
        # one read for the budgets' record and the particles' dp
        # (_check_restart_run), --continue's search included (PySPH reads
        # the file's arrays again)
        if o.continue_run and o.restart_file is None:
            o.restart_file, data = _last_restart(self.output_dir,
                                                 self.fname)
        else:
            data = (None if o.restart_file is None else
                    read_restart_file(o.restart_file))
        self.resume = (None if data is None else
                       restart_record(o.restart_file, data))
        self._restart_arrays = None if data is None else data['arrays']


    def make_geometry(self, dp, q, tank_depth, **kwargs):
        """The scene's :class:`geometry.SpillwayGeometry` (no back wall,
        tank_depth > 0; ``kwargs``, e.g. downstream_length, go to the
        geometry); a ValueError for an impossible one becomes an
        InputError naming --tank-depth and --q."""
        raise NotImplementedError

    # -- scheme ---------------------------------------------------------------
    def create_scheme(self):
        return ReaerationScheme(
            water='water', air='air', solids=['wall'],
            water_buffers=['inlet', 'outlet'],
            air_buffers=['air_inlet', 'air_outlet'], dim=2,
            dp=self.default_dp, c0_water=self.c0_water, c0_air=self.c0_air,
            Cs=self.Cs)

    def configure_scheme(self):
        s = self.scheme
        s.configure(dp=self.dp)
        tf = self.default_tf
        dt_out = self.options.output_interval
        s.configure_solver(tf=tf, pfreq=10**9, output_at_times=list(
            np.arange(dt_out, self.final_time + 0.5*dt_out, dt_out)))

    # -- particles ------------------------------------------------------------
    @property
    def buffer_length(self):
        return self.buffer_columns*self.dp

    @property
    def outlet_length(self):
        return self.outlet_columns*self.dp

    @property
    def x_out(self):
        return self.geometry.x_end - self.outlet_length

    @property
    def outlet_run_out(self):
        """How far the outlet buffers run on past the end of the floor:
        the kernel's support, rounded up to whole dp (inflow module)."""
        support = self.scheme.default_kernel(2).radius_scale*self.scheme.hdx
        return math.ceil(support)*self.dp

    @property
    def inflow_rows(self):
        """Rows of the water buffer: the lattice rows (y = (j + 1/2) dp)
        from dp/2 above the reservoir floor up to the pool level."""
        g, dp = self.geometry, self.dp
        j0 = np.ceil((g.reservoir_floor + 0.5*dp)/dp - 0.5 - 1e-9)
        j1 = np.floor(g.pool_level/dp - 0.5 + 1e-9)
        return int(j1 - j0 + 1)

    @property
    def inflow_depth(self):
        """The depth the water buffer carries: its rows times dp (not
        the pool level less the floor, up to 4 % more at dp = 0.004)."""
        return self.inflow_rows*self.dp

    @property
    def inflow_velocity(self):
        """U = q / (rows dp): each particle carries rho0 dp^2, so the
        buffer feeds exactly rho0 q."""
        return self.q/self.inflow_depth

    def _hydrostatic_density(self, y):
        """The water's density at height y of the initial pool.
        Hydrostatic pressure from the top row of water particles, where it
        equals the air's p_b: with the depth from the pool level the top
        row would stand 0.5 rho g dp above the air, which pushes a soft air
        off the surface (measured: a gap of 2.5 dp in 10 ms)."""
        s = self.scheme
        if getattr(self, '_surface', None) is None:
            self._surface = self.geometry.water_points()[1].max()
        return hydrostatic_water_density(
            s, np.maximum(self._surface - y, 0.0), -s.gy)

    def initial_wall_density(self, x, y):
        """The walls' density at a start: hydrostatic under the initial
        pool, rho0 elsewhere."""
        return np.where(np.asarray(x) <= self.geometry.water_x_end + 1e-12,
                        self._hydrostatic_density(np.asarray(y)),
                        self.scheme.rho0_water)

    def _check_restart_folder(self):
        """Refuse a restart among outputs of the same run after its step
        (not in read_info, which parses the options again after a run)."""
        if self.resume is None:
            return
        step = self.resume['record']['step']
        later = later_outputs(self.output_dir, self.fname, step)
        if later:
            blown = read_blow_up(self.output_dir)
            why = ('' if blown is None else
                   ' (the last is the blow-up dump of step %d: the run '
                   'would blow up there again unless its options changed)'
                   % blown['step'])
            raise InputError(
                '--restart-file %s: %s already holds %d output(s) after its '
                'step %d (%s ...)%s, which would mix with the new ones in '
                'the averages; restart into another folder (-d) or move '
                'them away' % (self.options.restart_file, self.output_dir,
                               len(later), step,
                               os.path.basename(later[0]), why))

    def _check_restart_run(self):
        """Refuse a restart that the options do not fit: a restart file
        whose particles were made at another dp (their h), and a restart
        in the run's own folder (--continue) whose physics differ from
        those that the segment it continues stored in flow_budget.json (a
        run made of segments with different models is no run; to change
        them, restart from the file into another folder, whose results.json
        lists each segment's)."""
        if self.resume is None:
            return
        restart = self.options.restart_file
        arrays = self._restart_arrays
        # the walls are never empty; h = hdx dp on every array
        pa = arrays.get('wall', arrays.get('water'))
        if pa is None or pa.get_number_of_particles() == 0:
            raise InputError('--restart-file %s: no wall or water particles, '
                             'not an output of a spillway scene' % restart)
        h, hdx = float(np.median(pa.get('h'))), self.scheme.hdx
        if not abs(h - hdx*self.dp) <= 1e-6*hdx*self.dp:
            raise InputError(
                '--restart-file %s: its particles have h = %.6g m (dp = '
                '%.6g m at hdx = %g), not this run\'s %.6g m (--dp %g); '
                'give the run\'s --dp' % (restart, h, h/hdx, hdx,
                                          hdx*self.dp, self.dp))
        same_run = os.path.realpath(os.path.dirname(restart)) == \
            os.path.realpath(self.output_dir)
        step = self.resume['record']['step']
        covering = [seg for seg in self.resume.get('segments') or []
                    if seg.get('from_step', 0) <= step]
        before = covering[-1].get('parameters') if covering else None
        if not same_run or before is None:   # None: recorded before stop 43
            return
        changed = changed_parameters(before, self.physics())
        if changed:
            flag = ('--continue' if self.options.continue_run else
                    '--restart-file %s' % restart)
            raise InputError(
                '%s in %s: the run was made with %s; continue it with its '
                'own options (flow_budget.json\'s segments hold its '
                'commands), or restart from the file into another folder '
                '(-d NEW --restart-file FILE, the file outside NEW)'
                % (flag, self.output_dir, ', '.join(changed)))

    def _create_particles(self, particle_factory, *args, **kw):
        self._check_restart_folder()
        self._check_restart_run()
        self._restart_arrays = None     # PySPH reads the file's own
        super(SpillwayScene, self)._create_particles(particle_factory, *args,
                                                     **kw)
        if self.options.restart_file is not None:
            # PySPH loads a restart file's arrays with the properties of the
            # model that wrote it; an option that adds equations at the
            # restart (--wall-relaxation) needs theirs too.
            self.scheme.setup_properties(self.particles, clean=False)

    def create_particles(self):
        g, s, dp = self.geometry, self.scheme, self.dp
        hdx, layers = s.hdx, g.layers
        buf = self.buffer_length
        x0, floor, pool = g.x_start, g.reservoir_floor, g.pool_level
        lid = self.lid
        U = self.inflow_velocity

        # the fluid lattice: that of geometry.fluid_points, origin (x0, 0)
        xw, yw = g.water_points()
        water_rho = self._hydrostatic_density

        xf, yf = g.fluid_points()
        in_duct = lid.signed_distance(xf, yf) >= 0.5*dp*(1 - 1e-9)
        air_mask = ~g.water_mask(xf, yf) & in_duct
        uw, vw = np.zeros_like(xw), np.zeros_like(xw)
        rw = water_rho(yw)
        if self.options.warm_start:
            chute, uc, vc = self.warm_start_water(xf, yf)
            chute &= air_mask & (xf < self.x_out)
            air_mask &= ~chute
            xw, yw = np.concatenate([xw, xf[chute]]), \
                np.concatenate([yw, yf[chute]])
            uw = np.concatenate([uw, uc[chute]])
            vw = np.concatenate([vw, vc[chute]])
            rw = np.concatenate([rw, np.full(chute.sum(), s.rho0_water)])
        water = make_phase('water', xw, yw, rho=rw, dp=dp, hdx=hdx,
                           rho0=s.rho0_water, u=uw, v=vw)

        xb, yb = cell_lattice(x0 - buf, x0, floor, lid.elevation(x0), dp,
                              origin=(x0, 0.0))
        xb, yb = xb[yb >= floor + 0.5*dp*(1 - 1e-9)], \
            yb[yb >= floor + 0.5*dp*(1 - 1e-9)]
        wet = yb <= pool + 1e-12
        # The splitter plate: one row of wall particles on the lattice row
        # above the water's top row, from the upstream end of the buffers
        # to plate_columns into the reservoir. The water enters under it,
        # the air over it, and the free surface begins downstream of the
        # frozen buffers (without it the corner where the two buffers and
        # the two moving phases met went unstable: docs/scenes.md).
        y_plate = yb[wet].max() + dp
        x_plate = x0 + (np.arange(-int(round(buf/dp)) - 3,
                                  self.plate_columns) + 0.5)*dp
        on_plate_row = np.abs(yf - y_plate) < 0.5*dp
        keep_air = air_mask & ~(on_plate_row & (xf < x_plate.max() +
                                                 0.5*dp))
        air = make_phase('air', xf[keep_air], yf[keep_air], rho=s.rho0_air,
                         dp=dp, hdx=hdx, rho0=s.rho0_air)
        below_lid = lid.signed_distance(xb, yb) >= 0.5*dp*(1 - 1e-9)
        inlet = make_phase('inlet', xb[wet], yb[wet], rho=water_rho(yb[wet]),
                           dp=dp, hdx=hdx, rho0=s.rho0_water, u=U)
        dry = (yb > y_plate + 0.5*dp) & below_lid
        Ua = U if self.options.air_inflow_speed is None \
            else self.options.air_inflow_speed
        air_inlet = make_phase('air_inlet', xb[dry], yb[dry], rho=s.rho0_air,
                               dp=dp, hdx=hdx, rho0=s.rho0_air, u=Ua)
        outlet = make_phase('outlet', [], [], rho=s.rho0_water, dp=dp,
                            hdx=hdx, rho0=s.rho0_water)
        air_outlet = make_phase('air_outlet', [], [], rho=s.rho0_air, dp=dp,
                                hdx=hdx, rho0=s.rho0_air)

        xs, ys = g.wall_points()
        # the reservoir floor continued under the inflow buffer
        i = np.arange(int(round(buf/dp)) + layers + 1)
        k = np.arange(layers)
        xe, ye = np.meshgrid(x0 - (i + 0.5)*dp, floor - (k + 0.5)*dp,
                             indexing='ij')
        xl, yl, _ = lid.wall_points(dp, layers)
        xs = np.concatenate([xs, xe.ravel(), xl, x_plate])
        ys = np.concatenate([ys, ye.ravel(), yl,
                             np.full(x_plate.size, y_plate)])
        wall = make_phase('wall', xs, ys, dp=dp, hdx=hdx, rho0=s.rho0_water,
                          rho=self.initial_wall_density(xs, ys))
        particles = [water, inlet, outlet, air, air_inlet, air_outlet, wall]
        s.setup_properties(particles)
        for pa in (water, inlet, outlet):
            if 'C' in pa.properties:
                pa.C[:] = self.Cu
            if 'C_t' in pa.properties:
                pa.C_t[:] = self.Cu
        return particles

    #: Darcy friction factor of a skimming flow on steps (Chanson 2002,
    #: "The hydraulics of stepped chutes and spillways": f ~ 0.2), for the
    #: velocity of the warm start
    friction_factor = 0.2

    def warm_start_depth(self):
        """Depth d_u of the warm start's uniform flow on the chute (m).

        ``skimming``: Darcy-Weisbach with the friction factor f of a
        skimming flow, d_u = (f q^2/(8 g sin a))^(1/3). ``viscous``: the
        laminar film of a fluid with the kinematic viscosity that the
        water's artificial viscosity stands for in 2-D, nu = alpha h c0/8
        (Monaghan 2005), q = g sin a d^3/(3 nu), so
        d_u = (3 nu q/(g sin a))^(1/3): the film the model itself carries q
        in when the artificial viscosity is its brake (docs/validation.md,
        "Why the two-phase chute flow slows")."""
        s, o = self.scheme, self.options
        a = np.radians(self.geometry.chute_angle)
        g_slope = -s.gy*np.sin(a)
        if o.warm_start_film == 'viscous':
            # o.dp: the scheme gets its dp (and h0) only in configure_scheme
            nu = s.alpha*s.hdx*o.dp*s.c0_water/8.0
            return (3.0*nu*o.q/g_slope)**(1.0/3.0)
        return (self.friction_factor*o.q*o.q/(8.0*g_slope))**(1.0/3.0)

    def warm_start_water(self, x, y):
        """The water of the warm start at the fluid points (x, y): a layer
        over the crest and down the chute carrying q, with the step cavities
        full and at rest. Its speed is the smaller of the frictionless
        V = sqrt(Uc^2 + 2 g (z_crest - z)) and the uniform-flow velocity
        q/d_u (:meth:`warm_start_depth`); its depth q/V, normal to
        the pseudo-bottom on the chute and to the solid over the crest;
        its direction along the pseudo-bottom on the chute, along the solid
        over the crest and horizontal past the toe. Returns (mask, u, v).
        A guess that only has to be closer to the steady flow than a dry
        chute (docs/scenes.md)."""
        g, q, grav = self.geometry, self.q, -self.scheme.gy
        a = np.radians(g.chute_angle)
        d_u = self.warm_start_depth()
        z = g.surface(x)
        V = np.minimum(np.sqrt(g.Uc**2 + 2.0*grav*np.maximum(
            g.crest_elevation - z, 0.0)), q/d_u)
        depth = q/V
        x0, y0 = g.chute_start
        xt = g.toe[0]
        on_chute = (x >= x0) & (x <= xt)
        over_crest = (x > g.water_x_end) & (x < x0)
        past_toe = x > xt
        above_pb = (y - g.pseudo_bottom(x))*np.cos(a)
        layer = np.where(on_chute, above_pb, g.signed_distance(x, y))
        mask = (x > g.water_x_end) & (layer <= depth)
        cavity = on_chute & (above_pb < 0.0)
        # direction of the flow
        eps = 0.5*self.dp
        slope = (g.surface(x + eps) - g.surface(x - eps))/(2*eps)
        tx = np.where(on_chute, np.cos(a),
                      np.where(over_crest, 1.0/np.sqrt(1 + slope**2), 1.0))
        ty = np.where(on_chute, -np.sin(a),
                      np.where(over_crest, slope/np.sqrt(1 + slope**2), 0.0))
        speed = np.where(cavity, 0.0, V)
        tx = np.where(past_toe, 1.0, tx)
        ty = np.where(past_toe, 0.0, ty)
        return mask, speed*tx, speed*ty

    # -- tools ----------------------------------------------------------------
    def create_tools(self):
        g = self.geometry
        outflow = {'water': 'outlet'}
        inflow = {'inlet': 'water'}
        s = self.scheme
        pressure_outlets = {}
        if self.options.water_outlet in ('pressure', 'overfall'):
            pressure_outlets['water'] = dict(
                rho0=s.rho0_water, p_b=s.background_pressure, c=s.c0_water)
            if self.options.water_outlet == 'overfall':
                pressure_outlets['water']['g'] = -s.gy
        if self.scheme.air_phase:
            outflow['air'] = 'air_outlet'
            inflow['air_inlet'] = 'air'
            if self.options.air_outlet == 'pressure':
                pressure_outlets['air'] = dict(
                    rho0=s.rho0_air, p_b=s.background_pressure, c=s.c_air)
        self.flow = FlowBoundaries(
            self.particles, inflow=inflow, x_in=g.x_start,
            buffer_length=self.buffer_length, x_out=self.x_out,
            outflow=outflow, outlet_length=self.outlet_length,
            pressure_outlets=pressure_outlets, run_out=self.outlet_run_out,
            # the scenes' budgets are RunRecord's; FlowBoundaries' own
            # history (its discharge()) need not grow by a row a step
            history_every=200)
        xmin, xmax, ymin, ymax = g.bounds(layers=g.layers)
        guard = BlowUpGuard(self.solver, bounds=(
            xmin - self.buffer_length, xmax, ymin, ymax),
            dt_reference=self.scheme.get_timestep())
        self.record = RunRecord(self, self.flow, resume=self.resume)
        if self.options.restart_file is not None and \
                self.scheme.stores_rates(self.particles) and \
                not self.options.reset_wall_density:
            self.solver.integrator.use_stored_accelerations = True
        if self.options.reset_wall_density and \
                self.options.restart_file is not None:
            wall = dict((pa.name, pa) for pa in self.particles)['wall']
            wall.rho[:] = self.initial_wall_density(wall.x, wall.y)
            wall.rho0[:] = wall.rho
        return [guard, self.flow, self.record]

    # -- results ------------------------------------------------------------
    def parameters(self):
        """Everything that defines the run, for results.json."""
        s = self.scheme
        names = ['dp', 'hdx', 'rho0_water', 'rho0_air', 'gamma_water',
                 'gamma_air', 'c0_water', 'c_air', 'B', 'B_air',
                 'background_pressure', 'cohesion', 'cohesion_form',
                 'alpha', 'alpha_air',
                 'beta', 'xsph_eps', 'pressure_form', 'water_continuity',
                 'wall_pressure', 'wall_relaxation', 'density_diffusion',
                 'air_shifting', 'air_phase', 'oxygen',
                 'hydrodynamics', 'D_mol', 'Cs', 'theta', 'sigma_t',
                 'schmidt_K', 'tracer_thetas',
                 'turbulent_diffusion', 'cfl']
        p = dict((n, getattr(s, n)) for n in names)
        p.update(q=self.q, air_band=self.air_band,
                 warm_start=bool(self.options.warm_start),
                 warm_start_film=self.options.warm_start_film,
                 reset_wall_density=bool(self.options.reset_wall_density),
                 air_outlet=self.options.air_outlet,
                 water_outlet=self.options.water_outlet,
                 tank_depth=self.options.tank_depth,
                 inflow_depth=self.inflow_depth, Cu=self.Cu,
                 inflow_velocity=self.inflow_velocity,
                 air_inflow_speed=(self.inflow_velocity
                                   if self.options.air_inflow_speed is None
                                   else self.options.air_inflow_speed),
                 output_interval=self.options.output_interval,
                 downstream_length=self.geometry.downstream_length,
                 x_in=self.geometry.x_start, x_out=self.x_out,
                 outlet_length=self.outlet_length,
                 outlet_run_out=self.outlet_run_out,
                 openmp=self._uses_openmp(),
                 neighbour_search=('linked_list_2d'
                                   if search_2d_wanted(self.options, 2)
                                   else self.options.nnps))
        return p

    def physics(self):
        """The parameters that define what the run computes (those of
        :meth:`parameters` less RUN_CONTROL), as flow_budget.json stores
        them (through JSON, so that they compare with a stored set)."""
        p = self.parameters()
        return json.loads(json.dumps(dict(
            (k, v) for k, v in p.items() if k not in RUN_CONTROL)))

    def _uses_openmp(self):
        """Whether the run asked for OpenMP: compyle's ``--openmp`` (dest
        ``openmp``) unless PySPH's ``--no-openmp`` (dest ``with_openmp``,
        None when not given) overrides it. Until stop 40 results.json read
        ``with_openmp`` alone and said False for every run; the records'
        commands say which ran with ``--openmp``."""
        if getattr(self.options, 'with_openmp', None) is not None:
            return bool(self.options.with_openmp)
        return bool(getattr(self.options, 'openmp', False))

    # -- post-processing ----------------------------------------------------
    def post_process(self, info_fname):
        """results.json and the plots of the run in its output folder, from
        its output files and ``flow_budget.json`` (docs/results.md)."""
        from pysph.solver.utils import load
        from . import probes
        if self.rank > 0:       # rank 0 writes the (gathered) output files
            return None
        self.read_info(info_fname)
        self._saved_budget = None   # the run may have gone on since
        # read_info's consume read a --continue run's restart file for the
        # restart checks, which a report does not make
        self._restart_arrays = None
        if len(self.output_files) == 0:
            return None
        # an output cut short when the run was killed (as --continue skips
        # it, later_outputs) is left out and named, not a crash
        data, skipped = [], []
        for f in self.output_files:
            try:
                data.append(load(f))
            except (OSError, KeyError, ValueError, RuntimeError) as e:
                skipped.append(os.path.basename(f))
                print('sphreaer: %s: unreadable output left out (%s)' % (
                    f, e), file=sys.stderr)
        if not data:
            return None
        times = np.array([d['solver_data']['t'] for d in data])
        # the run starts at t = 0 even when this folder holds only the
        # outputs after a restart
        window = probes.averaging_window(times, self.options.average_from,
                                         t_start=0.0)
        if len(window) == 0:    # an interrupted run, stopped before it
            window = np.array([len(times) - 1])
        arrays = [d['arrays'] for d in data]
        results = dict(case=self.case, parameters=self.parameters(),
                       commit=self._run_commit(), command=self._command(),
                       output_dir=os.path.abspath(self.output_dir),
                       t_end=float(times[-1]),
                       averaging=dict(t_from=float(times[window[0]]),
                                      t_to=float(times[-1]),
                                      samples=int(len(window))))
        if skipped:
            results['skipped_outputs'] = skipped
        blow_up = read_blow_up(self.output_dir)
        if blow_up is not None:     # its last output is the blown-up state
            results['blow_up'] = blow_up
        results['segments'] = self._budget_file().get('segments')
        results.update(self._run_numbers(data))
        results['budgets'] = self._budgets(arrays)
        results['discharge'] = self._discharges(arrays, times, window)
        results['mach'] = self._mach(arrays, times)
        results.update(self.case_results(arrays, times, window))
        tracers = self.tracer_results(arrays, times, window)
        if tracers:
            results['tracers'] = tracers
        path = os.path.join(self.output_dir, 'results.json')
        with open(path, 'w') as f:
            json.dump(_jsonable(results), f, indent=1)
        self.plot_snapshot(arrays[-1], times[-1])
        self.case_plots(results)
        return results

    def _mach(self, arrays, times):
        """Eq. (11) on the run: the water's largest speed over the
        folder's outputs, its Mach number against the run's c0_water (the
        paper's bound: 0.1) and the c0 that eq. (11) gives for it and the
        pool's depth (pool level less the reservoir floor)."""
        # a blown-up run's last output may hold non-finite speeds (the
        # guard's dump, docs/stability.md): the largest finite one counts
        top = []
        for a in arrays:
            water = a.get('water')
            n = 0 if water is None else water.get_number_of_particles()
            speed = (np.hypot(water.get('u'), water.get('v')) if n else
                     np.zeros(0))
            speed = speed[np.isfinite(speed)]
            top.append(speed.max() if len(speed) else -1.0)
        k = int(np.argmax(top))
        if top[k] < 0:      # no water in any output
            return None
        u_max = float(top[k])
        g = self.geometry
        depth = float(g.pool_level - g.reservoir_floor)
        c0 = self.scheme.c0_water
        return dict(u_max=u_max, t=float(times[k]), c0_water=c0,
                    mach=u_max/c0, depth=depth,
                    c0_eq11=reference_sound_speed(u_max, depth,
                                                  g=abs(self.scheme.gy)))

    def case_results(self, arrays, times, window):
        """The case's probe values (a dict merged into results.json)."""
        return {}

    def tracer_results(self, arrays, times, window):
        """The case's probe values at each theta of the run's DO tracers
        (``--tracer-thetas``, oxygen.DOTracers): :meth:`case_results` with
        the water's C taken from the tracer's column, as a run at that
        theta would have it. A list of dicts with ``theta`` first; [] for
        a run without tracers."""
        water = arrays[-1].get(self.scheme.water)
        if water is None or 'theta_t' not in water.constants:
            return []
        thetas = [float(t) for t in getattr(water, 'theta_t')]
        carriers = [pa for a in arrays for pa in a.values()
                    if 'C_t' in pa.properties and 'C' in pa.properties]
        saved = [pa.get('C').copy() for pa in carriers]
        out = []
        try:
            for k, theta in enumerate(thetas):
                for pa in carriers:
                    n = pa.get_number_of_particles()
                    pa.get_carray('C').get_npy_array()[:n] = \
                        pa.get('C_t').reshape(n, len(thetas))[:, k]
                out.append(dict(theta=theta, **self.case_results(
                    arrays, times, window)))
        finally:
            for pa, C in zip(carriers, saved):
                pa.get_carray('C').get_npy_array()[:len(C)] = C
        return out

    def case_plots(self, results):
        """The case's PNG plots."""

    def _command(self):
        args = getattr(self, 'args', None) or []
        return 'sphreaer run %s %s' % (self.fname, ' '.join(args))

    def _run_commit(self):
        """The commit the run was made with (from flow_budget.json; a
        restarted run made with other code lists each, 'A + B'), or the
        current one marked as such for a run that wrote none."""
        saved = self._budget_file()
        commits = [seg['commit'] for seg in saved.get('segments', [])
                   if seg.get('commit')] or \
            ([saved['commit']] if saved.get('commit') else [])
        if commits:
            return ' + '.join(c for k, c in enumerate(commits)
                              if c not in commits[:k])
        current = git_commit()
        return None if current is None else 'report-time ' + current

    def _budget_file(self):
        """flow_budget.json of the output folder ({} when there is none),
        read once per post-processing."""
        cached = getattr(self, '_saved_budget', None)
        if cached is not None:
            return cached
        path = os.path.join(self.output_dir, BUDGET_FILE)
        if not os.path.exists(path):
            return {}
        with open(path) as f:
            self._saved_budget = json.load(f)
        return self._saved_budget

    def _budget_history(self):
        return self._budget_file().get('history', [])

    def _run_numbers(self, data):
        h = self._budget_history()
        last = h[-1] if h else {}
        return dict(steps=int(data[-1]['solver_data'].get('count', 0)),
                    particle_steps=last.get('particle_steps'),
                    wall_time=last.get('wall_time'),
                    cpu_time=last.get('cpu_time'),
                    cpu_from_step=last.get('cpu_from_step'),
                    particles_initial=dict(
                        (n, int(pa.get_number_of_particles()))
                        for n, pa in data[0]['arrays'].items()),
                    particles_final=dict(
                        (n, int(pa.get_number_of_particles()))
                        for n, pa in data[-1]['arrays'].items()))

    def _budgets(self, arrays):
        """Water mass (kg/m) and DO content (mg/m): in, out, stored
        change and the closure in - out - back - stored change, at the last
        budget record (the last output when the run finished)."""
        saved = self._budget_file()
        h = saved.get('history', [])
        # the contents at t = 0 (from the first output file for a record
        # without them: that of a run that was never restarted)
        initial = saved.get('initial') or {}
        first = arrays[0]
        out = {}
        if not h:
            return out
        last = h[-1]
        for phase in ('water', 'air'):
            if phase not in last['mass_in']:
                continue
            m0 = initial.get('stored', {}).get(phase)
            if m0 is None:
                m0 = float(np.sum(first[phase].get('m')))
            stored = last['stored'][phase] - m0
            back = last.get('mass_back', {}).get(phase, 0.0)
            out[phase] = dict(mass_in=last['mass_in'][phase],
                              mass_out=last['mass_out'][phase],
                              mass_back=back, stored_change=stored,
                              closure=last['mass_in'][phase] -
                              last['mass_out'][phase] - back - stored,
                              t=last['t'])
        w = first['water']
        if 'C' in w.properties and last.get('do_stored') is not None:
            do0 = initial.get('do_stored')
            if do0 is None:
                do0 = 1e3*float(np.sum(w.get('m')*w.get('C')/w.get('rho')))
            stored = last['do_stored'] - do0
            source = last.get('do_source')
            # None for a record from before the exchange was metered
            # (its closure holds the exchange)
            exchange = last.get('do_exchange')
            out['do'] = dict(do_in=last['do_in'], do_out=last['do_out'],
                             source=source, exchange=exchange,
                             stored_change=stored,
                             closure=None if source is None else
                             last['do_in'] + source + (exchange or 0.0) -
                             last['do_out'] - stored,
                             units='mg per m of width', t=last['t'])
        return out

    def _discharges(self, arrays, times, window):
        """Time-averaged discharge over the crest (box-filtered flux through
        the vertical section there) and at the outflow (slope of the water
        mass crossing x_out), against q."""
        from . import probes
        x_crest = self.crest_section()
        qc = [probes.section_discharge(arrays[i], x_crest, 4*self.dp)
              for i in window]
        out = dict(q=self.q, x_crest=x_crest,
                   crest=float(np.mean(qc)) if qc else None)
        if out['crest'] is not None:
            out['crest_error'] = out['crest']/self.q - 1.0
        h = self._budget_history()
        # the window's budget records only: an interrupted run's go on
        # past its last output (every 200 steps)
        t0, t1 = times[window[0]], times[window[-1]]
        tw = [(r['t'], r['mass_out']['water']) for r in h
              if t0 <= r['t'] <= t1*(1 + 1e-12)]
        if len(tw) >= 3:
            t, m = np.array(tw).T
            out['outflow'] = float(np.polyfit(t, m, 1)[0] /
                                   self.scheme.rho0_water)
            out['outflow_error'] = out['outflow']/self.q - 1.0
        if len(window) >= 3 and h:
            # the crest's flux again, by conservation of the water
            # upstream of it: tells a filling reservoir from a biased probe
            ht = np.array([r['t'] for r in h])
            fed = np.array([r['mass_in']['water'] -
                            r.get('mass_back', {}).get('water', 0.0)
                            for r in h])
            tw = times[window]
            out['crest_from_storage'] = probes.discharge_from_storage(
                tw, np.interp(tw, ht, fed),
                [probes.water_upstream(arrays[i], x_crest) for i in window],
                self.scheme.rho0_water)
            out['crest_from_storage_error'] = \
                out['crest_from_storage']/self.q - 1.0
        return out

    def crest_section(self):
        """x of the section where the discharge over the crest is measured."""
        return 0.0

    def plot_snapshot(self, arrays, t):
        """Particles of the last output coloured by phase, and the water
        by DO: snapshot.png."""
        import matplotlib
        matplotlib.use('Agg')
        from matplotlib import pyplot as plt
        has_do = 'C' in arrays['water'].properties
        fig, axes = plt.subplots(1 + has_do, 1, figsize=(10, 5*(1 + has_do)),
                                 squeeze=False)
        size = 0.5
        ax = axes[0, 0]
        for name, colour in (('wall', 'k'), ('air', '#9ecae1'),
                             ('water', '#08519c'), ('inlet', '#74c476'),
                             ('air_inlet', '#c7e9c0'), ('outlet', '#fd8d3c'),
                             ('air_outlet', '#fdd0a2')):
            pa = arrays.get(name)
            if pa is not None and pa.get_number_of_particles():
                ax.scatter(pa.get('x'), pa.get('y'), s=size, c=colour,
                           label=name, linewidths=0)
        ax.set_aspect('equal')
        ax.set_title('%s, t = %.3f s: phases' % (self.case, t))
        ax.legend(markerscale=8, fontsize=7, loc='upper right')
        if has_do:
            ax = axes[1, 0]
            wall = arrays['wall']
            ax.scatter(wall.get('x'), wall.get('y'), s=size, c='k',
                       linewidths=0)
            w = arrays['water']
            sc = ax.scatter(w.get('x'), w.get('y'), s=size, c=w.get('C'),
                            cmap='viridis', vmin=self.Cu,
                            vmax=self.scheme.Cs, linewidths=0)
            fig.colorbar(sc, ax=ax, label='DO (mg/L)')
            ax.set_aspect('equal')
            ax.set_title('DO in the water')
        fig.tight_layout()
        fig.savefig(os.path.join(self.output_dir, 'snapshot.png'), dpi=130)
        plt.close(fig)


def _jsonable(obj):
    """NumPy scalars and arrays as plain Python, NaN as None."""
    if isinstance(obj, dict):
        return dict((k, _jsonable(v)) for k, v in obj.items())
    if isinstance(obj, (list, tuple)):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _jsonable(obj.tolist())
    if isinstance(obj, (np.floating, float)):
        v = float(obj)
        return v if np.isfinite(v) else None
    if isinstance(obj, (np.integer,)):
        return int(obj)
    if isinstance(obj, np.bool_):
        return bool(obj)
    return obj
