//! `dtcheck scene FILE...`: evaluates scene files and prints one table per
//! scene for people, or one JSON document for programs.
//!
//! Every file is read and checked before anything is printed, so a bad
//! file in the list produces its errors (file:line:column with hints) on
//! stderr and exit code 2, and no partial output.

use super::{CliError, Format};
use dtcheck::scene::{evaluate, parse_scene, render_errors, render_text, EvalOptions};
use std::path::PathBuf;

/// Arguments of `dtcheck scene`.
#[derive(Debug, clap::Args)]
pub struct SceneArgs {
    /// Scene files (TOML; see derivation/scenes/README.md).
    #[arg(value_name = "FILE", required = true)]
    pub files: Vec<PathBuf>,
    /// Output format: a table per scene, or one JSON document.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
    /// Do not time the candidate arithmetics (reproducible output).
    #[arg(long)]
    pub no_timing: bool,
}

/// The text of a scene file; one that is not UTF-8 is bad input, with the
/// line and column of its first bad byte.
pub(crate) fn read_scene(path: &std::path::Path) -> Result<String, CliError> {
    let bytes = std::fs::read(path).map_err(|source| CliError::Io {
        action: "read",
        path: path.to_path_buf(),
        source,
    })?;
    String::from_utf8(bytes).map_err(|e| {
        let name = path.display().to_string();
        super::verify::not_utf8(&name, e.as_bytes(), e.utf8_error().valid_up_to())
    })
}

/// Runs `dtcheck scene`.
pub fn run(args: SceneArgs) -> Result<(), CliError> {
    let mut scenes = Vec::new();
    let mut failed = Vec::new();
    for path in &args.files {
        let source = read_scene(path)?;
        match parse_scene(&source) {
            Ok(scene) => scenes.push(scene),
            Err(errors) => {
                let name = path.display().to_string();
                super::write_stderr(format_args!("{}", render_errors(&name, &source, &errors)));
                failed.push(name);
            }
        }
    }
    if !failed.is_empty() {
        return Err(CliError::BadInput {
            path: failed.join(", "),
            message: "invalid scene file (nothing was evaluated)".to_string(),
        });
    }
    let options = EvalOptions {
        measure_cost: !args.no_timing,
    };
    let reports: Vec<_> = scenes.iter().map(|s| evaluate(s, options)).collect();
    let text = match args.format {
        Format::Text => render_text(&reports),
        Format::Json => {
            let json = serde_json::json!({ "scenes": reports });
            format!("{json:#}\n")
        }
    };
    super::write_stdout(text.as_bytes())
}
