//! The knowledge table: the shared AI2-THOR CSV loads, and the table shipped in the crate
//! is exactly what it holds.

use crate::common;

use roblm::scene::knowledge::{Knowledge, Origin, Property};
use roblm::scene::NodeKind;

#[test]
fn shared_csv_loads_and_matches_the_shipped_table() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let path = shared.join("knowledge/ai2thor_object_types.csv");
    let k = match Knowledge::from_path(&path) {
        Ok(k) => k,
        Err(e) => panic!("{e}"),
    };
    let listed = k
        .types()
        .iter()
        .filter(|t| t.origin == Origin::Listed)
        .count();
    assert_eq!(listed, 124);
    assert_eq!(
        &k,
        Knowledge::builtin(),
        "regenerate with the graph2nl_tables example"
    );
    let shipped = include_str!("../../src/scene/ai2thor_object_types.csv");
    assert_eq!(k.to_csv(), shipped);
}

#[test]
fn builtin_table_answers_alfred_lookups() {
    let k = Knowledge::builtin();
    // ALFRED's lower-case types.
    for (alfred, canonical) in [
        ("sinkbasin", "SinkBasin"),
        ("countertop", "CounterTop"),
        ("butterknife", "ButterKnife"),
        ("tvstand", "TVStand"),
        ("applesliced", "AppleSliced"),
    ] {
        assert_eq!(k.canonical_name(alfred), Some(canonical));
    }
    assert_eq!(k.has("Fridge", Property::Openable), Some(true));
    assert_eq!(k.has("Microwave", Property::Toggleable), Some(true));
    assert_eq!(k.has("Bowl", Property::Receptacle), Some(true));
    assert_eq!(k.has("Bathtub", Property::Receptacle), Some(true));
    assert!(k
        .get("Bathtub")
        .is_some_and(|t| t.has_partially(Property::Receptacle)));
    assert_eq!(k.has("Potato", Property::Cookable), Some(true));
    assert_eq!(k.has("Cloth", Property::Dirtyable), Some(true));
    assert_eq!(k.can_hold("SinkBasin", "Mug"), Some(true));
    assert_eq!(k.can_hold("Microwave", "Mug"), Some(false));
    assert_eq!(k.default_kind("Bowl"), Some(NodeKind::Object));
    assert_eq!(k.default_kind("Fridge"), Some(NodeKind::Receptacle));
    assert!(k
        .get("Potato")
        .is_some_and(|t| t.heatable() && t.coolable() && t.cleanable()));
    // Types ALFRED uses that the table does not list are explicit unknowns.
    for unknown in ["GlassBottle", "Glassbottle", "Lamp", "LaundryHamperLid"] {
        assert!(k.get(unknown).is_none(), "{unknown}");
    }
    assert!(k
        .get("Cart")
        .is_some_and(|t| t.origin == Origin::InferredReceptacle));
    // Every compatible receptacle is itself a receptacle in the table.
    for t in k.types() {
        for r in &t.compatible_receptacles {
            assert_eq!(
                k.has(r, Property::Receptacle),
                Some(true),
                "{} in {r}",
                t.name
            );
        }
    }
}

#[test]
fn missing_file_is_an_error_naming_it() {
    let e = Knowledge::from_path("/nonexistent/types.csv").err();
    assert!(e.is_some_and(|e| e.to_string().starts_with("/nonexistent/types.csv: ")));
}
