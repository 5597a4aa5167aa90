"""The CPU kind a trial records (summary.json's versions.cpu) and what bench/same_results.py makes of
it: two records of one trial agree to the last bit only when made on one kind."""
import os
import sys

import numpy as np
import pytest

from uav_explorer.components import experiment_monitor
from uav_explorer.core import machine

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
from bench import same_results  # noqa: E402

try:
    from numpy._core import _multiarray_umath as umath
except ImportError:  # numpy < 2
    from numpy.core import _multiarray_umath as umath


def test_the_cpu_kind_names_the_widest_simd_level_numpy_runs_here():
    kind = machine.cpu_kind()
    level = kind.rsplit(' numpy ', 1)[1]
    assert umath.__cpu_features__[level]                      # this CPU has it
    wider = list(umath.__cpu_dispatch__)[list(umath.__cpu_dispatch__).index(level) + 1:] \
        if level in umath.__cpu_dispatch__ else list(umath.__cpu_dispatch__)
    assert not any(umath.__cpu_features__.get(t) for t in wider)  # and none wider
    assert experiment_monitor.versions()['cpu'] == kind


def test_an_avx512_machine_is_told_apart(monkeypatch):
    features = dict(umath.__cpu_features__, **{t: True for t in umath.__cpu_dispatch__})
    monkeypatch.setattr(umath, '__cpu_features__', features)
    assert machine.cpu_kind().endswith('numpy ' + list(umath.__cpu_dispatch__)[-1])


@pytest.mark.parametrize('old, new, said', [
    ('AMD EPYC, numpy X86_V4', 'AMD EPYC, numpy X86_V3',
     '[another CPU kind: the record AMD EPYC, numpy X86_V4, this trial AMD EPYC, numpy X86_V3]'),
    (None, 'AMD EPYC, numpy X86_V3', '[the record does not say its CPU kind]'),
    ('AMD EPYC, numpy X86_V3', 'AMD EPYC, numpy X86_V3', '[the same CPU kind: AMD EPYC, numpy X86_V3]'),
])
def test_a_differing_trial_says_on_which_kinds_both_were_made(old, new, said):
    record = {'versions': {'numpy': np.__version__}} if old is None else {'versions': {'cpu': old}}
    assert same_results.cpu_note(record, {'versions': {'cpu': new}}) == said
