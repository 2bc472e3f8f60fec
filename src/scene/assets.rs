//! Robot and scene files compiled into the binary, so the tool works from any folder.

use std::path::Path;

use super::{Scene, parse_robot};
use crate::robot::Robot;

const PUMA560: &str = include_str!("../../assets/robots/puma560.toml");

/// Built-in scenes by name, with their TOML text.
pub const BUILTIN_SCENES: &[(&str, &str)] = &[
    ("seed", include_str!("../../assets/scenes/seed.toml")),
    ("narrow", include_str!("../../assets/scenes/narrow.toml")),
    (
        "cluttered",
        include_str!("../../assets/scenes/cluttered.toml"),
    ),
    ("behind", include_str!("../../assets/scenes/behind.toml")),
    ("wrist", include_str!("../../assets/scenes/wrist.toml")),
    ("shelf", include_str!("../../assets/scenes/shelf.toml")),
];

/// A file of the embedded `assets/` tree by its path inside it.
pub(super) fn builtin_file(path: &Path) -> Option<&'static str> {
    match path.to_str()? {
        "robots/puma560.toml" => Some(PUMA560),
        other => BUILTIN_SCENES
            .iter()
            .find(|(name, _)| other == format!("scenes/{name}.toml"))
            .map(|(_, text)| *text),
    }
}

/// The built-in Puma560.
pub fn builtin_robot() -> Robot {
    parse_robot(PUMA560, "assets/robots/puma560.toml").expect("the built-in robot file is valid")
}

/// The TOML text of a built-in scene.
pub fn builtin_scene_text(name: &str) -> Option<&'static str> {
    BUILTIN_SCENES
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, t)| *t)
}

/// A built-in scene, validated.
pub fn builtin_scene(name: &str) -> Option<Scene> {
    let text = builtin_scene_text(name)?;
    let file = format!("assets/scenes/{name}.toml");
    Some(Scene::parse(text, &file, None).expect("built-in scenes are valid"))
}
