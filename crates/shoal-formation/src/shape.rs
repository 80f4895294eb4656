//! Formation shapes in the l-psi parameterisation (paper §2.1): slots, validated formations, the
//! paper's presets, desired inter-vehicle distances and the widths the leader's formation
//! selection compares against a gap (paper §2.3-4, narrow-waterway experiment of §3.2.1).

use std::f64::consts::PI;

use shoal_geom::{DVec2, Pose, wrap_angle};

use crate::error::{FormationError, positive};
use crate::target::virtual_target;

/// The paper's triangle: each follower's distance to the leader, m.
pub const TRIANGLE_DISTANCE: f64 = 20.0;

/// The paper's triangle: the followers' bearing from the leader's heading, rad (150 deg, so the
/// followers sit behind and to either side, 20 m apart laterally).
pub const TRIANGLE_ANGLE: f64 = 150.0 * PI / 180.0;

/// The paper's inline (column) formation: spacing between consecutive vehicles, m.
pub const INLINE_SPACING: f64 = 15.0;

/// Two places in a shape closer than this (m) are the same place: a formation is rejected if two
/// followers, or a follower and the leader, are this close.
pub const MIN_SLOT_SEPARATION: f64 = 1e-6;

/// Below this (m) a lateral difference counts as zero when compressing a formation, so a column
/// whose `sin(pi)` round-off leaves 1e-15 m of lateral offset is treated as exactly in line.
const LATERAL_EPSILON: f64 = 1e-9;

/// Follower i's place relative to the leader: the paper's l-psi parameters (l_i, phi_i).
///
/// The fields are plain data; [`Formation::new`] validates them.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Slot {
    /// l_i: the distance from the leader, m (> 0).
    pub distance: f64,
    /// phi_i: the bearing of the slot from the leader's heading, rad, counter-clockwise
    /// (positive = to port); pi is straight behind.
    pub angle: f64,
}

impl Slot {
    /// A slot at `distance` m and `angle` rad from the leader's heading.
    pub fn new(distance: f64, angle: f64) -> Self {
        Self { distance, angle }
    }

    /// The slot's position in the leader's body frame (x forward, y to port), m:
    /// `l (cos phi, sin phi)`. Its x is the longitudinal offset, its y the lateral one.
    pub fn offset_in_body(&self) -> DVec2 {
        let (s, c) = self.angle.sin_cos();
        DVec2::new(self.distance * c, self.distance * s)
    }
}

/// What a formation is, so a leader can say "the current formation is inline" and a follower can
/// tell when a formation change was commanded.
///
/// The kind is a label: [`Formation::new`] does not check that the slots look like the kind; the
/// presets guarantee it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum FormationKind {
    /// Three vehicles, followers symmetric about the leader's track (the paper's original
    /// formation).
    Triangle,
    /// A column behind the leader (the paper's transformation formation for narrow passages).
    Inline,
    /// A larger V: pairs of followers symmetric about the leader's track (the five-vehicle shape).
    Wedge,
    /// Any other shape given as (l_i, phi_i) pairs.
    Custom,
}

/// One pair of vehicles of a formation and their desired distance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairDistance {
    /// The first vehicle's index (0 = leader), always `< second`.
    pub first: usize,
    /// The second vehicle's index.
    pub second: usize,
    /// Their distance in the desired shape, m.
    pub distance: f64,
}

/// A validated formation: a kind and one slot per follower, in follower order.
///
/// Invariants: every slot's distance and angle are finite, every distance is at least
/// [`MIN_SLOT_SEPARATION`], angles are wrapped to (-pi, pi], and no two places of the shape
/// (leader included) are closer than [`MIN_SLOT_SEPARATION`]. An empty slot list is a single
/// vehicle and is valid.
#[derive(Clone, Debug, PartialEq)]
pub struct Formation {
    kind: FormationKind,
    slots: Vec<Slot>,
}

impl Default for Formation {
    /// The paper's triangle ([`Formation::paper_triangle`]).
    fn default() -> Self {
        Self::paper_triangle()
    }
}

impl Formation {
    /// Validates `slots` (one per follower, in follower order) into a formation of `kind`.
    ///
    /// Rejects non-finite values, distances below [`MIN_SLOT_SEPARATION`] (so non-positive
    /// ones), and two slots closer than [`MIN_SLOT_SEPARATION`]. Angles are wrapped to
    /// (-pi, pi] so that equal shapes compare equal.
    pub fn new(kind: FormationKind, slots: Vec<Slot>) -> Result<Self, FormationError> {
        let mut slots = slots;
        for (index, slot) in slots.iter_mut().enumerate() {
            let reason = if !slot.distance.is_finite() {
                Some("must be finite")
            } else if slot.distance <= 0.0 {
                Some("must be > 0")
            } else if slot.distance < MIN_SLOT_SEPARATION {
                Some("puts the follower on the leader (below the 1e-6 m minimum separation)")
            } else {
                None
            };
            if let Some(reason) = reason {
                return Err(FormationError::InvalidSlot {
                    index,
                    field: "distance",
                    value: slot.distance,
                    reason,
                });
            }
            if !slot.angle.is_finite() {
                return Err(FormationError::InvalidSlot {
                    index,
                    field: "angle",
                    value: slot.angle,
                    reason: "must be finite",
                });
            }
            slot.angle = wrap_angle(slot.angle);
        }
        for first in 0..slots.len() {
            for second in first + 1..slots.len() {
                let separation =
                    (slots[first].offset_in_body() - slots[second].offset_in_body()).length();
                if separation < MIN_SLOT_SEPARATION {
                    return Err(FormationError::SlotsCoincide {
                        first,
                        second,
                        separation,
                        minimum: MIN_SLOT_SEPARATION,
                    });
                }
            }
        }
        Ok(Self { kind, slots })
    }

    /// A triangle: two followers at `(distance, +angle)` (port) and `(distance, -angle)`
    /// (starboard), m and rad. `angle` must not be 0 or pi (the followers would coincide).
    pub fn triangle(distance: f64, angle: f64) -> Result<Self, FormationError> {
        Self::new(
            FormationKind::Triangle,
            vec![Slot::new(distance, angle), Slot::new(distance, -angle)],
        )
    }

    /// The paper's triangle: l = 20 m, phi = ±150 deg (followers 17.3 m behind the leader and
    /// 10 m to either side, so 20 m apart laterally).
    pub fn paper_triangle() -> Self {
        Self {
            kind: FormationKind::Triangle,
            slots: vec![
                Slot::new(TRIANGLE_DISTANCE, TRIANGLE_ANGLE),
                Slot::new(TRIANGLE_DISTANCE, -TRIANGLE_ANGLE),
            ],
        }
    }

    /// A column of `followers` vehicles behind the leader, `spacing` m apart: slot k - 1 is
    /// `(k * spacing, pi)`, k = 1..=followers. Zero followers gives a single vehicle.
    pub fn inline(spacing: f64, followers: usize) -> Result<Self, FormationError> {
        positive("spacing", spacing)?;
        let slots = (1..=followers)
            .map(|k| Slot::new(k as f64 * spacing, PI))
            .collect();
        Self::new(FormationKind::Inline, slots)
    }

    /// The paper's inline formation for three vehicles: two followers in a column, 15 m apart.
    pub fn paper_inline() -> Self {
        Self {
            kind: FormationKind::Inline,
            slots: vec![
                Slot::new(INLINE_SPACING, PI),
                Slot::new(2.0 * INLINE_SPACING, PI),
            ],
        }
    }

    /// The five-vehicle shape (paper Fig. 19): a wedge of followers at (20 m, ±150 deg) and
    /// (40 m, ±150 deg), in the order port-inner, starboard-inner, port-outer, starboard-outer.
    ///
    /// The paper's Table 8 values are not available to us; the wedge extends the triangle with
    /// the same angle, which is an assumption (see docs/algorithm.md).
    pub fn five_vehicle() -> Self {
        Self {
            kind: FormationKind::Wedge,
            slots: vec![
                Slot::new(TRIANGLE_DISTANCE, TRIANGLE_ANGLE),
                Slot::new(TRIANGLE_DISTANCE, -TRIANGLE_ANGLE),
                Slot::new(2.0 * TRIANGLE_DISTANCE, TRIANGLE_ANGLE),
                Slot::new(2.0 * TRIANGLE_DISTANCE, -TRIANGLE_ANGLE),
            ],
        }
    }

    /// What this formation is (triangle, inline, ...).
    pub fn kind(&self) -> FormationKind {
        self.kind
    }

    /// The followers' slots, in follower order (slot `i` belongs to vehicle `i + 1`).
    pub fn slots(&self) -> &[Slot] {
        &self.slots
    }

    /// The number of followers.
    pub fn follower_count(&self) -> usize {
        self.slots.len()
    }

    /// The number of vehicles: followers + the leader.
    pub fn vehicle_count(&self) -> usize {
        self.slots.len() + 1
    }

    /// Every vehicle's place in the leader's body frame, m: index 0 is the leader (the origin),
    /// index `i + 1` is slot `i`.
    pub fn shape_in_body(&self) -> Vec<DVec2> {
        std::iter::once(DVec2::ZERO)
            .chain(self.slots.iter().map(Slot::offset_in_body))
            .collect()
    }

    /// Every follower's virtual target for a leader at `leader` (paper §2.1), in follower order.
    pub fn virtual_targets(&self, leader: &Pose) -> Vec<Pose> {
        self.slots
            .iter()
            .map(|slot| virtual_target(leader, slot))
            .collect()
    }

    /// The desired distance of every pair of vehicles (i < j, 0 = leader), m, in the order
    /// (0,1), (0,2), ..., (1,2), ...: n (n - 1) / 2 pairs for n vehicles.
    pub fn desired_distances(&self) -> Vec<PairDistance> {
        let shape = self.shape_in_body();
        let mut pairs = Vec::with_capacity(shape.len() * shape.len().saturating_sub(1) / 2);
        for first in 0..shape.len() {
            for second in first + 1..shape.len() {
                pairs.push(PairDistance {
                    first,
                    second,
                    distance: (shape[first] - shape[second]).length(),
                });
            }
        }
        pairs
    }

    /// The spread of the lateral offsets `l_i sin phi_i`, leader (0) included: max − min, m.
    /// 20 m for the paper's triangle, 0 for a column.
    pub fn lateral_extent(&self) -> f64 {
        let (min, max) = self
            .slots
            .iter()
            .map(|slot| slot.offset_in_body().y)
            .fold((0.0_f64, 0.0_f64), |(lo, hi), y| (lo.min(y), hi.max(y)));
        max - min
    }

    /// The width of passage the uncompressed formation needs, m: its lateral extent plus the
    /// follower safety distance `safety_distance` (the paper's D_min, m) on each side.
    pub fn width(&self, safety_distance: f64) -> Result<f64, FormationError> {
        positive("safety_distance", safety_distance)?;
        Ok(self.lateral_extent() + 2.0 * safety_distance)
    }

    /// The lateral compression factor s in [0, 1] at which the formation's closest pair of
    /// vehicles is exactly `min_separation` m apart (the paper's d_min), longitudinal offsets
    /// unchanged.
    ///
    /// Per pair with longitudinal difference dx and lateral difference dy, the pair stays at
    /// least `min_separation` apart while `s >= sqrt(max(0, d_min² − dx²)) / |dy|`; pairs with
    /// dy = 0 do not constrain s. s is the largest of these, capped at 1 (a shape whose pairs are
    /// already closer than d_min cannot be compressed at all). A shape no pair constrains (a
    /// column, a single vehicle) gives 0.
    pub fn lateral_compression(&self, min_separation: f64) -> Result<f64, FormationError> {
        positive("min_separation", min_separation)?;
        // Only pairs less than d_min apart along the body's x constrain s: sorted along x, each
        // vehicle is paired with those that follow it within d_min (a sweep), not with all of
        // them, so a thousand-vehicle wedge costs thousands of pairs, not half a million (every
        // follower's standby leader computes this once).
        let mut shape = self.shape_in_body();
        shape.sort_by(|a, b| a.x.total_cmp(&b.x));
        let mut s = 0.0_f64;
        for (i, a) in shape.iter().enumerate() {
            for b in shape[i + 1..]
                .iter()
                .take_while(|b| b.x - a.x < min_separation)
            {
                s = s.max(pair_compression(*a, *b, min_separation));
            }
        }
        Ok(s.min(1.0))
    }

    /// The narrowest passage the formation fits through once compressed, m: the lateral extent
    /// scaled by [`Formation::lateral_compression`]`(min_separation)`, plus `safety_distance`
    /// (D_min) on each side. Between `2 safety_distance` and [`Formation::width`].
    ///
    /// The paper's triangle with d_min = 10 m and D_min = 10 m: s = 0.5, so 10 + 20 = 30 m — a
    /// 40 m section keeps the triangle, a 28 m section forces inline.
    pub fn min_compressible_width(
        &self,
        min_separation: f64,
        safety_distance: f64,
    ) -> Result<f64, FormationError> {
        let s = self.lateral_compression(min_separation)?;
        positive("safety_distance", safety_distance)?;
        Ok(s * self.lateral_extent() + 2.0 * safety_distance)
    }
}

/// The compression factor at which the pair `a`, `b` (body frame) is `min_separation` apart,
/// longitudinal offsets unchanged: sqrt(max(0, d_min² − dx²)) / |dy|, and 0 for a pair side by
/// side in x (dy = 0 does not constrain).
fn pair_compression(a: DVec2, b: DVec2, min_separation: f64) -> f64 {
    let dx = (a.x - b.x).abs();
    let dy = (a.y - b.y).abs();
    if dy < LATERAL_EPSILON || dx >= min_separation {
        return 0.0;
    }
    // sqrt(d² − dx²) as sqrt((d − dx)(d + dx)): no cancellation, no overflow.
    ((min_separation - dx) * (min_separation + dx)).sqrt() / dy
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// The plain twin of [`Formation::lateral_compression`]: every pair.
    fn every_pair(formation: &Formation, min_separation: f64) -> f64 {
        let shape = formation.shape_in_body();
        let mut s = 0.0_f64;
        for (i, a) in shape.iter().enumerate() {
            for b in &shape[i + 1..] {
                s = s.max(pair_compression(*a, *b, min_separation));
            }
        }
        s.min(1.0)
    }

    proptest! {
        /// The sweep along x finds the factor every pair gives, to the bit, for any shape
        /// (slots on a coarse grid, so that pairs level in x or y, and exactly d_min apart in
        /// x, are common).
        #[test]
        fn the_sweep_gives_what_every_pair_gives(
            slots in prop::collection::vec((1u32..40, -18i32..18), 1..40),
            min_separation in prop::sample::select(vec![2.5, 5.0, 10.0, 17.0]),
        ) {
            let slots: Vec<Slot> = slots
                .iter()
                .map(|&(d, a)| Slot::new(2.5 * f64::from(d), f64::from(a) * 10f64.to_radians()))
                .collect();
            let Ok(formation) = Formation::new(FormationKind::Custom, slots) else {
                return Ok(());
            };
            let fast = formation.lateral_compression(min_separation).unwrap();
            prop_assert_eq!(fast.to_bits(), every_pair(&formation, min_separation).to_bits());
        }
    }
}
