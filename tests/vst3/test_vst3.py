"""The bundled Fulcrum.vst3 in pedalboard (a JUCE-based VST3 host): parameters with
names and units, MIDI rendering in tune, release to silence, and state.

Run with pytest; FULCRUM_VST3 names the bundle (default: target/bundled/Fulcrum.vst3
under $CARGO_TARGET_DIR or the repository's target/).
"""

import os
from pathlib import Path

import numpy as np
import pedalboard
import pytest

FS = 48_000.0
ROOT = Path(__file__).resolve().parents[2]


def bundle() -> str:
    if "FULCRUM_VST3" in os.environ:
        return os.environ["FULCRUM_VST3"]
    target = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    return str(target / "bundled" / "Fulcrum.vst3")


_PLUGIN = {}


def load():
    """The plugin, loaded once (a load takes a while: JUCE queries the 2114 parameters,
    most of them the MIDI CC proxies a VST3 needs for pitch bend and controllers), reset
    to its initial state on every call."""
    if "plugin" not in _PLUGIN:
        path = bundle()
        assert Path(path).exists(), f"no bundle at {path}: run `cargo xtask bundle fulcrum-plugin`"
        plugin = pedalboard.load_plugin(path)
        _PLUGIN["plugin"] = plugin
        _PLUGIN["initial"] = plugin.raw_state
    plugin = _PLUGIN["plugin"]
    plugin.raw_state = _PLUGIN["initial"]
    plugin.reset()
    refresh()
    return plugin


def refresh():
    """Looks the parameters up again: loading a state replaces the host's objects."""
    _PLUGIN["params"] = {q.name: q for q in _PLUGIN["plugin"]._parameters}


def param(name):
    """A parameter by display name (pedalboard's C++ object: fast to read and set)."""
    return _PLUGIN["params"][name]


def plain(plugin):
    """No vibrato and no jitter: the pitch is the note's alone."""
    param("Vibrato depth").raw_value = 0.0
    param("Jitter").raw_value = 0.0
    return plugin


def note(key, on_s, off_s, velocity=127):
    return [(bytes([0x90, key, velocity]), on_s), (bytes([0x80, key, 0]), off_s)]


def render(plugin, messages, seconds):
    out = plugin(messages, duration=seconds, sample_rate=FS, num_channels=2, buffer_size=512)
    assert out.shape == (2, int(seconds * FS))
    assert np.all(np.isfinite(out))
    assert np.array_equal(out[0], out[1])
    return out[0].astype(np.float64)


def pitch_hz(x, f_min=50.0, f_max=1500.0):
    """Period from the difference function: its first deep minimum, refined over many
    periods with a parabola (sub-sample precision)."""
    x = x - x.mean()
    lag_min, lag_max = int(FS / f_max), int(FS / f_min) + 1

    def diff(lag):
        return float(np.sum((x[:-lag] - x[lag:]) ** 2)) if lag > 0 else 0.0

    d = np.array([diff(lag) for lag in range(lag_max + 2)])
    cum = np.cumsum(d[1:]) / np.arange(1, len(d))
    norm = np.ones_like(d)
    norm[1:] = d[1:] / np.maximum(cum, 1e-30)
    deepest = norm[lag_min:lag_max].min()
    lag = next(
        i
        for i in range(lag_min, lag_max)
        if norm[i] <= 2 * deepest + 0.01 and norm[i] <= norm[i - 1] and norm[i] <= norm[i + 1]
    )

    def refine(centre):
        a, b, c = diff(centre - 1), diff(centre), diff(centre + 1)
        den = a - 2 * b + c
        return centre + (0.5 * (a - c) / den if den > 0 else 0.0)

    period = refine(lag)
    m = 2
    while m * period < len(x) / 2:
        around = int(round(m * period))
        best = min(range(around - 2, around + 3), key=diff)
        period = refine(best) / m
        m *= 2
    return FS / period


def cents(f, reference):
    return 1200.0 * np.log2(f / reference)


def key_hz(key):
    return 440.0 * 2 ** ((key - 69) / 12)


def rms(x):
    return float(np.sqrt(np.mean(np.square(x)))) if len(x) else 0.0


def test_parameters_have_names_and_units():
    plugin = load()
    assert plugin.is_instrument
    params = [q for q in plugin._parameters if not q.name.startswith("MIDI Ch.")]
    for q in params:
        print(f"{q.name!r:<26} unit={q.label!r:<10} default={q.string_value}")
        assert q.is_automatable, q.name
    assert len(params) >= 34, [q.name for q in params]
    units = {
        "Fulcrum X0": "mm",
        "Stiffness K": "N/m",
        "Subglottal pressure Ps": "Pa",
        "Mass M": "g",
        "Tract length": "cm",
        "Vibrato rate": "Hz",
        "Attack": "ms",
        "Output gain": "dB",
        "Breathiness": "%",
    }
    for name, unit in units.items():
        assert (param(name).label or "").strip() == unit, (name, param(name).label)
    assert param("Vowel A").string_value == "/ɑ/ hod"


@pytest.mark.parametrize("key", [45, 57, 69])
def test_notes_are_in_tune_and_release_to_silence(key):
    plugin = plain(load())
    out = render(plugin, note(key, 0.0, 1.0), 1.6)
    held = out[int(0.4 * FS) : int(1.0 * FS)]
    f = pitch_hz(held)
    error = cents(f, key_hz(key))
    sustain = rms(held)
    window = int(0.01 * FS)
    start = int(1.0 * FS)
    to_60db = next(
        (
            (s - start) / FS
            for s in range(start, len(out) - window, window)
            if rms(out[s : s + window]) < sustain * 1e-3
        ),
        None,
    )
    tail = float(np.max(np.abs(out[int(1.5 * FS) :])))
    print(f"key {key}: {f:.3f} Hz, {error:+.3f} cents; -60 dB {to_60db} s after note-off; tail {tail:g}")
    assert abs(error) < 5.0
    assert sustain > 1e-3
    assert to_60db is not None and to_60db < 0.3
    assert tail < 1e-5


def test_pitch_bend_and_sustain_pedal():
    plugin = plain(load())
    bend = [(bytes([0xE0, 0x7F, 0x7F]), 0.0)] + note(57, 0.0, 1.0)
    out = render(plugin, bend, 1.0)
    error = cents(pitch_hz(out[int(0.4 * FS) :]), key_hz(59))
    print(f"full bend up: {error:+.3f} cents from key 59")
    assert abs(error) < 5.0

    pedal = [
        (bytes([0xB0, 64, 127]), 0.0),
        (bytes([0x90, 57, 127]), 0.0),
        (bytes([0x80, 57, 0]), 0.3),
        (bytes([0xB0, 64, 0]), 1.0),
    ]
    out = render(load(), pedal, 1.6)
    assert rms(out[int(0.8 * FS) : int(1.0 * FS)]) > 1e-3
    assert np.max(np.abs(out[int(1.5 * FS) :])) < 1e-4


def test_state_round_trips_and_bad_state_does_not_crash():
    plugin = load()
    names = ["Stiffness K", "Vowel A", "Voices", "Output gain"]
    for name, raw in zip(names, [0.7, 7 / 9, 11 / 63, 0.6]):
        param(name).raw_value = raw
    values = [param(n).raw_value for n in names]
    state = plugin.raw_state
    messages = note(57, 0.0, 0.3)
    before = render(plugin, messages, 0.5)
    load()  # back to the initial state
    assert [param(n).raw_value for n in names] != values
    plugin.raw_state = state
    refresh()
    assert [param(n).raw_value for n in names] == values
    assert plugin.raw_state == state
    plugin.reset()
    assert np.array_equal(render(plugin, messages, 0.5), before)

    for bad in [b"", b"\x00garbage{{{", state[: len(state) // 2]]:
        try:
            plugin.raw_state = bad
        except Exception as e:  # the host may report the refusal; it must not crash
            print(f"refused: {e}")
    refresh()
    assert rms(render(plugin, note(57, 0.0, 0.3), 0.5)) > 1e-3
