//! `SceneText`: scene files built in code, for the tests and the stress suite. It writes the TOML
//! a user would, so what it builds goes through the same parsing and validation as a file, and
//! the scenes the tests need differ from one small valid scene by the keys they name:
//!
//! ```
//! use tamshy::scene::SceneText;
//! let scene = SceneText::new()
//!     .set("solver.sound_speed", 35.0)
//!     .set("viscosity.artificial", 0.05)
//!     .set("domain.max", [1.2, 0.7, 0.6])
//!     .scene()
//!     .unwrap();
//! assert_eq!(scene.sound_speed(), 35.0);
//! ```

use super::file::SceneError;
use super::model::Scene;
use std::fmt;

/// A scene file under construction.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneText {
    table: toml::Table,
}

/// What a key can be set to.
pub trait SceneValue {
    fn into_toml(self) -> toml::Value;
}

impl SceneValue for f64 {
    fn into_toml(self) -> toml::Value {
        toml::Value::Float(self)
    }
}

impl SceneValue for i64 {
    fn into_toml(self) -> toml::Value {
        toml::Value::Integer(self)
    }
}

impl SceneValue for bool {
    fn into_toml(self) -> toml::Value {
        toml::Value::Boolean(self)
    }
}

impl SceneValue for &str {
    fn into_toml(self) -> toml::Value {
        toml::Value::String(self.to_owned())
    }
}

impl SceneValue for [f64; 3] {
    fn into_toml(self) -> toml::Value {
        toml::Value::Array(self.iter().map(|&v| toml::Value::Float(v)).collect())
    }
}

impl<const N: usize> SceneValue for [&str; N] {
    fn into_toml(self) -> toml::Value {
        toml::Value::Array(self.iter().map(|&v| toml::Value::String(v.to_owned())).collect())
    }
}

impl SceneValue for toml::Value {
    fn into_toml(self) -> toml::Value {
        self
    }
}

/// A table given as (key, value) pairs, for blocks and force fields.
pub type Entries = Vec<(&'static str, toml::Value)>;

/// `entries` as a table value: a nested table (`[solids.motion]`) or an item of an array of tables.
pub fn table(entries: Entries) -> toml::Value {
    toml::Value::Table(entries.into_iter().map(|(key, value)| (key.to_owned(), value)).collect())
}

/// `(key, value)` for an `Entries` list.
pub fn entry(key: &'static str, value: impl SceneValue) -> (&'static str, toml::Value) {
    (key, value.into_toml())
}

impl Default for SceneText {
    fn default() -> Self {
        Self::new()
    }
}

impl SceneText {
    /// A valid scene: a 1 m box with a 0.5 m cube of fluid in its corner at spacing 0.05
    /// (1 000 particles), WCSPH at c0 = 20 m/s, every other key at its default.
    pub fn new() -> Self {
        Self { table: toml::Table::new() }
            .set("end_time", 1.0)
            .set("domain.min", [0.0, 0.0, 0.0])
            .set("domain.max", [1.0, 1.0, 1.0])
            .set("fluid.spacing", 0.05)
            .add_box([0.0, 0.0, 0.0], [0.5, 0.5, 0.5])
            .set("solver.method", "wcsph")
            .set("solver.sound_speed", 20.0)
    }

    /// Sets the key at the dotted path `key` (e.g. `solver.sound_speed`), creating its tables.
    pub fn set(mut self, key: &str, value: impl SceneValue) -> Self {
        let (tables, last) = split_key(key);
        table_at(&mut self.table, &tables).insert(last.to_owned(), value.into_toml());
        self
    }

    /// Removes the key at the dotted path `key`, if it is there.
    pub fn remove(mut self, key: &str) -> Self {
        let (tables, last) = split_key(key);
        table_at(&mut self.table, &tables).remove(last);
        self
    }

    /// Removes every fluid block (add the scene's own with `add_box` / `add_block`).
    pub fn clear_blocks(mut self) -> Self {
        table_at(&mut self.table, &["fluid"]).remove("blocks");
        self
    }

    /// Adds a box block at rest.
    pub fn add_box(self, min: [f64; 3], max: [f64; 3]) -> Self {
        self.add_block(vec![entry("shape", "box"), entry("min", min), entry("max", max)])
    }

    /// Adds a block with the given keys (`shape`, `min`/`max` or `center`/`radius`, `velocity`).
    pub fn add_block(self, entries: Entries) -> Self {
        self.push_table(&["fluid"], "blocks", entries)
    }

    /// Adds a `[[forces.fields]]` entry.
    pub fn add_field(self, entries: Entries) -> Self {
        self.push_table(&["forces"], "fields", entries)
    }

    /// Adds a `[[solids]]` entry.
    pub fn add_solid(self, entries: Entries) -> Self {
        self.push_table(&[], "solids", entries)
    }

    /// Adds a `[[probes]]` entry.
    pub fn add_probe(self, entries: Entries) -> Self {
        self.push_table(&[], "probes", entries)
    }

    /// Adds a `[[flow.emitters]]` entry (set `flow.capacity` too).
    pub fn add_emitter(self, entries: Entries) -> Self {
        self.push_table(&["flow"], "emitters", entries)
    }

    /// Adds a `[[flow.drains]]` entry.
    pub fn add_drain(self, entries: Entries) -> Self {
        self.push_table(&["flow"], "drains", entries)
    }

    fn push_table(mut self, tables: &[&str], array: &str, entries: Entries) -> Self {
        let item: toml::Table = entries.into_iter().map(|(key, value)| (key.to_owned(), value)).collect();
        let list =
            table_at(&mut self.table, tables).entry(array.to_owned()).or_insert_with(|| toml::Value::Array(Vec::new()));
        if let toml::Value::Array(items) = list {
            items.push(toml::Value::Table(item));
        }
        self
    }

    /// The validated scene; errors name `scene.toml` as the file.
    pub fn scene(&self) -> Result<Scene, SceneError> {
        Scene::from_toml_str(&self.to_string(), "scene.toml")
    }
}

impl fmt::Display for SceneText {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&toml::to_string(&self.table).map_err(|_| fmt::Error)?)
    }
}

fn split_key(key: &str) -> (Vec<&str>, &str) {
    let mut parts: Vec<&str> = key.split('.').collect();
    let last = parts.pop().expect("a key has at least one part");
    (parts, last)
}

/// The table at `path`, created (replacing a non-table value) where missing.
fn table_at<'a>(root: &'a mut toml::Table, path: &[&str]) -> &'a mut toml::Table {
    path.iter().fold(root, |table, part| {
        let value = table.entry((*part).to_owned()).or_insert_with(|| toml::Value::Table(toml::Table::new()));
        if !value.is_table() {
            *value = toml::Value::Table(toml::Table::new());
        }
        value.as_table_mut().expect("made a table above")
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    #[test]
    fn the_default_text_is_a_valid_scene() {
        let scene = SceneText::new().scene().unwrap();
        assert_eq!(scene.particle_count(), 1000);
        assert_eq!(scene.sound_speed(), 20.0);
    }

    #[test]
    fn keys_blocks_and_fields_reach_the_scene() {
        let scene = SceneText::new()
            .set("solver.method", "sesph")
            .remove("solver.sound_speed")
            .set("solver.stiffness", 400.0)
            .set("domain.periodic", ["x"])
            .set("fluid.jitter", 0.1)
            .clear_blocks()
            .add_block(vec![entry("shape", "sphere"), entry("center", [0.5, 0.5, 0.5]), entry("radius", 0.2)])
            .add_field(vec![entry("kind", "damping"), entry("rate", 2.0)])
            .scene()
            .unwrap();
        assert_eq!(scene.sound_speed(), 20.0);
        assert_eq!(scene.domain.periodic, [true, false, false]);
        assert_eq!(scene.fluid.blocks[0].shape, super::super::Shape::Sphere { center: DVec3::splat(0.5), radius: 0.2 });
        assert_eq!(scene.forces.fields.len(), 1);
    }

    #[test]
    fn a_bad_value_is_refused_as_in_a_file() {
        let error = SceneText::new().set("solver.sound_speed", -1.0).scene().unwrap_err();
        assert_eq!((error.file.as_str(), error.key.as_deref()), ("scene.toml", Some("solver.sound_speed")));
    }
}
