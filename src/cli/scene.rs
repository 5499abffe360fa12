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
    if args
        .files
        .iter()
        .any(|p| std::fs::read_to_string(p).is_ok_and(|s| dtcheck::scene::names_a_derivation(&s)))
    {
        return run_derived(&args);
    }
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

/// Scenes that name a derivation (mixed with the note's, each kind is
/// evaluated its own way), printed in the order given.
fn run_derived(args: &SceneArgs) -> Result<(), CliError> {
    use dtcheck::scene::{
        evaluate_derived, names_a_derivation, parse_derived_scene, render_derived_text,
    };
    let options = EvalOptions {
        measure_cost: !args.no_timing,
    };
    let mut texts = Vec::new();
    let mut json = Vec::new();
    let mut failed = Vec::new();
    for path in &args.files {
        let source = read_scene(path)?;
        let name = path.display().to_string();
        if !names_a_derivation(&source) {
            match parse_scene(&source) {
                Ok(scene) => {
                    let report = evaluate(&scene, options);
                    texts.push(render_text(std::slice::from_ref(&report)));
                    json.push(serde_json::to_value(&report).unwrap_or_default());
                }
                Err(errors) => {
                    super::write_stderr(format_args!("{}", render_errors(&name, &source, &errors)));
                    failed.push(name);
                }
            }
            continue;
        }
        let fail = |errors: Vec<String>, failed: &mut Vec<String>| {
            for e in errors {
                super::write_stderr(format_args!("{name}: {e}\n"));
            }
            failed.push(name.clone());
        };
        let scene = match parse_derived_scene(&source) {
            Ok(s) => s,
            Err(errors) => {
                fail(errors, &mut failed);
                continue;
            }
        };
        // The derivation's path is relative to the scene file.
        let file = path
            .parent()
            .unwrap_or(std::path::Path::new("."))
            .join(&scene.derivation);
        let certified = super::eval::formula::load(&file)?;
        match evaluate_derived(
            &scene,
            certified.name(),
            certified.derivation(),
            certified.formula(),
        ) {
            Ok(report) => {
                texts.push(render_derived_text(&report));
                json.push(serde_json::to_value(&report).unwrap_or_default());
            }
            Err(errors) => fail(errors, &mut failed),
        }
    }
    if !failed.is_empty() {
        return Err(CliError::BadInput {
            path: failed.join(", "),
            message: "invalid scene file (nothing was evaluated)".to_string(),
        });
    }
    let text = match args.format {
        Format::Text => texts.join("\n"),
        Format::Json => format!("{:#}\n", serde_json::json!({ "scenes": json })),
    };
    super::write_stdout(text.as_bytes())
}
