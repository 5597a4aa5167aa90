"""The lock-step schedule (uav_explorer.sim.schedule): the order of events in one sync period, which the
sim node and the in-process engine both step by."""
from uav_explorer.sim import schedule


def test_one_sync_period_at_the_default_rates():
    # 200 Hz physics, 100 Hz state, 40 Hz scans, a sync point every 0.05 s
    period = schedule.period(scan_every=5, state_every=2, sync_every=10, first=1)
    assert [k for k, _ in period] == list(range(1, 11))
    by_step = dict(period)
    assert by_step[1] == ('collisions',)
    assert by_step[2] == ('collisions', 'state')
    assert by_step[5] == ('collisions', 'clock', 'scan')             # a scan instant that is no state instant
    assert by_step[10] == ('collisions', 'clock', 'state', 'scan', 'sync')
    assert sum('scan' in e for e in by_step.values()) == 2 and sum('state' in e for e in by_step.values()) == 5


def test_at_a_scan_instant_the_transform_and_the_state_come_before_the_scan():
    for k in range(1, 201):
        e = schedule.events(k, 5, 2, 10)
        if 'scan' in e:
            assert e.index('clock') < e.index('scan')
            if 'state' in e:
                assert e.index('state') < e.index('scan')
        if 'sync' in e:
            assert e[-1] == 'sync'
        assert e[0] == 'collisions'


def test_before_the_first_step_the_static_transform_clock_and_state_go_out():
    assert schedule.START == ('tf_static', 'clock', 'state')
