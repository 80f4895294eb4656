//! Formation widths for the leader's formation selection (paper §2.3-4, narrow waterway).

use proptest::prelude::*;
use shoal_formation::{Formation, FormationKind, Slot};

use crate::{assert_close, formations};

const D_MIN: f64 = 10.0; // minimum follower-follower distance d_min, m
const SAFETY: f64 = 10.0; // follower-obstacle safety distance D_min, m

#[test]
fn paper_triangle_compresses_to_30_m() {
    let f = Formation::paper_triangle();
    assert_close(f.lateral_extent(), 20.0, 1e-12);
    assert_close(f.width(SAFETY).unwrap(), 40.0, 1e-12);
    assert_close(f.lateral_compression(D_MIN).unwrap(), 0.5, 1e-12);
    assert_close(
        f.min_compressible_width(D_MIN, SAFETY).unwrap(),
        30.0,
        1e-12,
    );
}

#[test]
fn narrow_waterway_sections_select_the_papers_formations() {
    // Sections of 60, 40, 28, 23, 28 m: triangle through 60 uncompressed, compressed through 40,
    // inline from 28 on; the column fits the 23 m section.
    let triangle = Formation::paper_triangle();
    let inline = Formation::paper_inline();
    let min_triangle = triangle.min_compressible_width(D_MIN, SAFETY).unwrap();
    let full_triangle = triangle.width(SAFETY).unwrap();
    let min_inline = inline.min_compressible_width(D_MIN, SAFETY).unwrap();
    assert!(60.0 >= full_triangle);
    assert!(40.0 >= min_triangle && 40.0 <= full_triangle);
    assert!(28.0 < min_triangle);
    assert_close(min_inline, 2.0 * SAFETY, 1e-9);
    assert!(23.0 >= min_inline);
}

#[test]
fn five_vehicle_wedge_compresses_to_its_inner_pair() {
    let f = Formation::five_vehicle();
    assert_close(f.lateral_compression(D_MIN).unwrap(), 0.5, 1e-12);
    assert_close(
        f.min_compressible_width(D_MIN, SAFETY).unwrap(),
        40.0,
        1e-12,
    );
}

#[test]
fn a_shape_already_tighter_than_d_min_cannot_compress() {
    // Followers 4 m apart side by side: s would be 2.5, capped at 1.
    let f = Formation::new(
        FormationKind::Custom,
        vec![
            Slot::new(10.0, 2.0_f64.atan2(-10.0)),
            Slot::new(10.0, (-2.0_f64).atan2(-10.0)),
        ],
    )
    .unwrap();
    assert_eq!(f.lateral_compression(D_MIN).unwrap(), 1.0);
    assert_close(
        f.min_compressible_width(D_MIN, SAFETY).unwrap(),
        f.width(SAFETY).unwrap(),
        1e-12,
    );
}

#[test]
fn single_vehicle_needs_only_its_safety_margins() {
    let f = Formation::new(FormationKind::Custom, vec![]).unwrap();
    assert_eq!(f.min_compressible_width(D_MIN, SAFETY).unwrap(), 20.0);
    assert_eq!(f.width(SAFETY).unwrap(), 20.0);
}

#[test]
fn a_column_tighter_than_d_min_is_not_constrained_laterally() {
    // Followers 5 m apart in a column, d_min 10 m: no pair has a lateral difference (beyond the
    // sin(pi) round-off), so no compression is needed and the column needs only its margins.
    let f = Formation::inline(5.0, 3).unwrap();
    assert_eq!(f.lateral_compression(D_MIN).unwrap(), 0.0);
    assert_close(
        f.min_compressible_width(D_MIN, SAFETY).unwrap(),
        2.0 * SAFETY,
        1e-9,
    );
}

#[test]
fn a_lateral_difference_of_a_nanometre_already_constrains() {
    // A follower 1 m ahead and 1e-9 m to port (sin(1e-9) rounds to 1e-9): the smallest lateral
    // difference that still counts. The pair is closer than d_min, so the shape cannot compress.
    let f = Formation::new(FormationKind::Custom, vec![Slot::new(1.0, 1e-9)]).unwrap();
    assert_eq!(f.shape_in_body()[1].y, 1e-9);
    assert_eq!(f.lateral_compression(D_MIN).unwrap(), 1.0);
    // Half as far off the line is round-off: treated as a column.
    let g = Formation::new(FormationKind::Custom, vec![Slot::new(1.0, 5e-10)]).unwrap();
    assert_eq!(g.lateral_compression(D_MIN).unwrap(), 0.0);
}

proptest! {
    #[test]
    fn min_compressible_width_lies_between_the_margins_and_the_full_width(
        formation in formations(),
        d_min in 0.1..50.0_f64,
        safety in 0.1..50.0_f64,
    ) {
        let min = formation.min_compressible_width(d_min, safety).unwrap();
        let full = formation.width(safety).unwrap();
        prop_assert!(min <= full + 1e-12);
        prop_assert!(min >= 2.0 * safety - 1e-12);
    }

    #[test]
    fn compressed_shape_keeps_d_min_on_every_constraining_pair(
        formation in formations(),
        d_min in 0.1..50.0_f64,
    ) {
        let s = formation.lateral_compression(d_min).unwrap();
        prop_assert!((0.0..=1.0).contains(&s));
        if s >= 1.0 {
            return Ok(()); // capped: the shape is already tighter than d_min somewhere
        }
        let shape: Vec<_> = formation
            .shape_in_body()
            .into_iter()
            .map(|p| p * shoal_geom::DVec2::new(1.0, s))
            .collect();
        let original = formation.shape_in_body();
        let mut tightest = f64::INFINITY;
        for i in 0..shape.len() {
            for j in i + 1..shape.len() {
                if (original[i].y - original[j].y).abs() < 1e-9 {
                    continue; // no lateral difference: compression cannot change this pair
                }
                let d = (shape[i] - shape[j]).length();
                prop_assert!(d >= d_min * (1.0 - 1e-9), "pair ({i}, {j}) at {d} m < d_min {d_min}");
                tightest = tightest.min(d);
            }
        }
        if s > 0.0 {
            // Some pair is exactly at d_min: the compression is the tightest admissible.
            prop_assert!((tightest - d_min).abs() < 1e-6 * d_min.max(1.0));
        }
    }
}
