"""Chanson & Toombes's stepped chute: velocity profiles and the inception
of free-surface aeration.

Chanson, H. & Toombes, L. "Air-water flows down stepped chutes: turbulence
and flow structure observations", Int. J. Multiphase Flow 28 (2002)
1737-1761; the case of Wan et al., Water 2017, 9, 565, Section 4 (Table 1):
a broad-crested weir 0.6 m long with a 0.057 m rounded upstream corner,
nine steps 0.1 m high and 0.25 m long (21.8 degrees), q = 0.058 m^2/s.
The paper compares time-averaged velocity profiles U/Uc against y/hc at the
edges of steps 3 to 8, and finds the inception of free-surface aeration at
step 3.

The geometry is :class:`sphreaer_pysph.geometry.ChansonChute`
(docs/geometry.md), the flow domain
:class:`sphreaer_pysph.spillway.SpillwayScene` (docs/scenes.md). Uc and hc
are computed from q (docs/geometry.md). Writes results.json
(docs/results.md), velocity_profiles.png and snapshot.png.
"""
import os

import numpy as np

from sphreaer_pysph import probes
from sphreaer_pysph.geometry import ChansonChute, critical_depth
from sphreaer_pysph.spillway import SpillwayScene

#: steps whose edge profiles the paper shows (Section 4.3)
PROFILE_STEPS = (3, 4, 5, 6, 7, 8)


class ChansonScene(SpillwayScene):
    case = 'chanson'
    default_dp = 0.008          # Table 1
    default_q = 0.058           # Section 4.1
    default_tf = 3.0
    # The weir stands 0.1 m above the reservoir floor (the paper's tank is
    # not given; docs/scenes.md).
    default_tank_depth = 0.205
    c0_water = 28.0             # Table 1
    default_air_band = 1.6

    def create_scheme(self):
        s = super().create_scheme()
        # Chanson's case is hydrodynamics only: no DO equations, no DO
        # properties (--oxygen turns them on).
        s.configure(oxygen=False)
        return s

    def make_geometry(self, dp, q, tank_depth, **kwargs):
        # the geometry's default head over the crest, 1.5 dc
        weir_height = tank_depth - 1.5*critical_depth(q)
        return ChansonChute(dp=dp, q=q, weir_height=weir_height,
                            reservoir_length=0.25, back_wall=False,
                            **kwargs)

    def crest_section(self):
        """The discharge is measured at the weir's brink."""
        return self.geometry.weir_brink[0] - 2*self.dp

    def case_results(self, arrays, times, window):
        g = self.geometry
        hc, Uc = g.dc, g.Uc
        y = np.arange(0.0, 2.0*hc, self.dp/4)
        steps = list(range(1, g.n_steps))
        U, wet, air = [], [], []
        tx, ty = np.cos(np.radians(g.chute_angle)), \
            -np.sin(np.radians(g.chute_angle))
        for k in steps:
            px, py = g.normal_line(k, y)
            Uk, Wk, Ak = [], [], []
            for i in window:
                s = probes.sample(arrays[i], px, py)
                Uk.append(s['u']*tx + s['v']*ty)
                Wk.append(s['in_water'])
                Ak.append(1.0 - s['phi'])
            mean, frac = probes.masked_mean(np.array(Uk), np.array(Wk))
            U.append(mean)
            wet.append(frac)
            air.append(np.mean(Ak, axis=0))
        # below 4h of clear water the kernel-smoothed surface reaches d/2
        min_depth = 4.0*self.scheme.h0
        inception = probes.inception_step(steps, y, air, min_depth=min_depth)
        depths = [probes.clear_water_depth(y, a) for a in air]
        profiles = dict((str(k), dict(y_over_hc=(y/hc).tolist(),
                                      U_over_Uc=(U[k - 1]/Uc).tolist(),
                                      wet_fraction=wet[k - 1].tolist(),
                                      air_fraction=air[k - 1].tolist()))
                        for k in PROFILE_STEPS if k <= len(steps))
        return dict(hc=hc, Uc=Uc, velocity_profiles=profiles,
                    clear_water_depth=dict((str(k), dict(Y90=d[0], d=d[1]))
                                           for k, d in zip(steps, depths)),
                    inception_step=inception,
                    inception_criterion='first step edge with at least '
                    '%.4f m (4h) of clear water whose time-averaged air '
                    'fraction at half the clear-water depth is >= 0.05 '
                    '(probes.inception_step)' % min_depth,
                    paper_inception_step=3)

    def case_plots(self, results):
        import matplotlib
        matplotlib.use('Agg')
        from matplotlib import pyplot as plt
        prof = results['velocity_profiles']
        fig, axes = plt.subplots(1, len(prof), figsize=(2.2*len(prof), 4),
                                 sharey=True, squeeze=False)
        for ax, (k, p) in zip(axes[0], sorted(prof.items())):
            u = np.array([np.nan if v is None else v
                          for v in p['U_over_Uc']])
            ax.plot(u, p['y_over_hc'], '.-')
            ax.set_title('step %s' % k)
            ax.set_xlabel('U/Uc')
        axes[0, 0].set_ylabel('y/hc')
        fig.suptitle('Chanson chute, dp = %g m (Uc, hc from q)' % self.dp)
        fig.tight_layout()
        fig.savefig(os.path.join(self.output_dir, 'velocity_profiles.png'),
                    dpi=120)
        plt.close(fig)


if __name__ == '__main__':
    app = ChansonScene()
    app.run()
    app.post_process(app.info_filename)
