"""Inflow buffer and outflow: the discharge out matches the discharge in."""
import numpy as np
import pytest
from pysph.solver.utils import get_files, load

from flow_apps import Channel


def test_channel_discharge(tmp_path):
    """Water enters a channel at q = U H and falls off its end. The mass
    budget closes exactly (in - out = stored), the buffer feeds q, and once
    the flow is steady (after 1 s, 2.5 flow-throughs) the outflow matches q
    within 5% over the last 0.5 s."""
    app = Channel(fname='channel')
    app.run(['-d', str(tmp_path), '-q', '--openmp'])
    files = get_files(str(tmp_path))
    flow = app.flow
    first = load(files[0])['arrays']['water']
    last = load(files[-1])['arrays']['water']
    stored = np.sum(last.m) - np.sum(first.m)
    assert stored == pytest.approx(flow.mass_in['water'] - flow.mass_out['water'],
                                   abs=1e-9)
    q = app.U*app.H
    q_in, q_out = flow.discharge(1.0)
    assert q_in == pytest.approx(q, rel=0.02)
    assert q_out == pytest.approx(q, rel=0.05)
    # DO enters with the inflow's C and leaves with the outflow.
    assert flow.do_in > 0 and flow.do_out > 0
