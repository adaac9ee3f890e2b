"""A JACK MIDI client that loops a short MPE phrase, for the standalone's MPE test.

Usage: mpe_client.py NAME

Registers the JACK client NAME with one MIDI output, NAME:out, and loops, every 4 s:
  0.0 s  on the master channel 1: the MPE configuration (RPN 6, a lower zone of 15
         member channels) and its pitch bend centred; on member channel 2 a bend of
         +256/8192 of the member range (+1.5 semitones of ±48) and key 57 down;
  1.5 s  key 57 up on channel 2;
  2.0 s  the MPE configuration again; on member channel 3 a bend of −128/8192 (−0.75
         semitone) and, on the master channel, +4096/8192 of the pitch-bend range
         parameter (+1 semitone of ±2); key 57 down on channel 3;
  3.5 s  key 57 up on channel 3.
So the first note sounds 1.5 semitones above A3 and the second 0.25 semitone above it.
The configuration comes before each note because the standalone may connect at any
point of the loop: a note whose configuration it missed would be read as plain MIDI.
Runs until it is killed.
"""

import sys
import threading

import jack

LOOP_S = 4.0


def bend(channel, raw):
    return bytes([0xE0 | channel, raw & 0x7F, raw >> 7])


def phrase():
    """(time in s, MIDI message) of one loop; channels 0-based."""
    mpe_zone = [bytes([0xB0, 101, 0]), bytes([0xB0, 100, 6]), bytes([0xB0, 6, 15])]
    events = [(0.0, m) for m in mpe_zone]
    events += [(0.0, bend(0, 8192)), (0.0, bend(1, 8192 + 256)), (0.0, bytes([0x91, 57, 100]))]
    events += [(1.5, bytes([0x81, 57, 0]))]
    events += [(2.0, m) for m in mpe_zone]
    events += [(2.0, bend(2, 8192 - 128)), (2.0, bend(0, 8192 + 4096))]
    events += [(2.0, bytes([0x92, 57, 100])), (3.5, bytes([0x82, 57, 0]))]
    return events


def main():
    client = jack.Client(sys.argv[1], no_start_server=True)
    port = client.midi_outports.register("out")
    loop = int(LOOP_S * client.samplerate)
    events = [(int(t * client.samplerate), m) for t, m in phrase()]
    state = {"pos": 0}

    @client.set_process_callback
    def process(frames):
        port.clear_buffer()
        start = state["pos"]
        for frame, message in events:
            offset = (frame - start) % loop
            if offset < frames:
                port.write_midi_event(offset, message)
        state["pos"] = (start + frames) % loop

    with client:
        threading.Event().wait()


if __name__ == "__main__":
    main()
