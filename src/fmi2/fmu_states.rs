//! The FMU states an instance has handed out (fmi2GetFMUstate, fmi2DeSerializeFMUstate). The
//! instance owns them; the importer holds their addresses only, and every call that takes an
//! `fmi2FMUstate` looks it up here first, so a pointer this instance did not hand out (another
//! instance's, one already freed, garbage) is an error with a message, never a dereference.
//! States still held when the instance is freed are freed with it.

use super::snapshot::Snapshot;
use super::types::fmi2FMUstate;

/// The live FMU states of one instance.
#[derive(Default)]
pub struct FmuStates {
    /// Boxed: a state's address is its handle and must not move when the list grows.
    #[allow(clippy::vec_box)]
    states: Vec<Box<Snapshot>>,
}

fn address(s: &Snapshot) -> fmi2FMUstate {
    s as *const Snapshot as fmi2FMUstate
}

impl FmuStates {
    fn index(&self, s: fmi2FMUstate) -> Result<usize, String> {
        if s.is_null() {
            return Err("FMUstate is a null pointer".into());
        }
        self.states
            .iter()
            .position(|b| address(b) == s)
            .ok_or_else(|| format!("FMUstate {s:p} is not a state of this instance (freed, or never handed out by it)"))
    }

    /// Stores `snap` into the state `existing` (one of ours) or, for null, into a new state;
    /// returns its address.
    pub fn store(&mut self, existing: fmi2FMUstate, snap: Snapshot) -> Result<fmi2FMUstate, String> {
        if existing.is_null() {
            self.states.try_reserve(1).map_err(|e| format!("no memory for another FMU state: {e}"))?;
            let b = Box::new(snap);
            let s = address(&b);
            self.states.push(b);
            Ok(s)
        } else {
            let i = self.index(existing)?;
            *self.states[i] = snap;
            Ok(existing)
        }
    }

    /// The state behind `s`.
    pub fn get(&self, s: fmi2FMUstate) -> Result<&Snapshot, String> {
        Ok(&self.states[self.index(s)?])
    }

    /// Frees the state `s`.
    pub fn free(&mut self, s: fmi2FMUstate) -> Result<(), String> {
        let i = self.index(s)?;
        self.states.swap_remove(i);
        Ok(())
    }
}
