"""The package's own error types."""


class InputError(ValueError):
    """A parameter or option that cannot give a meaningful run, found before
    anything is compiled; the message names it."""


def require_positive(option, value, unit=''):
    """Refuse (InputError naming ``option``) a ``value`` that is not > 0
    and finite: NaN fails every comparison, and inf passes a bare "> 0"
    but is no length, time or speed."""
    if not (value is not None and 0 < value < float('inf')):
        raise InputError('%s must be > 0 and finite%s, got %r' % (
            option, ' (%s)' % unit if unit else '', value))


def check_solver_options(options):
    """PySPH's own ``--tf`` and ``--pfreq``, where given (they replace a
    scene's): at a final time <= 0 the solver runs no step, silently, and
    it divides by the output frequency at every step."""
    if getattr(options, 'final_time', None) is not None:
        require_positive('--tf', options.final_time, 's')
    if getattr(options, 'freq', None) is not None:
        require_positive('--pfreq', options.freq)
