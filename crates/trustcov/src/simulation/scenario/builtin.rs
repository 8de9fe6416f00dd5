//! The built-in scenarios of the paper (section 4), and the default output
//! folder.

use super::error::ScenarioError;
use super::schema::Scenario;
use std::path::PathBuf;

/// The built-in scenarios: `(name, TOML text)`; the files are in
/// `src/simulation/builtin/`.
pub const BUILTINS: [(&str, &str); 3] = [
    ("paper-a", include_str!("../builtin/paper-a.toml")),
    ("paper-b", include_str!("../builtin/paper-b.toml")),
    ("paper-c", include_str!("../builtin/paper-c.toml")),
];

impl Scenario {
    /// The names of the built-in scenarios.
    pub fn builtin_names() -> Vec<&'static str> {
        BUILTINS.iter().map(|(n, _)| *n).collect()
    }

    /// The TOML text of a built-in scenario.
    pub fn builtin_toml(name: &str) -> Option<&'static str> {
        BUILTINS.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
    }

    /// A built-in scenario by name.
    pub fn builtin(name: &str) -> Result<Scenario, ScenarioError> {
        let text = Scenario::builtin_toml(name).ok_or_else(|| ScenarioError::Unknown {
            name: name.to_string(),
            available: Scenario::builtin_names().join(", "),
        })?;
        Scenario::from_toml_str(text, name, None)
    }
}

/// The default output folder of a scenario: `out/NAME`.
pub fn default_out_dir(name: &str) -> PathBuf {
    PathBuf::from("out").join(name)
}
