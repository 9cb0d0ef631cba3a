//! The AI2-THOR object knowledge table: for each object type its actionable properties
//! (pickupable, receptacle, openable, toggleable, sliceable, cookable, dirtyable, ...),
//! its material properties and the receptacles it can be placed in by default.
//!
//! [`Knowledge::builtin`] is the table shipped in the crate (generated from AI2-THOR's
//! object type list, so no data folder is needed); [`Knowledge::from_path`] reads the
//! full CSV (`ObjectType, Scenes, Actionable Properties, Material Properties, Default
//! Compatible Receptacles, Contextual Interactions`) at run time. Both accept quoted
//! fields spanning lines; columns are found by their header names.
//!
//! Lookups are case-insensitive (ALFRED writes `sinkbasin`, AI2-THOR `SinkBasin`), and a
//! trailing `*` (AI2-THOR's mark of derived types such as `AppleSliced*`) is optional.
//! A type the table does not list is an explicit `None`, never a guess.
//!
//! Types that the table names only as a compatible receptacle (ALFRED's `Cart`) are
//! added as receptacles with [`Origin::InferredReceptacle`].
//!
//! ```
//! use roblm::scene::knowledge::{Knowledge, Property};
//! let k = Knowledge::builtin();
//! let apple = k.get("apple").expect("listed");
//! assert!(apple.has(Property::Pickupable) && apple.has(Property::Sliceable));
//! assert!(k.can_hold("CounterTop", "apple") == Some(true));
//! assert!(k.get("applesliced").is_some_and(|t| t.derived));
//! assert!(k.get("GlassBottle").is_none());
//! ```

use std::collections::HashMap;
use std::fmt;
use std::path::Path;
use std::sync::OnceLock;

use super::csv::{quote, read_records};
use super::{Error, NodeKind};

/// The table shipped in the crate (columns: type, actionable, material, receptacles).
const BUILTIN_CSV: &str = include_str!("ai2thor_object_types.csv");

/// An actionable property of an AI2-THOR object type.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[non_exhaustive]
pub enum Property {
    /// Can be picked up.
    Pickupable,
    /// Can hold other objects.
    Receptacle,
    /// Can be opened and closed.
    Openable,
    /// Can be switched on and off.
    Toggleable,
    /// Can be sliced.
    Sliceable,
    /// Can be cooked.
    Cookable,
    /// Can become dirty (and be cleaned).
    Dirtyable,
    /// Can be filled with a liquid.
    Fillable,
    /// Can break.
    Breakable,
    /// Can be used up.
    UsedUp,
    /// Can be moved (pushed), though not picked up.
    Moveable,
}

impl Property {
    /// Every property, in a fixed order.
    pub const ALL: [Property; 11] = [
        Property::Pickupable,
        Property::Receptacle,
        Property::Openable,
        Property::Toggleable,
        Property::Sliceable,
        Property::Cookable,
        Property::Dirtyable,
        Property::Fillable,
        Property::Breakable,
        Property::UsedUp,
        Property::Moveable,
    ];

    /// The name as the table writes it (`Pickupable`, `UsedUp`).
    pub fn name(self) -> &'static str {
        match self {
            Property::Pickupable => "Pickupable",
            Property::Receptacle => "Receptacle",
            Property::Openable => "Openable",
            Property::Toggleable => "Toggleable",
            Property::Sliceable => "Sliceable",
            Property::Cookable => "Cookable",
            Property::Dirtyable => "Dirtyable",
            Property::Fillable => "Fillable",
            Property::Breakable => "Breakable",
            Property::UsedUp => "UsedUp",
            Property::Moveable => "Moveable",
        }
    }

    /// Parses a table name, case-insensitively.
    pub fn parse(name: &str) -> Option<Property> {
        Property::ALL
            .into_iter()
            .find(|p| p.name().eq_ignore_ascii_case(name.trim()))
    }

    fn bit(self) -> u16 {
        1 << (self as u16)
    }
}

impl fmt::Display for Property {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A set of [`Property`] values.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash)]
pub struct Properties(u16);

impl Properties {
    /// The empty set.
    pub const EMPTY: Properties = Properties(0);

    /// Whether `p` is in the set.
    pub fn contains(self, p: Property) -> bool {
        self.0 & p.bit() != 0
    }

    /// Adds `p`.
    pub fn insert(&mut self, p: Property) {
        self.0 |= p.bit();
    }

    /// The members, in [`Property::ALL`] order.
    pub fn iter(self) -> impl Iterator<Item = Property> {
        Property::ALL.into_iter().filter(move |p| self.contains(*p))
    }

    /// Whether the set is empty.
    pub fn is_empty(self) -> bool {
        self.0 == 0
    }
}

impl FromIterator<Property> for Properties {
    fn from_iter<I: IntoIterator<Item = Property>>(iter: I) -> Self {
        let mut set = Properties::EMPTY;
        for p in iter {
            set.insert(p);
        }
        set
    }
}

/// Where a type's entry comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Origin {
    /// A row of the table.
    Listed,
    /// Not a row, but named as a compatible receptacle of some listed type: a receptacle
    /// with nothing else known.
    InferredReceptacle,
}

/// What the table knows about one object type.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ObjectType {
    /// The type name without the derived mark (`AppleSliced`).
    pub name: String,
    /// A derived type (`AppleSliced*`: made by slicing, cracking...).
    pub derived: bool,
    /// Actionable properties.
    pub properties: Properties,
    /// The properties only some instances have (`Receptacle (Some)`, `Breakable (Some)`);
    /// always a subset of `properties`.
    pub partial: Properties,
    /// Actionable property words the table uses that this crate does not know; kept, not
    /// dropped, so a newer table still loads.
    pub other_properties: Vec<String>,
    /// Material properties as written (`Temperature`, `ChangeTemp`, `Inherited: Sink`).
    pub materials: Vec<String>,
    /// Receptacle types this type can be placed in by default, deduplicated, in table order.
    pub compatible_receptacles: Vec<String>,
    /// Whether the entry is a row or was inferred.
    pub origin: Origin,
}

impl ObjectType {
    /// Whether the type has property `p` (in all or some instances).
    pub fn has(&self, p: Property) -> bool {
        self.properties.contains(p)
    }

    /// Whether only some instances have `p`.
    pub fn has_partially(&self, p: Property) -> bool {
        self.partial.contains(p)
    }

    /// Whether `receptacle` (any case) is a default compatible receptacle of this type.
    pub fn fits_in(&self, receptacle: &str) -> bool {
        let receptacle = receptacle.trim_end_matches('*');
        self.compatible_receptacles
            .iter()
            .any(|r| r.eq_ignore_ascii_case(receptacle))
    }

    /// Whether it can be heated by placing it in a microwave (ALFRED's heat task).
    pub fn heatable(&self) -> bool {
        self.fits_in("Microwave")
    }

    /// Whether it can be cooled by placing it in a fridge (ALFRED's cool task).
    pub fn coolable(&self) -> bool {
        self.fits_in("Fridge")
    }

    /// Whether it can be washed by placing it in a sink (ALFRED's clean task).
    pub fn cleanable(&self) -> bool {
        self.fits_in("SinkBasin") || self.fits_in("Sink")
    }

    /// Whether the material list marks it as changing the temperature of what it holds
    /// (fridge, microwave, stove burner, toaster, coffee machine).
    pub fn changes_temperature(&self) -> bool {
        self.materials.iter().any(|m| m == "ChangeTemp")
    }

    /// The default node kind: pickupable types are objects, the rest receptacles.
    pub fn default_kind(&self) -> NodeKind {
        if self.has(Property::Pickupable) {
            NodeKind::Object
        } else {
            NodeKind::Receptacle
        }
    }
}

/// The knowledge table: object types with case-insensitive lookup.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Knowledge {
    types: Vec<ObjectType>,
    index: HashMap<String, usize>,
}

/// Lower-cases a type name and drops a derived mark, for lookups.
fn key(name: &str) -> String {
    name.trim().trim_end_matches('*').to_ascii_lowercase()
}

fn split_list(field: &str) -> impl Iterator<Item = &str> {
    field
        .split([',', '\n'])
        .map(str::trim)
        .filter(|s| !s.is_empty())
}

impl Knowledge {
    /// The table shipped in the crate.
    pub fn builtin() -> &'static Knowledge {
        static BUILTIN: OnceLock<Knowledge> = OnceLock::new();
        BUILTIN.get_or_init(|| match Knowledge::from_csv_str(BUILTIN_CSV, "builtin") {
            Ok(k) => k,
            Err(e) => {
                // The shipped file is checked by the tests; an empty table keeps the
                // library working if it were ever broken.
                debug_assert!(false, "shipped knowledge table: {e}");
                log::error!("shipped knowledge table does not load: {e}");
                Knowledge::from_types(Vec::new())
            }
        })
    }

    /// Reads a knowledge CSV file.
    pub fn from_path(path: impl AsRef<Path>) -> Result<Knowledge, Error> {
        let path = path.as_ref();
        Knowledge::from_csv_str(&super::read(path)?, &path.display().to_string())
    }

    /// Parses knowledge CSV text; `source` names it in errors. Needs the columns
    /// `ObjectType` and `Actionable Properties`; `Material Properties` and `Default
    /// Compatible Receptacles` are read when present, other columns are ignored.
    pub fn from_csv_str(text: &str, source: &str) -> Result<Knowledge, Error> {
        let records = read_records(text, source)?;
        let Some((header, rows)) = records.split_first() else {
            return Err(Error::Csv {
                file: source.to_owned(),
                line: 1,
                column: 1,
                message: "empty table: expected a header line".to_owned(),
            });
        };
        let column = |name: &str| {
            header
                .fields
                .iter()
                .position(|h| h.trim().eq_ignore_ascii_case(name))
        };
        let missing = |name: &str| Error::MissingColumn {
            file: source.to_owned(),
            column: name.to_owned(),
        };
        let type_col = column("ObjectType").ok_or_else(|| missing("ObjectType"))?;
        let action_col =
            column("Actionable Properties").ok_or_else(|| missing("Actionable Properties"))?;
        let material_col = column("Material Properties");
        let receptacle_col = column("Default Compatible Receptacles");

        let mut types: Vec<ObjectType> = Vec::with_capacity(rows.len());
        let mut seen: HashMap<String, usize> = HashMap::new();
        for row in rows {
            let field = |i: usize| row.fields.get(i).map(String::as_str).unwrap_or("");
            let raw_name = field(type_col).trim();
            if raw_name.is_empty() {
                return Err(Error::Csv {
                    file: source.to_owned(),
                    line: row.line,
                    column: 1,
                    message: "empty ObjectType".to_owned(),
                });
            }
            if let Some(first) = seen.get(&key(raw_name)) {
                return Err(Error::Csv {
                    file: source.to_owned(),
                    line: row.line,
                    column: 1,
                    message: format!("type `{raw_name}` is listed twice (first on line {first})"),
                });
            }
            seen.insert(key(raw_name), row.line);
            let mut properties = Properties::EMPTY;
            let mut partial = Properties::EMPTY;
            let mut other_properties = Vec::new();
            for word in split_list(field(action_col)) {
                let (base, some) = match word.strip_suffix("(Some)") {
                    Some(base) => (base.trim(), true),
                    None => (word, false),
                };
                match Property::parse(base) {
                    Some(p) => {
                        properties.insert(p);
                        if some {
                            partial.insert(p);
                        }
                    }
                    None => {
                        log::debug!("{source}:{}: unknown property `{word}` kept", row.line);
                        other_properties.push(word.to_owned());
                    }
                }
            }
            let materials = material_col
                .map(|c| split_list(field(c)).map(str::to_owned).collect())
                .unwrap_or_default();
            let mut compatible_receptacles: Vec<String> = Vec::new();
            if let Some(c) = receptacle_col {
                for r in split_list(field(c)) {
                    if !compatible_receptacles.iter().any(|x| x == r) {
                        compatible_receptacles.push(r.to_owned());
                    }
                }
            }
            types.push(ObjectType {
                name: raw_name.trim_end_matches('*').to_owned(),
                derived: raw_name.ends_with('*'),
                properties,
                partial,
                other_properties,
                materials,
                compatible_receptacles,
                origin: Origin::Listed,
            });
        }
        // Receptacles named by some row but without a row of their own.
        let mut inferred: Vec<String> = Vec::new();
        for t in &types {
            for r in &t.compatible_receptacles {
                if !seen.contains_key(&key(r)) && !inferred.iter().any(|x| key(x) == key(r)) {
                    inferred.push(r.clone());
                }
            }
        }
        for name in inferred {
            log::debug!("{source}: `{name}` inferred as a receptacle");
            types.push(ObjectType {
                name,
                derived: false,
                properties: [Property::Receptacle].into_iter().collect(),
                partial: Properties::EMPTY,
                other_properties: Vec::new(),
                materials: Vec::new(),
                compatible_receptacles: Vec::new(),
                origin: Origin::InferredReceptacle,
            });
        }
        Ok(Knowledge::from_types(types))
    }

    /// A table from entries (later duplicates of a name are ignored).
    pub fn from_types(types: Vec<ObjectType>) -> Knowledge {
        let mut index = HashMap::with_capacity(types.len());
        for (i, t) in types.iter().enumerate() {
            index.entry(key(&t.name)).or_insert(i);
        }
        Knowledge { types, index }
    }

    /// The entry of a type, case-insensitively, with or without a trailing `*`;
    /// `None` when the table does not know it.
    pub fn get(&self, type_name: &str) -> Option<&ObjectType> {
        self.index.get(&key(type_name)).map(|&i| &self.types[i])
    }

    /// Whether `type_name` has property `p`; `None` for an unknown type.
    pub fn has(&self, type_name: &str, p: Property) -> Option<bool> {
        self.get(type_name).map(|t| t.has(p))
    }

    /// Whether `object` lists `receptacle` as a default compatible receptacle; `None`
    /// when the object type is unknown.
    pub fn can_hold(&self, receptacle: &str, object: &str) -> Option<bool> {
        self.get(object).map(|t| t.fits_in(receptacle))
    }

    /// The default compatible receptacles of a type; `None` for an unknown type.
    pub fn compatible_receptacles(&self, type_name: &str) -> Option<&[String]> {
        self.get(type_name)
            .map(|t| t.compatible_receptacles.as_slice())
    }

    /// The default node kind of a type (pickupable types are objects, the rest
    /// receptacles); `None` for an unknown type.
    pub fn default_kind(&self, type_name: &str) -> Option<NodeKind> {
        self.get(type_name).map(ObjectType::default_kind)
    }

    /// The canonical spelling of a type name (`sinkbasin` -> `SinkBasin`).
    pub fn canonical_name(&self, type_name: &str) -> Option<&str> {
        self.get(type_name).map(|t| t.name.as_str())
    }

    /// All entries: rows in table order, then inferred receptacles.
    pub fn types(&self) -> &[ObjectType] {
        &self.types
    }

    /// The number of entries.
    pub fn len(&self) -> usize {
        self.types.len()
    }

    /// Whether the table is empty.
    pub fn is_empty(&self) -> bool {
        self.types.is_empty()
    }

    /// Writes the listed rows as the crate's compact CSV (`ObjectType, Actionable
    /// Properties, Material Properties, Default Compatible Receptacles`), the form of the
    /// shipped table; [`Knowledge::from_csv_str`] reads it back to an equal table.
    pub fn to_csv(&self) -> String {
        let mut out = String::from(
            "ObjectType,Actionable Properties,Material Properties,Default Compatible Receptacles\n",
        );
        for t in self.types.iter().filter(|t| t.origin == Origin::Listed) {
            let name = if t.derived {
                format!("{}*", t.name)
            } else {
                t.name.clone()
            };
            let mut actions: Vec<String> = t
                .properties
                .iter()
                .map(|p| {
                    if t.partial.contains(p) {
                        format!("{p} (Some)")
                    } else {
                        p.name().to_owned()
                    }
                })
                .collect();
            actions.extend(t.other_properties.iter().cloned());
            let fields = [
                name,
                actions.join(", "),
                t.materials.join(", "),
                t.compatible_receptacles.join(", "),
            ];
            let line: Vec<String> = fields.iter().map(|f| quote(f)).collect();
            out.push_str(&line.join(","));
            out.push('\n');
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SAMPLE: &str = "ObjectType,Scenes,Actionable Properties,Material Properties,Default Compatible Receptacles,Contextual Interactions
Apple,Kitchens (All),\"Pickupable, Sliceable\",\"Temperature, Mass\",\"Pot, Bowl, Cart, Bowl\",
AppleSliced*,Kitchens (All),Pickupable,\"Temperature, Inherited: Slice (Apple)\",\"Pot, Fridge\",
Sink,\"Kitchens (All)
Bathrooms (All)\",Receptacle (Some),Temperature,,\"Water
runs\"
Curtains,Bedrooms,,Temperature,,
Gizmo,Labs,\"Pickupable, Glowing\",,,
";

    fn sample() -> Knowledge {
        match Knowledge::from_csv_str(SAMPLE, "sample.csv") {
            Ok(k) => k,
            Err(e) => panic!("{e}"),
        }
    }

    #[test]
    fn parses_properties_partial_and_derived() {
        let k = sample();
        let apple = k.get("APPLE").unwrap_or_else(|| panic!("apple"));
        assert_eq!(
            apple.properties.iter().collect::<Vec<_>>(),
            vec![Property::Pickupable, Property::Sliceable]
        );
        assert_eq!(apple.compatible_receptacles, vec!["Pot", "Bowl", "Cart"]);
        let sink = k.get("sink").unwrap_or_else(|| panic!("sink"));
        assert!(sink.has(Property::Receptacle) && sink.has_partially(Property::Receptacle));
        assert_eq!(sink.default_kind(), NodeKind::Receptacle);
        let sliced = k.get("appleSliced*").unwrap_or_else(|| panic!("sliced"));
        assert!(sliced.derived && sliced.name == "AppleSliced");
        assert!(sliced.coolable() && !sliced.heatable());
        assert!(k.get("curtains").is_some_and(|t| t.properties.is_empty()));
        assert_eq!(
            k.get("gizmo").map(|t| t.other_properties.clone()),
            Some(vec!["Glowing".to_owned()])
        );
    }

    #[test]
    fn unknown_types_are_none_and_named_receptacles_are_inferred() {
        let k = sample();
        assert!(k.get("GlassBottle").is_none());
        assert_eq!(k.has("GlassBottle", Property::Pickupable), None);
        assert_eq!(k.can_hold("Pot", "GlassBottle"), None);
        assert_eq!(k.default_kind("glassbottle"), None);
        let cart = k.get("cart").unwrap_or_else(|| panic!("cart"));
        assert_eq!(cart.origin, Origin::InferredReceptacle);
        assert!(cart.has(Property::Receptacle));
        assert_eq!(k.can_hold("cart", "apple"), Some(true));
        assert_eq!(k.can_hold("Fridge", "apple"), Some(false));
    }

    #[test]
    fn compact_form_round_trips() {
        let k = sample();
        let again = Knowledge::from_csv_str(&k.to_csv(), "again");
        assert_eq!(again.ok(), Some(k));
    }

    #[test]
    fn bad_tables_are_errors_with_places() {
        let e = Knowledge::from_csv_str("Name,Other\nx,y\n", "t.csv").err();
        assert_eq!(
            e.map(|e| e.to_string()),
            Some("t.csv: missing column `ObjectType`".to_owned())
        );
        let e = Knowledge::from_csv_str(
            "ObjectType,Actionable Properties\nA,Pickupable\na,Receptacle\n",
            "t.csv",
        )
        .err();
        assert_eq!(
            e.map(|e| e.to_string()),
            Some("t.csv:3:1: type `a` is listed twice (first on line 2)".to_owned())
        );
        assert!(Knowledge::from_csv_str("", "t.csv").is_err());
        assert!(Knowledge::from_csv_str("ObjectType,Actionable Properties\n,x\n", "t").is_err());
    }

    #[test]
    fn builtin_table_loads() {
        let k = Knowledge::builtin();
        assert!(k.len() >= 124);
        assert_eq!(k.canonical_name("sinkbasin"), Some("SinkBasin"));
        assert_eq!(k.canonical_name("countertop"), Some("CounterTop"));
        assert!(k
            .get("Microwave")
            .is_some_and(ObjectType::changes_temperature));
        assert_eq!(k.default_kind("mug"), Some(NodeKind::Object));
        assert_eq!(k.default_kind("toilet"), Some(NodeKind::Receptacle));
        assert!(k
            .get("Cart")
            .is_some_and(|t| t.origin == Origin::InferredReceptacle));
    }
}
