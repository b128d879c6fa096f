"""Cheng's WES-crested stepped spillway: DO at seven points (Table 4, 5).

Cheng, X. "Experimental study of reaeration of stepped spillways" (2004)
and Cheng, X., Chen, Y. & Luo, L. "Numerical simulation of air-water
two-phase flow over stepped spillways", Sci. China E 49 (2006) 674-684;
the case of Wan et al., Water 2017, 9, 565, Section 5 (Tables 2-5): a WES
crest y = 0.0304 x^1.85 (cm) meeting a 1:0.75 chute at T = (0.4145,
0.2987) m, 40 steps 0.033 x 0.025 m, q = 0.0168 m^2/s as printed (read by
default as 0.168 m^2/s, whose critical depth is the text's hc = 0.14 m:
``--reading``), DO 1.29 mg/L at the crest, saturation 10.48 mg/L. The
experiment's DO at points 2..7 and r'' at the toe are Table 4 and Table 5.

The geometry is :class:`sphreaer_pysph.geometry.ChengSpillway`
(docs/geometry.md), the flow domain
:class:`sphreaer_pysph.spillway.SpillwayScene` (docs/scenes.md), the
monitoring points the data file
``sphreaer_pysph/data/cheng_points.json``. Writes results.json
(docs/results.md), do_profile.png and snapshot.png in the output folder.
"""
import os

import numpy as np

from sphreaer_pysph import probes
from sphreaer_pysph.geometry import ChengSpillway
from sphreaer_pysph.errors import InputError
from sphreaer_pysph.spillway import SpillwayScene


class ChengScene(SpillwayScene):
    case = 'cheng'
    default_dp = 0.004          # Table 3
    default_tf = 2.0
    #: Table 2's discharge is printed as q = 0.0168 m^2/s, but the text's
    #: "hc about 0.14 m" is the critical depth of q = 0.168 (0.0168 gives
    #: 0.031 m): ``--reading`` picks one, with the reservoir and the air
    #: duct that go with it; --q, --tank-depth, --air-band override them
    #: (docs/scenes.md, The two readings of Table 2's q). The paper's tank
    #: is Hs = 0.8 m deep; these give the same flow over the crest for
    #: far fewer particles. The air band None is the scene's larger of
    #: 1.6 dc and dc/2 + 6 dp (SpillwayScene).
    readings = {
        # the default: its two-phase flow is steady (docs/validation.md,
        # items 9 and 12); at 'printed' the chute's film stalls (8, 10, 13)
        'hc': dict(q=0.168, tank_depth=0.3, air_band=0.15),
        'printed': dict(q=0.0168, tank_depth=0.1, air_band=None),
    }
    default_reading = 'hc'
    # From the skimming layer the two-phase chute flow stalls; from the
    # laminar film of the artificial viscosity it carried q over 1.6-2.4 s
    # before it stalled too (docs/validation.md, items 7-8; docs/scenes.md,
    # Warm start).
    default_warm_start_film = 'viscous'
    Cu = ChengSpillway.Cu       # Table 2
    Cs = ChengSpillway.Cs       # Table 2
    c0_water = 35.0             # Table 3

    def add_user_options(self, group):
        super().add_user_options(group)
        group.add_argument(
            '--reading', choices=sorted(self.readings),
            default=self.default_reading,
            help="Table 2's q: 'hc' reads it as 0.168 m^2/s, the critical "
            "depth hc = 0.14 m of the paper's text, with a 0.3 m reservoir "
            "and a 0.15 m air band; 'printed' as 0.0168 m^2/s, with 0.1 m "
            "and the scene's default air band (default: %(default)s; "
            "docs/scenes.md).")

    def consume_user_options(self):
        o = self.options
        for key, value in self.readings[o.reading].items():
            if getattr(o, key) is None:
                setattr(o, key, value)
        super().consume_user_options()
        # E20 needs the water temperature at which Cs is fresh water's
        # saturation (probes.water_temperature, whose range is the rule):
        # refused here, not when the results are written
        try:
            probes.water_temperature(self.scheme.Cs)
        except ValueError as exc:
            raise InputError('--Cs: %s (E20 needs the water temperature)'
                             % exc)

    def parameters(self):
        p = super().parameters()
        p['reading'] = self.options.reading
        return p

    def make_geometry(self, dp, q, tank_depth, **kwargs):
        return ChengSpillway(dp=dp, q=q, tank_depth=tank_depth,
                             reservoir_length=0.15, back_wall=False,
                             **kwargs)

    def case_results(self, arrays, times, window):
        g = self.geometry
        out = self.do_at_points(g.monitoring_points(), arrays, window)
        # The second reading (stop 35): the rule of cheng_points.json (the
        # points at fractions of dc) at this run's q, where the file's
        # offsets are those of the printed q; at the hc reading they sit
        # 4.6 times higher in the flow. Reported beside the file's
        # positions, which stay the record's (docs/geometry.md).
        scale = g.dc_offset_scale()
        out['points_dc_scaled'] = dict(
            offset_scale=scale,
            **self.do_at_points(g.monitoring_points(offset_scale=scale),
                                 arrays, window))
        out['bulk'] = self.bulk_do(arrays, window)
        out['section'] = self.section_do(arrays, window)
        return out

    def section_do(self, arrays, window):
        """The fourth reading (stop 44): the flux-weighted DO of the third
        at the same stations, from the water particles crossing each line
        (:func:`probes.section_do`, a box 4 dp wide as the crest's
        discharge) instead of kernel samples on it, whose flux is biased
        in the two-phase chute flow (docs/accuracy_cost.md, stop 44)."""
        g = self.geometry
        length, width = 2.0*g.dc, 4*self.dp
        outputs = [arrays[i] for i in window]
        stations = g.stations()
        mean, points = [], []
        for st in stations:
            p = st.point
            C, q = probes.section_do(
                outputs, st.origin, st.normal, st.tangent, width, length,
                st.section_start(self.dp))
            mean.append(C)
            points.append(dict(number=p.number, step=p.step, do=C,
                               discharge=q))
        out = dict(points=points, width=width, length=length,
                   start=stations[-1].section_start(self.dp))  # chute
        out.update(self._do_numbers(np.array(mean)))
        return out

    def bulk_do(self, arrays, window):
        """The third reading (stop 35): at the points' stations, the DO of
        the whole flow crossing them, weighted by the water's flux
        (:func:`probes.bulk_do`): point 1 over the vertical above the
        crest, points 2-7 over the pseudo-bottom normal from their step
        edges (:meth:`ChengSpillway.stations`), each line 2 dc long at
        dp/2 spacing (the flow, the air over it; points in the walls weigh
        nothing). No depth to choose."""
        g = self.geometry
        ds = 0.5*self.dp
        s = np.arange(0.5*ds, 2.0*g.dc, ds)
        outputs = [arrays[i] for i in window]
        mean, points = [], []
        for st in g.stations():
            C, flux = probes.bulk_do(outputs, *st.line(s), *st.tangent)
            mean.append(C)
            points.append(dict(number=st.point.number, step=st.point.step,
                               do=C, discharge=flux*ds))
        out = dict(points=points, line_length=float(s[-1] + 0.5*ds))
        out.update(self._do_numbers(np.array(mean)))
        return out

    def do_at_points(self, points, arrays, window):
        """Time-averaged DO at ``points`` over the outputs ``window``, with
        r'', E, E20 and the Table 4 errors from it."""
        px = np.array([p.x for p in points])
        py = np.array([p.y for p in points])
        C, inside = [], []
        for i in window:
            s = probes.sample(arrays[i], px, py)
            C.append(s['C'])
            inside.append(s['in_water'])
        C, inside = np.array(C), np.array(inside)
        mean, wet = probes.masked_mean(C, inside)
        out = dict(points=[dict(number=p.number, x=p.x, y=p.y,
                                step=p.step, do=mean[k],
                                wet_fraction=wet[k])
                           for k, p in enumerate(points)])
        out.update(self._do_numbers(mean))
        return out

    def _do_numbers(self, mean):
        """r'', E, E20 and the Table 4 errors from the DO at points 1-7."""
        out = {}
        Cd = mean[-1]
        Cs, Cu = self.scheme.Cs, self.Cu
        if np.isfinite(Cd):
            T = probes.water_temperature(Cs)
            E = probes.transfer_efficiency(Cs, Cu, Cd)
            out.update(r_double_prime=probes.deficit_ratio(Cs, Cu, Cd),
                       E=E, water_temperature=T,
                       E20=probes.efficiency_at_20C(E, T))
            out['r_double_prime_error'] = \
                out['r_double_prime']/probes.TABLE5_EXPERIMENT - 1.0
        if np.all(np.isfinite(mean[1:])):
            out['table4'] = probes.table4_errors(mean[1:])
        return out

    def case_plots(self, results):
        import matplotlib
        matplotlib.use('Agg')
        from matplotlib import pyplot as plt
        fig, ax = plt.subplots(figsize=(6, 4))
        for label, n, do, style in do_profiles(results, self.scheme.theta):
            ax.plot(n, do, style, label=label)
        ax.plot(range(2, 8), probes.TABLE4_EXPERIMENT, 's',
                label='experiment (Table 4)')
        ax.plot(range(2, 8), probes.TABLE4_PAPER_SPH, '^',
                label='Wan et al. SPH (Table 4)')
        ax.axhline(self.Cu, color='grey', lw=0.5)
        ax.set_xlabel('monitoring point')
        ax.set_ylabel('DO (mg/L)')
        # q and theta in the title: the records compare readings of both
        ax.set_title('Cheng spillway, dp = %g m, q = %g m$^2$/s, '
                     r'$\theta$ = %.4g, t = %.2f-%.2f s' % (
                         self.dp, self.q, self.scheme.theta,
                         results['averaging']['t_from'],
                         results['averaging']['t_to']), fontsize=10)
        ax.legend()
        fig.tight_layout()
        fig.savefig(os.path.join(self.output_dir, 'do_profile.png'), dpi=120)
        plt.close(fig)


def do_profiles(results, theta):
    """The simulated DO along the chute for do_profile.png: (label, point
    numbers, DO in mg/L with NaN where dry, matplotlib style) for the
    run's own DO and for each DO tracer's (``--tracer-thetas``: the same
    flow at another theta, dashed)."""
    def series(points):
        return ([p['number'] for p in points],
                [np.nan if p['do'] is None else p['do'] for p in points])
    out = [(r'sphreaer_pysph, $\theta$ = %.4g' % theta,) +
           series(results['points']) + ('o-',)]
    for tracer in results.get('tracers', []):
        out.append((r'same flow, $\theta$ = %.4g (tracer)' % tracer['theta'],)
                   + series(tracer['points']) + ('.--',))
    return out


def summary(results):
    """DO at the points beside Table 4, as printed at the end of a run."""
    lines = ['DO (mg/L), t = %.3f-%.3f s (%d outputs)' % (
        results['averaging']['t_from'], results['averaging']['t_to'],
        results['averaging']['samples']),
        'point  this run  experiment  Wan et al. SPH   (Table 4)']
    for p in results['points']:
        k = p['number']
        ref = ('%10.2f  %14.2f' % (probes.TABLE4_EXPERIMENT[k - 2],
                                   probes.TABLE4_PAPER_SPH[k - 2])
               if k >= 2 else '%10s  %14s' % ('Cu = 1.29', ''))
        do = '%8s' % 'dry' if p['do'] is None else '%8.2f' % p['do']
        lines.append('%5d  %s  %s' % (k, do, ref))
    if results.get('r_double_prime') is not None:
        lines.append("r'' = %.2f (Table 5: experiment %.2f, paper %.2f)" % (
            results['r_double_prime'], probes.TABLE5_EXPERIMENT,
            probes.TABLE5_PAPER_SPH))
    if results.get('table4'):
        lines.append('mean |error| against the experiment: %.1f %% '
                     '(paper: 8.8 %%)' % (100*results['table4']['mean_abs']))
    scaled = results.get('points_dc_scaled') or {}
    if scaled.get('table4'):
        lines.append(_reading_line("at the points' depths scaled with dc "
                                   "(x %.2f)" % scaled['offset_scale'],
                                   scaled))
    bulk = results.get('bulk') or {}
    if bulk.get('table4'):
        lines.append(_reading_line('flux-weighted across the stations',
                                   bulk))
    section = results.get('section') or {}
    if section.get('table4'):
        lines.append(_reading_line('flux-weighted, the particles crossing '
                                   'the stations (a reading defined after '
                                   'its DO was seen, docs/accuracy_cost.md)',
                                   section))
    for tracer in results.get('tracers', []):
        # the DO at another theta on the same flow (--tracer-thetas)
        for label, reading in (('', tracer),
                               (', flux-weighted', tracer.get('bulk')),
                               (', particles crossing',
                                tracer.get('section'))):
            if reading and reading.get('table4'):
                lines.append(_reading_line('tracer theta = %g%s' % (
                    tracer['theta'], label), reading))
    return '\n'.join(lines)


def _reading_line(label, reading):
    """One line of the summary for another reading of the DO at points
    2-7 (results.json's points_dc_scaled, bulk or section)."""
    return "%s: DO %s, r'' = %.2f, mean |error| %.1f %%" % (
        label, ' '.join('-' if p['do'] is None else '%.2f' % p['do']
                        for p in reading['points'][1:]),
        reading['r_double_prime'], 100*reading['table4']['mean_abs'])


if __name__ == '__main__':
    app = ChengScene()
    app.run()
    res = app.post_process(app.info_filename)
    if res is not None and app.rank == 0:
        print(summary(res))
        print('plots: %s' % ', '.join(os.path.join(app.output_dir, f) for f
                                      in ('do_profile.png', 'snapshot.png')))
