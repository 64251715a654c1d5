//! The values a host sets — parameters and inputs — kept by the model in a
//! [`ValueStore`].
//!
//! The model maps value references to its own fields (the required methods); the
//! provided methods add what FMI 2.0 asks of a single value, the same for every FMU:
//! a known value reference of the right type, settable with its causality and
//! variability in the current [`Phase`], a finite Real, inside the declared
//! `[min, max]`. The relations between parameters are the model's to judge when
//! initialisation ends ([`crate::Fmi2Model::build`]).

use std::fmt::Debug;

use crate::variables::{
    check_declared_range, lookup, settable, Causality, Phase, Start, VariableError,
    VariableErrorKind, VariableInfo, VariableType,
};

/// The parameters and inputs of one instance, mapped to value references.
///
/// `Default` must give the start values of the model description
/// ([`apply_start_values`] writes them over the model's own defaults).
pub trait ValueStore: Clone + Debug + Default {
    /// The generated variable table of the model description.
    fn variables() -> &'static [VariableInfo];

    /// The Real parameter or input `vr` (`None` if it is not one).
    fn real(&self, vr: u32) -> Option<f64>;
    /// Stores a Real parameter or input, already checked to be finite and in range.
    /// [`VariableErrorKind::NotMapped`] if `vr` is not one.
    fn store_real(&mut self, vr: u32, value: f64) -> Result<(), VariableErrorKind>;
    /// The Integer (or coded Integer, or Enumeration) parameter or input `vr`.
    fn integer(&self, vr: u32) -> Option<i32>;
    /// Stores an Integer, already checked to be in the declared range;
    /// [`VariableErrorKind::OutOfRange`] for a value the model cannot hold (a coded
    /// Integer that is none of its codes), [`VariableErrorKind::NotMapped`] if `vr`
    /// is not one.
    fn store_integer(&mut self, vr: u32, value: i32) -> Result<(), VariableErrorKind>;
    /// The Boolean parameter or input `vr` (none by default).
    fn boolean(&self, _vr: u32) -> Option<bool> {
        None
    }
    /// Stores a Boolean (none by default).
    fn store_boolean(&mut self, _vr: u32, _value: bool) -> Result<(), VariableErrorKind> {
        Err(VariableErrorKind::NotMapped)
    }
    /// The String parameter or input `vr` (none by default).
    fn string(&self, _vr: u32) -> Option<&str> {
        None
    }
    /// Stores a String (none by default).
    fn store_string(&mut self, _vr: u32, _value: &str) -> Result<(), VariableErrorKind> {
        Err(VariableErrorKind::NotMapped)
    }

    /// fmi2SetupExperiment's relative tolerance, given with `toleranceDefined`. A
    /// model whose integrator has a relative tolerance takes it where the host has not
    /// set that parameter itself (where it has, `Ok` without taking it); `Err` with a
    /// message if it cannot take `tolerance` and takes another value or none (the
    /// call then logs the message and returns fmi2Warning). The default: the model
    /// has no tolerance, and this one is ignored.
    fn set_experiment_tolerance(&mut self, _tolerance: f64) -> Result<(), String> {
        Ok(())
    }

    /// Sets a Real parameter or input in `phase`.
    fn set_real(&mut self, vr: u32, value: f64, phase: Phase) -> Result<(), VariableError> {
        let v = lookup(Self::variables(), VariableType::Real, vr)?;
        self.set_real_of(v, value, phase)
    }

    /// [`ValueStore::set_real`] of `v`, the variable that the lookup of a Real at
    /// its value reference finds (which an index may have found faster); so for
    /// each `…_of` below.
    fn set_real_of(
        &mut self,
        v: &'static VariableInfo,
        value: f64,
        phase: Phase,
    ) -> Result<(), VariableError> {
        let vr = v.value_reference;
        let unchanged = |s: &Self| s.real(vr).is_some_and(|x| x.to_bits() == value.to_bits());
        set_of(self, v, VariableType::Real, phase, unchanged, |s| {
            if value.is_finite() {
                check_declared_range(v, value).and_then(|()| s.store_real(vr, value))
            } else {
                Err(VariableErrorKind::NotFinite { value })
            }
        })
    }

    /// Sets an Integer parameter or input in `phase`.
    fn set_integer(&mut self, vr: u32, value: i32, phase: Phase) -> Result<(), VariableError> {
        let v = lookup(Self::variables(), VariableType::Integer, vr)?;
        self.set_integer_of(v, value, phase)
    }

    fn set_integer_of(
        &mut self,
        v: &'static VariableInfo,
        value: i32,
        phase: Phase,
    ) -> Result<(), VariableError> {
        let vr = v.value_reference;
        let unchanged = |s: &Self| s.integer(vr) == Some(value);
        set_of(self, v, VariableType::Integer, phase, unchanged, |s| {
            if v.var_type == VariableType::Integer {
                check_declared_range(v, f64::from(value)).and_then(|()| s.store_integer(vr, value))
            } else {
                Err(VariableErrorKind::NotMapped)
            }
        })
    }

    /// Sets a Boolean parameter or input in `phase`.
    fn set_boolean(&mut self, vr: u32, value: bool, phase: Phase) -> Result<(), VariableError> {
        let v = lookup(Self::variables(), VariableType::Boolean, vr)?;
        self.set_boolean_of(v, value, phase)
    }

    fn set_boolean_of(
        &mut self,
        v: &'static VariableInfo,
        value: bool,
        phase: Phase,
    ) -> Result<(), VariableError> {
        let vr = v.value_reference;
        let unchanged = |s: &Self| s.boolean(vr) == Some(value);
        set_of(self, v, VariableType::Boolean, phase, unchanged, |s| {
            s.store_boolean(vr, value)
        })
    }

    /// Sets a String parameter or input in `phase`.
    fn set_string(&mut self, vr: u32, value: &str, phase: Phase) -> Result<(), VariableError> {
        let v = lookup(Self::variables(), VariableType::String, vr)?;
        self.set_string_of(v, value, phase)
    }

    fn set_string_of(
        &mut self,
        v: &'static VariableInfo,
        value: &str,
        phase: Phase,
    ) -> Result<(), VariableError> {
        let vr = v.value_reference;
        let unchanged = |s: &Self| s.string(vr) == Some(value);
        set_of(self, v, VariableType::String, phase, unchanged, |s| {
            s.store_string(vr, value)
        })
    }

    /// Reads a Real parameter or input; an output or calculated parameter is
    /// [`VariableErrorKind::NotAvailable`] here (the model computes those).
    fn get_real(&self, vr: u32) -> Result<f64, VariableError> {
        self.get_real_of(lookup(Self::variables(), VariableType::Real, vr)?)
    }

    fn get_real_of(&self, v: &'static VariableInfo) -> Result<f64, VariableError> {
        get_of(self, v, VariableType::Real, Self::real)
    }

    /// Reads an Integer (a coded one as its code).
    fn get_integer(&self, vr: u32) -> Result<i32, VariableError> {
        self.get_integer_of(lookup(Self::variables(), VariableType::Integer, vr)?)
    }

    fn get_integer_of(&self, v: &'static VariableInfo) -> Result<i32, VariableError> {
        get_of(self, v, VariableType::Integer, Self::integer)
    }

    /// Reads a Boolean.
    fn get_boolean(&self, vr: u32) -> Result<bool, VariableError> {
        self.get_boolean_of(lookup(Self::variables(), VariableType::Boolean, vr)?)
    }

    fn get_boolean_of(&self, v: &'static VariableInfo) -> Result<bool, VariableError> {
        get_of(self, v, VariableType::Boolean, Self::boolean)
    }

    /// Reads a String.
    fn get_string(&self, vr: u32) -> Result<&str, VariableError> {
        self.get_string_of(lookup(Self::variables(), VariableType::String, vr)?)
    }

    fn get_string_of(&self, v: &'static VariableInfo) -> Result<&str, VariableError> {
        self.string(v.value_reference).ok_or_else(|| {
            VariableError::new(v, VariableType::String, VariableErrorKind::NotMapped)
        })
    }

    /// The first Real parameter or input (in declaration order) whose value is not
    /// finite, if any (only a deserialized state can hold one).
    fn first_non_finite(&self) -> Option<(&'static str, f64)> {
        Self::variables()
            .iter()
            .filter(|v| v.var_type == VariableType::Real)
            .filter_map(|v| Some((v.name, self.real(v.value_reference)?)))
            .find(|(_, x)| !x.is_finite())
    }
}

/// Writes every start value of the model description into `values`, over the
/// model's own defaults (for [`ValueStore`]'s `Default`).
///
/// The generator guarantees typed, finite starts inside their ranges; in a debug
/// build a start the store does not map panics here (at `Default`, never at the C
/// boundary, which the tests of each FMU reach first).
pub fn apply_start_values<V: ValueStore>(values: &mut V) {
    for v in V::variables() {
        let stored = match v.start {
            Some(Start::Real(x)) => values.store_real(v.value_reference, x),
            Some(Start::Integer(x)) => values.store_integer(v.value_reference, x),
            Some(Start::Boolean(x)) => values.store_boolean(v.value_reference, x),
            Some(Start::String(x)) => values.store_string(v.value_reference, x),
            None => Ok(()),
        };
        debug_assert!(stored.is_ok(), "start value of {} not applied", v.name);
    }
}

/// Sets `v` (accessed as `access`) by `store` if it may be set in `phase`, or
/// refuses it. A fixed parameter set again, after initialisation, to the value it
/// already has (`unchanged`) is a no-op, so that hosts that send every start value
/// before each step (the FMU Compliance Checker with an input file) can still set
/// parameters before initialisation. Any other value stays refused.
fn set_of<V: ValueStore>(
    values: &mut V,
    v: &'static VariableInfo,
    access: VariableType,
    phase: Phase,
    unchanged: impl FnOnce(&V) -> bool,
    store: impl FnOnce(&mut V) -> Result<(), VariableErrorKind>,
) -> Result<(), VariableError> {
    if !settable(v, phase) {
        if phase == Phase::Running && v.causality == Causality::Parameter && unchanged(values) {
            return Ok(());
        }
        return Err(VariableError::new(
            v,
            access,
            VariableErrorKind::NotSettable { phase },
        ));
    }
    store(values).map_err(|kind| VariableError::new(v, access, kind))
}

/// The value of `v`, found by the lookup of `access`; outputs and calculated
/// parameters are not the store's ([`VariableErrorKind::NotAvailable`]).
fn get_of<V: ValueStore, T>(
    values: &V,
    v: &'static VariableInfo,
    access: VariableType,
    read: impl FnOnce(&V, u32) -> Option<T>,
) -> Result<T, VariableError> {
    let kind = if v.causality.is_result() {
        VariableErrorKind::NotAvailable
    } else {
        match read(values, v.value_reference) {
            Some(x) => return Ok(x),
            None => VariableErrorKind::NotMapped,
        }
    };
    Err(VariableError::new(v, access, kind))
}
