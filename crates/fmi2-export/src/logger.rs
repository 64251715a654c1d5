//! Messages to the host through its `fmi2CallbackLogger`.
//!
//! Every message is formatted in Rust and handed to the host as the single argument
//! of the format `"%s"`: text that reaches the logger (instance names, parameter
//! values, …) is never interpreted as a printf format.
//!
//! Categories (which every model description declares in `LogCategories`; the code
//! generator checks it):
//! `logStatusError`, `logStatusWarning`, `logStatusDiscard`, `logStatusFatal`, `logCalls`,
//! `logEvents` (the status categories those FMI 2.0 §2.2.4 recommends).
//! A message reaches the logger only if its category is on (FMI 2.0.4 §2.1.5).
//! `fmi2SetDebugLogging(loggingOn, n, categories)` switches the listed categories on
//! or off (all of them when `n = 0`). The instance starts with the debug categories
//! (`logCalls`, `logEvents`) set to fmi2Instantiate's `loggingOn` and the four status
//! categories on: the reason of a refused, failed or discarded call reaches the user
//! without debug logging (§2.1.3 expects the logger to have shown it), until the
//! host switches its category off (the Reference FMUs, too, let
//! fmi2SetDebugLogging switch their error messages off).
//! A host that passes no logger (a null function pointer) gets no messages.

use std::ffi::{CStr, CString};

use crate::abi::{fmi2CallbackLogger, fmi2ComponentEnvironment, fmi2Status};

/// A log category of the FMU.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Category {
    /// Calls and values that were refused (fmi2Error).
    StatusError,
    /// Questionable but accepted calls and values (fmi2Warning).
    StatusWarning,
    /// Steps that ended early (fmi2Discard).
    StatusDiscard,
    /// Failures that leave the instance unusable (fmi2Fatal).
    StatusFatal,
    /// Every FMI function call with its arguments.
    Calls,
    /// Every communication step (with the model's statistics, if it keeps any).
    Events,
}

impl Category {
    /// Every category, in the order of the modelDescription.
    pub const ALL: [Category; 6] = [
        Category::StatusError,
        Category::StatusWarning,
        Category::StatusDiscard,
        Category::StatusFatal,
        Category::Calls,
        Category::Events,
    ];

    /// The category's name, as declared in the modelDescription.
    pub fn name(self) -> &'static str {
        match self {
            Category::StatusError => "logStatusError",
            Category::StatusWarning => "logStatusWarning",
            Category::StatusDiscard => "logStatusDiscard",
            Category::StatusFatal => "logStatusFatal",
            Category::Calls => "logCalls",
            Category::Events => "logEvents",
        }
    }

    /// The category named `name`.
    pub fn from_name(name: &CStr) -> Option<Category> {
        Category::ALL
            .into_iter()
            .find(|c| c.name().as_bytes() == name.to_bytes())
    }

    const fn bit(self) -> u8 {
        1 << self as u8
    }
}

const ALL_CATEGORIES: u8 = (1 << Category::ALL.len()) - 1;

/// The status categories, on when an instance starts.
const STATUS_CATEGORIES: u8 = Category::StatusError.bit()
    | Category::StatusWarning.bit()
    | Category::StatusDiscard.bit()
    | Category::StatusFatal.bit();

/// The host's logger of one instance and the instance's logging settings.
#[derive(Debug)]
pub struct Logger {
    callback: fmi2CallbackLogger,
    environment: fmi2ComponentEnvironment,
    instance_name: CString,
    /// The category names, NUL-terminated for the host, indexed by [`Category`].
    category_names: [CString; Category::ALL.len()],
    /// One bit per [`Category`]: whether its debug messages are passed on.
    enabled: u8,
}

impl Logger {
    /// A logger calling `callback` (if any) with `environment` for the instance
    /// `instance_name`: the status categories on, the debug categories on or off as
    /// `logging_on`.
    pub fn new(
        callback: fmi2CallbackLogger,
        environment: fmi2ComponentEnvironment,
        instance_name: CString,
        logging_on: bool,
    ) -> Logger {
        Logger {
            callback,
            environment,
            instance_name,
            category_names: Category::ALL.map(|c| CString::new(c.name()).unwrap_or_default()),
            enabled: if logging_on {
                ALL_CATEGORIES
            } else {
                STATUS_CATEGORIES
            },
        }
    }

    /// The instance name given to fmi2Instantiate.
    pub fn instance_name(&self) -> &CStr {
        &self.instance_name
    }

    /// fmi2SetDebugLogging: switches `categories` (all when empty) on or off. An unknown
    /// name refuses the whole call and changes nothing.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&CStr]) -> Result<(), String> {
        let mut bits = 0;
        for name in categories {
            match Category::from_name(name) {
                Some(c) => bits |= c.bit(),
                None => {
                    let known: Vec<_> = Category::ALL.iter().map(|c| c.name()).collect();
                    return Err(format!(
                        "unknown log category \"{}\" (known: {})",
                        name.to_string_lossy(),
                        known.join(", ")
                    ));
                }
            }
        }
        if categories.is_empty() {
            bits = ALL_CATEGORIES;
        }
        if on {
            self.enabled |= bits;
        } else {
            self.enabled &= !bits;
        }
        Ok(())
    }

    /// Whether messages of `category` are passed to the host.
    pub fn is_enabled(&self, category: Category) -> bool {
        self.callback.is_some() && self.enabled & category.bit() != 0
    }

    /// Passes `message`, of `status`, to the host if `category` is enabled.
    pub fn log(&self, status: fmi2Status, category: Category, message: &str) {
        let Some(callback) = self.callback else {
            return;
        };
        if !self.is_enabled(category) {
            return;
        }
        let text = CString::new(message.replace('\0', "\\0")).unwrap_or_default();
        let Some(category_name) = self.category_names.get(category as usize) else {
            return;
        };
        // SAFETY: the host promised a valid logger in fmi2Instantiate; every pointer
        // passed is a NUL-terminated string that outlives the call, and the format
        // "%s" consumes exactly the one string argument given.
        unsafe {
            callback(
                self.environment,
                self.instance_name.as_ptr(),
                status,
                category_name.as_ptr(),
                c"%s".as_ptr(),
                text.as_ptr(),
            );
        }
    }
}
