#!/usr/bin/env python3
"""Writes mpe.mid, the MPE chord that `fulcrum figures` renders as a spectrogram (and
`fulcrum demo` as a WAV).

An MPE configuration message opens the lower zone with 15 member channels; a D minor
triad follows, each note on a member channel of its own and shaped on its own: D3
(channel 2) swells with channel pressure and fades, A3 (channel 3) bends up a whole tone
and back, F3 (channel 4) moves towards vowel B with controller 74 (brightness) and back.
`python3 assets/demo/make_mpe.py` rewrites the file beside this script.
"""
from make_phrase import TICKS_PER_BEAT, write_smf

TEMPO_US_PER_BEAT = 500_000  # 120 beats per minute: a beat is half a second
NOTE_ON_S, NOTE_OFF_S = 0.1, 4.0
STEP_S = 0.05
BEND_RANGE = 48  # semitones each way, the MPE default of member channels


def tick(seconds):
    return int(round(seconds * 1e6 / TEMPO_US_PER_BEAT * TICKS_PER_BEAT))


def ramp(points):
    """Values every STEP_S along straight lines through (seconds, value) points."""
    out = []
    for (t0, v0), (t1, v1) in zip(points, points[1:]):
        n = max(1, int(round((t1 - t0) / STEP_S)))
        out += [(t0 + (t1 - t0) * i / n, v0 + (v1 - v0) * i / n) for i in range(n)]
    return out + [points[-1]]


def main():
    events = [(0, 0, bytes([0xB0, 101, 0])), (0, 0, bytes([0xB0, 100, 6])), (0, 0, bytes([0xB0, 6, 15]))]
    for channel, key in [(1, 50), (2, 57), (3, 53)]:  # 0-based: MIDI channels 2, 3, 4
        events.append((tick(NOTE_ON_S), 2, bytes([0x90 | channel, key, 96])))
        events.append((tick(NOTE_OFF_S), 3, bytes([0x80 | channel, key, 0])))
    for t, v in ramp([(NOTE_ON_S, 0), (2.0, 120), (3.5, 10)]):
        events.append((tick(t), 1, bytes([0xD1, int(round(v))])))
    for t, semitones in ramp([(0.0, 0.0), (1.0, 0.0), (2.0, 2.0), (3.0, 0.0)]):
        raw = 8192 + int(round(semitones / BEND_RANGE * 8192))
        events.append((tick(t), 1, bytes([0xE2, raw & 0x7F, raw >> 7])))
    for t, v in ramp([(0.0, 64), (0.5, 64), (2.5, 127), (3.5, 64)]):
        events.append((tick(t), 1, bytes([0xB3, 74, int(round(v))])))
    write_smf("mpe.mid", events, TEMPO_US_PER_BEAT)


if __name__ == "__main__":
    main()
