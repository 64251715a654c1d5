//! [`export_fmi2!`]: the 34 `#[no_mangle]` C symbols of an FMU for a concrete
//! model type.
//!
//! A C symbol cannot be generic, and a library cannot export a function it did not
//! define, so each FMU crate invokes the macro once, with its model, in its own
//! `cdylib`. Every symbol is one call into [`crate::calls`], where the contract of each
//! is documented.

/// Exports the complete FMI 2.0 common and Co-Simulation function set (34 symbols,
/// nothing else) for the model type `$model`, which implements
/// [`Fmi2Model`](crate::Fmi2Model).
///
/// Invoke it once per `cdylib`, in a module of its own (the functions are public
/// items of that module, so the crate's tests can call them directly):
///
/// ```ignore
/// pub mod exports {
///     fmi2_export::export_fmi2!(crate::MyModel);
/// }
/// ```
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        /// `fmi2GetTypesPlatform` of the model; its contract (ownership included) is that of
        /// [`fmi2_export::calls::fmi2GetTypesPlatform`].
        ///
        /// # Safety
        /// As for [`fmi2_export::calls::fmi2GetTypesPlatform`].
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetTypesPlatform() -> *const ::std::os::raw::c_char {
            unsafe { $crate::calls::fmi2GetTypesPlatform() }
        }

        /// `fmi2GetVersion` of the model; its contract (ownership included) is that of
        /// [`fmi2_export::calls::fmi2GetVersion`].
        ///
        /// # Safety
        /// As for [`fmi2_export::calls::fmi2GetVersion`].
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetVersion() -> *const ::std::os::raw::c_char {
            unsafe { $crate::calls::fmi2GetVersion() }
        }

        /// `fmi2SetDebugLogging` of the model; its contract (ownership included) is that of
        /// [`fmi2_export::calls::fmi2SetDebugLogging`].
        ///
        /// # Safety
        /// As for [`fmi2_export::calls::fmi2SetDebugLogging`].
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2SetDebugLogging(
            c: $crate::abi::fmi2Component,
            loggingOn: $crate::abi::fmi2Boolean,
            nCategories: usize,
            categories: *const $crate::abi::fmi2String,
        ) -> $crate::abi::fmi2Status {
            unsafe {
                $crate::calls::fmi2SetDebugLogging::<$model>(c, loggingOn, nCategories, categories)
            }
        }

        /// `fmi2Instantiate` of the model; its contract (ownership included) is that of
        /// [`fmi2_export::calls::fmi2Instantiate`].
        ///
        /// # Safety
        /// As for [`fmi2_export::calls::fmi2Instantiate`].
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2Instantiate(
            instanceName: $crate::abi::fmi2String,
            fmuType: $crate::abi::fmi2Type,
            fmuGUID: $crate::abi::fmi2String,
            _fmuResourceLocation: $crate::abi::fmi2String,
            functions: *const $crate::abi::fmi2CallbackFunctions,
            _visible: $crate::abi::fmi2Boolean,
            loggingOn: $crate::abi::fmi2Boolean,
        ) -> $crate::abi::fmi2Component {
            unsafe {
                $crate::calls::fmi2Instantiate::<$model>(
                    instanceName,
                    fmuType,
                    fmuGUID,
                    _fmuResourceLocation,
                    functions,
                    _visible,
                    loggingOn,
                )
            }
        }

        /// `fmi2FreeInstance` of the model; its contract (ownership included) is that of
        /// [`fmi2_export::calls::fmi2FreeInstance`].
        ///
        /// # Safety
        /// As for [`fmi2_export::calls::fmi2FreeInstance`].
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2FreeInstance(c: $crate::abi::fmi2Component) {
            unsafe { $crate::calls::fmi2FreeInstance::<$model>(c) }
        }

        /// `fmi2SetupExperiment` of the model; its contract (ownership included) is that of
        /// [`fmi2_export::calls::fmi2SetupExperiment`].
        ///
        /// # Safety
        /// As for [`fmi2_export::calls::fmi2SetupExperiment`].
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2SetupExperiment(
            c: $crate::abi::fmi2Component,
            toleranceDefined: $crate::abi::fmi2Boolean,
            tolerance: $crate::abi::fmi2Real,
            startTime: $crate::abi::fmi2Real,
            stopTimeDefined: $crate::abi::fmi2Boolean,
            stopTime: $crate::abi::fmi2Real,
        ) -> $crate::abi::fmi2Status {
            unsafe {
                $crate::calls::fmi2SetupExperiment::<$model>(
                    c,
                    toleranceDefined,
                    tolerance,
                    startTime,
                    stopTimeDefined,
                    stopTime,
                )
            }
        }

        /// `fmi2EnterInitializationMode` of the model; its contract (ownership included) is that of
        /// [`fmi2_export::calls::fmi2EnterInitializationMode`].
        ///
        /// # Safety
        /// As for [`fmi2_export::calls::fmi2EnterInitializationMode`].
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2EnterInitializationMode(
            c: $crate::abi::fmi2Component,
        ) -> $crate::abi::fmi2Status {
            unsafe { $crate::calls::fmi2EnterInitializationMode::<$model>(c) }
        }

        /// `fmi2ExitInitializationMode` of the model; its contract (ownership included) is that of
        /// [`fmi2_export::calls::fmi2ExitInitializationMode`].
        ///
        /// # Safety
        /// As for [`fmi2_export::calls::fmi2ExitInitializationMode`].
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2ExitInitializationMode(
            c: $crate::abi::fmi2Component,
        ) -> $crate::abi::fmi2Status {
            unsafe { $crate::calls::fmi2ExitInitializationMode::<$model>(c) }
        }

        /// `fmi2Terminate` of the model; its contract (ownership included) is that of
        /// [`fmi2_export::calls::fmi2Terminate`].
        ///
        /// # Safety
        /// As for [`fmi2_export::calls::fmi2Terminate`].
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2Terminate(
            c: $crate::abi::fmi2Component,
        ) -> $crate::abi::fmi2Status {
            unsafe { $crate::calls::fmi2Terminate::<$model>(c) }
        }

        /// `fmi2Reset` of the model; its contract (ownership included) is that of
        /// [`fmi2_export::calls::fmi2Reset`].
        ///
        /// # Safety
        /// As for [`fmi2_export::calls::fmi2Reset`].
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2Reset(
            c: $crate::abi::fmi2Component,
        ) -> $crate::abi::fmi2Status {
            unsafe { $crate::calls::fmi2Reset::<$model>(c) }
        }

        /// `fmi2GetReal` of the model; its contract (ownership included) is that of
        /// [`fmi2_export::calls::fmi2GetReal`].
        ///
        /// # Safety
        /// As for [`fmi2_export::calls::fmi2GetReal`].
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetReal(
            c: $crate::abi::fmi2Component,
            vr: *const $crate::abi::fmi2ValueReference,
            nvr: usize,
            value: *mut $crate::abi::fmi2Real,
        ) -> $crate::abi::fmi2Status {
            unsafe { $crate::calls::fmi2GetReal::<$model>(c, vr, nvr, value) }
        }

        /// `fmi2GetInteger` of the model; its contract (ownership included) is that of
        /// [`fmi2_export::calls::fmi2GetInteger`].
        ///
        /// # Safety
        /// As for [`fmi2_export::calls::fmi2GetInteger`].
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetInteger(
            c: $crate::abi::fmi2Component,
            vr: *const $crate::abi::fmi2ValueReference,
            nvr: usize,
            value: *mut $crate::abi::fmi2Integer,
        ) -> $crate::abi::fmi2Status {
            unsafe { $crate::calls::fmi2GetInteger::<$model>(c, vr, nvr, value) }
        }

        /// `fmi2GetBoolean` of the model; its contract (ownership included) is that of
        /// [`fmi2_export::calls::fmi2GetBoolean`].
        ///
        /// # Safety
        /// As for [`fmi2_export::calls::fmi2GetBoolean`].
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetBoolean(
            c: $crate::abi::fmi2Component,
            vr: *const $crate::abi::fmi2ValueReference,
            nvr: usize,
            value: *mut $crate::abi::fmi2Boolean,
        ) -> $crate::abi::fmi2Status {
            unsafe { $crate::calls::fmi2GetBoolean::<$model>(c, vr, nvr, value) }
        }

        /// `fmi2GetString` of the model; its contract (ownership included) is that of
        /// [`fmi2_export::calls::fmi2GetString`].
        ///
        /// # Safety
        /// As for [`fmi2_export::calls::fmi2GetString`].
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetString(
            c: $crate::abi::fmi2Component,
            vr: *const $crate::abi::fmi2ValueReference,
            nvr: usize,
            value: *mut $crate::abi::fmi2String,
        ) -> $crate::abi::fmi2Status {
            unsafe { $crate::calls::fmi2GetString::<$model>(c, vr, nvr, value) }
        }

        /// `fmi2SetReal` of the model; its contract (ownership included) is that of
        /// [`fmi2_export::calls::fmi2SetReal`].
        ///
        /// # Safety
        /// As for [`fmi2_export::calls::fmi2SetReal`].
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2SetReal(
            c: $crate::abi::fmi2Component,
            vr: *const $crate::abi::fmi2ValueReference,
            nvr: usize,
            value: *const $crate::abi::fmi2Real,
        ) -> $crate::abi::fmi2Status {
            unsafe { $crate::calls::fmi2SetReal::<$model>(c, vr, nvr, value) }
        }

        /// `fmi2SetInteger` of the model; its contract (ownership included) is that of
        /// [`fmi2_export::calls::fmi2SetInteger`].
        ///
        /// # Safety
        /// As for [`fmi2_export::calls::fmi2SetInteger`].
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2SetInteger(
            c: $crate::abi::fmi2Component,
            vr: *const $crate::abi::fmi2ValueReference,
            nvr: usize,
            value: *const $crate::abi::fmi2Integer,
        ) -> $crate::abi::fmi2Status {
            unsafe { $crate::calls::fmi2SetInteger::<$model>(c, vr, nvr, value) }
        }

        /// `fmi2SetBoolean` of the model; its contract (ownership included) is that of
        /// [`fmi2_export::calls::fmi2SetBoolean`].
        ///
        /// # Safety
        /// As for [`fmi2_export::calls::fmi2SetBoolean`].
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2SetBoolean(
            c: $crate::abi::fmi2Component,
            vr: *const $crate::abi::fmi2ValueReference,
            nvr: usize,
            value: *const $crate::abi::fmi2Boolean,
        ) -> $crate::abi::fmi2Status {
            unsafe { $crate::calls::fmi2SetBoolean::<$model>(c, vr, nvr, value) }
        }

        /// `fmi2SetString` of the model; its contract (ownership included) is that of
        /// [`fmi2_export::calls::fmi2SetString`].
        ///
        /// # Safety
        /// As for [`fmi2_export::calls::fmi2SetString`].
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2SetString(
            c: $crate::abi::fmi2Component,
            vr: *const $crate::abi::fmi2ValueReference,
            nvr: usize,
            value: *const $crate::abi::fmi2String,
        ) -> $crate::abi::fmi2Status {
            unsafe { $crate::calls::fmi2SetString::<$model>(c, vr, nvr, value) }
        }

        /// `fmi2GetFMUstate` of the model; its contract (ownership included) is that of
        /// [`fmi2_export::calls::fmi2GetFMUstate`].
        ///
        /// # Safety
        /// As for [`fmi2_export::calls::fmi2GetFMUstate`].
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetFMUstate(
            c: $crate::abi::fmi2Component,
            FMUstate: *mut $crate::abi::fmi2FMUstate,
        ) -> $crate::abi::fmi2Status {
            unsafe { $crate::calls::fmi2GetFMUstate::<$model>(c, FMUstate) }
        }

        /// `fmi2SetFMUstate` of the model; its contract (ownership included) is that of
        /// [`fmi2_export::calls::fmi2SetFMUstate`].
        ///
        /// # Safety
        /// As for [`fmi2_export::calls::fmi2SetFMUstate`].
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2SetFMUstate(
            c: $crate::abi::fmi2Component,
            FMUstate: $crate::abi::fmi2FMUstate,
        ) -> $crate::abi::fmi2Status {
            unsafe { $crate::calls::fmi2SetFMUstate::<$model>(c, FMUstate) }
        }

        /// `fmi2FreeFMUstate` of the model; its contract (ownership included) is that of
        /// [`fmi2_export::calls::fmi2FreeFMUstate`].
        ///
        /// # Safety
        /// As for [`fmi2_export::calls::fmi2FreeFMUstate`].
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2FreeFMUstate(
            c: $crate::abi::fmi2Component,
            FMUstate: *mut $crate::abi::fmi2FMUstate,
        ) -> $crate::abi::fmi2Status {
            unsafe { $crate::calls::fmi2FreeFMUstate::<$model>(c, FMUstate) }
        }

        /// `fmi2SerializedFMUstateSize` of the model; its contract (ownership included) is that of
        /// [`fmi2_export::calls::fmi2SerializedFMUstateSize`].
        ///
        /// # Safety
        /// As for [`fmi2_export::calls::fmi2SerializedFMUstateSize`].
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
            c: $crate::abi::fmi2Component,
            FMUstate: $crate::abi::fmi2FMUstate,
            size: *mut usize,
        ) -> $crate::abi::fmi2Status {
            unsafe { $crate::calls::fmi2SerializedFMUstateSize::<$model>(c, FMUstate, size) }
        }

        /// `fmi2SerializeFMUstate` of the model; its contract (ownership included) is that of
        /// [`fmi2_export::calls::fmi2SerializeFMUstate`].
        ///
        /// # Safety
        /// As for [`fmi2_export::calls::fmi2SerializeFMUstate`].
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2SerializeFMUstate(
            c: $crate::abi::fmi2Component,
            FMUstate: $crate::abi::fmi2FMUstate,
            serializedState: *mut $crate::abi::fmi2Byte,
            size: usize,
        ) -> $crate::abi::fmi2Status {
            unsafe {
                $crate::calls::fmi2SerializeFMUstate::<$model>(c, FMUstate, serializedState, size)
            }
        }

        /// `fmi2DeSerializeFMUstate` of the model; its contract (ownership included) is that of
        /// [`fmi2_export::calls::fmi2DeSerializeFMUstate`].
        ///
        /// # Safety
        /// As for [`fmi2_export::calls::fmi2DeSerializeFMUstate`].
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
            c: $crate::abi::fmi2Component,
            serializedState: *const $crate::abi::fmi2Byte,
            size: usize,
            FMUstate: *mut $crate::abi::fmi2FMUstate,
        ) -> $crate::abi::fmi2Status {
            unsafe {
                $crate::calls::fmi2DeSerializeFMUstate::<$model>(c, serializedState, size, FMUstate)
            }
        }

        /// `fmi2GetDirectionalDerivative` of the model; its contract (ownership included) is that of
        /// [`fmi2_export::calls::fmi2GetDirectionalDerivative`].
        ///
        /// # Safety
        /// As for [`fmi2_export::calls::fmi2GetDirectionalDerivative`].
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
            c: $crate::abi::fmi2Component,
            _vUnknown_ref: *const $crate::abi::fmi2ValueReference,
            nUnknown: usize,
            _vKnown_ref: *const $crate::abi::fmi2ValueReference,
            nKnown: usize,
            _dvKnown: *const $crate::abi::fmi2Real,
            _dvUnknown: *mut $crate::abi::fmi2Real,
        ) -> $crate::abi::fmi2Status {
            unsafe {
                $crate::calls::fmi2GetDirectionalDerivative::<$model>(
                    c,
                    _vUnknown_ref,
                    nUnknown,
                    _vKnown_ref,
                    nKnown,
                    _dvKnown,
                    _dvUnknown,
                )
            }
        }

        /// `fmi2SetRealInputDerivatives` of the model; its contract (ownership included) is that of
        /// [`fmi2_export::calls::fmi2SetRealInputDerivatives`].
        ///
        /// # Safety
        /// As for [`fmi2_export::calls::fmi2SetRealInputDerivatives`].
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
            c: $crate::abi::fmi2Component,
            _vr: *const $crate::abi::fmi2ValueReference,
            nvr: usize,
            _order: *const $crate::abi::fmi2Integer,
            _value: *const $crate::abi::fmi2Real,
        ) -> $crate::abi::fmi2Status {
            unsafe {
                $crate::calls::fmi2SetRealInputDerivatives::<$model>(c, _vr, nvr, _order, _value)
            }
        }

        /// `fmi2GetRealOutputDerivatives` of the model; its contract (ownership included) is that of
        /// [`fmi2_export::calls::fmi2GetRealOutputDerivatives`].
        ///
        /// # Safety
        /// As for [`fmi2_export::calls::fmi2GetRealOutputDerivatives`].
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
            c: $crate::abi::fmi2Component,
            _vr: *const $crate::abi::fmi2ValueReference,
            nvr: usize,
            _order: *const $crate::abi::fmi2Integer,
            _value: *mut $crate::abi::fmi2Real,
        ) -> $crate::abi::fmi2Status {
            unsafe {
                $crate::calls::fmi2GetRealOutputDerivatives::<$model>(c, _vr, nvr, _order, _value)
            }
        }

        /// `fmi2DoStep` of the model; its contract (ownership included) is that of
        /// [`fmi2_export::calls::fmi2DoStep`].
        ///
        /// # Safety
        /// As for [`fmi2_export::calls::fmi2DoStep`].
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2DoStep(
            c: $crate::abi::fmi2Component,
            currentCommunicationPoint: $crate::abi::fmi2Real,
            communicationStepSize: $crate::abi::fmi2Real,
            noSetFMUStatePriorToCurrentPoint: $crate::abi::fmi2Boolean,
        ) -> $crate::abi::fmi2Status {
            unsafe {
                $crate::calls::fmi2DoStep::<$model>(
                    c,
                    currentCommunicationPoint,
                    communicationStepSize,
                    noSetFMUStatePriorToCurrentPoint,
                )
            }
        }

        /// `fmi2CancelStep` of the model; its contract (ownership included) is that of
        /// [`fmi2_export::calls::fmi2CancelStep`].
        ///
        /// # Safety
        /// As for [`fmi2_export::calls::fmi2CancelStep`].
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2CancelStep(
            c: $crate::abi::fmi2Component,
        ) -> $crate::abi::fmi2Status {
            unsafe { $crate::calls::fmi2CancelStep::<$model>(c) }
        }

        /// `fmi2GetStatus` of the model; its contract (ownership included) is that of
        /// [`fmi2_export::calls::fmi2GetStatus`].
        ///
        /// # Safety
        /// As for [`fmi2_export::calls::fmi2GetStatus`].
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetStatus(
            c: $crate::abi::fmi2Component,
            s: $crate::abi::fmi2StatusKind,
            _value: *mut $crate::abi::fmi2Status,
        ) -> $crate::abi::fmi2Status {
            unsafe { $crate::calls::fmi2GetStatus::<$model>(c, s, _value) }
        }

        /// `fmi2GetRealStatus` of the model; its contract (ownership included) is that of
        /// [`fmi2_export::calls::fmi2GetRealStatus`].
        ///
        /// # Safety
        /// As for [`fmi2_export::calls::fmi2GetRealStatus`].
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetRealStatus(
            c: $crate::abi::fmi2Component,
            s: $crate::abi::fmi2StatusKind,
            value: *mut $crate::abi::fmi2Real,
        ) -> $crate::abi::fmi2Status {
            unsafe { $crate::calls::fmi2GetRealStatus::<$model>(c, s, value) }
        }

        /// `fmi2GetIntegerStatus` of the model; its contract (ownership included) is that of
        /// [`fmi2_export::calls::fmi2GetIntegerStatus`].
        ///
        /// # Safety
        /// As for [`fmi2_export::calls::fmi2GetIntegerStatus`].
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetIntegerStatus(
            c: $crate::abi::fmi2Component,
            s: $crate::abi::fmi2StatusKind,
            _value: *mut $crate::abi::fmi2Integer,
        ) -> $crate::abi::fmi2Status {
            unsafe { $crate::calls::fmi2GetIntegerStatus::<$model>(c, s, _value) }
        }

        /// `fmi2GetBooleanStatus` of the model; its contract (ownership included) is that of
        /// [`fmi2_export::calls::fmi2GetBooleanStatus`].
        ///
        /// # Safety
        /// As for [`fmi2_export::calls::fmi2GetBooleanStatus`].
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetBooleanStatus(
            c: $crate::abi::fmi2Component,
            s: $crate::abi::fmi2StatusKind,
            value: *mut $crate::abi::fmi2Boolean,
        ) -> $crate::abi::fmi2Status {
            unsafe { $crate::calls::fmi2GetBooleanStatus::<$model>(c, s, value) }
        }

        /// `fmi2GetStringStatus` of the model; its contract (ownership included) is that of
        /// [`fmi2_export::calls::fmi2GetStringStatus`].
        ///
        /// # Safety
        /// As for [`fmi2_export::calls::fmi2GetStringStatus`].
        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetStringStatus(
            c: $crate::abi::fmi2Component,
            s: $crate::abi::fmi2StatusKind,
            _value: *mut $crate::abi::fmi2String,
        ) -> $crate::abi::fmi2Status {
            unsafe { $crate::calls::fmi2GetStringStatus::<$model>(c, s, _value) }
        }
    };
}
