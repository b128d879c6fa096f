"""Run one of the test scenes as a script, for the MPI tests
(tests/test_mpi.py), which start it with and without ``mpirun``::

    python tests/mpi_apps.py dam_break_do -d OUT [PySPH/scene options]
    python tests/mpi_apps.py channel -d OUT [options]

The output file prefix is the scene's name. After the run, rank 0 writes
``OUT/budget.json`` with the run's size and, for ``channel``, the water
budget of the flow boundaries summed over all ranks
(:meth:`FlowBoundaries.budget`, :meth:`FlowBoundaries.discharge`).
"""
import json
import os
import sys

from pysph.solver.tools import Tool
from pysph.solver.utils import get_files

from do_apps import DamBreakDO
from flow_apps import Channel


class InletCount(Tool):
    """The fewest and most inflow-buffer particles this rank owned after
    any step."""

    def __init__(self, inlet):
        self.inlet = inlet
        self.least = None
        self.most = 0

    def post_step(self, solver):
        n = self.inlet.get_number_of_particles(real=True)
        self.least = n if self.least is None else min(self.least, n)
        self.most = max(self.most, n)


class ChannelCounted(Channel):
    def create_tools(self):
        tools = super().create_tools()
        inlet = [pa for pa in self.particles if pa.name == 'inlet'][0]
        self.inlet_count = InletCount(inlet)
        return tools + [self.inlet_count]


SCENES = {'dam_break_do': DamBreakDO, 'channel': ChannelCounted}


def gather(app, value):
    return app.comm.gather(value, root=0) if app.num_procs > 1 else [value]


def main(argv):
    name, args = argv[0], argv[1:]
    app = SCENES[name](fname=name)
    app.run(args)
    result = {'size': app.num_procs}
    flow = getattr(app, 'flow', None)
    if flow is not None:
        # Collective: every rank takes part; only rank 0 writes.
        result.update(flow.budget())
        # Mean discharges in and out after t = 0.1 s (collective).
        result['discharge'] = list(flow.discharge(0.1))
        # Per rank: particles fed, and the fewest/most buffer particles
        # owned after a step.
        result['local_count_in'] = gather(app, flow.count_in)
        result['local_inlet_least'] = gather(app, app.inlet_count.least)
        result['local_inlet_most'] = gather(app, app.inlet_count.most)
    if app.rank == 0:
        result['files'] = [os.path.basename(f)
                           for f in get_files(app.output_dir, name)]
        with open(os.path.join(app.output_dir, 'budget.json'), 'w') as f:
            json.dump(result, f, indent=1)


if __name__ == '__main__':
    main(sys.argv[1:])
