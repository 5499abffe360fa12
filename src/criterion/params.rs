//! The eight physical parameters of the bound (1.9), validated once.
//!
//! Every arithmetic receives a [`Params`] and may therefore assume finite
//! numbers with the signs the derivation needs: A, B, C, H, ρ > 0;
//! σ, η ≥ 0; ν ∈ {0, 1, 2}. Anything else is refused here with an error that
//! names the parameter and the offending value, so no evaluation ever has to
//! guess what a NaN or a negative length would mean.

use std::fmt;

/// The name of one parameter, as written on the command line and in CSV headers.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ParamName {
    /// A: fraction of the disturbance D a particle may travel in one step.
    A,
    /// B: fraction of H over which the pressure drops to zero.
    B,
    /// C: central element of the Laplace operator (typically 2 … 10).
    C,
    /// H: local particle spacing.
    H,
    /// σ: surface tension.
    Sigma,
    /// ν: number of space dimensions minus one.
    Nu,
    /// η: dynamic viscosity.
    Eta,
    /// ρ: density.
    Rho,
}

impl ParamName {
    /// All parameters, in the order of the note's list.
    pub const ALL: [ParamName; 8] = [
        ParamName::A,
        ParamName::B,
        ParamName::C,
        ParamName::H,
        ParamName::Sigma,
        ParamName::Nu,
        ParamName::Eta,
        ParamName::Rho,
    ];

    /// The ASCII spelling used on the command line and in CSV headers.
    pub fn as_str(self) -> &'static str {
        match self {
            ParamName::A => "A",
            ParamName::B => "B",
            ParamName::C => "C",
            ParamName::H => "H",
            ParamName::Sigma => "sigma",
            ParamName::Nu => "nu",
            ParamName::Eta => "eta",
            ParamName::Rho => "rho",
        }
    }

    /// Parses the exact spelling of [`ParamName::as_str`].
    pub fn from_name(name: &str) -> Option<ParamName> {
        ParamName::ALL.into_iter().find(|p| p.as_str() == name)
    }

    /// A parameter whose spelling differs from `name` only in case or by a
    /// Greek letter, to suggest when `name` is unknown.
    pub fn suggest(name: &str) -> Option<ParamName> {
        let lowered = name.to_lowercase();
        let greek = match lowered.as_str() {
            "σ" => Some(ParamName::Sigma),
            "ν" => Some(ParamName::Nu),
            "η" => Some(ParamName::Eta),
            "ρ" => Some(ParamName::Rho),
            "mu" | "μ" | "viscosity" => Some(ParamName::Eta),
            "density" => Some(ParamName::Rho),
            "dx" | "h" => Some(ParamName::H),
            _ => None,
        };
        greek.or_else(|| {
            ParamName::ALL
                .into_iter()
                .find(|p| p.as_str().to_lowercase() == lowered)
        })
    }
}

impl fmt::Display for ParamName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Why a parameter value was refused.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ParamError {
    /// NaN or an infinity.
    #[error("{name} = {value} is not a finite number")]
    NotFinite {
        /// The parameter.
        name: ParamName,
        /// The refused value.
        value: f64,
    },
    /// Zero or negative where the derivation needs a strictly positive value.
    #[error("{name} = {value} must be greater than zero")]
    NotPositive {
        /// The parameter.
        name: ParamName,
        /// The refused value.
        value: f64,
    },
    /// Negative where zero is allowed (σ, η).
    #[error("{name} = {value} must not be negative")]
    Negative {
        /// The parameter.
        name: ParamName,
        /// The refused value.
        value: f64,
    },
    /// ν is not 0, 1 or 2.
    #[error("nu = {value} must be 0, 1 or 2 (the number of space dimensions minus one)")]
    BadDimension {
        /// The refused value.
        value: f64,
    },
}

impl ParamError {
    /// The parameter the error is about.
    pub fn name(&self) -> ParamName {
        match self {
            ParamError::NotFinite { name, .. }
            | ParamError::NotPositive { name, .. }
            | ParamError::Negative { name, .. } => *name,
            ParamError::BadDimension { .. } => ParamName::Nu,
        }
    }
}

/// Validated parameters of the bound (1.9). Fields are private so that every
/// value in circulation has passed [`Params::new`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Params {
    a: f64,
    b: f64,
    c: f64,
    h: f64,
    sigma: f64,
    nu: u8,
    eta: f64,
    rho: f64,
}

/// The same eight numbers before validation, named like the note.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct RawParams {
    /// A > 0.
    pub a: f64,
    /// B > 0.
    pub b: f64,
    /// C > 0.
    pub c: f64,
    /// H > 0.
    pub h: f64,
    /// σ ≥ 0.
    pub sigma: f64,
    /// ν ∈ {0, 1, 2}.
    pub nu: f64,
    /// η ≥ 0.
    pub eta: f64,
    /// ρ > 0.
    pub rho: f64,
}

impl RawParams {
    /// Sets one parameter by name.
    pub fn set(&mut self, name: ParamName, value: f64) {
        *self.slot(name) = value;
    }

    fn slot(&mut self, name: ParamName) -> &mut f64 {
        match name {
            ParamName::A => &mut self.a,
            ParamName::B => &mut self.b,
            ParamName::C => &mut self.c,
            ParamName::H => &mut self.h,
            ParamName::Sigma => &mut self.sigma,
            ParamName::Nu => &mut self.nu,
            ParamName::Eta => &mut self.eta,
            ParamName::Rho => &mut self.rho,
        }
    }
}

fn positive(name: ParamName, value: f64) -> Result<f64, ParamError> {
    if !value.is_finite() {
        Err(ParamError::NotFinite { name, value })
    } else if value > 0.0 {
        Ok(value)
    } else {
        Err(ParamError::NotPositive { name, value })
    }
}

fn nonnegative(name: ParamName, value: f64) -> Result<f64, ParamError> {
    if !value.is_finite() {
        Err(ParamError::NotFinite { name, value })
    } else if value >= 0.0 {
        // −0.0 passes the comparison; store +0.0 so signs never leak into results.
        Ok(value + 0.0)
    } else {
        Err(ParamError::Negative { name, value })
    }
}

impl Params {
    /// Validates the eight parameters, checking them in the note's order and
    /// reporting the first one that is out of its domain.
    pub fn new(raw: RawParams) -> Result<Params, ParamError> {
        let a = positive(ParamName::A, raw.a)?;
        let b = positive(ParamName::B, raw.b)?;
        let c = positive(ParamName::C, raw.c)?;
        let h = positive(ParamName::H, raw.h)?;
        let sigma = nonnegative(ParamName::Sigma, raw.sigma)?;
        let nu = if !raw.nu.is_finite() {
            return Err(ParamError::NotFinite {
                name: ParamName::Nu,
                value: raw.nu,
            });
        } else if raw.nu == 0.0 || raw.nu == 1.0 || raw.nu == 2.0 {
            raw.nu as u8
        } else {
            return Err(ParamError::BadDimension { value: raw.nu });
        };
        let eta = nonnegative(ParamName::Eta, raw.eta)?;
        let rho = positive(ParamName::Rho, raw.rho)?;
        Ok(Params {
            a,
            b,
            c,
            h,
            sigma,
            nu,
            eta,
            rho,
        })
    }

    /// A.
    pub fn a(&self) -> f64 {
        self.a
    }
    /// B.
    pub fn b(&self) -> f64 {
        self.b
    }
    /// C.
    pub fn c(&self) -> f64 {
        self.c
    }
    /// H.
    pub fn h(&self) -> f64 {
        self.h
    }
    /// σ.
    pub fn sigma(&self) -> f64 {
        self.sigma
    }
    /// ν as an integer 0, 1 or 2.
    pub fn nu(&self) -> u8 {
        self.nu
    }
    /// η.
    pub fn eta(&self) -> f64 {
        self.eta
    }
    /// ρ.
    pub fn rho(&self) -> f64 {
        self.rho
    }

    /// The value of one parameter by name (ν as a float).
    pub fn get(&self, name: ParamName) -> f64 {
        match name {
            ParamName::A => self.a,
            ParamName::B => self.b,
            ParamName::C => self.c,
            ParamName::H => self.h,
            ParamName::Sigma => self.sigma,
            ParamName::Nu => f64::from(self.nu),
            ParamName::Eta => self.eta,
            ParamName::Rho => self.rho,
        }
    }

    /// The raw numbers again, e.g. to vary one parameter and revalidate.
    pub fn raw(&self) -> RawParams {
        RawParams {
            a: self.a,
            b: self.b,
            c: self.c,
            h: self.h,
            sigma: self.sigma,
            nu: f64::from(self.nu),
            eta: self.eta,
            rho: self.rho,
        }
    }

    /// True when σν = 0: the derivation divides by σν, and without surface
    /// tension (or in one space dimension) there is no limit at all.
    pub fn has_no_limit(&self) -> bool {
        self.sigma == 0.0 || self.nu == 0
    }
}
