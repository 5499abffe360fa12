//! Helpers shared by the integration tests.

/// The stems of the files in `dir` (relative to the crate root) that end in
/// `suffix`, sorted: what a "every fixture has a test" check compares with.
pub fn file_stems(dir: &str, suffix: &str) -> Vec<String> {
    let path = format!("{}/{dir}", env!("CARGO_MANIFEST_DIR"));
    let mut names: Vec<String> = std::fs::read_dir(&path)
        .unwrap_or_else(|e| panic!("{path}: {e}"))
        .filter_map(|e| e.ok())
        .filter_map(|e| {
            e.file_name()
                .to_str()?
                .strip_suffix(suffix)
                .map(str::to_string)
        })
        .collect();
    names.sort();
    names
}
