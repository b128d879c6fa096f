"""The ``sphreaer`` command (sphreaer_pysph/cli.py), run as a subprocess both
as ``python -m sphreaer_pysph.cli`` and as the installed console script.

The two short runs compile PySPH code the first time (10-20 s each); after
that the file takes a few seconds.
"""
import ast
import json
import os
import subprocess
import sys
import types

import pytest

from sphreaer_pysph import cli

SCRIPT = os.path.join(os.path.dirname(sys.executable), 'sphreaer')
MODULE = [sys.executable, '-m', 'sphreaer_pysph.cli']
NAMES = ('dam_break', 'hydrostatic_tank')


def _script():
    if not os.path.exists(SCRIPT):
        pytest.skip('console script %s not installed (pip install -e .)'
                    % SCRIPT)
    return [SCRIPT]


LAUNCHERS = {'module': lambda: MODULE, 'script': _script}


@pytest.fixture(params=sorted(LAUNCHERS))
def sphreaer(request, tmp_path):
    """Run ``sphreaer ARGS`` (both ways) in tmp_path; a CompletedProcess."""
    base = LAUNCHERS[request.param]()

    def run(*args, timeout=300):
        return subprocess.run(base + [str(a) for a in args], cwd=tmp_path,
                              capture_output=True, text=True,
                              timeout=timeout)
    return run


def _run_script(tmp_path, *args):
    return subprocess.run(_script() + [str(a) for a in args], cwd=tmp_path,
                          capture_output=True, text=True, timeout=300)


def _check(proc, status=0):
    assert proc.returncode == status, (
        'exit %d, wanted %d\n--- stdout\n%s\n--- stderr\n%s' % (
            proc.returncode, status, proc.stdout[-3000:],
            proc.stderr[-3000:]))
    return proc


def _first_paragraph(path):
    with open(path) as f:
        doc = ast.get_docstring(ast.parse(f.read()))
    return ' '.join(doc.split('\n\n')[0].split())


@pytest.mark.parametrize('flag', ['-h', '--help'])
def test_help(sphreaer, flag):
    out = _check(sphreaer(flag)).stdout
    assert out.startswith('usage: sphreaer')
    for command in ('list', 'cat', 'run', 'report'):
        assert command in out


def test_no_command_prints_usage(sphreaer):
    proc = _check(sphreaer(), status=2)
    assert 'usage: sphreaer' in proc.stderr


def test_list(sphreaer):
    out = _check(sphreaer('list')).stdout
    listed = {line.split()[0]: line for line in out.splitlines()}
    for name in NAMES:
        assert name in listed
    examples = os.path.dirname(cli.example_path('dam_break'))
    # The summary is the docstring's first paragraph, on one line.
    assert _first_paragraph(os.path.join(examples, 'dam_break.py')) in \
        listed['dam_break']
    assert 'hydrostatic tank' in listed['hydrostatic_tank']


def test_examples_found_in_installed_package():
    import sphreaer_pysph.examples as pkg
    where = os.path.dirname(os.path.abspath(pkg.__file__))
    files = sorted(f[:-3] for f in os.listdir(where)
                   if f.endswith('.py') and not f.startswith('_'))
    assert cli.example_names() == files
    assert set(NAMES) <= set(files)
    for name in files:
        assert os.path.samefile(cli.example_path(name),
                                os.path.join(where, name + '.py'))
    out = _check(subprocess.run(MODULE + ['list'], capture_output=True,
                                text=True, timeout=300)).stdout
    assert [line.split()[0] for line in out.splitlines()] == files


def test_cat(sphreaer):
    out = _check(sphreaer('cat', 'hydrostatic_tank')).stdout
    with open(cli.example_path('hydrostatic_tank')) as f:
        source = f.read()
    assert out == source
    assert ast.get_docstring(ast.parse(out)).startswith(
        'Two-phase hydrostatic tank')
    # Other spellings of the name.
    for name in ('hydrostatic_tank.py',
                 'sphreaer_pysph.examples.hydrostatic_tank'):
        assert _check(sphreaer('cat', name)).stdout == source


def test_run_unknown_name(sphreaer):
    proc = _check(sphreaer('run', 'no_such_example', '--max-steps', '1'),
                  status=2)
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    assert 'no_such_example' in lines[0]
    for name in NAMES:
        assert name in lines[0]
    assert proc.stdout == ''


def test_run_without_name_prints_usage(sphreaer):
    proc = _check(sphreaer('run'), status=2)
    assert 'usage: sphreaer run' in proc.stderr
    assert 'hydrostatic_tank' in proc.stderr


def test_cat_unknown_name(sphreaer):
    proc = _check(sphreaer('cat', 'nope'), status=2)
    assert 'nope' in proc.stderr and 'dam_break' in proc.stderr


def test_run_hydrostatic_tank(sphreaer, tmp_path):
    out = tmp_path / 'tank'
    _check(sphreaer('run', 'hydrostatic_tank', '--max-steps', '2', '--dp',
                    '0.01', '-d', out))
    info = out / 'hydrostatic_tank.info'
    assert info.exists()
    with open(info) as f:
        data = json.load(f)
    assert data['fname'] == 'hydrostatic_tank'
    # The example saw exactly the arguments after NAME.
    assert data['args'] == ['--max-steps', '2', '--dp', '0.01', '-d',
                            str(out)]
    assert list(out.glob('hydrostatic_tank_*.hdf5'))


def test_run_passes_help_to_the_example(sphreaer):
    out = _check(sphreaer('run', 'dam_break', '-h')).stdout
    assert '--T-final' in out and '--max-steps' in out


def test_report_missing_dir(sphreaer, tmp_path):
    missing = tmp_path / 'not_there'
    proc = sphreaer('report', missing)
    assert proc.returncode != 0
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    assert str(missing) in lines[0] and 'does not exist' in lines[0]


def test_report_dir_without_info(sphreaer, tmp_path):
    proc = sphreaer('report', tmp_path)
    assert proc.returncode != 0
    assert 'no .info file' in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1


def test_report_unknown_example(sphreaer, tmp_path):
    with open(tmp_path / 'other.info', 'w') as f:
        json.dump(dict(fname='other', output_dir=str(tmp_path), args=[]), f)
    proc = _check(sphreaer('report', tmp_path), status=2)
    assert "'other'" in proc.stderr and 'dam_break' in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1


def test_run_and_report_dam_break(tmp_path):
    out = tmp_path / 'db'
    _check(_run_script(tmp_path, 'run', 'dam_break', '--dp', '0.0125',
                       '--max-steps', '2', '-d', out))
    assert (out / 'dam_break.info').exists()
    # The example's __main__ post-processes too: start from a clean slate.
    for name in ('results.json', 'front.png'):
        if (out / name).exists():
            (out / name).unlink()
    proc = _check(_run_script(tmp_path, 'report', out))
    assert 'results.json' in proc.stdout
    with open(out / 'results.json') as f:
        results = json.load(f)
    assert len(results['T']) == len(results['Z']) >= 2
    # The .info file itself is accepted too, and also from another cwd.
    (out / 'results.json').unlink()
    _check(subprocess.run(MODULE + ['report', str(out / 'dam_break.info')],
                          cwd=out, capture_output=True, text=True,
                          timeout=300))
    assert (out / 'results.json').exists()


def test_find_application():
    from pysph.solver.application import Application
    import importlib
    for name, cls_name in (('dam_break', 'DamBreak'),
                           ('hydrostatic_tank', 'HydrostaticTank')):
        mod = importlib.import_module('sphreaer_pysph.examples.' + name)
        assert cli.find_application(mod).__name__ == cls_name

    mod = types.ModuleType('fake_example')
    imported = type('Imported', (Application,), {'__module__': 'elsewhere'})
    mod.Imported = imported
    with pytest.raises(cli.CLIError, match='found 0'):
        cli.find_application(mod)
    mod.A = type('A', (Application,), {'__module__': 'fake_example'})
    assert cli.find_application(mod) is mod.A
    mod.B = type('B', (mod.A,), {'__module__': 'fake_example'})
    with pytest.raises(cli.CLIError, match=r'found 2 \(A, B\)'):
        cli.find_application(mod)


def test_resolve():
    assert cli.resolve('dam_break') == 'dam_break'
    assert cli.resolve('examples/dam_break.py') == 'dam_break'
    assert cli.resolve('sphreaer_pysph.examples.dam_break') == 'dam_break'
    with pytest.raises(cli.CLIError) as exc:
        cli.resolve('x')
    assert exc.value.status == 2


@pytest.mark.parametrize('name, args, word', [
    ('hydrostatic_tank', ['--dp', '-1'], '--dp'),
    ('hydrostatic_tank', ['--dp', '0.2'], '--dp'),
    ('hydrostatic_tank', ['--alpha', '-0.5'], '--alpha'),
    ('hydrostatic_tank', ['--c0-water', '0'], '--c0-water'),
    # at tf <= 0 PySPH's solver runs no step, silently; it divides by
    # pfreq at every step
    ('hydrostatic_tank', ['--tf-tank', '0'], '--tf-tank'),
    ('hydrostatic_tank', ['--tf', 'nan'], '--tf'),
    ('hydrostatic_tank', ['--pfreq', '0'], '--pfreq'),
    ('dam_break', ['--T-final', 'inf'], '--T-final'),
    ('dam_break', ['--pfreq', '-1'], '--pfreq'),
    ('dam_break', ['--dp', '0.1'], '--dp'),
])
def test_run_rejects_bad_input_in_one_line(sphreaer, tmp_path, name, args,
                                           word):
    """Bad scene or scheme input: one line, exit status 2, no traceback,
    nothing compiled (it is rejected while the options are read)."""
    proc = sphreaer('run', name, '-d', tmp_path/'out', *args)
    assert proc.returncode == 2, proc.stderr
    lines = [l for l in proc.stderr.strip().splitlines() if l]
    assert len(lines) == 1 and word in lines[0], proc.stderr
    assert 'Traceback' not in proc.stderr
    assert not list((tmp_path/'out').glob('*.hdf5'))
