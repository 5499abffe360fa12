//! The columns `dtcheck eval --input` adds to each row (`--columns`):
//! for the note, Δt and optionally the time scales b and c, the regime
//! number Z and the regime's name.

use std::fmt;

/// One added column.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum OutputColumn {
    /// The bound Δt (or a derivation's result).
    Dt,
    /// The viscous time scale b = ABCηH/(σν), s.
    B,
    /// The capillary scale c = ABρH³/(σν), s².
    C,
    /// The regime number Z = b/(2√c).
    Z,
    /// `capillary`, `mixed` or `viscous` (from Z), `none` without a limit.
    Regime,
}

impl OutputColumn {
    const ALL: [OutputColumn; 5] = [
        OutputColumn::Dt,
        OutputColumn::B,
        OutputColumn::C,
        OutputColumn::Z,
        OutputColumn::Regime,
    ];

    /// The header of the column.
    pub(crate) fn as_str(self) -> &'static str {
        match self {
            OutputColumn::Dt => "dt",
            OutputColumn::B => "b",
            OutputColumn::C => "c",
            OutputColumn::Z => "Z",
            OutputColumn::Regime => "regime",
        }
    }
}

impl fmt::Display for OutputColumn {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// The value of `--columns`: a comma-separated list, each column once.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct OutputColumns(pub(crate) Vec<OutputColumn>);

impl Default for OutputColumns {
    fn default() -> OutputColumns {
        OutputColumns(vec![OutputColumn::Dt])
    }
}

impl OutputColumns {
    /// Whether the run adds Δt alone.
    pub(crate) fn is_dt_only(&self) -> bool {
        self.0 == [OutputColumn::Dt]
    }
}

impl std::str::FromStr for OutputColumns {
    type Err = String;

    fn from_str(text: &str) -> Result<OutputColumns, String> {
        let mut columns = Vec::new();
        for name in text.split(',').map(str::trim) {
            let column = OutputColumn::ALL
                .into_iter()
                .find(|c| c.as_str() == name || (name == "z" && *c == OutputColumn::Z))
                .ok_or_else(|| {
                    format!("unknown column `{name}`: the columns are dt, b, c, Z, regime")
                })?;
            if columns.contains(&column) {
                return Err(format!("column `{name}` is named twice"));
            }
            columns.push(column);
        }
        Ok(OutputColumns(columns))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn columns_parse_in_the_order_given_and_refuse_repeats_and_unknowns() {
        let columns: OutputColumns = "dt, Z,regime,b".parse().unwrap();
        assert_eq!(
            columns.0,
            [
                OutputColumn::Dt,
                OutputColumn::Z,
                OutputColumn::Regime,
                OutputColumn::B
            ]
        );
        assert!(!columns.is_dt_only());
        assert!("dt,dt".parse::<OutputColumns>().is_err());
        assert!("dt,zeta".parse::<OutputColumns>().is_err());
        assert!(OutputColumns::default().is_dt_only());
    }
}
