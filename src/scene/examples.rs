//! The example scenes of `derivation/scenes/`, compiled in, so that the
//! report and the tests can show them without reading files.

/// (file name, TOML source) of every example scene, in the README's order.
pub const EXAMPLES: &[(&str, &str)] = &[
    (
        "water-droplet-3d.toml",
        include_str!("../../derivation/scenes/water-droplet-3d.toml"),
    ),
    (
        "glycerol-film-3d.toml",
        include_str!("../../derivation/scenes/glycerol-film-3d.toml"),
    ),
    (
        "mercury-2d.toml",
        include_str!("../../derivation/scenes/mercury-2d.toml"),
    ),
    (
        "liquid-steel-3d.toml",
        include_str!("../../derivation/scenes/liquid-steel-3d.toml"),
    ),
    (
        "water-1d.toml",
        include_str!("../../derivation/scenes/water-1d.toml"),
    ),
    (
        "inviscid-3d.toml",
        include_str!("../../derivation/scenes/inviscid-3d.toml"),
    ),
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_example_is_a_valid_scene() {
        for (name, source) in EXAMPLES {
            assert!(super::super::parse_scene(source).is_ok(), "{name}");
        }
    }
}
