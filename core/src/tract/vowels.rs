//! Every vowel's shape and formants for one voice and shape set: read-only once made,
//! and shared by every tract that sings them, so that the 64 voices of an engine (each
//! with two tubes and a formant filter) hold one table instead of 192 copies of it.

use std::sync::{Arc, Mutex, PoisonError, Weak};

use super::{ShapeSet, TractError};
use crate::voice_type::VoiceType;
use crate::vowel::{AreaFunction, FormantTarget, TunedShapes, Vowel, VowelData};

/// The ten vowels of one voice and shape set: the tube's area functions and the formant
/// filter's targets. A handle: cloning it shares the table.
#[derive(Clone, Debug)]
pub struct Vowels(Arc<Table>);

#[derive(Debug)]
struct Table {
    voice: VoiceType,
    set: ShapeSet,
    shapes: [AreaFunction; 10],
    formants: [FormantTarget; 10],
}

/// The tables some tract still holds, by voice and shape set. An entry whose table no
/// tract holds any more is dropped at the next look-up, so the list stays as long as the
/// voices in use.
static SHARED: Mutex<Vec<Weak<Table>>> = Mutex::new(Vec::new());

impl Vowels {
    /// The vowels of `voice` with `set`: the table a tract already holds, or one made now
    /// (which allocates, and computes a tuned set's shapes for sizes between the groups).
    /// Call it where allocation is allowed, as [`Tract::new`](super::Tract::new) does.
    pub fn of(voice: VoiceType, set: ShapeSet) -> Result<Self, TractError> {
        // A poisoned lock still holds whole entries: each is pushed whole.
        let mut shared = SHARED.lock().unwrap_or_else(PoisonError::into_inner);
        shared.retain(|w| w.strong_count() > 0);
        let same = |t: &Table| t.voice == voice && t.set == set;
        if let Some(table) = shared.iter().filter_map(Weak::upgrade).find(|t| same(t)) {
            return Ok(Self(table));
        }
        let table = Arc::new(Table::new(voice, set)?);
        shared.push(Arc::downgrade(&table));
        Ok(Self(table))
    }

    /// The voice whose vowels these are.
    pub fn voice(&self) -> VoiceType {
        self.0.voice
    }

    /// The area function the tube sings for `vowel`.
    pub fn area_function(&self, vowel: Vowel) -> &AreaFunction {
        &self.0.shapes[vowel.index()]
    }

    /// The formants the formant filter sings for `vowel`.
    pub fn formant_target(&self, vowel: Vowel) -> &FormantTarget {
        &self.0.formants[vowel.index()]
    }

    /// Whether `self` and `other` are one table.
    pub fn is_shared_with(&self, other: &Self) -> bool {
        Arc::ptr_eq(&self.0, &other.0)
    }
}

impl Table {
    /// Every vowel's shape and formants: the MRI shapes as measured, or tuned to the
    /// voice's targets; the formant targets of the voice either way.
    fn new(voice: VoiceType, set: ShapeSet) -> Result<Self, TractError> {
        let data = VowelData::builtin()?;
        let tuned = TunedShapes::builtin()?;
        let shapes = Vowel::ALL.map(|v| match set {
            ShapeSet::Mri => data.area_function(v).clone(),
            ShapeSet::Tuned => {
                let mut shape = data.area_function(v).clone();
                voice.tuned_shape_into(tuned, v, &mut shape.areas_m2);
                let (a, _, _) = voice.between();
                shape.source = tuned.area_function(a, v).source;
                shape.section_length_m =
                    voice.tract_length_cm() / 100.0 / shape.areas_m2.len() as f64;
                shape
            }
        });
        let formants = Vowel::ALL.map(|v| voice.formants(data, v));
        Ok(Self { voice, set, shapes, formants })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tracts_of_one_voice_share_one_table_and_other_voices_have_their_own() {
        let a = Vowels::of(VoiceType::WOMAN, ShapeSet::Tuned).unwrap();
        let b = Vowels::of(VoiceType::WOMAN, ShapeSet::Tuned).unwrap();
        let mri = Vowels::of(VoiceType::WOMAN, ShapeSet::Mri).unwrap();
        let child = Vowels::of(VoiceType::CHILD, ShapeSet::Tuned).unwrap();
        assert!(a.is_shared_with(&b));
        assert!(!a.is_shared_with(&mri) && !a.is_shared_with(&child));
        let (iy, aa) = (Vowel::Iy, Vowel::Aa);
        assert_ne!(a.area_function(iy).areas_m2, mri.area_function(iy).areas_m2);
        assert_ne!(a.formant_target(aa), child.formant_target(aa));
        // Held by no one, a table is made anew when asked for again.
        drop((a, b));
        let again = Vowels::of(VoiceType::WOMAN, ShapeSet::Tuned).unwrap();
        let made = Table::new(VoiceType::WOMAN, ShapeSet::Tuned).unwrap();
        assert_eq!(again.area_function(iy).areas_m2, made.shapes[iy.index()].areas_m2);
    }
}
