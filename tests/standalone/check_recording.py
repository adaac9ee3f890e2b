"""Checks a recording of the standalone playing a looped note: pitch and release.

Usage: check_recording.py FILE.wav KEY NOTE_S

The recording holds one or more loops of: key KEY down for NOTE_S seconds, then up.
Checks, on the first note that lies wholly inside the recording:
  - pitch within 5 cents of the key's equal-tempered frequency (A4 = 440 Hz): the median,
    over the held part after the attack, of the pitch of each cycle of the fundamental
    (isolated by a band-pass around the expected frequency, timed by its upward zero
    crossings). The app plays with its default vibrato (±30 cents), and the median of a
    sinusoid's values is its centre, while an autocorrelation over a vibrato is pulled
    sharp (+4.5 cents on an offline render of the default voice whose cycles, counted
    over nine whole vibrato periods, come at +0.1 cents); the median also ignores the odd
    cycle broken by an xrun of the JACK dummy driver on a loaded machine;
  - it sounds (RMS above 0.005 of full scale) while held;
  - it falls silent: 60 dB below the held level from 0.3 s after note-off on.
Prints the figures; exits 1 with a one-line reason when a check fails.
"""

import sys
import wave

import numpy as np


def fail(msg):
    print(f"FAIL: {msg}")
    sys.exit(1)


def read(path):
    with wave.open(path, "rb") as w:
        fs = w.getframerate()
        ch = w.getnchannels()
        width = w.getsampwidth()
        raw = w.readframes(w.getnframes())
    if width == 2:
        x = np.frombuffer(raw, dtype="<i2").astype(np.float64) / 32768.0
    elif width == 4:
        x = np.frombuffer(raw, dtype="<i4").astype(np.float64) / 2147483648.0
    else:
        fail(f"unsupported sample width {width}")
    return fs, x.reshape(-1, ch)[:, 0]


def frame_rms(x, n):
    m = len(x) // n
    return np.sqrt(np.mean(x[: m * n].reshape(m, n) ** 2, axis=1))


def cycle_pitches_hz(x, fs, expect_hz):
    """The frequency of each cycle of the fundamental of `x`, near `expect_hz`."""
    x = x - np.mean(x)
    spec = np.fft.rfft(x)
    freq = np.fft.rfftfreq(len(x), 1.0 / fs)
    spec[(freq < expect_hz / 1.5) | (freq > expect_hz * 1.5)] = 0.0
    y = np.fft.irfft(spec, len(x))
    i = np.where((y[:-1] < 0.0) & (y[1:] >= 0.0))[0]
    crossings = i + (-y[i]) / (y[i + 1] - y[i])
    # The band-pass wraps around the ends of the excerpt: drop the edge cycles.
    periods_s = np.diff(crossings)[3:-3] / fs
    return 1.0 / periods_s


def main():
    path, key, note_s = sys.argv[1], int(sys.argv[2]), float(sys.argv[3])
    fs, x = read(path)
    hop = fs // 100  # 10 ms frames
    env = frame_rms(x, hop)
    if env.max() <= 0:
        fail("the recording is silent")
    loud = env > env.max() * 10 ** (-30 / 20)
    # The first onset after a stretch of silence (the recording may start mid-note).
    onset = None
    for i in range(10, len(loud)):
        if loud[i] and not loud[i - 10 : i].any():
            onset = i
            break
    if onset is None:
        fail("no note onset after silence in the recording")
    start = onset * hop
    off = start + int(note_s * fs)
    if off + int(1.0 * fs) > len(x):
        fail("the recording ends before the note's release is over")
    held = x[start + int(0.25 * fs) : off - int(0.05 * fs)]
    want = 440.0 * 2 ** ((key - 69) / 12)
    cycles = cycle_pitches_hz(held, fs, want)
    if len(cycles) < 10:
        fail(f"only {len(cycles)} cycles of the fundamental found in the held note")
    f = float(np.median(cycles))
    cents = 1200 * np.log2(f / want)
    rms = float(np.sqrt(np.mean(held**2)))
    tail = x[off + int(0.3 * fs) : off + int(1.0 * fs)]
    tail_rms = float(np.sqrt(np.mean(tail**2)))
    print(
        f"recording {len(x) / fs:.2f} s at {fs} Hz; note onset at {start / fs:.3f} s; "
        f"pitch {f:.3f} Hz for {want:.3f} Hz ({cents:+.2f} cents, median of {len(cycles)} cycles); "
        f"held RMS {rms:.4f}; "
        f"RMS 0.3-1.0 s after note-off {tail_rms:.2e} ({20 * np.log10(max(tail_rms, 1e-12) / rms):.1f} dB)"
    )
    if rms < 0.005:
        fail(f"the held note is too quiet: RMS {rms}")
    if abs(cents) > 5:
        fail(f"out of tune: {cents:+.2f} cents")
    if tail_rms > rms * 1e-3:
        fail(f"still sounding after release: {tail_rms:.2e} against {rms:.2e}")


if __name__ == "__main__":
    main()
