"""A trial directory: its files' names and columns, the summary, refusing to overwrite. ROS-free."""
import csv
import glob
import io
import os
import tempfile

from uav_explorer.core.files import (DISK_FULL, disk_full, read_json, read_object,  # noqa: F401 (theirs too)
                                    write_atomic)

#: The columns of coverage.csv, in order (sim time, then every metric of docs/design.md, "Metrics").
#: the columns of coverage.csv; those after ``replans`` came with the reconstruction scores (mean over
#: the targets, every RECON_PERIOD_S of sim time; blank before the first), and a record made before
#: them compares on the columns it has (records.project)
COLUMNS = ('t', 'mesh_coverage', 'cell_coverage', 'surface_completeness', 'target_completeness',
           'surface_accuracy', 'occupied_voxels', 'collisions', 'path_length_m', 'replans',
           'target_recall_5cm', 'target_fscore_5cm', 'target_recall_10cm', 'target_fscore_10cm')
RECON_COLUMNS = COLUMNS[10:]
METRICS = ('mesh_coverage', 'cell_coverage', 'surface_completeness', 'target_completeness', 'surface_accuracy',
           'collisions', 'path_length_m', 'replans', 'wall_s', 'rtf')


class TrialExists(RuntimeError):
    """The output directory already holds a complete trial."""


def summary_paths(out_dir):
    """The summary.json files of a sweep directory's trials (DIR/<world>/<strategy>/<seed>/), sorted."""
    return sorted(glob.glob(os.path.join(out_dir, '*', '*', '*', 'summary.json')))


def no_trials(out_dir):
    """The message for a sweep directory without trials."""
    return 'no trials under %s (expected %s)' % (
        out_dir, os.path.join(out_dir, '<world>', '<strategy>', '<seed>', 'summary.json'))


def read_summary(folder):
    """The summary.json of a trial directory, or None if there is none (or it is unreadable)."""
    return read_json(os.path.join(folder, 'summary.json'))


def interrupted(summary):
    """A trial stopped from outside (Ctrl-C of its sweep or roslaunch): not a failure, just not run."""
    return summary.get('status') != 'ok' and str(summary.get('reason', '')).startswith('interrupted')


def is_complete(folder):
    s = read_summary(folder)
    return bool(s) and s.get('status') == 'ok'


def prepare(folder, overwrite=False):
    """Creates the trial directory; refuses one that holds a complete trial unless overwrite.

    Raises:
        TrialExists: a complete trial is there and overwrite is False.
        OSError: the directory cannot be created or written.
    """
    if is_complete(folder) and not overwrite:
        raise TrialExists('%s already holds a complete trial (summary.json status ok); pass overwrite:=true '
                          'to replace it' % folder)
    os.makedirs(folder, exist_ok=True)
    probe = tempfile.NamedTemporaryFile(dir=folder, prefix='.probe-')
    probe.close()


def csv_text(rows):
    """coverage.csv text of rows (dicts with COLUMNS keys)."""
    out = io.StringIO()
    w = csv.DictWriter(out, fieldnames=COLUMNS, extrasaction='ignore', lineterminator='\n')
    w.writeheader()
    for r in rows:
        w.writerow({k: ('%.6g' % v if isinstance(v, float) else v) for k, v in r.items()})
    return out.getvalue()


def summary(status, reason, info, metrics):
    """The summary.json dict: status ('ok' or 'failed'), reason, the trial's settings and metrics."""
    out = {'status': status, 'reason': reason}
    out.update(info)
    out.update({k: metrics.get(k) for k in METRICS})
    out.update({k: v for k, v in metrics.items() if k not in out})
    return out


#: summary.json fields that describe the machine or the run, not the trial: left out when two trials
#: are compared (wall time and its RTF, package versions, the world file's path, which engine ran it,
#: CPU and planning-time figures, the reason's wording of an ok trial)
MACHINE = ('wall_s', 'rtf', 'versions', 'world_file', 'engine', 'components_cpu_s', 'planning_time_ms')
#: the files of a trial directory that must be the same, byte for byte, in two runs of one trial
SAME_FILES = ('summary.json', 'coverage.csv', 'map.bt', 'reconstruction.ply', 'overview.png')


def differences(a, b, ignore=()):
    """What differs between two trial directories of the same world, strategy and seed (an empty list:
    the same trial): the files of SAME_FILES and targets/*.ply byte for byte, summary.json field for
    field (in order) but for MACHINE and the fields named in `ignore`."""
    out = []
    names = set(SAME_FILES) - {'summary.json'}
    for folder in (a, b):
        t = os.path.join(folder, 'targets')
        names |= {os.path.join('targets', n) for n in (os.listdir(t) if os.path.isdir(t) else [])}
    for name in sorted(names):
        try:
            with open(os.path.join(a, name), 'rb') as fa, open(os.path.join(b, name), 'rb') as fb:
                if fa.read() != fb.read():
                    out.append(name)
        except OSError:
            out.append(name + ' (missing)')
    try:
        sa, sb = (read_object(os.path.join(d, 'summary.json')) for d in (a, b))
    except (OSError, ValueError):
        return out + ['summary.json (missing)']
    skip = set(MACHINE) | set(ignore)
    strip = [[(k, v) for k, v in s.items() if k not in skip] for s in (sa, sb)]
    if strip[0] != strip[1]:
        keys = [k for k, _ in strip[0]]
        changed = sorted({k for k in set(sa) | set(sb) if k not in skip and sa.get(k) != sb.get(k)})
        out.append('summary.json (%s)' % (', '.join(changed) if changed else 'field order: %s' % keys))
    return out
