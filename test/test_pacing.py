"""Wall-clock pacing with synthetic times: no drift, catch-up, overruns, dropped ticks."""

import pytest

from hybrid_actuator_sim.pacing import WallClockPacer


def test_on_time_calls_run_their_ticks_and_never_drift():
    pacer = WallClockPacer(1000.0, ticks_per_call=2)
    assert pacer.due(10.0) == 1  # the first call starts the clock with one tick
    total = 1
    for k in range(1, 501):  # a call every 2 ms of wall time for 1 s
        total += pacer.due(10.0 + 0.002 * k)
    assert total == 1001 and pacer.overruns == 0  # 1 kHz, exactly, over the second


def test_a_late_call_catches_up_and_counts_an_overrun():
    pacer = WallClockPacer(1000.0, ticks_per_call=1)
    pacer.due(0.0)
    assert pacer.due(0.0105) == 10  # 10.5 ms late: the owed ticks, back to back
    assert pacer.overruns == 1 and pacer.slipped == 0
    assert pacer.due(0.0115) == 1


def test_too_far_behind_drops_the_backlog_and_says_so():
    pacer = WallClockPacer(1000.0, max_catchup=50)
    pacer.due(0.0)
    assert pacer.due(0.2) == 50  # 200 ms owed: at most 50 now
    assert pacer.slipped == 150
    assert pacer.due(0.201) == 1  # and on time again from there


def test_bad_rate_is_refused():
    with pytest.raises(ValueError, match='rate_hz = 0'):
        WallClockPacer(0)
