//! fmi2Instantiate: checks the arguments against the FMU and creates an instance.

use std::ffi::CStr;
use std::panic::{catch_unwind, AssertUnwindSafe};

use crate::abi::{
    fmi2CallbackFunctions, fmi2CoSimulation, fmi2Error, fmi2Fatal, fmi2ModelExchange, fmi2OK,
    fmi2String, fmi2Type,
};
use crate::boundary::panic_message;
use crate::instance::Instance;
use crate::logger::{Category, Logger};
use crate::model::Fmi2Model;

/// fmi2Instantiate: a new instance, or null (with the reason logged if the host gave
/// a logger) when the arguments are not for this FMU.
///
/// # Safety
/// `instance_name` and `guid` are null or NUL-terminated strings; `functions` is null
/// or points to valid callbacks, whose logger and environment stay valid for the
/// instance's lifetime.
pub unsafe fn instantiate<M: Fmi2Model>(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    guid: fmi2String,
    functions: *const fmi2CallbackFunctions,
    logging_on: bool,
) -> Option<Box<Instance<M>>> {
    // SAFETY: null or valid by the contract.
    let callbacks = unsafe { functions.as_ref() };
    let (callback, environment) = callbacks.map_or((None, std::ptr::null_mut()), |f| {
        (f.logger, f.componentEnvironment)
    });
    // SAFETY: null or NUL-terminated by the contract.
    let name = (!instance_name.is_null()).then(|| unsafe { CStr::from_ptr(instance_name) });
    let new_logger = || {
        Logger::new(
            callback,
            environment,
            name.map(CStr::to_owned).unwrap_or_default(),
            logging_on,
        )
    };
    // The boundary's guard would return null without a word: a panic is logged here,
    // where the host's logger is known.
    // SAFETY: `guid` is null or NUL-terminated by the contract.
    let created = catch_unwind(AssertUnwindSafe(|| unsafe {
        checked::<M>(new_logger(), name, fmu_type, guid, logging_on)
    }));
    created.unwrap_or_else(|payload| {
        let message = format!(
            "fmi2Instantiate: internal error, no instance created: {}",
            panic_message(payload.as_ref())
        );
        // A panicking logger must not escape either.
        let _ = catch_unwind(AssertUnwindSafe(|| {
            new_logger().log(fmi2Fatal, Category::StatusFatal, &message)
        }));
        None
    })
}

/// The instance for checked arguments, or null with the reason logged by `logger`.
///
/// # Safety
/// `guid` is null or a NUL-terminated string.
unsafe fn checked<M: Fmi2Model>(
    logger: Logger,
    name: Option<&CStr>,
    fmu_type: fmi2Type,
    guid: fmi2String,
    logging_on: bool,
) -> Option<Box<Instance<M>>> {
    let refuse = |message: String| {
        logger.log(
            fmi2Error,
            Category::StatusError,
            &format!("fmi2Instantiate: {message}"),
        );
        None
    };
    let Some(name) = name else {
        return refuse("instanceName is a null pointer".into());
    };
    if name.to_bytes().iter().all(u8::is_ascii_whitespace) {
        return refuse(format!(
            "instanceName = {:?} has no character that is not white space (FMI 2.0 §2.1.5)",
            name.to_string_lossy()
        ));
    }
    if fmu_type != fmi2CoSimulation {
        return refuse(format!(
            "fmuType = {fmu_type}{}, but this FMU implements Co-Simulation only (fmuType = {fmi2CoSimulation})",
            if fmu_type == fmi2ModelExchange { " (ModelExchange)" } else { "" }
        ));
    }
    let ours = M::GUID;
    // SAFETY: null or NUL-terminated by the contract.
    let given = (!guid.is_null()).then(|| unsafe { CStr::from_ptr(guid) });
    if given.map(CStr::to_bytes) != Some(ours.as_bytes()) {
        return refuse(format!(
            "fmuGUID = {} does not match this FMU's GUID {ours}",
            given.map_or("(null)".into(), CStr::to_string_lossy)
        ));
    }
    if logger.is_enabled(Category::Calls) {
        let message = format!(
            "fmi2Instantiate(instanceName = \"{}\", fmuType = {fmu_type}, fmuGUID = {ours}, loggingOn = {logging_on}): build {}",
            logger.instance_name().to_string_lossy(),
            M::BUILD_ID
        );
        logger.log(fmi2OK, Category::Calls, &message);
    }
    Some(Box::new(Instance::new(logger)))
}
