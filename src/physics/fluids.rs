//! The built-in fluid table: surface tension, density and viscosity of the
//! fluids the example scenes and figures use, each with its source.
//!
//! Values are at 20 °C unless the entry says otherwise. Where the
//! literature gives a range (liquid steel) the table holds its midpoint and
//! keeps the range beside it, so that output can say how uncertain the
//! number is rather than pretend to four digits.

/// A closed range of literature values, `low ≤ high`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Span {
    /// Lower end.
    pub low: f64,
    /// Upper end.
    pub high: f64,
}

impl Span {
    /// The midpoint, the value the table uses.
    pub fn midpoint(&self) -> f64 {
        0.5 * (self.low + self.high)
    }
}

/// One fluid of the table.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fluid {
    /// Canonical lower-case key, e.g. `silicone-oil-10cst`.
    pub name: &'static str,
    /// Name for people, e.g. `silicone oil 10 cSt`.
    pub label: &'static str,
    /// Other keys accepted by [`fluid`].
    pub aliases: &'static [&'static str],
    /// Surface tension against air σ, in N/m (0 for air itself).
    pub sigma: f64,
    /// Density ρ, in kg/m³.
    pub rho: f64,
    /// Dynamic viscosity η, in Pa·s.
    pub eta: f64,
    /// Temperature the values hold at, in °C.
    pub temperature_celsius: f64,
    /// Literature range behind `sigma`, when the table holds a midpoint.
    pub sigma_range: Option<Span>,
    /// Literature range behind `rho`, when the table holds a midpoint.
    pub rho_range: Option<Span>,
    /// Literature range behind `eta`, when the table holds a midpoint.
    pub eta_range: Option<Span>,
    /// Where the numbers come from.
    pub source: &'static str,
}

const STEEL_SIGMA: Span = Span {
    low: 1.3,
    high: 1.42,
};
const STEEL_RHO: Span = Span {
    low: 6843.0,
    high: 7057.0,
};
const STEEL_ETA: Span = Span {
    low: 5.7e-3,
    high: 6.4e-3,
};

/// The table, in the order of the guide's list.
pub const FLUIDS: &[Fluid] = &[
    Fluid {
        name: "water",
        label: "water",
        aliases: &["h2o"],
        sigma: 0.07286,
        rho: 998.2,
        eta: 1.002e-3,
        temperature_celsius: 20.0,
        sigma_range: None,
        rho_range: None,
        eta_range: None,
        source: "σ: Pallas & Harrison 1990; ρ, η: handbook values",
    },
    Fluid {
        name: "mercury",
        label: "mercury",
        aliases: &["hg"],
        sigma: 0.4865,
        rho: 13546.0,
        eta: 1.55e-3,
        temperature_celsius: 20.0,
        sigma_range: None,
        rho_range: None,
        eta_range: None,
        source: "σ: Adamson & Gast; ρ, η: handbook values",
    },
    Fluid {
        name: "glycerol",
        label: "glycerol",
        aliases: &["glycerine", "glycerin"],
        sigma: 0.0634,
        rho: 1261.0,
        eta: 1.41,
        temperature_celsius: 20.0,
        sigma_range: Some(Span {
            low: 0.063,
            high: 0.064,
        }),
        rho_range: None,
        eta_range: None,
        source: "handbook values (σ 0.063–0.064 N/m)",
    },
    Fluid {
        name: "ethanol",
        label: "ethanol",
        aliases: &["ethyl-alcohol"],
        sigma: 0.02239,
        rho: 789.0,
        eta: 1.2e-3,
        temperature_celsius: 20.0,
        sigma_range: None,
        rho_range: None,
        eta_range: None,
        source: "σ: surface-tension tables; ρ, η: handbook values",
    },
    Fluid {
        name: "silicone-oil-10cst",
        label: "silicone oil 10 cSt",
        aliases: &["silicone-oil-10-cst", "pdms-10cst", "silicone-oil"],
        sigma: 0.0201,
        rho: 935.0,
        eta: 9.35e-3,
        temperature_celsius: 20.0,
        sigma_range: None,
        rho_range: None,
        eta_range: None,
        source: "manufacturer data (PDMS)",
    },
    Fluid {
        name: "liquid-steel",
        label: "liquid steel (~1600 °C)",
        aliases: &["steel", "molten-steel"],
        sigma: 1.36,
        rho: 6950.0,
        eta: 6.05e-3,
        temperature_celsius: 1600.0,
        sigma_range: Some(STEEL_SIGMA),
        rho_range: Some(STEEL_RHO),
        eta_range: Some(STEEL_ETA),
        source: "Bellé et al., Steel Res. Int. 2024, doi 10.1002/srin.202400252 \
                 (midpoints of σ 1.3–1.42 N/m, ρ 6843–7057 kg/m³, η 5.7–6.4 mPa·s)",
    },
    Fluid {
        name: "air",
        label: "air",
        aliases: &[],
        // Air is the outer phase of two-phase comparisons; it has no
        // surface tension of its own.
        sigma: 0.0,
        rho: 1.204,
        eta: 1.81e-5,
        temperature_celsius: 20.0,
        sigma_range: None,
        rho_range: None,
        eta_range: None,
        source: "handbook values",
    },
];

/// Looks a fluid up by name or alias, ignoring case and treating spaces,
/// underscores and hyphens alike (`Silicone oil 10cSt`, `silicone_oil_10cst`).
pub fn fluid(name: &str) -> Option<&'static Fluid> {
    let key: String = name
        .trim()
        .chars()
        .map(|c| match c {
            ' ' | '_' => '-',
            c => c.to_ascii_lowercase(),
        })
        .collect();
    FLUIDS
        .iter()
        .find(|f| f.name == key || f.aliases.contains(&key.as_str()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_and_aliases_resolve() {
        assert_eq!(fluid("water").unwrap().rho, 998.2);
        assert_eq!(
            fluid("Silicone oil 10cSt").unwrap().name,
            "silicone-oil-10cst"
        );
        assert_eq!(fluid("silicone_oil_10cst").unwrap().eta, 9.35e-3);
        assert_eq!(fluid("glycerine").unwrap().name, "glycerol");
        assert_eq!(fluid("steel").unwrap().name, "liquid-steel");
        assert!(fluid("honey").is_none());
    }

    #[test]
    fn midpoints_are_the_table_values() {
        let steel = fluid("liquid-steel").unwrap();
        let near = |x: f64, span: Option<Span>| {
            let m = span.unwrap().midpoint();
            assert!((x - m).abs() <= 1e-15 * m, "{x} vs {m}");
        };
        near(steel.sigma, steel.sigma_range);
        near(steel.rho, steel.rho_range);
        near(steel.eta, steel.eta_range);
        assert_eq!(steel.temperature_celsius, 1600.0);
    }

    #[test]
    fn keys_are_unique_and_normalised() {
        let mut keys: Vec<&str> = FLUIDS
            .iter()
            .flat_map(|f| std::iter::once(f.name).chain(f.aliases.iter().copied()))
            .collect();
        for k in &keys {
            assert!(fluid(k).is_some(), "{k}");
            assert!(!k.contains(' ') && k.to_ascii_lowercase() == *k, "{k}");
        }
        let n = keys.len();
        keys.sort_unstable();
        keys.dedup();
        assert_eq!(keys.len(), n);
    }
}
