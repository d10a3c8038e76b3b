"""
What a recording misses, counted as it happens: no gap in a log is silent.

- **Missing**: ticks absent from a stamped state topic, from its header stamps, which
  step by one tick: the recorder lagged by more than the send history, or the node did
  not send them (it counts what the middleware refused). Exact: the ticks between the
  first and last stamp, less those received. A stamp that goes back (a sim-clock
  restart) starts a new span. ``trace`` has no header and is not counted. (DDS's
  ``message_lost`` event would do, but taking it under the EventsExecutor deadlocked
  the recorder against the reader's own lock.)
- **Silences**: a state topic (1 kHz) that received nothing for :data:`SILENCE_S` while
  its publisher is still matched: the node stalled, or the stream from it died. The
  recorder's own pauses (the host did not run it) are not silences: there the messages
  wait in the send history, or are counted as missing.

Both are warnings as they happen, lines of the closing summary, and the log's metadata
record :data:`RECORD` (``silences``, ``missing.<topic>``).
"""

import time

__all__ = ['RECORD', 'SILENCE_S', 'LossWatch']

SILENCE_S = 2.0  # [s] of quiet on a state topic, its publisher matched, that is reported
RECORD = 'recorder'


class LossWatch:
    """Count the ticks a recording misses and its silent streams; ``check`` runs on a timer."""

    def __init__(self, logger, streams, check_period_s):
        """Watch ``streams`` ({topic: subscription}); ``check`` is called every period."""
        self._logger = logger
        self._streams = streams
        self._late_ns = (check_period_s + SILENCE_S / 2) * 1e9
        self._spans = {}  # stream: [first stamp, last stamp, received, tick] [ns]
        self._missing_before = {}  # stream: ticks missing in its spans before this one
        self.silences = 0  # how often state topics fell silent, publisher matched
        self._last_ns = {}  # stream: reception time of its last message [ns]
        self._silent = {}  # stream: its last message before it fell silent [ns]
        self._checked_ns = time.time_ns()

    def received(self, topic, now_ns, stamp_ns=None):
        """Note a message on ``topic`` received at ``now_ns``, stamped ``stamp_ns`` [ns]."""
        self._last_ns[topic] = now_ns
        if stamp_ns is None or topic not in self._streams:
            return
        span = self._spans.get(topic)
        if span is None or stamp_ns <= span[1]:  # the first, or the clock went back
            if span is not None:
                self._missing_before[topic] = self.missing(topic)
            self._spans[topic] = [stamp_ns, stamp_ns, 1, 0]
            return
        step = stamp_ns - span[1]
        if span[3] and step > 1.5 * span[3]:
            self._logger.warning(
                f'{topic}: {round(step / span[3]) - 1} tick(s) missing before '
                f'{stamp_ns * 1e-9:.3f} s (the recorder lagged by more than the send '
                'history, or the node did not send them)', throttle_duration_sec=1.0)
        if not span[3] or step < span[3]:
            span[3] = step
        span[1] = stamp_ns
        span[2] += 1

    def missing(self, topic):
        """Return how many ticks ``topic`` misses between its first and last stamp."""
        before = self._missing_before.get(topic, 0)
        span = self._spans.get(topic)
        if span is None or not span[3]:
            return before
        return before + round((span[1] - span[0]) / span[3]) + 1 - span[2]

    def check(self):
        """Report streams that fell silent, or came back; skip a round after our own pause."""
        now = time.time_ns()
        late = now - self._checked_ns > self._late_ns
        self._checked_ns = now
        if late:
            return  # this process was not run: its own pause, not the node's silence
        back = [t for t, last in self._silent.items() if self._last_ns[t] != last]
        if back:
            quiet_s = max(self._last_ns[t] - self._silent.pop(t) for t in back) / 1e9
            self._logger.info(f'messages again after {quiet_s:.1f} s on {", ".join(back)}')
        quiet = [t for t, sub in self._streams.items() if t in self._last_ns
                 and t not in self._silent and now - self._last_ns[t] > SILENCE_S * 1e9
                 and sub.get_publisher_count()]
        if quiet and not self._silent:  # one warning per silence, however many topics
            self.silences += 1
            quiet_s = (now - min(self._last_ns[t] for t in quiet)) / 1e9
            self._logger.warning(
                f'no message for {quiet_s:.1f} s on {", ".join(quiet)} although the '
                'publisher is matched: the node stalled, or the stream from it died '
                '(README, "Known gaps"); the log has a gap from here')
        self._silent.update((t, self._last_ns[t]) for t in quiet)

    def record(self):
        """Return the metadata record's values."""
        return {'silences': self.silences,
                **{f'missing.{t}': self.missing(t) for t in sorted(self._spans)}}

    def summary(self):
        """Return the closing summary's lines about losses ('' when nothing was missed)."""
        lines = []
        missing = {t: self.missing(t) for t in sorted(self._spans)}
        if any(missing.values()):
            lines.append('ticks missing from the log: '
                         + ', '.join(f'{t} {n}' for t, n in missing.items()))
        if self.silences:
            lines.append(f'state topics fell silent {self.silences} time(s) with the '
                         'publisher matched (see the warnings)')
        return ''.join('\n' + line for line in lines)
