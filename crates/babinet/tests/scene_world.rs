//! The render-ready `Scene`: primitive → shape mapping, lazily built edge adjacency, bounds.

use babinet::scene::{mitsuba, Scene};
use glam::DVec3;
use std::path::Path;

fn demo() -> Scene {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/cornell-box/cornell-box.xml");
    Scene::new(mitsuba::load_scene(&path, &[]).unwrap()).unwrap()
}

#[test]
fn hits_report_the_shape_they_belong_to() {
    let scene = demo();
    let id = |o: DVec3, d: DVec3| {
        scene
            .intersect(o, d, f64::INFINITY)
            .map(|h| scene.shapes[h.shape].id.clone())
    };
    let centre = DVec3::new(0.0, 0.5, 0.9); // above both boxes
    assert_eq!(id(centre, DVec3::NEG_X).as_deref(), Some("left"));
    assert_eq!(id(centre, DVec3::X).as_deref(), Some("right"));
    assert_eq!(id(centre, DVec3::NEG_Z).as_deref(), Some("back"));
    assert_eq!(
        id(DVec3::new(0.0, 0.5, 0.0), DVec3::Y).as_deref(),
        Some("light")
    );
    assert_eq!(
        id(DVec3::new(0.33, 0.5, 0.3), DVec3::NEG_Y).as_deref(),
        Some("short_box")
    );
    // Leaving through the open front of the box.
    assert!(id(centre, DVec3::Z).is_none());
}

#[test]
fn edge_adjacency_is_built_once_per_shape() {
    let scene = demo();
    let floor = scene.shapes.iter().position(|s| s.id == "floor").unwrap();
    let cube = scene
        .shapes
        .iter()
        .position(|s| s.id == "tall_box")
        .unwrap();
    // A rectangle has 4 boundary edges; Mitsuba's cube (24 vertices, 4 per face) welds closed.
    assert_eq!(scene.adjacency(floor).boundary_edges().count(), 4);
    assert_eq!(scene.adjacency(cube).boundary_edges().count(), 0);
    assert_eq!(scene.adjacency(cube).euler_characteristic(), 2);
    assert!(std::ptr::eq(scene.adjacency(cube), scene.adjacency(cube)));
}

#[test]
fn bounds_enclose_the_room() {
    let scene = demo();
    assert!((scene.bounds_min - DVec3::splat(-1.0)).abs().max_element() < 1e-6);
    assert!((scene.bounds_max - DVec3::splat(1.0)).abs().max_element() < 1e-6);
    assert_eq!(scene.triangle_count(), 36);
}
