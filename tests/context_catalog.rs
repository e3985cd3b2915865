//! Detector labels mapped through the project's real `objects.yaml`.

use std::path::Path;

use gazegrammar::catalog::Catalog;
use gazegrammar::perception::detections::{Detection, DetectionFrame, LabelMap, SkipReason};
use gazegrammar::perception::eyetracker::GazeSample;
use gazegrammar::perception::observer::{NoDepth, Observer, ObserverConfig};
use gazegrammar::perception::scene::{PixelBox, ScenePixel};

fn catalog() -> Catalog {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    Catalog::load(&root.join("objects.yaml"), &root.join("actions")).expect("objects.yaml loads")
}

#[test]
fn every_catalogue_label_maps_to_its_class() {
    let catalog = catalog();
    let labels = LabelMap::from_objects(&catalog.objects).unwrap();
    let mut count = 0;
    for class in &catalog.objects.classes {
        for label in &class.labels {
            let info = labels.class_of(label).unwrap();
            // The same answer as the catalogue's own lookup, with the class's bits.
            assert_eq!(Some(info.class), catalog.objects.class_by_label(label));
            assert_eq!(info.affordances, class.affordances, "{label}");
            count += 1;
        }
    }
    assert!(count >= 5, "the catalogue declares labels");
    assert_eq!(labels.class_of("person"), None);
}

#[test]
fn a_cup_and_a_dining_table_from_coco_and_an_unknown_person() {
    let catalog = catalog();
    let labels = LabelMap::from_objects(&catalog.objects).unwrap();
    let mut observer = Observer::new(&ObserverConfig::default(), labels).unwrap();
    let d = |label: &str, x0, y0, x1, y1| Detection {
        bbox: PixelBox::new(x0, y0, x1, y1).unwrap(),
        label: label.into(),
        confidence: 0.8,
    };
    let frame = |k: usize| DetectionFrame {
        time_s: k as f64 / 30.0,
        detections: vec![
            d("dining table", 0.0, 400.0, 960.0, 720.0),
            d("cup", 500.0, 350.0, 560.0, 450.0),
            d("person", 700.0, 0.0, 900.0, 400.0),
        ],
    };
    let mut observations = Vec::new();
    let mut next = 0;
    for i in 0..30 {
        let time_s = i as f64 / 60.0;
        while next as f64 / 30.0 <= time_s {
            let classified = observer.on_detections(&frame(next)).unwrap();
            assert_eq!(classified.skipped.len(), 1);
            assert_eq!(classified.skipped[0].reason, SkipReason::UnknownLabel);
            assert_eq!(classified.skipped[0].label, "person");
            next += 1;
        }
        let sample = GazeSample {
            time_s,
            pixel: ScenePixel::new(550.0, 430.0),
            confidence: 0.9,
        };
        observations.push(observer.on_gaze(&sample, None, &NoDepth));
    }
    let fired: Vec<_> = observations.iter().filter(|o| o.intent).collect();
    assert_eq!(fired.len(), 1);
    let gazed = fired[0].gazed.unwrap();
    // The cup (inside the table's box) wins the overlap, with the catalogue's bits.
    let cup = catalog.objects.class_by_label("cup").unwrap();
    assert_eq!(gazed.class, cup);
    assert_eq!(
        gazed.affordances,
        catalog.objects.classes[cup.0].affordances
    );
}
