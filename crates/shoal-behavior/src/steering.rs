//! Around obstacles, as the leader and the followers both do it: the paper's sector planner on
//! the full clearance corridor; tight water (the safety distance and a small margin) where that
//! finds nothing or turns far from the goal; the turn the vehicle needs to come round to the
//! chosen heading; and, with no admissible heading it can turn onto, the turn (or, only when
//! every turn would touch, the cut thrust) that keeps farthest from what it knows.

use std::f64::consts::FRAC_PI_2;

use shoal_geom::SectorLayout;
use shoal_geom::{DVec2, Pose, angle_diff, wrap_angle};
use shoal_planner::{LocalPlanner, PlanRequest, SectorTerms};

use crate::Command;
use crate::config::BehaviorParams;
use crate::leader::most_open;
use crate::separation::TurnCheck;
use crate::view::ObstacleView;

/// With no admissible heading, a vehicle keeps steerage unless every turn it could make would
/// bring it this near an obstacle, m (about its own half-length: contact).
const TRAPPED_CONTACT_M: f64 = 1.0;

/// What a vehicle needs to steer round obstacles at one decision.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SteerRequest {
    /// Its pose.
    pub(crate) pose: Pose,
    /// Its speed, m/s (for the turn it can make).
    pub(crate) speed: f64,
    /// The speed it will be commanded, m/s (for the predicted turn).
    pub(crate) command_speed: f64,
    /// Where it would go without obstacles, rad.
    pub(crate) goal_heading: f64,
    /// The safety distance with the full corridor (the leader's enlarged one in the original
    /// formation), m.
    pub(crate) safety: f64,
    /// The safety distance in tight water, m.
    pub(crate) tight_safety: f64,
    /// The sonar's range, m.
    pub(crate) max_range: f64,
    /// The side of the goal heading the vehicle has been avoiding on (+1 port, -1 starboard),
    /// if it has.
    pub(crate) side: Option<f64>,
    /// The way the vehicle turned when it was last trapped, a moment ago (+1 to port, -1 to
    /// starboard of its own heading), if it was.
    pub(crate) trapped_turn: Option<f64>,
    /// The water's velocity over ground as the vehicle estimates it, m/s: predicted turns drift
    /// with it.
    pub(crate) current: DVec2,
}

/// How a vehicle steers around obstacles at one decision.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Steer {
    /// The planner's heading with the full clearance corridor.
    Clear(f64),
    /// The planner's heading with the tight corridor, where no heading keeps the full corridor
    /// or the full corridor's best turns far from the goal.
    Tight(f64),
    /// No heading is admissible even in tight water: the most open sector, slowly, or a stop
    /// where even that sector or the current heading has no room.
    Trapped {
        /// The most open sector's heading, rad.
        heading: f64,
        /// The minimum speed, or 0.
        speed: f64,
    },
}

/// Plans around the `view`'s obstacles for `request` (see the module's description).
pub(crate) fn steer<P: LocalPlanner + ?Sized>(
    planner: &mut P,
    layout: SectorLayout,
    view: &mut ObstacleView,
    params: &BehaviorParams,
    request: &SteerRequest,
    terms_out: &mut Vec<SectorTerms>,
) -> Steer {
    let steer = steer_planned(planner, layout, view, params, request, terms_out);
    if terms_out.is_empty() {
        terms_out.extend_from_slice(planner.sector_terms());
    }
    steer
}

/// [`steer`]; `terms_out` is left empty when the planner's latest terms are the deciding ones.
fn steer_planned<P: LocalPlanner + ?Sized>(
    planner: &mut P,
    layout: SectorLayout,
    view: &mut ObstacleView,
    params: &BehaviorParams,
    request: &SteerRequest,
    terms_out: &mut Vec<SectorTerms>,
) -> Steer {
    terms_out.clear();
    let pose = request.pose;
    let normal = params.corridor_half_width();
    let plan = |view: &mut ObstacleView, planner: &mut P, half_width, safety| {
        let ranges = view.sector_ranges(&layout, &pose, half_width, request.max_range);
        let plan_request = PlanRequest {
            heading: pose.heading,
            goal_heading: request.goal_heading,
            sector_ranges: ranges,
            safety_distance: safety,
        };
        planner.plan(&plan_request)
    };
    let turn_limits = |clearance: f64| {
        let mut limits = params.separation_limits(params.min_speed);
        limits.clearance = clearance;
        limits.current = request.current;
        limits
    };
    let full = plan(view, planner, normal, request.safety);
    // Tight water is looked at when the full corridor finds nothing, or when its best heading
    // turns well away from the goal; it is taken when its own best heading is nearer the goal
    // by more than the detour angle (a passage toward the goal beats going round it; a slightly
    // shorter way past an obstacle does not beat keeping the margin).
    let detour = params.tight_detour_deg.to_radians();
    let deviation = |h: f64| angle_diff(h, request.goal_heading).abs();
    if let Ok(c) = &full
        && deviation(c.heading) <= detour
    {
        let mut turns = TurnCheck::new(&pose, request.speed, view.points(), &turn_limits(normal));
        return match turnable(planner.sector_terms(), &mut turns, request, c.heading) {
            Some(heading) => Steer::Clear(heading),
            None => trapped(planner.sector_terms(), view, request, params),
        };
    }
    if full.is_ok() {
        terms_out.extend_from_slice(planner.sector_terms());
    }
    // In tight water a vehicle cannot turn round: a heading is admissible only with room to
    // stop in beyond the safety distance.
    let tight_admissible = request.tight_safety + params.tight_stop_m;
    let tight = params.tight_corridor(request.tight_safety, view.nearest_distance(pose.position));
    match (full, plan(view, planner, tight, tight_admissible)) {
        (Ok(c), Ok(t)) if deviation(c.heading) <= deviation(t.heading) + detour => {
            let mut turns =
                TurnCheck::new(&pose, request.speed, view.points(), &turn_limits(normal));
            match turnable(terms_out, &mut turns, request, c.heading) {
                Some(heading) => Steer::Clear(heading),
                None => trapped(terms_out, view, request, params),
            }
        }
        (_, Ok(t)) => {
            terms_out.clear();
            let mut turns =
                TurnCheck::new(&pose, request.speed, view.points(), &turn_limits(tight));
            match turnable(planner.sector_terms(), &mut turns, request, t.heading) {
                Some(heading) => Steer::Tight(heading),
                None => trapped(planner.sector_terms(), view, request, params),
            }
        }
        (Ok(c), Err(_)) => {
            let mut turns =
                TurnCheck::new(&pose, request.speed, view.points(), &turn_limits(normal));
            match turnable(terms_out, &mut turns, request, c.heading) {
                Some(heading) => Steer::Clear(heading),
                None => trapped(terms_out, view, request, params),
            }
        }
        (Err(_), Err(_)) => {
            terms_out.clear();
            trapped(planner.sector_terms(), view, request, params)
        }
    }
}

/// A choice on the other side of the goal heading from the one the vehicle has been avoiding
/// on is dropped for the best admissible sector on that side, if that one scores within this
/// much of it (planner score units: about 9 deg of goal deviation with the `Max` normalisation):
/// changing sides at every decision between two nearly equal ways round takes neither, and
/// carries the vehicle straight on into what it is avoiding.
const COMMIT_SCORE: f64 = 0.05;

/// How long the side of an avoidance is remembered, s: past this the vehicle chooses afresh.
const SIDE_MEMORY_S: f64 = 10.0;

/// How long the way a trapped vehicle turned is kept to, s: a few decisions, so that it does
/// not swing its rudder from one side to the other while it has hardly turned.
const TRAPPED_TURN_MEMORY_S: f64 = 5.0;

/// A commanded heading this far off the vehicle's own is a hard turn, rad (40 deg): the rudder
/// is over, and a vehicle trapped just after keeps turning that way unless the other is clearly
/// roomier (reversing the rudder costs seconds it does not have).
const HARD_TURN: f64 = 40.0 * std::f64::consts::PI / 180.0;

/// A turn the other way from the one a trapped vehicle has been making is taken only when its
/// predicted track keeps this much farther from the obstacles, m.
const TRAPPED_TURN_COMMIT_M: f64 = 2.0;

/// The side of its goal heading a vehicle last avoided on (+1 port, -1 starboard), and when;
/// and the way it last turned when trapped, and when.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct SideMemory {
    side: Option<(f64, f64)>,
    trapped_turn: Option<(f64, f64)>,
}

impl SideMemory {
    /// The side, while it is recent enough to keep to ([`SIDE_MEMORY_S`]): the request's `side`.
    pub(crate) fn recent(&self, now: f64) -> Option<f64> {
        self.side
            .filter(|(t, _)| now - t <= SIDE_MEMORY_S)
            .map(|(_, side)| side)
    }

    /// The last side, however long ago.
    pub(crate) fn last(&self) -> Option<f64> {
        self.side.map(|(_, side)| side)
    }

    /// The way the vehicle turned when trapped, if that was a moment ago
    /// ([`TRAPPED_TURN_MEMORY_S`]): the request's `trapped_turn`.
    pub(crate) fn trapped_turn(&self, now: f64) -> Option<f64> {
        self.trapped_turn
            .filter(|(t, _)| now - t <= TRAPPED_TURN_MEMORY_S)
            .map(|(_, turn)| turn)
    }

    /// Remembers, from `now`, the side of the request's goal heading that `steered` went to
    /// (nothing for a heading on the goal heading itself), and the way the vehicle turns when
    /// it is trapped, or turning hard ([`HARD_TURN`]) with steerage (at `steerage_speed` or
    /// more: a slower vehicle hardly turns, so reversing costs it nothing).
    pub(crate) fn note(
        &mut self,
        now: f64,
        request: &SteerRequest,
        steered: Steer,
        steerage_speed: f64,
    ) {
        match steered {
            Steer::Clear(heading) | Steer::Tight(heading) => {
                let side = side_of(heading, request.goal_heading);
                if side != 0.0 {
                    self.side = Some((now, side));
                }
                if request.speed >= steerage_speed
                    && angle_diff(heading, request.pose.heading).abs() >= HARD_TURN
                {
                    self.trapped_turn = Some((now, side_of(heading, request.pose.heading)));
                }
            }
            Steer::Trapped { heading, .. } => {
                let turn = side_of(heading, request.pose.heading);
                if turn != 0.0 {
                    self.trapped_turn = Some((now, turn));
                }
            }
        }
    }
}

/// Which side of the goal heading `heading` lies on: +1 port, -1 starboard, 0 on it (within a
/// degree).
fn side_of(heading: f64, goal_heading: f64) -> f64 {
    let d = angle_diff(heading, goal_heading);
    if d.abs() < 1f64.to_radians() {
        0.0
    } else {
        d.signum()
    }
}

/// `decision`, or the best admissible sector on the vehicle's committed `side` of the goal
/// heading when that scores nearly as well (see [`COMMIT_SCORE`]).
fn committed(terms: &[SectorTerms], request: &SteerRequest, decision: f64) -> f64 {
    let Some(side) = request.side.filter(|s| *s != 0.0) else {
        return decision;
    };
    if side_of(decision, request.goal_heading) != -side {
        return decision;
    }
    let score_of = |h: f64| terms.iter().find(|t| t.heading == h).map(|t| t.score);
    let Some(score) = score_of(decision) else {
        return decision;
    };
    terms
        .iter()
        .filter(|t| t.admissible && side_of(t.heading, request.goal_heading) == side)
        .max_by(|a, b| a.score.total_cmp(&b.score))
        .filter(|t| t.score >= score - COMMIT_SCORE)
        .map_or(decision, |t| t.heading)
}

/// The planner's `decision` heading (kept on the committed side, see [`committed`]), unless
/// the turn the vehicle needs to come round to it would take it inside the corridor; then the
/// best-scoring admissible sector whose turn does not. If no turn keeps the corridor, the
/// heading whose turn keeps farthest from the obstacle points among the admissible ones and a
/// hard turn to either side, or the planner's own where it keeps nearly as far
/// ([`FALLBACK_SLACK_M`]); and `None` when even the farthest would touch
/// ([`TRAPPED_CONTACT_M`]): no heading is a way out the vehicle can turn onto, and it is
/// trapped.
fn turnable(
    terms: &[SectorTerms],
    turns: &mut TurnCheck,
    request: &SteerRequest,
    decision: f64,
) -> Option<f64> {
    let decision = committed(terms, request, decision);
    let mut clear = |heading: f64| {
        turns.clear(Command {
            speed: request.command_speed,
            heading,
        })
    };
    if clear(decision) {
        return Some(decision);
    }
    let mut ranked: Vec<&SectorTerms> = terms.iter().filter(|t| t.admissible).collect();
    ranked.sort_by(|a, b| b.score.total_cmp(&a.score));
    if let Some(h) = ranked.iter().map(|t| t.heading).find(|&h| clear(h)) {
        return Some(h);
    }
    // No admissible heading's turn keeps the corridor: the one whose turn keeps farthest from
    // what the vehicle knows, or the planner's own where it keeps nearly as far.
    let mut least = |heading: f64| {
        turns.least_clearance(Command {
            speed: request.command_speed,
            heading,
        })
    };
    let own = least(decision);
    let mut best = (decision, own);
    // The hard turns either way, beyond the fan: the straight leg after a turn to the fan's
    // edge may run into what a turn with the rudder held over passes.
    let hard = [FRAC_PI_2, -FRAC_PI_2].map(|turn| wrap_angle(request.pose.heading + turn));
    for heading in ranked.iter().map(|t| t.heading).chain(hard) {
        let c = least(heading);
        if c > best.1 {
            best = (heading, c);
        }
    }
    if own >= TRAPPED_CONTACT_M && own >= best.1 - FALLBACK_SLACK_M {
        return Some(decision);
    }
    (best.1 >= TRAPPED_CONTACT_M).then_some(best.0)
}

/// Where no turn keeps the corridor, the planner's own heading is kept over one whose track
/// keeps farther from the obstacles by less than this, m.
const FALLBACK_SLACK_M: f64 = 1.0;

/// The turn check for a trapped vehicle's manoeuvres: each predicted track is judged over the
/// same length of water, as far as the avoidance speed takes the vehicle within the
/// prediction's horizon, and the horizon is stretched so that the minimum speed gets as far.
/// Judged over the same time instead, the slow turn would always look the safer one because
/// it is looked at over less of its path, although it is the wider (a rudder's force goes with
/// the square of the speed) and the vehicle will sail the rest of it. A coasting track that
/// stops, or drifts with the current, is followed over the stretched horizon.
fn whole_track(request: &SteerRequest, view: &ObstacleView, params: &BehaviorParams) -> TurnCheck {
    let mut limits = params.separation_limits(params.min_speed);
    let slowest = params.min_speed.max(MIN_JUDGED_SPEED);
    let fastest = params.avoid_min_speed.max(params.min_speed);
    limits.clear_ahead = fastest * limits.horizon_s;
    limits.horizon_s *= fastest / slowest;
    limits.current = request.current;
    TurnCheck::new(&request.pose, request.speed, view.points(), &limits)
}

/// The slowest speed a trapped manoeuvre's track is stretched for, m/s: a minimum speed near
/// zero would stretch the prediction without bound.
const MIN_JUDGED_SPEED: f64 = 0.25;

/// No admissible heading even in tight water. A vehicle without brakes cannot stop where it
/// is: with the thrust cut it coasts on, straight, for metres, and without steerage. So it keeps
/// way on (its minimum speed, or the avoidance speed where that turns it tighter) and turns hard
/// toward whichever side (or the most open sector) its predicted track keeps farthest from every
/// obstacle it knows, the way it began unless the other keeps clearly farther
/// ([`TRAPPED_TURN_COMMIT_M`]); only when even that track would come within
/// [`TRAPPED_CONTACT_M`] of one does it cut the thrust, the shortest way to lose speed.
fn trapped(
    terms: &[SectorTerms],
    view: &ObstacleView,
    request: &SteerRequest,
    params: &BehaviorParams,
) -> Steer {
    let pose = request.pose;
    let mut turns = whole_track(request, view, params);
    let open = most_open(terms, pose.heading);
    // Each turn at the minimum speed, and at the avoidance speed: a slow vehicle turns wide, so
    // the tighter turn may be the faster one.
    let headings = [
        open,
        wrap_angle(pose.heading - FRAC_PI_2),
        wrap_angle(pose.heading + FRAC_PI_2),
    ];
    let speeds = [
        params.min_speed,
        params.avoid_min_speed.max(params.min_speed),
    ];
    let steerage: [Command; 6] = std::array::from_fn(|i| Command {
        speed: speeds[i / 3],
        heading: headings[i % 3],
    });
    // A turn the way the vehicle has been turning counts as a little clearer: swinging from
    // one side to the other at every decision is no turn at all.
    let kept = |command: &Command| {
        request
            .trapped_turn
            .is_some_and(|turn| side_of(command.heading, pose.heading) == turn)
    };
    // A track that keeps off every obstacle ranks above any that touches, by how far off it
    // keeps; among tracks that touch, the one with the most water before it touches ranks
    // first (the next decisions, and what the sonar sees meanwhile, may still find a way).
    let (best, least, _) = steerage
        .into_iter()
        .map(|command| {
            let least = turns.least_clearance(command);
            let credit = if kept(&command) {
                TRAPPED_TURN_COMMIT_M
            } else {
                0.0
            };
            let keeps = least >= TRAPPED_CONTACT_M;
            let measure = if keeps {
                least
            } else {
                turns.room(command, TRAPPED_CONTACT_M)
            };
            (command, least, (keeps, measure + credit))
        })
        .fold(
            (steerage[0], f64::NEG_INFINITY, (false, f64::NEG_INFINITY)),
            |best, c| {
                if (c.2.0 && !best.2.0) || (c.2.0 == best.2.0 && c.2.1 > best.2.1) {
                    c
                } else {
                    best
                }
            },
        );
    // Only when even the best turn would touch is cutting the thrust weighed (the vehicle
    // coasts on, turning less and less as it slows), and taken if its track keeps farther off.
    let coast = Command {
        speed: 0.0,
        heading: best.heading,
    };
    let Command { heading, speed } =
        if least < TRAPPED_CONTACT_M && turns.least_clearance(coast) > least {
            coast
        } else {
            best
        };
    Steer::Trapped { heading, speed }
}

/// `decision` with its heading kept off the perceived hulls ([`clear_of_hulls`]) while it
/// commands way on: what every pilot of the proposed method applies last.
pub(crate) fn guarded(
    mut decision: crate::Decision,
    observation: &crate::Observation<'_>,
    safety: f64,
) -> crate::Decision {
    if decision.command.speed > 0.0 {
        decision.command.heading = clear_of_hulls(
            observation.pose.position,
            decision.command.heading,
            observation.hulls,
            safety,
        );
    }
    decision
}

/// `decision`, unless the sonar is blind ([`shoal_geom::Scan::blind`]): then the vehicle does
/// not go on into water it cannot see, it stops and holds its heading until the sonar sees
/// again (what it remembers still counts for everything else). An arrived or failed vehicle
/// keeps its status; any other waits.
pub(crate) fn halted_if_blind(
    decision: crate::Decision,
    observation: &crate::Observation<'_>,
) -> crate::Decision {
    use crate::PilotStatus;
    if !observation.scan.blind {
        return decision;
    }
    crate::Decision {
        command: crate::Command {
            speed: 0.0,
            heading: observation.pose.heading,
        },
        behavior: crate::BehaviorKind::Hold,
        status: match decision.status {
            status @ (PilotStatus::Arrived | PilotStatus::Failed(_)) => status,
            _ => PilotStatus::Waiting,
        },
        formation: decision.formation,
    }
}

/// Steps, rad, in which a commanded heading is moved off a hull (5 deg).
const CLEAR_STEP: f64 = 5.0 * std::f64::consts::PI / 180.0;

/// The commanded heading, or the heading nearest it (in 5 deg steps, either side) along which no
/// perceived hull lies within `safety` of `position`: safety before everything else, a vehicle is
/// never pointed at an obstacle it knows is nearer than its safety distance. A turn chosen for
/// its predicted track (hard over, toward the roomier side) may set a heading that points at a
/// hull the turn itself passes inside of; with the rudder hard over either way, the nearest
/// clear heading on the way makes the same turn. Where every heading meets a hull (boxed in),
/// the command stands.
fn clear_of_hulls(position: DVec2, heading: f64, hulls: &[shoal_geom::Hull], safety: f64) -> f64 {
    let blocked = |h: f64| shoal_geom::range_along(position, h, hulls, safety).is_some();
    if !blocked(heading) {
        return heading;
    }
    let steps = (std::f64::consts::PI / CLEAR_STEP).round() as usize;
    for k in 1..=steps {
        for side in [1.0, -1.0] {
            let candidate = wrap_angle(heading + side * k as f64 * CLEAR_STEP);
            if !blocked(candidate) {
                return candidate;
            }
        }
    }
    heading
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::{ScriptedScan, p};
    use shoal_geom::Obstacle;

    /// A vehicle heading east at 1 m/s toward a long wall 14 m ahead, turned `tilt` radians
    /// counter-clockwise (positive: its starboard end farther off): whichever way it turns, it
    /// is trapped.
    fn trapped_before_wall(tilt: f64, trapped_turn: Option<f64>) -> f64 {
        let wall = Obstacle::rect(p(15.0, 0.0), p(1.0, 60.0), tilt).expect("rect");
        match trapped_east_toward(wall, 1.0, trapped_turn) {
            Steer::Trapped { heading, .. } => side_of(heading, 0.0),
            other => panic!("{other:?}"),
        }
    }

    /// What [`trapped`] commands a vehicle at the origin heading east at `speed` (the goal
    /// east too) that has pinged `obstacle` once with a 60 m, 64-sector sonar.
    fn trapped_east_toward(obstacle: Obstacle, speed: f64, trapped_turn: Option<f64>) -> Steer {
        let params = BehaviorParams::default();
        let mut sonar = ScriptedScan::new(vec![obstacle], 60.0, 64);
        let pose = Pose::new(p(0.0, 0.0), 0.0);
        let (scan, hulls) = sonar.ping(0.0, &pose, &[]);
        let mut view = ObstacleView::default();
        view.update(&scan, &hulls, &[], 100.0);
        let request = SteerRequest {
            pose,
            speed,
            command_speed: speed,
            goal_heading: 0.0,
            safety: params.obstacle_safety,
            tight_safety: params.obstacle_safety,
            max_range: 60.0,
            side: None,
            trapped_turn,
            current: DVec2::ZERO,
        };
        trapped(&[], &view, &request, &params)
    }

    /// A trapped vehicle judges its turns over the same length of water: creeping at 0.6 m/s
    /// toward a long wall 30 m ahead, the turn at the minimum speed (0.5 m/s) is the wider one
    /// and runs nearer the wall over 25 m of track than the turn at the avoidance speed, so the
    /// avoidance speed is chosen. Judged over the same 25 s instead, the slow turn covered half
    /// the water, looked the safer, and was chosen (in dense clutter, leaders crept at 0.5 m/s
    /// into cylinders seen dead ahead).
    #[test]
    fn a_trapped_vehicle_judges_its_turns_over_the_same_length_of_water() {
        let params = BehaviorParams::default();
        let wall = Obstacle::rect(p(31.0, 0.0), p(1.0, 80.0), 0.0).expect("rect");
        match trapped_east_toward(wall, 0.6, None) {
            Steer::Trapped { heading, speed } => {
                assert_eq!(
                    speed,
                    params.avoid_min_speed,
                    "heading {}",
                    heading.to_degrees()
                );
                assert!(angle_diff(heading, 0.0).abs() > 1.0, "a turn: {heading}");
            }
            other => panic!("{other:?}"),
        }
    }

    /// Where no admissible heading's turn keeps the corridor, a hard turn beyond the fan is
    /// weighed with them: heading east at 1.5 m/s with obstacles dead ahead and where the
    /// straight leg after a turn to 20 degrees to starboard runs, a turn with the rudder held
    /// over passes them (before, every admissible heading came within a metre and the vehicle was
    /// trapped; in dense clutter leaders took tracks predicted 2-5 m from a cylinder).
    #[test]
    fn a_hard_turn_is_weighed_where_no_admissible_turn_keeps_the_corridor() {
        let params = BehaviorParams::default();
        let pose = Pose::new(p(0.0, 0.0), 0.0);
        let mut points = Vec::new();
        for i in 0..8 {
            let a = f64::from(i) * std::f64::consts::TAU / 8.0;
            points.push(p(15.0 + a.cos(), a.sin()));
            points.push(p(20.5 + a.cos(), -5.9 + a.sin()));
        }
        let term = |deg: f64, score: f64| SectorTerms {
            heading: deg.to_radians(),
            range: 60.0,
            goal: 0.0,
            dist: 0.0,
            goal_norm: 0.0,
            dist_norm: 0.0,
            score,
            admissible: true,
        };
        let terms = [term(0.0, 1.0), term(-20.0, 0.5)];
        let request = SteerRequest {
            pose,
            speed: 1.5,
            command_speed: 1.5,
            goal_heading: 0.0,
            safety: params.obstacle_safety,
            tight_safety: params.obstacle_safety,
            max_range: 60.0,
            side: None,
            trapped_turn: None,
            current: DVec2::ZERO,
        };
        let mut limits = params.separation_limits(params.min_speed);
        limits.clearance = params.corridor_half_width();
        let mut turns = TurnCheck::new(&pose, request.speed, &points, &limits);
        for t in &terms {
            let least = turns.least_clearance(Command {
                speed: 1.5,
                heading: t.heading,
            });
            assert!(least < TRAPPED_CONTACT_M, "{}: {least}", t.heading);
        }
        let chosen = turnable(&terms, &mut turns, &request, 0.0).expect("a way out");
        assert!(
            (chosen.abs() - FRAC_PI_2).abs() < 1e-9,
            "{}",
            chosen.to_degrees()
        );
    }

    /// A hard turn (the rudder over) is remembered as the way the vehicle is turning, so that,
    /// trapped a moment later, it keeps to it (a follower catching up at 2.5 m/s, trapped in
    /// the middle of a hard turn to starboard, reversed its rudder to port and ran into the
    /// cylinder it had been turning away from); a small correction is not.
    #[test]
    fn a_hard_turn_is_kept_to_when_trapped_just_after() {
        let request = |heading_deg: f64| SteerRequest {
            pose: Pose::new(p(0.0, 0.0), heading_deg.to_radians()),
            speed: 2.5,
            command_speed: 2.5,
            goal_heading: 0.0,
            safety: 10.0,
            tight_safety: 10.0,
            max_range: 60.0,
            side: None,
            trapped_turn: None,
            current: DVec2::ZERO,
        };
        let steerage = BehaviorParams::default().steerage_speed;
        let mut memory = SideMemory::default();
        memory.note(
            0.0,
            &request(0.0),
            Steer::Clear(10f64.to_radians()),
            steerage,
        );
        assert_eq!(memory.trapped_turn(0.5), None);
        memory.note(
            1.0,
            &request(0.0),
            Steer::Clear((-60f64).to_radians()),
            steerage,
        );
        assert_eq!(memory.trapped_turn(1.5), Some(-1.0));
        memory.note(
            2.0,
            &request(30.0),
            Steer::Tight(80f64.to_radians()),
            steerage,
        );
        assert_eq!(memory.trapped_turn(2.5), Some(1.0));
        assert_eq!(memory.trapped_turn(2.0 + 2.0 * TRAPPED_TURN_MEMORY_S), None);
        // Without steerage a hard turn is no turn yet.
        let slow = SteerRequest {
            speed: 0.5 * steerage,
            ..request(0.0)
        };
        let mut memory = SideMemory::default();
        memory.note(0.0, &slow, Steer::Clear((-60f64).to_radians()), steerage);
        assert_eq!(memory.trapped_turn(0.5), None);
    }

    /// A trapped vehicle keeps turning the way it began (it used to swing its rudder from one
    /// side to the other at every decision and ran straight on into the wall): square to a
    /// wall, and with a little more room the other way, it turns the way it has been turning;
    /// only a clearly roomier side ([`TRAPPED_TURN_COMMIT_M`]) makes it change.
    #[test]
    fn a_trapped_vehicle_keeps_to_its_turn_unless_the_other_way_is_clearly_roomier() {
        let tilted = |deg: f64, turn| trapped_before_wall(deg.to_radians(), turn);
        for turn in [1.0, -1.0] {
            assert_eq!(
                tilted(0.0, Some(turn)),
                turn,
                "square to the wall, kept {turn}"
            );
        }
        // Tilted 10 degrees, the turn to starboard keeps about 0.5 m farther from the wall: a
        // fresh choice, but not reason enough to give up a turn to port.
        assert_eq!(tilted(10.0, None), -1.0);
        assert_eq!(tilted(10.0, Some(1.0)), 1.0);
        // Tilted 40 degrees, it is clearly roomier: the turn to port is given up.
        assert_eq!(tilted(40.0, Some(1.0)), -1.0);
    }
}
