"""The ``sphreaer`` command: list, show, run and post-process the examples.

It offers the same interface as ``pysph run`` for the scenes of this package,
the modules of the installed subpackage ``sphreaer_pysph.examples``::

    sphreaer list               # each example and its one-line summary
    sphreaer cat NAME           # the example's source, as it is installed
    sphreaer run NAME [ARGS]    # as `python -m sphreaer_pysph.examples.NAME
                                #   ARGS` would, in this process
    sphreaer report DIR [--example NAME]
                                # redo the post-processing of an output dir

``NAME`` may be given as ``dam_break``, ``dam_break.py`` or
``sphreaer_pysph.examples.dam_break``. Everything after ``NAME`` goes to the
example unchanged (``sphreaer run dam_break -h`` shows the example's options).

``run`` does not start a subprocess: it replaces ``sys.argv`` and runs the
module as ``__main__`` with :func:`runpy.run_module`, the way PySPH's own
``pysph run`` does, so ``mpirun -np 2 sphreaer run dam_break ...`` runs one
MPI rank per process. An unknown ``NAME`` is refused (exit status 2) before
anything is imported or compiled.

``report DIR`` rebuilds the results of a finished or interrupted run: the
``<fname>.info`` JSON that PySPH's ``Application`` writes in its output folder
holds ``fname`` (the output file prefix, which is the example's module name
unless the run was given ``--fname``) and ``args`` (the command line after the
script name). ``report`` imports that example, instantiates its Application
class with ``sys.argv`` set to the original command line, and calls
``app.post_process(info_file)``, which re-reads the options from the info file
(``Application.read_info``). ``--example NAME`` names the example when the run
used ``--fname``. ``DIR`` may also be the ``.info`` file itself.

Convention for the example modules
----------------------------------

* an example is a public module (no leading underscore) directly in
  ``sphreaer_pysph.examples`` (the top-level folder ``examples/`` of the
  source tree); its docstring's first paragraph is its summary in ``list``;
* it defines exactly **one** subclass of
  ``pysph.solver.application.Application`` in the module itself (classes
  imported from elsewhere do not count), constructible without arguments;
  that class is what ``report`` instantiates;
* it runs under ``if __name__ == '__main__':`` (instantiate the class, call
  ``app.run()`` and, if it has one, ``app.post_process(app.info_filename)``),
  and does nothing heavy at import time;
* results that ``report`` should rebuild come from its ``post_process``
  method, which starts with ``self.read_info(info_file)``.
"""
import argparse
import ast
import importlib
import importlib.resources
import json
import os
import runpy
import sys

from .errors import InputError
from .guard import NumericalBlowUp, read_blow_up

PACKAGE = 'sphreaer_pysph.examples'
PROG = 'sphreaer'


class CLIError(Exception):
    """A user error: printed as one line ``sphreaer: <message>``."""

    def __init__(self, message, status=2):
        super().__init__(message)
        self.status = status


# ---------------------------------------------------------------------------
# Finding the examples.

def examples_dir():
    """The installed ``sphreaer_pysph.examples`` package directory (a
    :class:`importlib.resources.abc.Traversable`)."""
    return importlib.resources.files(PACKAGE)


def _example_files():
    """{name: Traversable} of the public example modules, sorted by name."""
    found = {}
    for entry in examples_dir().iterdir():
        fname = entry.name
        if (entry.is_file() and fname.endswith('.py')
                and not fname.startswith('_')):
            found[fname[:-3]] = entry
    return dict(sorted(found.items()))


def example_names():
    """The names of the examples (module names without the package)."""
    return list(_example_files())


def _summary(source):
    """The first paragraph of the module docstring of ``source``, on one
    line ('' when there is none)."""
    try:
        doc = ast.get_docstring(ast.parse(source))
    except SyntaxError:
        return '(cannot be parsed)'
    if not doc:
        return ''
    return ' '.join(doc.strip().split('\n\n')[0].split())


def list_examples():
    """[(name, summary)] for every example, sorted by name."""
    return [(name, _summary(entry.read_text(encoding='utf-8')))
            for name, entry in _example_files().items()]


def resolve(name):
    """The example name for ``name`` (``x``, ``x.py``,
    ``sphreaer_pysph.examples.x`` or ``examples/x.py``), or CLIError
    naming the available ones."""
    key = name
    if key.endswith('.py'):
        key = key[:-3]
    key = key.replace(os.sep, '.').replace('/', '.')
    for prefix in (PACKAGE + '.', 'examples.'):
        if key.startswith(prefix):
            key = key[len(prefix):]
    names = example_names()
    if key not in names:
        raise CLIError('unknown example %r; available: %s' % (
            name, ', '.join(names) or '(none)'))
    return key


def example_path(name):
    """The file of the (resolved) example ``name``, as a string."""
    return str(_example_files()[name])


def find_application(module):
    """The single subclass of ``pysph.solver.application.Application`` that
    ``module`` defines itself; CLIError when there is none or several."""
    from pysph.solver.application import Application
    classes = [obj for obj in vars(module).values()
               if isinstance(obj, type) and issubclass(obj, Application)
               and obj is not Application
               and obj.__module__ == module.__name__]
    if len(classes) != 1:
        raise CLIError(
            'example module %s must define exactly one Application subclass,'
            ' found %d%s' % (module.__name__, len(classes),
                             (' (%s)' % ', '.join(sorted(
                                 c.__name__ for c in classes)))
                             if classes else ''), status=1)
    return classes[0]


# ---------------------------------------------------------------------------
# The commands.

def cmd_list(out=None):
    out = out or sys.stdout
    items = list_examples()
    width = max([len(n) for n, _ in items] + [0])
    for name, summary in items:
        out.write('%-*s  %s\n' % (width, name, summary))
    return 0


def cmd_cat(name, out=None):
    out = out or sys.stdout
    out.write(_example_files()[resolve(name)].read_text(encoding='utf-8'))
    return 0


def cmd_run(name, args):
    """Run example ``name`` with command line ``args`` as ``__main__`` in
    this process (no subprocess, so it works under mpirun)."""
    name = resolve(name)
    module = '%s.%s' % (PACKAGE, name)
    _check_output_dir(args)
    saved = sys.argv
    # run_module(alter_sys=True) then sets sys.argv[0] to the module's file
    # (so PySPH names the output after the example) and makes it __main__.
    sys.argv = [example_path(name)] + list(args)
    try:
        runpy.run_module(module, run_name='__main__', alter_sys=True)
    except InputError as exc:
        raise CLIError(str(exc), status=2)
    except NumericalBlowUp as exc:
        raise CLIError(str(exc), status=1)
    finally:
        sys.argv = saved
    return 0


def _check_output_dir(args):
    """Refuse, before anything is imported or compiled, an output folder
    (PySPH's ``-d``/``--directory``) that cannot be made or written."""
    parser = argparse.ArgumentParser(add_help=False)
    parser.add_argument('-d', '--directory', dest='output_dir')
    known, _ = parser.parse_known_args(list(args))
    d = known.output_dir
    if d is None:
        return
    try:
        os.makedirs(d, exist_ok=True)
        # one probe file per process: under mpirun every rank checks
        probe = os.path.join(d, '.sphreaer-write-test-%d' % os.getpid())
        with open(probe, 'w'):
            pass
        os.remove(probe)
    except OSError as exc:
        raise CLIError('cannot write the output folder %r: %s' % (
            d, exc.strerror or exc))


def _read_info(path):
    try:
        with open(path) as f:
            info = json.load(f)
    except (OSError, ValueError) as exc:
        raise CLIError('cannot read %s: %s' % (path, exc), status=1)
    if not isinstance(info, dict) or not isinstance(info.get('fname'), str):
        raise CLIError('%s is not a PySPH info file (no "fname")' % path,
                       status=1)
    return info


def _select_info(target, example):
    """(info_file, info) for the output folder (or .info file) ``target``."""
    if not os.path.exists(target):
        raise CLIError('output directory %s does not exist' % target,
                       status=1)
    if os.path.isfile(target):
        if not target.endswith('.info'):
            raise CLIError('%s is neither an output directory nor an .info '
                           'file' % target, status=1)
        path = os.path.abspath(target)
        return path, _read_info(path)
    infos = sorted(f for f in os.listdir(target) if f.endswith('.info'))
    if not infos:
        raise CLIError(
            'no .info file in %s: not a PySPH output directory, or the run '
            'stopped before writing one' % target, status=1)
    found = [(os.path.abspath(os.path.join(target, f)), None) for f in infos]
    if len(found) == 1:
        path = found[0][0]
        return path, _read_info(path)
    names = set(example_names())
    read = [(p, _read_info(p)) for p, _ in found]
    wanted = [(p, i) for p, i in read
              if (i['fname'] == example if example else i['fname'] in names)]
    if len(wanted) != 1:
        raise CLIError('several .info files in %s (%s); pass the one to use '
                       'instead of the directory' % (target, ', '.join(infos)),
                       status=1)
    return wanted[0]


def cmd_report(target, example=None):
    """Rebuild the results of the output folder ``target``: instantiate the
    Application of the example that wrote it and call its post_process."""
    if example is not None:
        example = resolve(example)
    info_file, info = _select_info(target, example)
    if example is None:
        fname = info['fname']
        names = example_names()
        if fname not in names:
            raise CLIError(
                '%s was written by %r, which is not an example (available: '
                '%s); name it with --example NAME' % (
                    info_file, fname, ', '.join(names)))
        example = fname
    args = info.get('args') or []
    if not isinstance(args, list):
        raise CLIError('%s: "args" is not a list' % info_file, status=1)

    module = importlib.import_module('%s.%s' % (PACKAGE, example))
    cls = find_application(module)
    from pysph.solver.application import Application
    if cls.post_process is Application.post_process:
        raise CLIError('example %s (%s) has no post_process: nothing to '
                       'report' % (example, cls.__name__), status=1)

    out_dir = os.path.dirname(info_file)
    before = _snapshot(out_dir)
    saved = sys.argv
    # Build the application as the original command line would have.
    sys.argv = [module.__file__] + [str(a) for a in args]
    try:
        app = cls()
        app.post_process(info_file)
    finally:
        sys.argv = saved
    after = _snapshot(out_dir)
    changed = sorted(f for f, m in after.items() if before.get(f) != m)
    print('%s: report of %s (%s) in %s: %s' % (
        PROG, example, cls.__name__, out_dir,
        ('wrote ' + ', '.join(changed)) if changed else 'no file written'))
    blow_up = read_blow_up(out_dir)
    if blow_up is not None:
        print('%s: the run blew up at t = %g s, step %d (%s): the results '
              'are of that state' % (PROG, blow_up['t'], blow_up['step'],
                                     blow_up['cause']))
    return 0


def _snapshot(directory):
    try:
        return {f: os.stat(os.path.join(directory, f)).st_mtime_ns
                for f in os.listdir(directory)}
    except OSError:
        return {}


# ---------------------------------------------------------------------------
# Command line.

def _parser():
    parser = argparse.ArgumentParser(
        prog=PROG,
        description='List, show, run and post-process the examples of '
                    'sphreaer_pysph (the modules of sphreaer_pysph.examples).',
        epilog="'%s run NAME -h' shows the options of example NAME. "
               "'report' uses the single Application subclass that the "
               "example module defines." % PROG)
    sub = parser.add_subparsers(dest='command', metavar='COMMAND')
    sub.add_parser('list', help='list the examples and their summaries',
                   description='List the examples and their summaries.')
    p = sub.add_parser('cat', help="print an example's source",
                       description="Print an example's source.")
    p.add_argument('name', metavar='NAME', help='example name')
    p = sub.add_parser(
        'run', help='run an example (all further arguments go to it)',
        usage='%s run [-h] NAME [ARGS ...]' % PROG,
        description='Run example NAME in this process, as `python -m '
                    'sphreaer_pysph.examples.NAME ARGS...` would (works '
                    'under mpirun). ARGS go to the example unchanged.')
    p.add_argument('name', metavar='NAME', nargs='?', help='example name')
    parser.run_parser = p
    p = sub.add_parser(
        'report', help='redo the post-processing of an output directory',
        description='Rebuild the results of a finished or interrupted run '
                    'from its output directory: find the example from the '
                    '<fname>.info file there and call its Application\'s '
                    'post_process.')
    p.add_argument('directory', metavar='DIR',
                   help='output directory (or its .info file)')
    p.add_argument('--example', metavar='NAME', default=None,
                   help='the example that wrote DIR (needed only when the '
                        'run used --fname)')
    return parser


def main(argv=None):
    """Entry point of the ``sphreaer`` console script; returns the exit
    status."""
    if argv is None:
        argv = sys.argv[1:]
    argv = list(argv)
    parser = _parser()
    rest = []
    if argv and argv[0] == 'run':
        # argparse sees only "run NAME": the example's own arguments (even
        # -h) pass through untouched.
        argv, rest = argv[:2], argv[2:]
    options = parser.parse_args(argv)
    try:
        if options.command is None:
            parser.error('a COMMAND is required (list, cat, run, report); '
                         'see %s --help' % PROG)
        if options.command == 'list':
            return cmd_list()
        if options.command == 'cat':
            return cmd_cat(options.name)
        if options.command == 'run':
            if options.name is None:
                parser.run_parser.error(
                    'NAME is required; available examples: %s'
                    % ', '.join(example_names()))
            return cmd_run(options.name, rest)
        if options.command == 'report':
            return cmd_report(options.directory, options.example)
    except CLIError as exc:
        sys.stderr.write('%s: error: %s\n' % (PROG, exc))
        return exc.status
    raise AssertionError(options.command)  # pragma: no cover


if __name__ == '__main__':
    sys.exit(main())
