//! The repository's own catalogue loads, and says what the paper says.

use std::path::Path;

use gazegrammar::catalog::{
    AffordancePattern, AffordanceSet, Catalog, Changes, HoldsChange, HoldsRequirement, Requires,
    Shape, Step, Value,
};
use gazegrammar::grammar::ast::Grip;

fn catalog() -> Catalog {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    match Catalog::load(&root.join("objects.yaml"), &root.join("actions")) {
        Ok(catalog) => catalog,
        Err(diagnostics) => panic!("the catalogue does not load: {diagnostics:#?}"),
    }
}

#[test]
fn bits_and_empty_hand_are_the_papers() {
    let c = catalog();
    let names: Vec<&str> = c.objects.bits.iter().map(|b| b.name.as_str()).collect();
    assert_eq!(names, ["G", "P"]);
    assert!(c.objects.bits.iter().all(|b| !b.meaning.is_empty()));
    assert_eq!(c.objects.bit_index("G"), Some(0));
    assert_eq!(c.objects.bit_index("P"), Some(1));
    assert_eq!(c.objects.bit_index("Q"), None);
    // "01": G clear, P set.
    assert_eq!(c.objects.empty_hand, AffordanceSet(0b10));
}

#[test]
fn classes_have_the_papers_bits_labels_and_sizes() {
    let c = catalog();
    let g = 1;
    let p = 2;
    for (name, label, bits) in [
        ("cup", "cup", g | p),
        ("bottle", "bottle", g | p),
        ("bowl", "bowl", 0),
        ("apple", "apple", g),
        ("orange", "orange", g),
        ("table", "dining table", p),
    ] {
        let id = c.objects.class_by_name(name).expect(name);
        assert_eq!(c.objects.class_by_label(label), Some(id), "{label}");
        let class = c.objects.class(id).expect(name);
        assert_eq!(class.affordances, AffordanceSet(bits), "{name}");
        assert!(class.mass_kg > 0.0);
    }
    assert_eq!(c.objects.class_by_label("giraffe"), None);
    let cup = c
        .objects
        .class(c.objects.class_by_name("cup").unwrap())
        .unwrap();
    assert_eq!(
        cup.shape,
        Shape::Cylinder {
            radius_m: 0.04,
            height_m: 0.1
        }
    );
    assert_eq!(cup.span.text(), "cup");
}

#[test]
fn actions_require_and_change_what_the_design_says() {
    let c = catalog();
    let names: Vec<&str> = c.actions.keys().map(String::as_str).collect();
    for needed in ["drop", "grasp", "pour", "reach", "release"] {
        assert!(names.contains(&needed), "{needed} missing from {names:?}");
    }
    let grasp = c.action("grasp").unwrap();
    assert_eq!(
        grasp.requires,
        Requires {
            grip: Some(Grip::Open),
            holds: Some(HoldsRequirement::Nothing)
        }
    );
    assert_eq!(
        grasp.changes,
        Changes {
            grip: Some(Grip::Closed),
            holds: Some(HoldsChange::Gazed)
        }
    );
    let pour = c.action("pour").unwrap();
    let p = c.objects.bit_index("P").unwrap();
    assert_eq!(
        pour.requires,
        Requires {
            grip: Some(Grip::Closed),
            holds: Some(HoldsRequirement::Matching(AffordancePattern {
                set: 1 << p,
                clear: 0
            }))
        }
    );
    assert_eq!(pour.changes, Changes::default());
    for name in ["drop", "release"] {
        assert_eq!(
            c.action(name).unwrap().changes,
            Changes {
                grip: Some(Grip::Open),
                holds: Some(HoldsChange::Nothing)
            },
            "{name}"
        );
    }
    let reach = c.action("reach").unwrap();
    assert_eq!(reach.changes, Changes::default());
    assert_eq!(reach.arguments.len(), 1);
    assert_eq!(reach.arguments[0].name, "target");
    assert!(reach.moves_arm());
    // Release runs without intent (after a grasp failure), so it must not move the arm.
    assert!(!c.action("release").unwrap().moves_arm());
}

#[test]
fn pour_tilts_holds_three_seconds_and_tilts_back() {
    let c = catalog();
    let pour = c.action("pour").unwrap();
    let [first, wait, back] = pour.steps.as_slice() else {
        panic!("pour has {} steps", pour.steps.len());
    };
    let Step::ArmRotateTool {
        axis: a1,
        angle_rad: angle1,
        ..
    } = first
    else {
        panic!("{first:?}")
    };
    let Step::ArmRotateTool {
        axis: a2,
        angle_rad: angle2,
        ..
    } = back
    else {
        panic!("{back:?}")
    };
    assert_eq!(angle1, angle2);
    assert_eq!(a1.map(|x| -x), *a2);
    let Step::Wait {
        duration_s: Value::Param(hold),
    } = wait
    else {
        panic!("{wait:?}")
    };
    let hold = &pour.parameters[hold];
    assert_eq!((hold.unit.as_str(), hold.default), ("s", 3.0));
    for parameter in c.actions.values().flat_map(|a| a.parameters.values()) {
        let (min, max) = (parameter.min.unwrap(), parameter.max.unwrap());
        assert!(min <= parameter.default && parameter.default <= max);
        assert!(!parameter.doc.is_empty() && !parameter.unit.is_empty());
    }
}
