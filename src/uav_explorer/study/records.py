"""A sweep's trial records, small enough to keep in git: what the report reads, without maps, bags, logs.

ROS-free. The reproduction takes hours of two cores; its maps, bags and logs stay out of git, so a
lost results folder would lose the trials too. The records keep what the report needs (docs/sweeps.md, "Trial
records in git"):
for every trial ``DIR/<world>/<strategy>/<seed>/`` its ``summary.json`` and its ``coverage.csv``
thinned to one row every ``--step`` s of sim time (and the first and last rows), plus
``DIR/sweep.json``, in the same layout; a trial interrupted from outside is not a record. So

- ``python -m uav_explorer.study.report RECORDS`` writes the same ``table.md`` as the full sweep (every
  time it reads, 60, 120, 300 s and the end, is a kept row) and the figures from the kept rows;
- copying records back into a sweep directory lets ``sweep`` resume there: their trials are done.

::

    python -m uav_explorer.study.records DIR DEST [--step 5]      # or: rosrun uav_explorer keep_records

A trial already in DEST with the same summary is left alone (a full coverage.csv is not replaced by a
thinned one). A world file under this package is recorded relative to it (``config/worlds/…``), so no
machine's path is kept. Refused, with the reason and before anything is written (exit 2): a DIR
without trials, a malformed summary.json or coverage.csv, a DEST holding a sweep of other settings, an
unwritable DEST.
"""
import argparse
import csv
import io
import json
import os
import sys
import tempfile

from uav_explorer.evaluation.trial_dir import interrupted, no_trials, read_object, summary_paths, write_atomic
from uav_explorer.core.world import shipped_name

#: [s] default sim-time step of the kept coverage.csv rows; the report's times are multiples of it.
STEP = 5.0
#: where a world file of this package lies, relative to the package.
WORLDS_DIR = os.path.join('config', 'worlds')


class RecordsError(ValueError):
    """Records cannot be kept; the message says what and where."""


def thin(text, step, where='coverage.csv'):
    """coverage.csv text keeping the header, the first and last rows and the rows at multiples of step.

    Raises:
        RecordsError: no ``t`` column, or a ``t`` that is not a number (the message names where).
    """
    rows = list(csv.reader(io.StringIO(text)))
    if not rows or 't' not in rows[0]:
        raise RecordsError('%s: no header with a t column' % where)
    col = rows[0].index('t')
    body = [r for r in rows[1:] if r]
    kept = []
    for i, r in enumerate(body):
        try:
            t = float(r[col])
        except (IndexError, ValueError):
            raise RecordsError('%s: row %d has no numeric t (%r)' % (where, i + 2, r[col] if len(r) > col else ''))
        k = round(t / step)
        if i in (0, len(body) - 1) or abs(t - k * step) < 1e-6:
            kept.append(r)
    out = io.StringIO()
    csv.writer(out, lineterminator='\n').writerows([rows[0]] + kept)
    return out.getvalue()


def project(text, columns, where='coverage.csv'):
    """coverage.csv text with only `columns`, in that order, each field's text as it was: how a trial
    compares with a record made before later columns were added.

    Raises:
        ValueError: a column is missing (naming it and `where`).
    """
    rows = list(csv.reader(io.StringIO(text)))
    if not rows:
        raise ValueError('%s: empty' % where)
    header = rows[0]
    missing = [c for c in columns if c not in header]
    if missing:
        raise ValueError('%s: no column %s' % (where, ', '.join(missing)))
    idx = [header.index(c) for c in columns]
    out = io.StringIO()
    csv.writer(out, lineterminator='\n').writerows([[r[i] if i < len(r) else '' for i in idx] for r in rows])
    return out.getvalue()


def portable(summary):
    """The summary with a world file of this package named relative to it (no machine's path)."""
    path = summary.get('world_file')
    name = shipped_name(path) if isinstance(path, str) and os.path.isabs(path) else None
    if name is not None:
        summary = dict(summary, world_file=os.path.join(WORLDS_DIR, os.path.normpath(name + '.yaml')))
    return summary


def collect(src, step):
    """Every record of src, read and checked before anything is written.

    Returns:
        tuple: ([(trial folder relative to src, portable summary, thinned coverage.csv text or None)],
        the sweep.json document or None).

    Raises:
        RecordsError: src has no trials or a malformed coverage.csv. ValueError: a malformed JSON file.
    """
    trials = []
    paths = summary_paths(src)
    if not paths:
        raise RecordsError(no_trials(src))
    for path in paths:
        summary = portable(read_object(path))
        if interrupted(summary):    # stopped from outside: nothing to report, the sweep runs it again
            continue
        folder = os.path.dirname(path)
        cov = os.path.join(folder, 'coverage.csv')
        curve = None
        if os.path.isfile(cov):
            with open(cov, newline='') as f:
                curve = thin(f.read(), step, cov)
        trials.append((os.path.relpath(folder, src), summary, curve))
    record = os.path.join(src, 'sweep.json')
    return trials, read_object(record) if os.path.isfile(record) else None


def keep(src, dest, step=STEP):
    """Writes src's records into dest (each file atomically); returns (trials written, trials left alone).

    Raises:
        ValueError: bad src (see :func:`collect`), dest holds a sweep of other settings, or dest
            cannot be written; nothing is written then.
    """
    if step <= 0:
        raise RecordsError('--step must be > 0 s, not %g' % step)
    if os.path.abspath(src) == os.path.abspath(dest):
        raise RecordsError('DIR and DEST are the same folder (%s)' % src)
    trials, sweep = collect(src, step)
    mine = os.path.join(dest, 'sweep.json')
    if sweep is not None and os.path.isfile(mine):
        held = read_object(mine)
        theirs, ours = held.get('settings'), sweep.get('settings')
        if theirs != ours:
            raise RecordsError('%s holds a sweep of other settings (%s); %s has %s: use another DEST'
                               % (dest, json.dumps(theirs), src, json.dumps(ours)))
        # two sweeps of the same settings into one DEST (another strategy, a resumed copy): keep the
        # runs DEST already lists, then src's that it does not
        runs = list(held.get('runs') or [])
        sweep = dict(sweep, runs=runs + [r for r in sweep.get('runs') or [] if r not in runs])
    try:
        os.makedirs(dest, exist_ok=True)
        tempfile.NamedTemporaryFile(dir=dest, prefix='.probe-').close()
    except OSError as e:
        raise RecordsError('%s is not a writable directory: %s' % (dest, e.strerror or e)) from None
    written = 0
    for rel, summary, curve in trials:
        folder = os.path.join(dest, rel)
        try:
            if portable(read_object(os.path.join(folder, 'summary.json'))) == summary:
                continue
        except (OSError, ValueError):
            pass                        # none there, or unreadable: write it
        os.makedirs(folder, exist_ok=True)
        if curve is not None:           # coverage.csv first: a trial is done once its summary is there
            write_atomic(os.path.join(folder, 'coverage.csv'), curve)
        write_atomic(os.path.join(folder, 'summary.json'), json.dumps(summary, indent=2) + '\n')
        written += 1
    if sweep is not None:
        write_atomic(mine, json.dumps(sweep, indent=2) + '\n')
    return written, len(trials) - written


def main(argv=None):
    parser = argparse.ArgumentParser(prog='python -m uav_explorer.study.records',
                                     description="Keeps a sweep's trial records (summary.json, coverage.csv "
                                                 'every STEP s, sweep.json) in DEST, in the same layout.')
    parser.add_argument('src', metavar='DIR', help='a sweep directory (or records) to copy from')
    parser.add_argument('dest', metavar='DEST', help='where the records go (e.g. docs/reproduction)')
    parser.add_argument('--step', type=float, default=STEP, help='[s] keep a coverage.csv row every STEP s '
                        '(default %g; the report reads 60, 120, 300 s and the end)' % STEP)
    a = parser.parse_args(argv)
    if not os.path.isdir(a.src):
        print('records: %s is not a directory' % a.src, file=sys.stderr)
        return 2
    try:
        written, same = keep(a.src, a.dest, a.step)
    except (OSError, ValueError) as e:
        print('records: %s' % e, file=sys.stderr)
        return 2
    print('records: %d trial(s) of %s written to %s, %d already there (coverage.csv every %g s)'
          % (written, a.src, a.dest, same, a.step))
    return 0


if __name__ == '__main__':
    sys.exit(main())
