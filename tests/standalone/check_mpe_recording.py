"""Checks a recording of the standalone playing mpe_client.py's phrase: each note at
its own pitch.

Usage: check_mpe_recording.py FILE.wav

Every note that lies wholly inside the recording (an onset after silence, 1.5 s held) is
measured as check_recording.py measures one (the median pitch of the fundamental's
cycles, after the attack). The phrase alternates two notes on key 57 (A3, 220 Hz): one on
member channel 2 bent +1.5 semitones (240.07 Hz) and one on member channel 3 bent
−0.75 semitone under a master bend of +1 (+0.25, 223.18 Hz). Each note must be within
5 cents of one of the two, and both must be heard. Exits 1 with a one-line reason when a
check fails.
"""

import sys

import numpy as np

from check_recording import cycle_pitches_hz, fail, frame_rms, read

NOTE_S = 1.5
EXPECTED_HZ = {"channel 2, +1.5": 220.0 * 2 ** (1.5 / 12), "channel 3, +0.25": 220.0 * 2 ** (0.25 / 12)}


def main():
    fs, x = read(sys.argv[1])
    hop = fs // 100  # 10 ms frames
    env = frame_rms(x, hop)
    if env.max() <= 0:
        fail("the recording is silent")
    loud = env > env.max() * 10 ** (-30 / 20)
    heard = {}
    for i in range(10, len(loud)):
        if not (loud[i] and not loud[i - 10 : i].any()):
            continue
        start = i * hop
        if start + int(NOTE_S * fs) > len(x):
            break
        held = x[start + int(0.25 * fs) : start + int((NOTE_S - 0.05) * fs)]
        cycles = cycle_pitches_hz(held, fs, 231.0)
        if len(cycles) < 10:
            fail(f"only {len(cycles)} cycles of the fundamental in the note at {start / fs:.2f} s")
        f = float(np.median(cycles))
        name, want = min(EXPECTED_HZ.items(), key=lambda kv: abs(np.log2(f / kv[1])))
        cents = 1200 * np.log2(f / want)
        print(f"note at {start / fs:.3f} s: {f:.3f} Hz, {name} semitones ({want:.3f} Hz): {cents:+.2f} cents")
        if abs(cents) > 5:
            fail(f"the note at {start / fs:.2f} s is {cents:+.2f} cents from {name} semitones")
        heard[name] = True
    missing = [n for n in EXPECTED_HZ if n not in heard]
    if missing:
        fail(f"no note heard for: {', '.join(missing)}")


if __name__ == "__main__":
    main()
