//! Files a scenario names (`plant.path` of an FMU plant) are relative to the scenario file's
//! folder. The CLI keeps the scenario's text as written (it is recorded with every run) and
//! builds from a table anchored by [`anchor_paths`] (after `--set`, so a path given there is
//! relative to the scenario's folder too; a path a sweep sets is relative to the working
//! folder). The Python package anchors a scenario file's path in the same way, in the table it
//! passes on (so its recorded scenario names the absolute path).

use std::path::Path;

/// Rewrites each relative file path of `table` (today `plant.path` where `plant.kind =
/// "fmu"`) as `dir` joined with it; absolute paths and other keys are left alone.
pub fn anchor_paths(table: &mut toml::Table, dir: &Path) {
    let Some(toml::Value::Table(plant)) = table.get_mut("plant") else {
        return;
    };
    if plant.get("kind").and_then(toml::Value::as_str) != Some("fmu") {
        return;
    }
    if let Some(toml::Value::String(path)) = plant.get_mut("path") {
        if Path::new(path.as_str()).is_relative() && !dir.as_os_str().is_empty() {
            *path = dir.join(path.as_str()).to_string_lossy().into_owned();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relative_fmu_paths_join_the_folder_and_nothing_else_changes() {
        let mut t: toml::Table = "[plant]\nkind = \"fmu\"\npath = \"bench.fmu\"\n"
            .parse()
            .unwrap();
        anchor_paths(&mut t, Path::new("/data/scenarios"));
        assert_eq!(
            t["plant"]["path"].as_str(),
            Some("/data/scenarios/bench.fmu")
        );
        let mut abs: toml::Table = "[plant]\nkind = \"fmu\"\npath = \"/x.fmu\"\n"
            .parse()
            .unwrap();
        anchor_paths(&mut abs, Path::new("/data"));
        assert_eq!(abs["plant"]["path"].as_str(), Some("/x.fmu"));
        let mut other: toml::Table = "[plant]\nkind = \"pendulum\"\npath = \"p\"\n"
            .parse()
            .unwrap();
        anchor_paths(&mut other, Path::new("/data"));
        assert_eq!(other["plant"]["path"].as_str(), Some("p"));
    }
}
