"""How many numba threads a run's kernels use: a fixed count, or ``auto`` (the default), the faster of one thread
and numba's count, measured on the run's own steps and measured again as the run goes on.

A parallel region synchronises its threads several times per step. On an idle machine two threads run a large box
up to ~1.8x faster than one; with another CPU-bound process on the machine the same two threads wait for each other
at every barrier and run it 7-13x slower than one thread (``python benchmarks/bench_threads_under_load.py``). No
fixed count is right on both, so ``auto`` runs a short trial of the other count every :data:`RETRIAL_CHUNKS` chunks
of steps and keeps the faster. Results do not depend on the thread count (bitwise; tests/test_kernel.py), so
switching between chunks changes nothing but the time.
"""

import numba

#: the thread choice of runs that are not given one: the faster of one thread and numba's count, by measurement
AUTO = "auto"
#: below this many particles per thread a step is too short to share: such a run stays on one thread (waking
#: threads costs more than it saves, badly so on a busy machine)
MIN_PARTICLES_PER_THREAD = 2000
#: ``auto``: a trial of the other count after this many chunks on the chosen one
RETRIAL_CHUNKS = 8
#: ``auto``: a trial takes this share of a chunk's steps (at most a few seconds even when the other count is
#: 10x slower)
TRIAL_SHARE = 1 / 8

_choice = AUTO


def set_thread_choice(choice) -> None:
    """Every later run's thread choice: :data:`AUTO` or a fixed count (1 <= count <= numba's thread count
    ``numba.config.NUMBA_NUM_THREADS``); ``sphablate run --threads N`` sets N."""
    global _choice
    if choice != AUTO and not (isinstance(choice, int) and 1 <= choice <= numba.config.NUMBA_NUM_THREADS):
        raise ValueError(f"thread choice = {choice!r}: 'auto' or a count from 1 to {numba.config.NUMBA_NUM_THREADS}")
    _choice = choice


def thread_choice():
    """The thread choice of the next run (:func:`set_thread_choice`)."""
    return _choice


class ThreadChooser:
    """The thread count of each chunk of a run of ``n_particles`` with ``steps_per_chunk`` steps per chunk.

    A fixed choice gives that count; :data:`AUTO` runs a first short chunk (:data:`TRIAL_SHARE` of the steps) on
    one thread and a second on numba's count, keeps whichever ran a step faster, and tries the other again for a
    short chunk after every :data:`RETRIAL_CHUNKS` chunks. A run of fewer than :data:`MIN_PARTICLES_PER_THREAD`
    particles per thread runs on one thread either way.
    """

    def __init__(self, n_particles: int, steps_per_chunk: int, choice=None):
        choice = _choice if choice is None else choice
        most = numba.get_num_threads() if choice == AUTO else choice
        useful = max(1, min(most, n_particles // MIN_PARTICLES_PER_THREAD))
        self.counts = [1, useful] if choice == AUTO and useful > 1 else [useful]
        self.steps_per_chunk = steps_per_chunk
        self.current = self.counts[0]
        self.seconds_per_step = {}
        self.steps = dict.fromkeys(self.counts, 0)
        self._until_trial = 1
        self._trial = None

    def next(self):
        """(threads, steps) of the next chunk: the first two (one thread, then numba's count) as short as a trial."""
        trial_steps = max(1, int(self.steps_per_chunk * TRIAL_SHARE))
        if len(self.counts) > 1 and self.current not in self.seconds_per_step:
            return self.current, trial_steps
        if len(self.counts) > 1 and self._until_trial <= 0:
            self._trial = self.counts[1] if self.current == self.counts[0] else self.counts[0]
            return self._trial, trial_steps
        return self.current, self.steps_per_chunk

    def observe(self, threads: int, steps: int, seconds: float) -> None:
        """A chunk on ``threads`` took ``seconds`` for ``steps`` steps."""
        self.steps[threads] += steps
        if steps:
            self.seconds_per_step[threads] = seconds / steps
        if self._trial is None:
            self._until_trial -= 1
            return
        rates = self.seconds_per_step
        if self._trial in rates and self.current in rates and rates[self._trial] < rates[self.current]:
            self.current = self._trial
        self._trial = None
        self._until_trial = RETRIAL_CHUNKS

    @property
    def most_used(self) -> int:
        """The count that ran the most steps."""
        return max(self.steps, key=self.steps.get)
