//! The note envelope: how the subglottal pressure rises at note-on and falls at note-off.

/// Stage of the envelope.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// Silent; the voice is free.
    Idle,
    /// Rising towards 1.
    Attack,
    /// Held at 1.
    Sustain,
    /// Falling towards 0.
    Release,
}

/// A linear ramp shaped by smoothstep, so that the pressure starts and stops with zero
/// slope (no corner, no click). The attack time is from 0 to 1 and the release time from
/// 1 to 0; from a partial level each takes its share.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Envelope {
    ramp: f64,
    stage: Stage,
    attack_step: f64,
    release_step: f64,
}

impl Envelope {
    /// An idle envelope.
    pub fn new(attack_s: f64, release_s: f64, fs_hz: f64) -> Self {
        let mut e = Self { ramp: 0.0, stage: Stage::Idle, attack_step: 1.0, release_step: 1.0 };
        e.set_times(attack_s, release_s, fs_hz);
        e
    }

    /// Changes the attack and release times, s (at least one sample each).
    pub fn set_times(&mut self, attack_s: f64, release_s: f64, fs_hz: f64) {
        self.attack_step = 1.0 / (attack_s * fs_hz).max(1.0);
        self.release_step = 1.0 / (release_s * fs_hz).max(1.0);
    }

    /// Starts (or restarts, from the current level) the attack.
    pub fn gate_on(&mut self) {
        self.stage = Stage::Attack;
    }

    /// Starts the release from the current level.
    pub fn gate_off(&mut self) {
        if self.stage != Stage::Idle {
            self.stage = Stage::Release;
        }
    }

    /// Silences at once (the voice must already be inaudible, or be reset).
    pub fn kill(&mut self) {
        self.ramp = 0.0;
        self.stage = Stage::Idle;
    }

    /// The stage.
    pub const fn stage(&self) -> Stage {
        self.stage
    }

    /// The current level, 0–1, without stepping.
    pub fn level(&self) -> f64 {
        smoothstep(self.ramp)
    }

    /// One step; returns the level, 0–1.
    #[inline]
    pub fn tick(&mut self) -> f64 {
        match self.stage {
            Stage::Idle | Stage::Sustain => {}
            Stage::Attack => {
                self.ramp += self.attack_step;
                if self.ramp >= 1.0 {
                    self.ramp = 1.0;
                    self.stage = Stage::Sustain;
                }
            }
            Stage::Release => {
                self.ramp -= self.release_step;
                if self.ramp <= 0.0 {
                    self.ramp = 0.0;
                    self.stage = Stage::Idle;
                }
            }
        }
        smoothstep(self.ramp)
    }

    /// Steps through `level.len()` samples (at most 64), each one's level into `level`;
    /// returns the samples (bit `i` for sample `i`) on which the note is held after its
    /// step (attack or sustain). A sustained note stays sustained at level 1.
    #[inline]
    pub fn levels(&mut self, level: &mut [f64]) -> u64 {
        if self.stage == Stage::Sustain {
            level.fill(1.0);
            return u64::MAX;
        }
        let mut held = 0u64;
        for (i, l) in level.iter_mut().enumerate() {
            *l = self.tick();
            held |= u64::from(matches!(self.stage, Stage::Attack | Stage::Sustain)) << i;
        }
        held
    }
}

/// `3x² − 2x³`: from 0 to 1 over 0 ≤ x ≤ 1 with zero slope at both ends.
#[inline]
pub(crate) fn smoothstep(x: f64) -> f64 {
    x * x * (3.0 - 2.0 * x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn attack_and_release_take_their_times() {
        let fs = 1000.0;
        let mut e = Envelope::new(0.1, 0.2, fs);
        e.gate_on();
        let n_attack = (0..1000).take_while(|_| e.tick() < 1.0).count() + 1;
        assert_eq!(n_attack, 100);
        assert_eq!(e.stage(), Stage::Sustain);
        e.gate_off();
        let n_release = (0..1000).take_while(|_| e.tick() > 0.0).count() + 1;
        assert_eq!(n_release, 200);
        assert_eq!(e.stage(), Stage::Idle);
    }
}
