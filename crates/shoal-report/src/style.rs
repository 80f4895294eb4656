//! Colours and names shared by the figures, so a vehicle, a behaviour or a formation looks the
//! same in every picture.

use plotters::style::RGBColor;

/// The leader: dark blue, as the paper draws it.
pub(crate) const LEADER: RGBColor = RGBColor(0x1F, 0x3A, 0x93);

/// Followers, in follower order (cycled past the end).
const FOLLOWERS: [RGBColor; 6] = [
    RGBColor(0xE6, 0x7E, 0x22),
    RGBColor(0x27, 0xAE, 0x60),
    RGBColor(0x8E, 0x44, 0xAD),
    RGBColor(0xC0, 0x39, 0x2B),
    RGBColor(0x16, 0xA0, 0x85),
    RGBColor(0x7F, 0x5A, 0x3C),
];

/// One colour per algorithm in comparisons (cycled past the end).
const ALGORITHMS: [RGBColor; 8] = [
    RGBColor(0x1F, 0x77, 0xB4),
    RGBColor(0xD6, 0x27, 0x28),
    RGBColor(0x2C, 0xA0, 0x2C),
    RGBColor(0xFF, 0x7F, 0x0E),
    RGBColor(0x94, 0x67, 0xBD),
    RGBColor(0x8C, 0x56, 0x4B),
    RGBColor(0xE3, 0x77, 0xC2),
    RGBColor(0x17, 0xBE, 0xCF),
];

/// Obstacle fill.
pub(crate) const OBSTACLE: RGBColor = RGBColor(0xB0, 0xB0, 0xB0);
/// Obstacle outline.
pub(crate) const OBSTACLE_EDGE: RGBColor = RGBColor(0x70, 0x70, 0x70);
/// The goal marker.
pub(crate) const GOAL: RGBColor = RGBColor(0xC6, 0x28, 0x28);
/// Start markers, text.
pub(crate) const INK: RGBColor = RGBColor(0x21, 0x21, 0x21);
/// Grid lines.
pub(crate) const GRID: RGBColor = RGBColor(0xE4, 0xE4, 0xE4);
/// Formation-switch markers.
pub(crate) const SWITCH: RGBColor = RGBColor(0xAD, 0x14, 0x57);

/// Vehicle `id`'s colour (0 is the leader).
pub(crate) fn vehicle(id: usize) -> RGBColor {
    match id {
        0 => LEADER,
        k => FOLLOWERS[(k - 1) % FOLLOWERS.len()],
    }
}

/// The `k`-th algorithm's colour.
pub(crate) fn algorithm(k: usize) -> RGBColor {
    ALGORITHMS[k % ALGORITHMS.len()]
}

/// A behaviour's colour, by its name (`BehaviorKind::name`).
pub(crate) fn behavior(name: &str) -> RGBColor {
    match name {
        "move_to_goal" => RGBColor(0x4C, 0xAF, 0x50),
        "avoid_obstacle" => RGBColor(0xE5, 0x39, 0x35),
        "keep" => RGBColor(0xFF, 0xB3, 0x00),
        "follow" => RGBColor(0x1E, 0x88, 0xE5),
        "reform" => RGBColor(0x8E, 0x24, 0xAA),
        "hold" => RGBColor(0x78, 0x90, 0x9C),
        _ => RGBColor(0x6D, 0x4C, 0x41),
    }
}

/// The colour of the lines joining a formation snapshot, by formation name.
pub(crate) fn formation(name: &str) -> RGBColor {
    match name {
        "triangle" => RGBColor(0x42, 0x42, 0x42),
        "inline" => RGBColor(0xAD, 0x14, 0x57),
        "wedge" => RGBColor(0x00, 0x69, 0x5C),
        _ => RGBColor(0x5D, 0x40, 0x37),
    }
}

/// The lower-case name of a formation kind, as `metrics.json` writes it. Taken through `Debug`
/// so this crate need not name shoal-behavior's type.
pub(crate) fn kind_name(kind: impl std::fmt::Debug) -> String {
    format!("{kind:?}").to_lowercase()
}

/// A vehicle's label in legends and timelines.
pub(crate) fn vehicle_label(id: usize) -> String {
    match id {
        0 => "leader".to_string(),
        k => format!("follower {k}"),
    }
}
