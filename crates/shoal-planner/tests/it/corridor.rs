use proptest::prelude::*;
use shoal_geom::{DVec2, Pose, SectorLayout, deg, heading_vector};
use shoal_planner::{corridor_range, corridor_ranges};

#[test]
fn zero_width_is_the_nearest_return_on_the_heading() {
    let points = [DVec2::new(10.0, 0.0), DVec2::new(20.0, 0.0)];
    assert_eq!(corridor_range(DVec2::ZERO, 0.0, 0.0, 60.0, &points), 10.0);
    assert_eq!(corridor_range(DVec2::ZERO, 1.0, 0.0, 60.0, &points), 60.0);
}

#[test]
fn a_point_beside_the_heading_limits_a_wide_corridor() {
    // A point 3 m off the line, 20 m ahead: a 5 m corridor touches it 4 m early.
    let points = [DVec2::new(20.0, 3.0)];
    assert!((corridor_range(DVec2::ZERO, 0.0, 5.0, 60.0, &points) - 16.0).abs() < 1e-12);
    assert_eq!(corridor_range(DVec2::ZERO, 0.0, 2.0, 60.0, &points), 60.0);
}

#[test]
fn too_close_already_means_moving_away_only() {
    // A wall point 5 m to port inside an 11 m corridor: every heading closing on it has no
    // room, every heading opening from it is free.
    let points = [DVec2::new(0.0, 5.0)];
    assert_eq!(corridor_range(DVec2::ZERO, 0.5, 11.0, 60.0, &points), 0.0);
    assert_eq!(corridor_range(DVec2::ZERO, -0.5, 11.0, 60.0, &points), 60.0);
    assert_eq!(corridor_range(DVec2::ZERO, 0.0, 11.0, 60.0, &points), 60.0);
}

/// [`corridor_ranges`] gives one range per sector, each equal to [`corridor_range`] along the
/// sector's heading, to the bit (60 m range).
fn same_as_single_headings(
    layout: &SectorLayout,
    pose: &Pose,
    width: f64,
    points: &[DVec2],
) -> Result<(), TestCaseError> {
    // Whatever `out` held before, it holds one range per sector after.
    let mut out = vec![-1.0; 3];
    corridor_ranges(layout, pose, width, 60.0, points, &mut out);
    prop_assert_eq!(out.len(), layout.count());
    for (i, &r) in out.iter().enumerate() {
        let h = pose.heading + layout.sector_bearing(i);
        let single = corridor_range(pose.position, h, width, 60.0, points);
        prop_assert_eq!(
            r.to_bits(),
            single.to_bits(),
            "sector {}: {} vs {}",
            i,
            r,
            single
        );
    }
    Ok(())
}

proptest! {
    /// The per-sector ranges equal the one-heading range along each sector heading, to the bit:
    /// the culling only leaves out points that could not lower a range.
    #[test]
    fn sector_ranges_match_single_headings(
        pts in prop::collection::vec((-80.0..80.0f64, -80.0..80.0f64), 0..60),
        heading in -3.2..3.2f64, width in 0.0..15.0f64, n in 1usize..40, opening in 20.0..360.0f64,
    ) {
        let points: Vec<DVec2> = pts.iter().map(|&(x, y)| DVec2::new(x, y)).collect();
        let layout = SectorLayout::new(deg(opening), n).unwrap();
        let pose = Pose::new(DVec2::ZERO, heading);
        same_as_single_headings(&layout, &pose, width, &points)?;
    }

    /// Points beside the outermost sectors' corridors, just inside and outside their reach,
    /// where only the culling angles tell them apart: the ranges still equal the one-heading
    /// ranges to the bit.
    #[test]
    fn points_beside_the_fan_edges_match_single_headings(
        beside in prop::collection::vec((0.3..70.0f64, 0.0..1.6f64, any::<bool>()), 1..8),
        heading in -3.2..3.2f64, width in 0.5..15.0f64, n in 1usize..128, opening in 20.0..180.0f64,
    ) {
        let layout = SectorLayout::new(deg(opening), n).unwrap();
        let pose = Pose::new(DVec2::new(3.0, -2.0), heading);
        let points: Vec<DVec2> = beside
            .iter()
            .map(|&(along, out, port)| {
                let (i, side) = if port { (0, 1.0) } else { (n - 1, -1.0) };
                let dir = heading_vector(pose.heading + layout.sector_bearing(i));
                pose.position + dir * along + dir.perp() * (side * out * width)
            })
            .collect();
        same_as_single_headings(&layout, &pose, width, &points)?;
    }

    /// Travelling the reported range along a heading never comes closer than the half-width to
    /// any point (when starting outside every point's reach).
    #[test]
    fn the_range_is_free(
        pts in prop::collection::vec((-60.0..60.0f64, -60.0..60.0f64), 1..30),
        heading in -3.2..3.2f64, width in 0.5..10.0f64,
    ) {
        let points: Vec<DVec2> = pts.iter().map(|&(x, y)| DVec2::new(x, y)).filter(|p| p.length() > width).collect();
        let r = corridor_range(DVec2::ZERO, heading, width, 60.0, &points);
        let dir = heading_vector(heading);
        for k in 0..=50 {
            let at = dir * (r * k as f64 / 50.0);
            for p in &points {
                prop_assert!(p.distance(at) >= width - 1e-9);
            }
        }
    }
}
