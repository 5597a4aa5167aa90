"""What a map missed: the completeness metrics of one trial broken down by surface, height and side.

ROS-free. ``target_completeness`` says how much of the ducks is in the map, not which part is not;
this says where the missed ground-truth samples (docs/design.md, "Metrics") are: per surface of the world, per
height band, and per side of each target (the azimuth of a sample about its object's footprint
centre, 0° facing +x, 90° facing +y). It is how we found that all autonomous strategies end at the
same ceiling on single_target (the misses all lie below 0.19 m, under the duck's body) and that
frontier exploration sees the duck's far side last.

    python -m uav_explorer.evaluation.breakdown TRIAL_DIR [TRIAL_DIR ...] [--world NAME] [--z-step 0.2]
                                     [--sectors 8] [--json] [--plot FILE.png]

TRIAL_DIR is a trial directory (its ``map.bt`` is scored, its ``summary.json`` names the world) or a
``.bt``/``.ot`` file with ``--world``. Several maps of one world are broken down in turn, and
``--plot`` draws them side by side: the target samples covered per height band and per side, a line
per map. Exit status 2 on bad input, with the reason; nothing is written then.
"""
import argparse
import json
import os
import sys

import numpy as np

from uav_explorer.core.files import write_png
from uav_explorer.core.world import WorldError, load_world, of_summary
from uav_explorer.evaluation import scoring, trial_dir


def bands(values, covered, edges):
    """Rows (lo, hi, samples, covered fraction or None) of values binned by edges (lo <= v < hi; the
    last bin also takes v == its hi)."""
    values = np.asarray(values, dtype=np.float64)
    idx = np.clip(np.searchsorted(edges, values, side='right') - 1, 0, len(edges) - 2)
    rows = []
    for i in range(len(edges) - 1):
        m = idx == i
        n = int(m.sum())
        rows.append((float(edges[i]), float(edges[i + 1]), n, float(covered[m].mean()) if n else None))
    return rows


def height_edges(z, step):
    """Band edges [m] from 0 (or below, if samples are) in steps of step up to the highest sample."""
    if step <= 0:
        raise ValueError('z step must be > 0, got %r' % (step,))
    lo = min(0.0, float(np.floor(np.min(z) / step) * step)) if len(z) else 0.0
    hi = float(np.max(z)) if len(z) else step
    n = max(1, int(np.ceil((hi - lo) / step - 1e-9)))
    return lo + step * np.arange(n + 1)


def azimuths(points, centres_xy):
    """Degrees in [-180, 180) of each point about its own centre (rows of centres_xy)."""
    d = np.asarray(points)[:, :2] - np.asarray(centres_xy)
    a = np.degrees(np.arctan2(d[:, 1], d[:, 0]))
    return np.where(a >= 180.0, a - 360.0, a)


def footprint_centre(surface):
    """(2,) x/y centre [m] of a surface's axis-aligned bounds."""
    lo, hi = surface.aabb()
    return (lo[:2] + hi[:2]) / 2


def breakdown(scorer, world, centers, z_step=0.2, sectors=8):
    """The breakdown of one map.

    Args:
        scorer (scoring.Scorer): of ``world``.
        world (uav_explorer.core.world.World): the world.
        centers (np.ndarray): (M, 3) occupied voxel centres [m] (:func:`scoring.occupied_centers`).
        z_step (float): height band [m].
        sectors (int): sides per target (azimuth sectors of 360 / sectors degrees).

    Returns:
        dict: ``surface_completeness``, ``target_completeness`` (None without targets), ``surfaces``
        (rows name, target, samples, covered), and for the target samples ``target_height`` and
        ``target_side`` (rows lo, hi, samples, covered fraction or None).
    """
    if int(sectors) < 1:
        raise ValueError('sectors must be >= 1, got %r' % (sectors,))
    covered = scorer.covered(centers)
    surfaces = world.surfaces()
    rows = []
    for i, s in enumerate(surfaces):
        m = scorer.surface == i
        if m.any():
            rows.append({'name': s.name, 'target': bool(s.target), 'samples': int(m.sum()),
                         'covered': float(covered[m].mean())})
    out = {'surface_completeness': float(covered.mean()) if len(covered) else 0.0,
           'target_completeness': None, 'surfaces': rows, 'target_height': [], 'target_side': []}
    t = scorer.target
    if not t.any():
        return out
    pts, cov = scorer.samples[t], covered[t]
    centres = np.array([footprint_centre(s) for s in surfaces])
    out['target_completeness'] = float(cov.mean())
    out['target_height'] = bands(pts[:, 2], cov, height_edges(pts[:, 2], z_step))
    width = 360.0 / int(sectors)
    out['target_side'] = bands(azimuths(pts, centres[scorer.surface[t]]), cov,
                               -180.0 + width * np.arange(int(sectors) + 1))
    return out


def _pct(v):
    return '   n/a' if v is None else '%5.1f%%' % (100 * v)


def format_text(result, title):
    """The breakdown as text for a terminal."""
    lines = [title,
             'surface_completeness %s, target_completeness %s' % (_pct(result['surface_completeness']).strip(),
                                                                 _pct(result['target_completeness']).strip()),
             'by surface (samples, covered):']
    for r in result['surfaces']:
        lines.append('  %-24s %6d %s%s' % (r['name'], r['samples'], _pct(r['covered']),
                                          '  (target)' if r['target'] else ''))
    if result['target_height']:
        lines.append('target samples by height [m] (samples, covered, missed):')
        lines += _band_lines(result['target_height'], '[%5.2f, %5.2f)')
        lines.append('target samples by side, azimuth about the target centre [deg] (samples, covered, missed):')
        lines += _band_lines(result['target_side'], '[%+6.1f, %+6.1f)')
    return '\n'.join(lines)


def _band_lines(rows, edges_fmt):
    """One line per (lo, hi, samples, covered fraction) row: edges, samples, covered, missed."""
    return ['  %s %6d %s %6d' % (edges_fmt % (lo, hi), n, _pct(f), 0 if f is None else round(n * (1 - f)))
            for lo, hi, n, f in rows]


def label(path):
    """A map's name in a figure: ``strategy/seed at T s`` from its trial's summary.json, with the
    parameters of a variant (``nbv_params``: ``view_gain/heights=[0.5, 1.0]``); else the path."""
    folder = path if os.path.isdir(path) else os.path.dirname(path)
    s = trial_dir.read_summary(folder) if os.path.isfile(os.path.join(folder, 'summary.json')) else None
    if not (s and s.get('strategy') is not None and s.get('seed') is not None):
        return os.path.normpath(path)
    text = '%s/%s' % (s['strategy'], s['seed'])
    if s.get('duration') is not None:
        text += ' at %g s' % float(s['duration'])
    if isinstance(s.get('nbv_params'), dict):
        flat = []

        def walk(d, prefix):
            for k, v in d.items():
                if isinstance(v, dict):
                    walk(v, prefix + str(k) + '/')
                else:
                    flat.append('%s%s=%s' % (prefix, k, json.dumps(v)))
        walk(s['nbv_params'], '')
        text += ', ' + '; '.join(flat)
    return text


def plot(results, labels, world_name, path):
    """Writes a PNG of the target breakdowns of several maps of one world (atomically): covered
    fraction per height band (left) and per side (right), a line per map."""
    import matplotlib
    matplotlib.use('Agg')  # headless; must precede the pyplot import
    import matplotlib.pyplot as plt
    fig, (ax_h, ax_s) = plt.subplots(1, 2, figsize=(10, 4.2), gridspec_kw={'width_ratios': [1, 1.3]})
    try:
        for result, name in zip(results, labels):
            h = [(0.5 * (lo + hi), 100 * f) for lo, hi, _n, f in result['target_height'] if f is not None]
            a = [(0.5 * (lo + hi), 100 * f) for lo, hi, _n, f in result['target_side'] if f is not None]
            line, = ax_h.plot([c for _z, c in h], [z for z, _c in h], marker='o', label=name)
            ax_s.plot([x for x, _c in a], [c for _x, c in a], marker='o', color=line.get_color(), label=name)
        rows = results[0]['target_height']
        ax_h.set_yticks([lo for lo, _hi, _n, _f in rows] + [rows[-1][1]])
        ax_h.set(xlabel='target samples covered [%]', ylabel='height of the sample [m]', xlim=(0, 102),
                 title='by height band')
        ax_s.set(xlabel='side: azimuth about the target centre [deg] (0: facing +x)',
                 ylabel='target samples covered [%]', ylim=(0, 102), xlim=(-180, 180), title='by side')
        ax_s.set_xticks(np.arange(-180, 181, 45))
        for ax in (ax_h, ax_s):
            ax.grid(alpha=0.3)
        ax_s.legend(loc='lower right', fontsize=8)
        fig.suptitle('What the maps missed of the targets: world %s' % world_name)
        fig.tight_layout()
        write_png(path, fig)
    finally:
        plt.close(fig)


def parser():
    ap = argparse.ArgumentParser(prog='breakdown', description=__doc__.split('\n\n')[0])
    ap.add_argument('paths', nargs='+', metavar='path',
                    help='a trial directory (map.bt, summary.json) or a .bt/.ot file; several: of one world')
    ap.add_argument('--world', help="world name or YAML path (default: the trial's summary.json)")
    ap.add_argument('--z-step', type=float, default=0.2, help='height band [m] (0.2)')
    ap.add_argument('--sectors', type=int, default=8, help='sides per target (8)')
    ap.add_argument('--json', action='store_true', help='print JSON instead of text (a list for several maps)')
    ap.add_argument('--plot', metavar='FILE.png', help="also draw the maps' target breakdowns side by side")
    return ap


def resolve(path, world_name):
    """(map path, world name) from the command line; raises ValueError with the reason."""
    if os.path.isdir(path):
        bt = os.path.join(path, 'map.bt')
        if not os.path.isfile(bt):
            raise ValueError('%s: no map.bt in this trial directory' % path)
        if world_name is None:
            summary = trial_dir.read_summary(path)
            if not summary or not summary.get('world'):
                raise ValueError('%s: no readable summary.json naming the world; pass --world' % path)
            try:
                world_name = of_summary(summary)
            except WorldError as e:
                raise ValueError('%s: world %s; pass --world' % (path, e.reason))
        return bt, world_name
    if not os.path.isfile(path):
        raise ValueError('%s: no such trial directory or map file' % path)
    if world_name is None:
        raise ValueError('%s: a map file needs --world' % path)
    return path, world_name


def main(argv=None):
    args = parser().parse_args(argv)
    results = []
    try:
        if args.plot and not args.plot.lower().endswith('.png'):
            raise ValueError('--plot %s: the figure is a PNG; name it FILE.png' % args.plot)
        maps = [resolve(p, args.world) for p in args.paths]
        worlds = sorted({w for _bt, w in maps})
        if len(worlds) > 1:
            raise ValueError('the maps are of different worlds (%s): their bands cannot be compared; '
                             'break them down one world at a time'
                             % ', '.join('%s: %s' % (p, w) for p, (_bt, w) in zip(args.paths, maps)))
        world = load_world(worlds[0])
        scorer = scoring.Scorer(world)
        for bt, _world_name in maps:
            results.append(breakdown(scorer, world, scoring.occupied_centers(scoring.read_tree(bt)),
                                     z_step=args.z_step, sectors=args.sectors))
        if args.plot:
            if not results[0]['target_height']:
                raise ValueError('--plot: world %s has no targets to draw' % worlds[0])
            plot(results, [label(p) for p in args.paths], worlds[0], args.plot)
    except (ValueError, OSError) as e:
        print('breakdown: %s' % e, file=sys.stderr)
        return 2
    if args.json:
        out = [dict(r, map=bt, world=w) for r, (bt, w) in zip(results, maps)]
        print(json.dumps(out[0] if len(out) == 1 else out, indent=1))
    else:
        print('\n\n'.join(format_text(r, '%s (world %s)' % (bt, w)) for r, (bt, w) in zip(results, maps)))
    if args.plot:
        print('breakdown: wrote %s' % args.plot, file=sys.stderr)
    return 0


if __name__ == '__main__':
    sys.exit(main())
