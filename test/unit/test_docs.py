"""The documentation a user reads: every relative link and image resolves, every command a page shows
in a code block parses with the package's own parsers, the README stays short, and the pages cite no
document the repository does not have."""
import glob
import importlib.util
import os
import re
import shlex

import pytest

from uav_explorer.core.world import WorldError, load_world, world_names
from uav_explorer.planning import strategies
from uav_explorer.study.report import cli as report_cli
from uav_explorer.study.sweep import args as sweep_args
from uav_explorer.trial import args as trial_args
from uav_explorer.trial import interface

#: the checkout this file is in (resources.package_dir() may be a workspace folder of links to it)
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.realpath(__file__))))
#: documents that are not in the repository; nothing may cite them (spelt apart so this file does not)
ABSENT = ['DESIGN' + '.md', 'STYLE' + '.md']
#: top-level folders of the repository: a path in a command or an inline code span starting with one
#: of them must exist
REPO_DIRS = ('src', 'config', 'bench', 'test', 'launch', 'scripts', 'docs', 'rviz', 'urdf', 'msg', 'srv', 'deps')
#: commands a page may show that this test does not check further
PLAIN_COMMANDS = {'cd', 'git', 'apt-get', 'pip', 'catkin_make', 'dask', 'export', 'mkdir', 'ls', 'cat', 'cp',
                  'rosbag', 'rviz', 'rostopic', 'rosparam', 'vmstat'}
SKIP_DIRS = {'.git', '.venv', '.ws', 'results', '.pytest_cache', '__pycache__'}


def rel(path):
    return os.path.relpath(path, ROOT)


def markdown_files():
    """Every .md file of the repository (not the venv, the workspace or results)."""
    out = []
    for top, dirs, files in os.walk(ROOT):
        dirs[:] = sorted(d for d in dirs if d not in SKIP_DIRS)
        out += [os.path.join(top, f) for f in sorted(files) if f.endswith('.md')]
    return out


def pages():
    """The pages a user reads: README.md, CHANGELOG.md, docs/*.md and each study's docs/*/STUDY.md (the
    reports, docs/*/table.md, are generated and only have their links checked)."""
    found = [os.path.join(ROOT, 'README.md'), os.path.join(ROOT, 'CHANGELOG.md')]
    found += sorted(glob.glob(os.path.join(ROOT, 'docs', '*.md')))
    found += sorted(glob.glob(os.path.join(ROOT, 'docs', '*', 'STUDY.md')))
    return found


def read(path):
    with open(path, encoding='utf-8') as f:
        return f.read()


FENCE = re.compile(r'^( *)```([^\n`]*)\n(.*?)^\1```[ \t]*$', re.M | re.S)


def without_code(text):
    """The text with fenced blocks blanked (line numbers kept) and inline code spans removed."""
    text = FENCE.sub(lambda m: '\n' * m.group(0).count('\n'), text)
    return re.sub(r'`[^`\n]*`', '', text)


def blocks(text):
    """(first line number, language, body) of each fenced block."""
    for m in FENCE.finditer(text):
        line = text.count('\n', 0, m.start()) + 2
        yield line, m.group(2).strip().lower(), m.group(3)


# -- links ---------------------------------------------------------------------------------------------

LINK = re.compile(r'!?\[[^\]]*\]\(\s*<?([^)\s>]+)>?(?:\s+"[^"]*")?\s*\)')
HTML_LINK = re.compile(r'<(?:img|a)\b[^>]*\b(?:src|href)="([^"]+)"', re.I)


def slug(heading):
    """The anchor GitHub gives a heading."""
    text = re.sub(r'`([^`]*)`', r'\1', heading.strip().lower())
    text = re.sub(r'\[([^\]]*)\]\([^)]*\)', r'\1', text)
    return re.sub(r'[^\w\- ]', '', text).replace(' ', '-')


def anchors(path):
    seen, out = {}, set()
    for line in without_code(read(path)).splitlines():
        m = re.match(r'#{1,6}\s+(.*?)\s*#*\s*$', line)
        if m:
            s = slug(m.group(1))
            n = seen.get(s, 0)
            seen[s] = n + 1
            out.add(s if n == 0 else '%s-%d' % (s, n))
    return out


def link_problems(path, text=None):
    """What is wrong with the relative links and images of one Markdown file."""
    text = read(path) if text is None else text
    problems = []
    for i, line in enumerate(without_code(text).splitlines(), 1):
        for target in LINK.findall(line) + HTML_LINK.findall(line):
            if re.match(r'[a-z][a-z0-9+.-]*:', target, re.I):
                continue  # http:, https:, mailto:
            where, _, anchor = target.partition('#')
            dest = os.path.normpath(os.path.join(os.path.dirname(path), where)) if where else path
            if not os.path.exists(dest):
                problems.append('%s:%d: %s: no such file or folder' % (rel(path), i, target))
            elif anchor and dest.endswith('.md') and anchor not in anchors(dest):
                problems.append('%s:%d: %s: no heading with that anchor in %s' % (rel(path), i, target, rel(dest)))
    return problems


@pytest.mark.parametrize('path', markdown_files(), ids=rel)
def test_every_relative_link_and_image_resolves(path):
    assert link_problems(path) == []


def test_no_file_cites_a_document_the_repository_does_not_have():
    cited = []
    for top, dirs, files in os.walk(ROOT):
        dirs[:] = [d for d in dirs if d not in SKIP_DIRS]
        for f in files:
            if f.endswith(('.png', '.pyc', '.bt', '.bag', '.ply', '.csv', '.json', '.nbi', '.nbc')):
                continue
            path = os.path.join(top, f)
            try:
                text = read(path)
            except UnicodeDecodeError:
                continue
            cited += ['%s: %s' % (rel(path), name) for name in ABSENT if name in text]
    assert cited == []


def test_readme_is_short():
    assert len(read(os.path.join(ROOT, 'README.md')).splitlines()) <= 300


def test_the_readme_shows_no_p_values():
    text = read(os.path.join(ROOT, 'README.md'))
    assert re.findall(r'\bp\s*[=<>≤]\s*[0-9.]', text) == [], 'p-values belong on the study pages'


HEX = re.compile(r'\b(?=[0-9a-f]*[0-9])(?=[0-9a-f]*[a-f])[0-9a-f]{7,40}\b')


@pytest.mark.parametrize('path', pages(), ids=rel)
def test_headings_name_no_issue_numbers_or_commits(path):
    for line in without_code(read(path)).splitlines():
        if line.startswith('#'):
            assert not re.search(r'\bissues?\s*#?\d+|#\d+\b', line, re.I), (rel(path), line)
            assert not HEX.search(line), (rel(path), line)


# -- commands ------------------------------------------------------------------------------------------

def shown_commands(path):
    """(line number, command line) of every command a page shows in a shell code block: the lines that
    start with '$ ' where there are any (the rest is output), else every line but comments."""
    out = []
    for first, lang, body in blocks(read(path)):
        if lang not in ('', 'bash', 'sh', 'shell', 'console'):
            continue
        lines = body.splitlines()
        prompted = any(l.lstrip().startswith('$ ') for l in lines)
        joined, start = '', None
        for n, raw in enumerate(lines):
            line = raw.strip()
            if prompted:
                if not line.startswith('$ ') and not joined:
                    continue
                line = line[2:] if line.startswith('$ ') else line
            if not joined and (not line or line.startswith('#')):
                continue
            if start is None:
                start = first + n
            if line.endswith('\\'):
                joined += line[:-1] + ' '
                continue
            out.append((start, joined + line))
            joined, start = '', None
    return out


def simple_commands(line):
    """The simple commands of a shell line: its words, split at &&, ||, ; and |."""
    words = shlex.split(line, comments=True)
    out, cur = [], []
    for w in words:
        if w in ('&&', '||', ';', '|'):
            out.append(cur)
            cur = []
        else:
            cur.append(w)
    return [c for c in out + [cur] if c]


def makefile_targets():
    return set(re.findall(r'^([A-Za-z0-9_.-]+)\s*:(?!=)', read(os.path.join(ROOT, 'Makefile')), re.M))


def repo_path_must_exist(path, what):
    if path.split('/', 1)[0] in REPO_DIRS and not os.path.exists(os.path.join(ROOT, path)):
        raise AssertionError('%s %s: no such file in the repository' % (what, path))


def check_trial(items, what):
    try:
        a = trial_args.check_args(trial_args.parse_args(items))
    except trial_args.Refused as e:
        raise AssertionError('%s: %s' % (what, e))
    if a.get('nbv_params'):
        repo_path_must_exist(a['nbv_params'], what)


def parse_with(parser, argv, what):
    parser.allow_abbrev = False  # an abbreviation in a page would break when an option is added
    try:
        return parser.parse_args(argv)
    except SystemExit:
        raise AssertionError('%s: %s refuses %r' % (what, parser.prog, argv))


def check_world(name, what):
    try:
        load_world(name)
    except (WorldError, OSError, ValueError) as e:
        raise AssertionError('%s: world %r (%s); worlds: %s' % (what, name, e, ', '.join(world_names())))


def check_sweep(argv, what):
    a = parse_with(sweep_args.parser(), argv, what)
    for w in (w for item in a.worlds for w in item.split(',') if w):
        check_world(w, what)
    for s in (s for item in a.strategies for s in item.split(',') if s):
        assert s in strategies.names() or ':' in s, '%s: no strategy %r (registered: %s)' % (
            what, s, ', '.join(strategies.names()))
    if a.nbv_params:
        repo_path_must_exist(a.nbv_params, what)


def check_report(argv, what):
    a = parse_with(report_cli.parser(), argv, what)
    for path in a.others + a.claims + ([a.paper] if a.paper else []):
        repo_path_must_exist(path, what)
        if path.split('/', 1)[0] in REPO_DIRS:
            continue
        assert path.startswith('results/'), '%s: %s is neither in the repository nor under results/' % (what, path)


def check_command(words, what):
    """Raises AssertionError when one simple command a page shows would not run as shown."""
    words = list(words)
    while words and (words[0] == 'sudo' or re.match(r'[A-Za-z_][A-Za-z0-9_]*=', words[0])):
        words.pop(0)
    if not words:
        return
    cmd, rest = words[0], words[1:]
    if cmd == 'make':
        args = dict(w.split('=', 1) for w in rest if '=' in w)
        targets = [w for w in rest if '=' not in w]
        assert targets, '%s: make without a target' % what
        for t in targets:
            assert t in makefile_targets(), '%s: the Makefile has no target %r' % (what, t)
        extra = shlex.split(args.get('ARGS', ''))
        if 'run' in targets or 'demo' in targets:
            check_trial(extra, what)
        if 'sweep' in targets:
            check_sweep(extra, what)
    elif cmd == 'rosrun':
        assert rest[:1] == ['uav_explorer'] and len(rest) >= 2, '%s: rosrun of another package' % what
        script = rest[1]
        assert os.path.isfile(os.path.join(ROOT, 'scripts', script)), '%s: no script scripts/%s' % (what, script)
        if script == 'trial':
            check_trial(rest[2:], what)
        elif script == 'sweep':
            check_sweep(rest[2:], what)
    elif cmd == 'roslaunch':
        assert rest[:1] == ['uav_explorer'] and len(rest) >= 2, '%s: roslaunch of another package' % what
        launch = rest[1]
        assert os.path.isfile(os.path.join(ROOT, 'launch', launch)), '%s: no launch/%s' % (what, launch)
        declared = interface.declared(launch)
        for item in rest[2:]:
            name, sep, value = item.partition(':=')
            assert sep, '%s: %r is not name:=value' % (what, item)
            assert name in declared, '%s: %s declares no argument %r (it has %s)' % (
                what, launch, name, ', '.join(declared))
            if name == 'world':
                check_world(value, what)
    elif cmd == 'rostest':
        assert rest[:1] == ['uav_explorer'] and len(rest) >= 2, '%s: rostest of another package' % what
        assert os.path.isfile(os.path.join(ROOT, 'test', 'rostest', rest[1])), '%s: no test/rostest/%s' % (
            what, rest[1])
    elif cmd in ('python', 'python3'):
        if rest[:1] == ['-m']:
            module = rest[1]
            assert importlib.util.find_spec(module) is not None, '%s: no module %s' % (what, module)
            if module == 'uav_explorer.study.report':
                check_report(rest[2:], what)
            elif module == 'uav_explorer.study.sweep':
                check_sweep(rest[2:], what)
        else:
            assert rest and os.path.isfile(os.path.join(ROOT, rest[0])), '%s: no file %s' % (what, rest[:1])
    elif cmd == 'source':
        assert rest and (os.path.isfile(os.path.join(ROOT, rest[0])) or rest[0].endswith('setup.bash')), \
            '%s: cannot source %s' % (what, rest[:1])
    else:
        assert cmd in PLAIN_COMMANDS, '%s: %r is not a command this test knows' % (what, cmd)


def all_shown_commands():
    return [(rel(path), n, line) for path in pages() for n, line in shown_commands(path)]


@pytest.mark.parametrize('page, line, command', all_shown_commands(),
                         ids=['%s:%d' % (p, n) for p, n, _ in all_shown_commands()])
def test_every_shown_command_parses(page, line, command, monkeypatch):
    monkeypatch.chdir(ROOT)  # relative paths in a shown command are the checkout's
    for words in simple_commands(command):
        check_command(words, '%s:%d: %s' % (page, line, command))


def test_the_readme_starts_with_make_demo_and_make_test():
    path = os.path.join(ROOT, 'README.md')
    first = [line for _, line in shown_commands(path)][:2]
    assert [shlex.split(c, comments=True) for c in first] == [['make', 'demo'], ['make', 'test']]


@pytest.mark.parametrize('command', [
    "make sweep ARGS='--worlds office --seedz 3 --out results/x'",       # a misspelt option
    "make sweep ARGS='--worlds ofice --out results/x'",                  # a world that does not exist
    "make sweep ARGS='--seed 3 --out results/x'",                        # an abbreviation
    "make run ARGS='world:=office seeed:=1'",                            # an argument the launch file lacks
    "rosrun uav_explorer trial strategy:=zigzag",                        # no such strategy
    "roslaunch uav_explorer experiment.launch rviz:=true real_time_fator:=1",
    "roslaunch uav_explorer expriment.launch",
    "python -m uav_explorer.study.report docs/reproduction --wiht docs/new_worlds_rerun2",
    "python -m uav_explorer.study.report results/x --with docs/no_such_study",
    "python bench/no_such_bench.py",
    "make no_such_target",
    "rosrun uav_explorer no_such_script",
    "frobnicate --now",
])
def test_the_command_check_fails_on_a_misspelling(command, monkeypatch):
    monkeypatch.chdir(ROOT)
    with pytest.raises(AssertionError):
        for words in simple_commands(command):
            check_command(words, command)


def test_the_link_check_fails_on_a_broken_link_or_anchor():
    page = os.path.join(ROOT, 'docs', 'studies.md')
    assert link_problems(page, '[a](sweeps.md#no-such-heading)\n![b](no_such.png)\n[c](design.md)\n') == [
        'docs/studies.md:1: sweeps.md#no-such-heading: no heading with that anchor in docs/sweeps.md',
        'docs/studies.md:2: no_such.png: no such file or folder']


# -- paths and studies ---------------------------------------------------------------------------------

@pytest.mark.parametrize('path', pages(), ids=rel)
def test_the_repository_paths_a_page_names_exist(path):
    missing = []
    for span in re.findall(r'`([^`\n]+)`', FENCE.sub('', read(path))):
        span = span.rstrip('/')
        if re.fullmatch(r'(%s)/[A-Za-z0-9_./-]+' % '|'.join(REPO_DIRS), span) and \
                not os.path.exists(os.path.join(ROOT, span)):
            missing.append(span)
    assert missing == []


def record_folders():
    # a study's folder has its sweep's sweep.json, or at least its page (a sweep whose machine was lost
    # before it wrote sweep.json still leaves records)
    return sorted({os.path.basename(os.path.dirname(p)) for f in ('sweep.json', 'STUDY.md')
                   for p in glob.glob(os.path.join(ROOT, 'docs', '*', f))})


def test_every_record_folder_has_a_study_page_that_the_index_lists():
    index = read(os.path.join(ROOT, 'docs', 'studies.md'))
    for name in record_folders():
        assert os.path.isfile(os.path.join(ROOT, 'docs', name, 'STUDY.md')), name
        assert '](%s/STUDY.md)' % name in index, name


@pytest.mark.parametrize('name', record_folders())
def test_a_study_page_says_its_status_and_copies_its_tables_from_the_reports(name):
    text = read(os.path.join(ROOT, 'docs', name, 'STUDY.md'))
    assert re.search(r'\*\*Status: (current|superseded|a check|the records are current|running)', text), name
    reports = set()
    for path in glob.glob(os.path.join(ROOT, 'docs', '*', 'table.md')):
        reports |= set(read(path).splitlines())
    copied = [line for line in FENCE.sub('', text).splitlines()
              if line.startswith('|') and not re.fullmatch(r'[|\- ]+', line)]
    if os.path.isfile(os.path.join(ROOT, 'docs', name, 'table.md')):
        assert copied, '%s: no rows of its report' % name
    assert [line for line in copied if line not in reports] == [], 'rows not copied from a table.md'


def test_the_index_counts_the_trials_each_study_keeps():
    """docs/studies.md's trials column is the number of trial records in the study's folder."""
    rows = [line for line in read(os.path.join(ROOT, 'docs', 'studies.md')).splitlines()
            if re.match(r'\| \[[^\]]+\]\([a-z0-9_]+/STUDY\.md\)', line)]
    assert len(rows) == len(record_folders())
    for row in rows:
        name = re.search(r'\]\(([a-z0-9_]+)/STUDY\.md\)', row).group(1)
        count = int([c.strip() for c in row.strip().strip('|').split('|')][2])
        kept = glob.glob(os.path.join(ROOT, 'docs', name, '*', '*', '*', 'summary.json'))
        assert count == len(kept), name
