//! A short whole-sample delay: what lines up the faster settings of a voice with the
//! latency of its slowest (see `Voice::delay_samples`).

/// Longest delay a [`DelayLine`] holds, samples. The voice's settings differ by at most
/// about three samples at any rate (`core/tests/voice.rs` measures them), so a pad never
/// needs more.
pub const MAX_DELAY_SAMPLES: usize = 15;

/// Ring length: a power of two above [`MAX_DELAY_SAMPLES`], so that wrapping is a mask.
const RING: usize = 16;

/// A delay of 0 to [`MAX_DELAY_SAMPLES`] whole samples, in a fixed array: it never
/// allocates, and changing its length never does either.
///
/// A change of length moves the read position at once, so the output jumps by the
/// change; the voice changes it only together with a change of the processing in front
/// of it whose delay moves the other way by about as much.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DelayLine {
    ring: [f64; RING],
    /// Where the next input goes.
    pos: usize,
    len: usize,
}

impl Default for DelayLine {
    fn default() -> Self {
        Self::new(0)
    }
}

impl DelayLine {
    /// A delay of `len` samples (at most [`MAX_DELAY_SAMPLES`]) holding silence.
    pub const fn new(len: usize) -> Self {
        let len = if len < MAX_DELAY_SAMPLES { len } else { MAX_DELAY_SAMPLES };
        Self { ring: [0.0; RING], pos: 0, len }
    }

    /// The delay, samples.
    pub const fn len(&self) -> usize {
        self.len
    }

    /// Whether the delay is zero.
    pub const fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Sets the delay to `len` samples, at most [`MAX_DELAY_SAMPLES`]; what the line holds
    /// is kept, so a longer delay replays the last inputs.
    pub fn set_len(&mut self, len: usize) {
        self.len = len.min(MAX_DELAY_SAMPLES);
    }

    /// Takes one sample and returns the one of `len` samples ago.
    #[inline]
    pub fn tick(&mut self, x: f64) -> f64 {
        self.ring[self.pos] = x;
        let out = self.ring[(self.pos + RING - self.len) & (RING - 1)];
        self.pos = (self.pos + 1) & (RING - 1);
        out
    }

    /// Silence inside.
    pub fn clear(&mut self) {
        self.ring = [0.0; RING];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_impulse_comes_out_len_samples_later() {
        for len in [0, 1, 3, MAX_DELAY_SAMPLES] {
            let mut d = DelayLine::new(len);
            let out: Vec<f64> = (0..40).map(|i| d.tick(if i == 5 { 1.0 } else { 0.0 })).collect();
            let at = out.iter().position(|&y| y == 1.0);
            assert_eq!(at, Some(5 + len), "delay {len}");
            assert_eq!(out.iter().filter(|&&y| y != 0.0).count(), 1, "delay {len}");
        }
    }

    #[test]
    fn a_longer_delay_replays_what_the_line_holds_and_clear_silences_it() {
        let mut d = DelayLine::new(1);
        for x in 1..=10 {
            d.tick(f64::from(x));
        }
        d.set_len(4);
        // The newest input is 11; four samples ago was 7.
        assert_eq!(d.tick(11.0), 7.0);
        d.set_len(usize::MAX);
        assert_eq!(d.len(), MAX_DELAY_SAMPLES);
        d.clear();
        assert_eq!(d.tick(12.0), 0.0);
    }
}
