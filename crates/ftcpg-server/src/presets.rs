//! The config presets a server offers: the curated list in its configs folder's
//! `presets.toml`, each config complete (`extends` resolved).

use std::path::Path;

use serde::Deserialize;

/// The list of presets inside a configs folder.
pub const PRESETS_FILE: &str = "presets.toml";

/// One entry of `presets.toml`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ListedPreset {
    /// The config's file name in the folder, without `.toml`.
    name: String,
    /// One line for the Train panel.
    description: String,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct PresetList {
    preset: Vec<ListedPreset>,
}

/// A config a user can start a job from.
#[derive(Clone, Debug, PartialEq)]
pub struct PresetFile {
    pub name: String,
    pub description: Option<String>,
    /// The complete TOML text.
    pub config: String,
}

/// The presets of `dir`: those `presets.toml` lists, in its order, or every `*.toml` in name
/// order when the folder has no list (a user's own folder). A listed config that cannot be
/// read is left out with a warning; so is an unreadable list, which offers nothing.
pub fn read_presets(dir: &Path) -> Vec<PresetFile> {
    let list = dir.join(PRESETS_FILE);
    let listed = match std::fs::read_to_string(&list) {
        Ok(text) => match toml::from_str::<PresetList>(&text) {
            Ok(l) => l.preset,
            Err(e) => {
                tracing::warn!(path = %list.display(), error = %e.message(), "bad preset list");
                return Vec::new();
            }
        },
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => every_config(dir),
        Err(e) => {
            tracing::warn!(path = %list.display(), error = %e, "cannot read the preset list");
            return Vec::new();
        }
    };
    listed
        .into_iter()
        .filter_map(|p| {
            let path = dir.join(format!("{}.toml", p.name));
            match ftcpg_train::config_file::read_config(&path) {
                Ok(config) => Some(PresetFile {
                    name: p.name,
                    description: (!p.description.is_empty()).then_some(p.description),
                    config,
                }),
                Err(e) => {
                    tracing::warn!(preset = %p.name, error = %e, "preset left out");
                    None
                }
            }
        })
        .collect()
}

fn every_config(dir: &Path) -> Vec<ListedPreset> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .map(|entries| {
            entries
                .filter_map(|e| {
                    let path = e.ok()?.path();
                    let is_toml = path.extension().is_some_and(|x| x == "toml");
                    let name = path.file_stem()?.to_str()?.to_owned();
                    (is_toml && path.is_file()).then_some(name)
                })
                .collect()
        })
        .unwrap_or_default();
    names.sort();
    names
        .into_iter()
        .map(|name| ListedPreset {
            name,
            description: String::new(),
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    const CONFIG: &str = "[run]\nname = \"a\"\n";

    #[test]
    fn the_list_decides_which_and_in_what_order_and_overlays_come_complete() {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        std::fs::write(d.join("a.toml"), CONFIG).unwrap();
        std::fs::write(d.join("b.toml"), "extends = \"a.toml\"\n[run]\nseed = 5\n").unwrap();
        std::fs::write(d.join("unlisted.toml"), CONFIG).unwrap();
        std::fs::write(
            d.join(PRESETS_FILE),
            "[[preset]]\nname = \"b\"\ndescription = \"B\"\n\
             [[preset]]\nname = \"missing\"\ndescription = \"gone\"\n\
             [[preset]]\nname = \"a\"\ndescription = \"A\"\n",
        )
        .unwrap();
        let presets = read_presets(d);
        let names: Vec<_> = presets.iter().map(|p| p.name.as_str()).collect();
        assert_eq!(names, ["b", "a"]);
        assert_eq!(presets[0].description.as_deref(), Some("B"));
        let b: toml::Table = toml::from_str(&presets[0].config).unwrap();
        assert!(!b.contains_key("extends"));
        assert_eq!(b["run"]["seed"].as_integer(), Some(5));
        assert_eq!(presets[1].config, CONFIG);
    }

    #[test]
    fn a_folder_without_a_list_offers_every_config_and_a_bad_list_offers_none() {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        std::fs::write(d.join("z.toml"), CONFIG).unwrap();
        std::fs::write(d.join("a.toml"), CONFIG).unwrap();
        std::fs::write(d.join("notes.txt"), "").unwrap();
        let names: Vec<_> = read_presets(d).into_iter().map(|p| p.name).collect();
        assert_eq!(names, ["a", "z"]);
        std::fs::write(d.join(PRESETS_FILE), "[[preset]]\nnam = \"a\"\n").unwrap();
        assert!(read_presets(d).is_empty());
    }
}
