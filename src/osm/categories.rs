//! The place categories of the index: category name → OSM tags.
//!
//! The built-in table is `assets/osm-categories.toml`; a user file of the
//! same form (`name = ["key=value", ...]`) adds categories or replaces
//! built-in ones of the same name.

use std::collections::{BTreeMap, HashMap};
use std::path::Path;

/// The built-in table.
pub const BUILTIN: &str = include_str!("../../assets/osm-categories.toml");

/// The file name of the user's table in the config folder.
pub const USER_FILE: &str = "osm-categories.toml";

/// A bad category table.
#[derive(Debug, thiserror::Error)]
pub enum CategoryError {
    /// The file could not be read.
    #[error("{file}: {source}")]
    Read {
        /// The file.
        file: String,
        /// Why.
        source: std::io::Error,
    },
    /// The file is not a table of string lists.
    #[error("{file}: {message}")]
    Parse {
        /// The file.
        file: String,
        /// What is wrong (with the line where known).
        message: String,
    },
}

/// Category names and their tags, sorted by name.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Categories {
    table: BTreeMap<String, Vec<(String, String)>>,
}

impl Categories {
    /// The built-in table.
    pub fn builtin() -> Categories {
        // The built-in table is part of the build and covered by a test.
        Self::parse(BUILTIN, "assets/osm-categories.toml").unwrap_or(Categories {
            table: BTreeMap::new(),
        })
    }

    /// A table from TOML text; `file` names it in errors.
    pub fn parse(text: &str, file: &str) -> Result<Categories, CategoryError> {
        let err = |message: String| CategoryError::Parse {
            file: file.to_string(),
            message,
        };
        let raw: BTreeMap<String, Vec<String>> = toml::from_str(text).map_err(|e| {
            err(format!(
                "{e}expected lines like supermarket = [\"shop=supermarket\"]"
            ))
        })?;
        let mut table = BTreeMap::new();
        for (name, tags) in raw {
            if name.is_empty() || tags.is_empty() {
                return Err(err(format!(
                    "category \"{name}\" needs a name and at least one tag"
                )));
            }
            let mut pairs = Vec::new();
            for tag in tags {
                match tag.split_once('=') {
                    Some((k, v)) if !k.trim().is_empty() && !v.trim().is_empty() => {
                        pairs.push((k.trim().to_string(), v.trim().to_string()))
                    }
                    _ => {
                        return Err(err(format!(
                            "category \"{name}\": tag \"{tag}\" is not of the form key=value"
                        )));
                    }
                }
            }
            table.insert(name, pairs);
        }
        Ok(Categories { table })
    }

    /// The built-in table with `file`'s entries added (replacing same names).
    pub fn with_file(mut self, file: &Path) -> Result<Categories, CategoryError> {
        let name = file.display().to_string();
        let text = std::fs::read_to_string(file).map_err(|source| CategoryError::Read {
            file: name.clone(),
            source,
        })?;
        let user = Categories::parse(&text, &name)?;
        self.table.extend(user.table);
        Ok(self)
    }

    /// The category names, sorted.
    pub fn names(&self) -> Vec<&str> {
        self.table.keys().map(String::as_str).collect()
    }

    /// Whether `name` is a category.
    pub fn contains(&self, name: &str) -> bool {
        self.table.contains_key(name)
    }

    /// The table as TOML (stored in the index).
    pub fn to_toml(&self) -> String {
        let lists: BTreeMap<&String, Vec<String>> = self
            .table
            .iter()
            .map(|(n, tags)| (n, tags.iter().map(|(k, v)| format!("{k}={v}")).collect()))
            .collect();
        toml::to_string(&lists).unwrap_or_default()
    }

    /// A lookup from (key, value) to the categories that tag means.
    pub fn matcher(&self) -> Matcher {
        let mut by_key: HashMap<String, HashMap<String, Vec<String>>> = HashMap::new();
        for (name, tags) in &self.table {
            for (k, v) in tags {
                let values = by_key.entry(k.clone()).or_default();
                values.entry(v.clone()).or_default().push(name.clone());
            }
        }
        Matcher { by_key }
    }
}

/// Finds the categories of an element from its tags.
#[derive(Debug, Clone)]
pub struct Matcher {
    by_key: HashMap<String, HashMap<String, Vec<String>>>,
}

impl Matcher {
    /// The categories these tags fall into, sorted, without repeats.
    pub fn categories<'a>(&self, tags: impl Iterator<Item = (&'a str, &'a str)>) -> Vec<String> {
        let mut out: Vec<String> = Vec::new();
        for (k, v) in tags {
            if let Some(names) = self.by_key.get(k).and_then(|values| values.get(v)) {
                out.extend(names.iter().cloned());
            }
        }
        out.sort();
        out.dedup();
        out
    }
}
