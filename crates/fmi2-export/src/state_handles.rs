//! The FMU states an instance has handed to the host, and the handles it knows them by.
//!
//! fmi2GetFMUstate and fmi2DeSerializeFMUstate hand a state to the host as an opaque
//! pointer (`fmi2FMUstate`), which the host passes back to fmi2SetFMUstate,
//! fmi2FreeFMUstate, fmi2SerializedFMUstateSize, fmi2SerializeFMUstate and to the
//! next fmi2GetFMUstate or fmi2DeSerializeFMUstate to overwrite it. The instance keeps
//! every state it has handed out, keyed by that pointer's address, and never
//! dereferences a pointer from the host: a handle that is not one of its live states
//! (a state of another instance, one already freed, or any other value) is refused
//! with fmi2Error and a message instead of being read as a state. The states still
//! live when the instance is freed are freed with it (FMI 2.0 §2.1.5:
//! fmi2FreeInstance frees all the memory that the functions of the FMU interface
//! allocated). A state moves to another instance serialized
//! (fmi2SerializeFMUstate, then fmi2DeSerializeFMUstate on that instance).

use std::collections::HashMap;
use std::ptr;

use crate::abi::fmi2FMUstate;
use crate::boundary::Refusal;
use crate::fmu_state::FmuState;
use crate::model::Fmi2Model;

/// The live states of one instance, by the handle the host holds.
pub struct StateHandles<M: Fmi2Model> {
    /// Each state boxed, so that its address, the handle, stays fixed while it lives.
    live: HashMap<usize, Box<FmuState<M>>>,
}

impl<M: Fmi2Model> Default for StateHandles<M> {
    fn default() -> Self {
        StateHandles {
            live: HashMap::new(),
        }
    }
}

impl<M: Fmi2Model> StateHandles<M> {
    /// The live state `handle` names (borrowed), or a refusal naming it.
    pub fn get(&self, handle: fmi2FMUstate) -> Result<&FmuState<M>, Refusal> {
        if handle.is_null() {
            return Err(Refusal::error("FMUstate is a null pointer"));
        }
        self.live
            .get(&(handle as usize))
            .map(|state| &**state)
            .ok_or_else(|| unknown(handle))
    }

    /// Stores `state` under the handle in `*slot`: over the live state it names, or,
    /// if it is null, as a new state whose handle is written to `*slot`. A handle
    /// that names no live state is refused, and nothing changes.
    pub fn store(&mut self, slot: &mut fmi2FMUstate, state: FmuState<M>) -> Result<(), Refusal> {
        if slot.is_null() {
            let boxed = Box::new(state);
            let handle: fmi2FMUstate = ptr::from_ref::<FmuState<M>>(&boxed).cast_mut().cast();
            self.live.insert(handle as usize, boxed);
            *slot = handle;
            return Ok(());
        }
        let existing = self
            .live
            .get_mut(&(*slot as usize))
            .ok_or_else(|| unknown(*slot))?;
        **existing = state;
        Ok(())
    }

    /// Frees the state named by `*slot` and sets `*slot` to null; a null `*slot` is
    /// ignored, a handle that names no live state refused.
    pub fn free(&mut self, slot: &mut fmi2FMUstate) -> Result<(), Refusal> {
        if slot.is_null() {
            return Ok(());
        }
        self.live
            .remove(&(*slot as usize))
            .ok_or_else(|| unknown(*slot))?;
        *slot = ptr::null_mut();
        Ok(())
    }
}

/// The refusal of a handle that names no live state of this instance.
#[cold]
fn unknown(handle: fmi2FMUstate) -> Refusal {
    Refusal::error(format!(
        "FMUstate = {handle:p} is not a live state of this instance (one that \
         fmi2GetFMUstate or fmi2DeSerializeFMUstate returned on it and fmi2FreeFMUstate \
         has not freed)"
    ))
}
