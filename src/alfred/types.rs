//! What the ALFRED world needs to know about an AI2-THOR type, from the knowledge table
//! ([`crate::scene::knowledge`]) and, for types the table lacks (`GlassBottle`, `Cart`),
//! from how the data uses them: a type seen in `object_poses` is movable, any other
//! unknown type is a fixed receptacle.

use std::collections::HashSet;

use crate::scene::knowledge::{Knowledge, Property};

/// Type facts for rebuilding ALFRED worlds.
#[derive(Debug, Clone)]
pub struct TypeTable {
    knowledge: &'static Knowledge,
    movable: HashSet<String>,
}

impl Default for TypeTable {
    fn default() -> Self {
        TypeTable::new(Knowledge::builtin())
    }
}

impl TypeTable {
    /// A table over a knowledge table.
    pub fn new(knowledge: &'static Knowledge) -> Self {
        TypeTable {
            knowledge,
            movable: HashSet::new(),
        }
    }

    /// Whether the knowledge table lists the type.
    pub fn is_known(&self, type_name: &str) -> bool {
        self.knowledge.get(type_name).is_some()
    }

    /// Marks a type as movable (it was seen in `object_poses`).
    pub fn add_movable(&mut self, type_name: &str) {
        self.movable.insert(type_name.to_ascii_lowercase());
    }

    /// The canonical spelling (`sinkbasin` -> `SinkBasin`); unknown types keep theirs.
    pub fn canonical(&self, type_name: &str) -> String {
        self.knowledge
            .canonical_name(type_name)
            .unwrap_or(type_name)
            .to_string()
    }

    fn has(&self, type_name: &str, p: Property) -> Option<bool> {
        self.knowledge.has(type_name, p)
    }

    /// Whether instances can be picked up (and so come from `object_poses`).
    pub fn is_movable(&self, type_name: &str) -> bool {
        self.has(type_name, Property::Pickupable).unwrap_or(false)
            || self.movable.contains(&type_name.to_ascii_lowercase())
    }

    /// Whether it holds other objects (unknown fixed types are taken as receptacles).
    pub fn is_receptacle(&self, type_name: &str) -> bool {
        self.has(type_name, Property::Receptacle)
            .unwrap_or(!self.is_movable(type_name))
    }

    /// A movable receptacle (bowl, plate, mug, box...).
    pub fn is_receptacle_object(&self, type_name: &str) -> bool {
        self.is_movable(type_name) && self.has(type_name, Property::Receptacle) == Some(true)
    }

    /// Whether it opens.
    pub fn is_openable(&self, type_name: &str) -> bool {
        self.has(type_name, Property::Openable) == Some(true)
    }

    /// Whether it switches on and off.
    pub fn is_toggleable(&self, type_name: &str) -> bool {
        self.has(type_name, Property::Toggleable) == Some(true)
    }

    /// Whether it can be sliced.
    pub fn is_sliceable(&self, type_name: &str) -> bool {
        self.has(type_name, Property::Sliceable) == Some(true)
    }

    /// Whether an object of `object` type can be placed in a `receptacle` by default.
    /// Unknown object types, and types with no listed receptacles, fit anywhere;
    /// a basin (`SinkBasin`) also accepts what its fixture (`Sink`) accepts.
    pub fn fits(&self, object: &str, receptacle: &str) -> bool {
        let Some(t) = self.knowledge.get(object) else {
            return true;
        };
        if t.compatible_receptacles.is_empty() {
            return true;
        }
        t.fits_in(receptacle)
            || receptacle
                .strip_suffix("Basin")
                .is_some_and(|base| t.fits_in(base) || t.fits_in(&format!("{base}Basin")))
    }
}
