"""The thread choice of a run: auto (the faster of one thread and numba's count, by measurement) or fixed."""

import numba
import numpy as np
import pytest

from sphablate.solver import simulate, threads
from sphablate.solver.threads import ThreadChooser


def _drive(chooser, seconds_per_step, chunks):
    """Run ``chunks`` chunks through the chooser with the given time per step per thread count; the counts used."""
    used = []
    for _ in range(chunks):
        count, steps = chooser.next()
        chooser.observe(count, steps, steps * seconds_per_step[count])
        used.append((count, steps))
    return used


@pytest.mark.parametrize("faster", [1, 2])
def test_auto_keeps_the_faster_count_after_short_trials(faster):
    times = {1: 1.0, 2: 0.5} if faster == 2 else {1: 1.0, 2: 8.0}  # idle: two help; busy: two lose 8x
    chooser = ThreadChooser(100_000, 800, threads.AUTO)
    chooser.counts = [1, 2]  # as on a machine with two threads
    used = _drive(chooser, times, 40)
    assert used[0] == (1, 100) and used[1] == (2, 100)  # two short trials first
    assert chooser.most_used == faster
    trial_share = sum(s for c, s in used if c != faster) / sum(s for _, s in used)
    assert trial_share < 0.05  # the other count only in short trials, every RETRIAL_CHUNKS chunks


def test_auto_follows_a_change_of_load():
    chooser = ThreadChooser(100_000, 800, threads.AUTO)
    chooser.counts = [1, 2]
    _drive(chooser, {1: 1.0, 2: 0.5}, 20)
    assert chooser.current == 2
    _drive(chooser, {1: 1.0, 2: 8.0}, 2 * (threads.RETRIAL_CHUNKS + 1))  # another process takes a core
    assert chooser.current == 1


def test_a_small_run_and_a_fixed_choice_use_one_count():
    assert ThreadChooser(threads.MIN_PARTICLES_PER_THREAD - 1, 100, threads.AUTO).counts == [1]
    assert ThreadChooser(10**6, 100, 1).counts == [1]
    with pytest.raises(ValueError, match="thread choice"):
        threads.set_thread_choice(0)


def test_auto_runs_give_the_fixed_runs_results(make_scene):
    """Switching counts between chunks changes nothing: the same run auto and on one thread, bitwise."""
    if numba.config.NUMBA_NUM_THREADS < 2:
        pytest.skip("numba has a single thread on this machine")
    scene = make_scene(domain={"dimension": 3, "size_um": [4.0, 4.0, 4.0], "spacing_um": 0.2},
                       laser={"fluence_J_cm2": 6.0, "pulse_duration_ns": 1.0}, numerics={"reduce": False})
    numba.set_num_threads(2)
    auto = simulate(scene)
    threads.set_thread_choice(1)
    one = simulate(scene)
    assert one.attrs["threads"] == 1 and auto.attrs["thread_choice"] == "auto"
    for name in ("ablation_depth", "peak_surface_temperature", "depth", "surface_temperature", "absorbed_energy"):
        assert np.array_equal(auto[name].values, one[name].values), name
