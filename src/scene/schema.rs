//! The scene format's schema constants: its keys and its limits, shared by
//! the parser (`file`) and its error messages (`error`) so that neither
//! imports the other.

/// The keys of the format, in the documented order.
pub const KEYS: &[&str] = &[
    "name",
    "dimensions",
    "fluid",
    "sigma",
    "rho",
    "eta",
    "spacing",
    "A",
    "B",
    "C",
    "tolerance",
    "position_update",
    "safety",
];

/// The most spacings one range may ask for.
pub const MAX_COUNT: i64 = 10_000;

/// The tolerance when the scene gives none.
pub const DEFAULT_TOLERANCE: f64 = 1e-6;
