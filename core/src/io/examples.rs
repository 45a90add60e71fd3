//! The example projects bundled with Poise (the files in `assets/`, embedded at build time).

use crate::error::{CoreError, Result};
use crate::io::project::Project;

/// `(name, project file text)` of every bundled example.
pub const EXAMPLES: &[(&str, &str)] = &[
    ("paper1-ex2-case1", include_str!("../../../assets/paper1-ex2-case1.poise.json")),
    ("paper1-ex2-case2", include_str!("../../../assets/paper1-ex2-case2.poise.json")),
    ("paper1-ex2-case3", include_str!("../../../assets/paper1-ex2-case3.poise.json")),
    ("paper1-ex2-case4", include_str!("../../../assets/paper1-ex2-case4.poise.json")),
    ("arm-support", include_str!("../../../assets/arm-support.poise.json")),
];

/// Names of the bundled examples.
pub fn example_names() -> Vec<&'static str> {
    EXAMPLES.iter().map(|e| e.0).collect()
}

/// A bundled example project by name.
pub fn example(name: &str) -> Result<Project> {
    let text = EXAMPLES
        .iter()
        .find(|e| e.0 == name)
        .map(|e| e.1)
        .ok_or_else(|| CoreError::UnknownExample { name: name.to_string(), available: example_names().join(", ") })?;
    Project::from_json_str(text)
}
