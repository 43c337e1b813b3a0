//! Path smoothing by shortcutting: from a state of the path, the control grid is
//! re-run as a pursuit of a reference — each step drives toward the first reference
//! point more than a lookahead away — until the goal region is reached. A new tail
//! that is valid at every step and cheaper than the old one, by the chosen `Cost`,
//! replaces it: the result is never worse than the input.
//!
//! The first reference is a route through free space (A* on a grid, pulled taut),
//! which may go round obstacles the other way than the tree did. Then two references
//! alternate: the path's own positions, and the path pulled taut (each waypoint the
//! farthest later path point in line of sight, so the wiggles of the tree branch are
//! gone before the pursuit starts).
//!
//! Every state of the result is reached from the one before by one control step of
//! the model, so every limit (speeds, accelerations) holds as it does for planned
//! paths, and every arc is checked by the same validity check. The goal's heading,
//! speed and turn-rate tolerances are honoured: the pursuit must end inside the region,
//! which a goal at rest it reaches by braking into it (`braking::braking_into`).

mod certify;
mod profile;
mod route;
mod track;

pub use certify::certify;

use crate::braking::{brakes_safely, braking_into};
use crate::controls::GridControls;
use crate::cost::Cost;
use crate::extend::{cheapest, ranked, CostWeights};
use crate::model::Propagator;
use crate::problem::GoalRegion;
use crate::robot::State;
use crate::validity::Validity;
use profile::{speed_profile, Capped};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use route::{around, shortest_route};
use std::time::{Duration, Instant};

/// Attempts cycle through (pursue the taut path?, lookahead in steps of v_max·dt, track
/// the speed profile?): the taut path gains most where it succeeds, short lookaheads
/// succeed most often, and tracking (`track`, for the duration objective) keeps the
/// heading from swinging where the nearest-end choice cannot.
const SCHEDULE: [(bool, f64, bool); 8] = [
    (true, 1.5, true),
    (true, 1.5, false),
    (true, 1.0, true),
    (false, 1.5, false),
    (true, 1.0, false),
    (false, 1.5, true),
    (true, 2.0, false),
    (false, 1.0, false),
];

/// (lookahead in steps of v_max·dt, track?) of the pursuits of the route through free
/// space, in turn until one reaches the goal cheaper (`route_attempt`).
const ROUTE_PURSUITS: [(f64, bool); 3] = [(1.5, true), (1.5, false), (1.0, false)];

/// Seconds of look-ahead per unit of speed, over the model's agility in steps: a robot
/// that needs twenty steps to change its turn rate looks ten steps' travel ahead.
const LOOK_TIME: f64 = 0.5;

/// What one pursuit follows: the reference points, the lookahead, and whether it tracks
/// the speed profile (`track`) or takes the Extend's cheapest control.
struct Attempt<'r> {
    reference: &'r [[f64; 2]],
    lookahead: f64,
    track: bool,
}

/// Turns in place one attempt may make to get unstuck.
const MAX_SPINS: usize = 6;

/// How hard the smoother tries.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SmoothOptions {
    /// Shortcut attempts.
    pub attempts: usize,
    /// Wall-time cap in seconds.
    pub time_limit: f64,
    /// Control grid of the pursuit: a coarse one makes more attempts fit a budget, and
    /// more attempts shorten a path more than finer steps within each.
    pub n_v: usize,
    pub n_omega: usize,
    pub seed: u64,
    /// What "better" means.
    pub cost: Cost,
}

impl Default for SmoothOptions {
    fn default() -> Self {
        SmoothOptions {
            attempts: 60,
            time_limit: 1.0,
            n_v: 3,
            n_omega: 5,
            seed: 0,
            cost: Cost::default(),
        }
    }
}

/// Summed |Δω| between consecutive edges: how much the path wiggles.
pub fn turn_variation(path: &[State]) -> f64 {
    path.windows(2)
        .skip(1)
        .map(|w| (w[1].omega - w[0].omega).abs())
        .sum()
}

/// The points `p` pulled taut: from each waypoint, the farthest later point
/// whose segment the footprint sweeps freely (found by galloping, then bisecting),
/// re-sampled every `spacing` so a pursuit can look ahead along it. A segment keeps
/// `margin` from the walls, or as much as the path it replaces kept: hugging a corner
/// would leave the pursuit, which cuts corners by its lookahead, no way round it.
/// None when `deadline` passes first.
fn pulled<V: Validity>(
    valid: &V,
    p: &[[f64; 2]],
    spacing: f64,
    margin: f64,
    deadline: Instant,
) -> Option<Vec<[f64; 2]>> {
    let room: Vec<f64> = p.iter().map(|&q| valid.clearance_bound(q)).collect();
    let last = p.len() - 1;
    let mut waypoints = vec![p[0]];
    let mut i = 0;
    while i < last {
        if Instant::now() >= deadline {
            return None;
        }
        let free = |j: usize| {
            let need = room[i..=j].iter().fold(margin, |m, &r| m.min(r));
            let (a, b) = (p[i], p[j]);
            let n = ((b[0] - a[0]).hypot(b[1] - a[1]) / spacing).ceil() as usize;
            (1..n).all(|k| {
                let t = k as f64 / n as f64;
                valid.clearance_bound([a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]) >= need
            }) && valid.segment_free(a, b)
        };
        let (mut good, mut step) = (i + 1, 1);
        while good + step <= last && free(good + step) {
            good += step;
            step *= 2;
        }
        let mut bad = (good + step).min(last + 1);
        while bad - good > 1 {
            let mid = (good + bad) / 2;
            if free(mid) {
                good = mid;
            } else {
                bad = mid;
            }
        }
        waypoints.push(p[good]);
        i = good;
    }
    let mut dense = vec![waypoints[0]];
    for w in waypoints.windows(2) {
        let d = (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]);
        let n = (d / spacing).ceil().max(1.0) as usize;
        dense.extend((1..=n).map(|k| {
            let t = k as f64 / n as f64;
            [
                w[0][0] + t * (w[1][0] - w[0][0]),
                w[0][1] + t * (w[1][1] - w[0][1]),
            ]
        }));
    }
    Some(dense)
}

/// The reference point nearest `p`, searching forward from `from` while points get nearer.
fn nearest_ahead(reference: &[[f64; 2]], from: usize, p: [f64; 2]) -> usize {
    let gap = |q: [f64; 2]| (q[0] - p[0]).hypot(q[1] - p[1]);
    let mut i = from;
    while i + 1 < reference.len() && gap(reference[i + 1]) <= gap(reference[i]) {
        i += 1;
    }
    i
}

fn positions(path: &[State]) -> Vec<[f64; 2]> {
    path.iter().map(State::position).collect()
}

/// The grid, weights and scratch space one smoothing run shares between attempts.
struct Pursuit<'a, P, V> {
    model: &'a P,
    valid: &'a V,
    goal: &'a GoalRegion,
    grid: GridControls,
    /// The same grid with its turns in place, for when nothing else is admissible.
    spin_grid: GridControls,
    /// Turns in place the current attempt may still make (an attempt that keeps
    /// needing them is going nowhere).
    spins_left: usize,
    weights: CostWeights,
    candidates: Vec<(f64, State)>,
    braking: Vec<State>,
    checks: u64,
    /// The robot can stand still (else it never brakes to rest and is not filtered).
    stoppable: bool,
    cost: Cost,
    deadline: Instant,
}

impl<'a, P: Propagator, V: Validity> Pursuit<'a, P, V> {
    /// A pursuit with `options`' control grid from paths starting at `start`, its cost's
    /// distances in steps (its targets are a few steps ahead), until `options`' time
    /// limit after `started`.
    fn new(
        model: &'a P,
        valid: &'a V,
        goal: &'a GoalRegion,
        start: State,
        options: &SmoothOptions,
        started: Instant,
    ) -> Self {
        let reach = model.max_speed() * model.dt();
        Pursuit {
            model,
            valid,
            goal,
            grid: GridControls::new(options.n_v, options.n_omega, true),
            spin_grid: GridControls::new(options.n_v, options.n_omega, false),
            spins_left: 0,
            weights: CostWeights {
                w1: 1.0,
                w2: 0.3,
                inv_scale: 1.0 / reach,
            },
            candidates: Vec::new(),
            braking: Vec::new(),
            checks: 0,
            stoppable: model.may_stand_still(&State {
                v: 0.0,
                omega: 0.0,
                ..start
            }),
            cost: options.cost,
            deadline: started + Duration::from_secs_f64(options.time_limit.max(0.0)),
        }
    }

    /// The cheapest admissible candidate after the cheapest (which was not); a turn in
    /// place only when nothing that moves is admissible.
    fn fallback<R: Rng>(
        &mut self,
        rng: &mut R,
        at: &State,
        target: [f64; 2],
        cap: f64,
    ) -> Option<State> {
        let mut out = std::mem::take(&mut self.candidates);
        let mut found = None;
        for spin in [false, true] {
            if spin && self.spins_left == 0 {
                break;
            }
            let grid = if spin {
                &mut self.spin_grid
            } else {
                &mut self.grid
            };
            let capped = Capped {
                model: self.model,
                cap,
            };
            ranked(&capped, grid, rng, at, target, &self.weights, &mut out);
            found = self.first_admissible(at, &out, usize::from(!spin), |c| !spin || c.v == 0.0);
            if found.is_some() {
                self.spins_left -= usize::from(spin);
                break;
            }
        }
        self.candidates = out;
        found
    }

    /// The best-tracking admissible candidate (`track`) below the speed `cap`.
    fn tracked<R: Rng>(
        &mut self,
        rng: &mut R,
        at: &State,
        target: [f64; 2],
        cap: f64,
    ) -> Option<State> {
        let mut out = std::mem::take(&mut self.candidates);
        let capped = Capped {
            model: self.model,
            cap,
        };
        track::ranked(&capped, &mut self.grid, rng, at, target, &mut out);
        let found = self.first_admissible(at, &out, 0, |_| true);
        self.candidates = out;
        found
    }

    /// Pursuits draw their speeds below the reference's speed profile (`profile`) for the
    /// duration objective: at full speed they overshoot every corner under tight
    /// accelerations.
    fn timed(&self) -> bool {
        self.cost.objective == crate::cost::Objective::Duration
    }

    /// The first of the candidates `out` after `skip` that `keep` takes and that is
    /// admissible, looked at while the deadline lasts (a state pressed against a wall
    /// fails every candidate).
    fn first_admissible(
        &mut self,
        at: &State,
        out: &[(f64, State)],
        skip: usize,
        keep: impl Fn(&State) -> bool,
    ) -> Option<State> {
        let deadline = self.deadline;
        out.iter()
            .skip(skip)
            .map(|c| c.1)
            .take_while(|_| Instant::now() < deadline)
            .find(|c| keep(c) && self.admissible(at, c))
    }

    /// The step is free and its end can still brake to rest.
    fn admissible(&mut self, from: &State, to: &State) -> bool {
        self.valid.arc_free(from, to, self.model.dt())
            && (!self.stoppable
                || brakes_safely(
                    self.model,
                    self.valid,
                    to,
                    &mut self.braking,
                    &mut self.checks,
                ))
    }

    /// The states after `from` of a pursuit of `attempt`'s reference that reaches the
    /// goal for less than `budget` cost; None when it collides, stalls or runs out of
    /// budget.
    fn run<R: Rng>(
        &mut self,
        rng: &mut R,
        from: State,
        attempt: &Attempt<'_>,
        budget: f64,
        max_steps: usize,
    ) -> Option<Vec<State>> {
        let (reference, lookahead) = (attempt.reference, attempt.lookahead);
        let dt = self.model.dt();
        let mut tail: Vec<State> = Vec::with_capacity(max_steps.min(1024));
        let mut at = from;
        let (mut k, mut near) = (0, 0); // the target, and the reference point nearest
        let mut spent = 0.0;
        let max_speed = self.model.max_speed();
        self.spins_left = MAX_SPINS;
        let profile = self.timed().then(|| {
            // The goal's speed from the first reference point inside the goal disk on.
            let inside = reference
                .iter()
                .position(|&p| self.goal.distance(p) == 0.0)
                .unwrap_or(reference.len() - 1);
            let end = (inside, self.goal.speed.unwrap_or(max_speed));
            speed_profile(self.model, reference, lookahead, from.v, end)
        });
        // Under tight accelerations a turn takes many steps to build up and unwind: the
        // faster the pursuer, the farther ahead it looks.
        let look_time = LOOK_TIME * dt / self.model.agility().max(f64::EPSILON);
        for _ in 0..max_steps {
            if Instant::now() >= self.deadline {
                return None;
            }
            // The first reference point beyond the lookahead and past the nearest one,
            // never going back.
            near = nearest_ahead(reference, near, at.position());
            let ahead = lookahead + at.v.abs() * look_time;
            while k + 1 < reference.len()
                && (k <= near || (reference[k][0] - at.x).hypot(reference[k][1] - at.y) < ahead)
            {
                k += 1;
            }
            let target = if k + 1 >= reference.len() {
                self.goal.centre
            } else {
                reference[k]
            };
            // The profile's speed at the next reference point (half a step ahead at
            // full speed): its backward pass already brakes for what lies beyond.
            let cap = profile
                .as_ref()
                .map_or(f64::INFINITY, |caps| caps[(near + 1).min(caps.len() - 1)]);
            let next = if attempt.track && profile.is_some() {
                self.tracked(rng, &at, target, cap)?
            } else {
                self.greedy(rng, &at, target, cap)?
            };
            spent += self.cost.edge(&at, &next, dt);
            // The goal is at least its distance away: stop as soon as no cheaper is possible.
            let to_goal = self.goal.distance(next.position());
            if spent + self.cost.lower_bound(to_goal, max_speed) >= budget - 1e-9 {
                return None;
            }
            tail.push(next);
            at = next;
            if self.goal.contains(&next) {
                return Some(tail);
            }
            if let Some(braked) = self.braked_into_goal(&next, budget - spent) {
                tail.extend_from_slice(braked);
                return Some(tail);
            }
        }
        None
    }

    /// A goal at rest is reached by braking into it, as the planners do: the braking
    /// from `s` when it ends in the goal for less than `budget`.
    fn braked_into_goal(&mut self, s: &State, budget: f64) -> Option<&[State]> {
        if !self.stoppable {
            return None;
        }
        let (model, valid, goal) = (self.model, self.valid, self.goal);
        let k = braking_into(model, valid, goal, s, &mut self.braking, &mut self.checks)?;
        let braked = self.cost.chain(s, &self.braking[..k], model.dt());
        (braked < budget - 1e-9).then_some(&self.braking[..k])
    }

    /// The cheapest control below `cap` by the Extend's cost toward `target`; the
    /// others in cost order only when it collides or leads where braking cannot avoid a
    /// wall (the pursuit would get stuck).
    fn greedy<R: Rng>(
        &mut self,
        rng: &mut R,
        at: &State,
        target: [f64; 2],
        cap: f64,
    ) -> Option<State> {
        let capped = Capped {
            model: self.model,
            cap,
        };
        let first = cheapest(&capped, &mut self.grid, rng, at, target, &self.weights);
        if self.admissible(at, &first) {
            Some(first)
        } else {
            self.fallback(rng, at, target, cap)
        }
    }
}

/// A pursuit from `path`'s start of the route through free space around it, pulled taut:
/// it may go round an obstacle the other way than the tree did, which no shortcut of the
/// path can. The states after the start when it reaches the goal cheaper than `path`.
fn route_attempt<P: Propagator, V: Validity, R: Rng>(
    pursuit: &mut Pursuit<'_, P, V>,
    rng: &mut R,
    path: &[State],
    reach: f64,
) -> Option<Vec<State>> {
    let (valid, goal, deadline) = (pursuit.valid, pursuit.goal, pursuit.deadline);
    // The search gets at most half the time left, so that a failed one leaves the rest
    // to shortcuts.
    let now = Instant::now();
    let half = now + deadline.saturating_duration_since(now) / 2;
    let ends = [path[0].position(), goal.centre];
    let region = around(path, goal.centre, 2.0 * reach);
    let route = shortest_route(valid, region, ends, reach, 0.5 * reach, half)
        .and_then(|r| pulled(valid, &r, 0.5 * reach, reach, deadline))?;
    let old = pursuit.cost.of_path(path, pursuit.model.dt());
    let max_steps = 2 * path.len() + 10;
    ROUTE_PURSUITS.iter().find_map(|&(steps, track)| {
        let attempt = Attempt {
            reference: &route,
            lookahead: reach * steps,
            track,
        };
        pursuit.run(rng, path[0], &attempt, old, max_steps)
    })
}

/// A cheaper path (by `options.cost`) with the same start that still ends in `goal`;
/// `path` itself when no shortcut is found. `path` must be a valid path of one-step edges.
pub fn shortcut<P: Propagator, V: Validity>(
    model: &P,
    valid: &V,
    goal: &GoalRegion,
    path: &[State],
    options: &SmoothOptions,
) -> Vec<State> {
    let started = Instant::now();
    let mut best: Vec<State> = path.to_vec();
    if best.len() < 3 || !goal.contains(best.last().expect("non-empty")) {
        return best;
    }
    let reach = model.max_speed() * model.dt();
    let mut rng = ChaCha8Rng::seed_from_u64(options.seed);
    let mut pursuit = Pursuit::new(model, valid, goal, best[0], options, started);
    // First the route through free space (it does not count as an attempt): it is the
    // one attempt that can go round an obstacle the other way, and a fast plan's budget
    // may be spent before it if shortcuts come first.
    if options.attempts > 0 && Instant::now() < pursuit.deadline {
        if let Some(tail) = route_attempt(&mut pursuit, &mut rng, &best, reach) {
            best.truncate(1);
            best.extend(tail);
        }
    }
    shortcuts(&mut pursuit, &mut rng, &mut best, options.attempts, reach);
    best
}

/// `attempts` shortcuts of `best` in turn, the first few from its start, later ones from
/// a random state of it, pursuing the references of `SCHEDULE`: one that reaches the goal
/// cheaper replaces the tail after the state it started from.
fn shortcuts<P: Propagator, V: Validity, R: Rng>(
    pursuit: &mut Pursuit<'_, P, V>,
    rng: &mut R,
    best: &mut Vec<State>,
    attempts: usize,
    reach: f64,
) {
    let dt = pursuit.model.dt();
    let mut taut: Option<Vec<[f64; 2]>> = None; // pulled from best[0], until best changes
    for attempt in 0..attempts {
        if Instant::now() >= pursuit.deadline {
            break;
        }
        if best.len() < 3 {
            break; // a start and one step: nothing left to shortcut
        }
        // The first attempts start at the beginning; later ones anywhere.
        let i = if attempt < 3 {
            0
        } else {
            rng.random_range(0..best.len() - 2)
        };
        let (use_taut, steps, track) = SCHEDULE[attempt % SCHEDULE.len()];
        if track && !pursuit.timed() {
            continue; // the same pursuit as its untracked neighbour
        }
        let lookahead = reach * steps;
        let Some(reference) = reference(pursuit, best, i, use_taut, reach, &mut taut) else {
            break;
        };
        let old = pursuit.cost.of_path(&best[i..], dt);
        let max_steps = 2 * (best.len() - i) + 10;
        let attempt = Attempt {
            reference: &reference,
            lookahead,
            track,
        };
        if let Some(tail) = pursuit.run(rng, best[i], &attempt, old, max_steps) {
            best.truncate(i + 1);
            best.extend(tail);
            taut = None;
        }
    }
}

/// What a shortcut from `best[i]` pursues: the path's own positions from there, or with
/// `use_taut` the path pulled taut from there (from the start, the one in `taut`, pulled
/// when there is none). None when the deadline passes while pulling.
fn reference<P, V: Validity>(
    pursuit: &Pursuit<'_, P, V>,
    best: &[State],
    i: usize,
    use_taut: bool,
    reach: f64,
    taut: &mut Option<Vec<[f64; 2]>>,
) -> Option<Vec<[f64; 2]>> {
    let (valid, deadline) = (pursuit.valid, pursuit.deadline);
    if !use_taut {
        Some(best[i..].iter().map(State::position).collect())
    } else if i == 0 {
        if taut.is_none() {
            *taut = pulled(valid, &positions(best), 0.5 * reach, reach, deadline);
        }
        taut.clone()
    } else {
        pulled(valid, &positions(&best[i..]), 0.5 * reach, reach, deadline)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cost::{measure, Objective};
    use crate::model::Unicycle;
    use crate::robot::{Footprint, Robot, BUNDLED_LIMITS};
    use crate::validity::WorldValidity;
    use crate::world::{Shapes, World};

    #[test]
    fn a_wiggly_path_gets_shorter_and_stays_one_step_a_state() {
        smooths_a_wiggle(BUNDLED_LIMITS);
    }

    #[test]
    fn a_robot_that_never_stops_is_smoothed_too() {
        // v_min > 0: no braking to rest exists, so none may be asked of the pursuit.
        smooths_a_wiggle(crate::robot::Limits {
            v_min: 2.0,
            ..BUNDLED_LIMITS
        });
    }

    #[test]
    fn a_goal_at_rest_is_reached_by_braking_into_it() {
        // Slow braking (12 px/s in 6 steps): a pursuit reaching the goal at speed overshoots.
        let limits = crate::robot::Limits {
            a_v: 4.0,
            ..BUNDLED_LIMITS
        };
        smooths_a_wiggle_into(limits, Some(0.5));
    }

    fn smooths_a_wiggle(limits: crate::robot::Limits) {
        smooths_a_wiggle_into(limits, None);
    }

    /// A zig-zag path, braked to rest at its end when the goal asks for a `speed` at most.
    fn smooths_a_wiggle_into(limits: crate::robot::Limits, speed: Option<f64>) {
        let world = World::new([0.0, 0.0, 400.0, 300.0], None, &Shapes::default()).unwrap();
        let robot = Robot::new(Footprint::Disk { radius: 4.0 }, limits).unwrap();
        let model = Unicycle { limits };
        let valid = WorldValidity {
            world: &world,
            robot: &robot,
        };
        // Zig-zag at full turn rate from (20, 50) eastward.
        let mut path = vec![State::new(20.0, 150.0, 0.0, 0.0, 0.0)];
        for k in 0..40 {
            let last = *path.last().unwrap();
            let omega: f64 = if k < 2 || ((k - 2) / 4) % 2 == 1 {
                0.7
            } else {
                -0.7
            };
            let v = (last.v + limits.a_v * limits.dt).min(12.0);
            let dw = limits.a_omega * limits.dt;
            let omega = omega.clamp(last.omega - dw, last.omega + dw);
            path.push(model.propagate(&last, v, omega));
        }
        while speed.is_some() && path.last().unwrap().v > 0.0 {
            let last = *path.last().unwrap();
            let v = (last.v - limits.a_v * limits.dt).max(0.0);
            path.push(model.propagate(&last, v, 0.0));
        }
        let end = *path.last().unwrap();
        let goal = GoalRegion {
            speed,
            ..GoalRegion::disk([end.x, end.y], 10.0)
        };
        assert!(goal.contains(&end));
        let lengthwise = SmoothOptions {
            cost: Cost {
                objective: Objective::Length,
                effort_weight: 0.0,
            },
            ..SmoothOptions::default()
        };
        let shorter = shortcut(&model, &valid, &goal, &path, &lengthwise);
        // The wiggle is 9 % longer than the straight line; stopping in the goal leaves less.
        let bound = if speed.is_some() { 0.95 } else { 0.9 };
        let (old, dt) = (measure(&path, 0.5), limits.dt);
        assert!(measure(&shorter, dt).length < bound * old.length);
        // The default objective: the path driven at up to v_max, not 12, takes less time.
        let quicker = shortcut(&model, &valid, &goal, &path, &SmoothOptions::default());
        assert!(
            measure(&quicker, dt).duration < 0.8 * old.duration,
            "{} vs {}",
            measure(&quicker, dt).duration,
            old.duration
        );
        for out in [shorter, quicker] {
            assert_eq!(out[0], path[0]);
            assert!(goal.contains(out.last().unwrap()));
            for w in out.windows(2) {
                let again = model.propagate(&w[0], w[1].v, w[1].omega);
                assert!((again.x - w[1].x).abs() < 1e-9 && (again.y - w[1].y).abs() < 1e-9);
                let win = model.window(&w[0]);
                assert!(w[1].v >= win.v[0] - 1e-12 && w[1].v <= win.v[1] + 1e-12);
                assert!(w[1].omega >= win.turn[0] - 1e-12 && w[1].omega <= win.turn[1] + 1e-12);
                assert!(valid.arc_free(&w[0], &w[1], 0.5));
            }
        }
    }

    /// A 300 x 300 map with these walls, and the bundled disk robot.
    pub(super) fn walled(rectangles: &[[f64; 4]]) -> (World, Robot) {
        let shapes = Shapes {
            rectangles: rectangles.to_vec(),
            ..Shapes::default()
        };
        let world = World::new([0.0, 0.0, 300.0, 300.0], None, &shapes).unwrap();
        let robot = Robot::new(Footprint::Disk { radius: 4.0 }, BUNDLED_LIMITS).unwrap();
        (world, robot)
    }

    #[test]
    fn the_taut_path_is_in_sight_and_keeps_its_margin() {
        // A wall from below at x = 100..120; the path goes round its top in small steps.
        let (world, robot) = walled(&[[100.0, 0.0, 120.0, 150.0]]);
        let valid = WorldValidity {
            world: &world,
            robot: &robot,
        };
        let corners = [[20.0, 50.0], [20.0, 200.0], [200.0, 200.0], [200.0, 50.0]];
        let mut path = Vec::new();
        for c in corners.windows(2) {
            for k in 0..30 {
                let t = f64::from(k) / 30.0;
                let (x, y) = (
                    c[0][0] + t * (c[1][0] - c[0][0]),
                    c[0][1] + t * (c[1][1] - c[0][1]),
                );
                path.push(State::new(x, y, 0.0, 0.0, 0.0));
            }
        }
        path.push(State::new(200.0, 50.0, 0.0, 0.0, 0.0));
        let margin = 10.0;
        let far = Instant::now() + Duration::from_secs(60);
        let taut = pulled(&valid, &positions(&path), 5.0, margin, far).unwrap();
        assert_eq!(taut[0], [20.0, 50.0]);
        assert_eq!(*taut.last().unwrap(), [200.0, 50.0]);
        let long = |q: &[[f64; 2]]| -> f64 {
            q.windows(2)
                .map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]))
                .sum()
        };
        let raw: Vec<[f64; 2]> = path.iter().map(State::position).collect();
        assert!(
            long(&taut) < 0.85 * long(&raw),
            "{} vs {}",
            long(&taut),
            long(&raw)
        );
        for w in taut.windows(2) {
            assert!(valid.segment_free(w[0], w[1]));
            assert!((w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]) <= 5.0 + 1e-9);
            // The path itself keeps > 40 from the wall's top, so the taut one keeps the margin
            // (the field bound is exact to a cell; allow one).
            assert!(valid.clearance_bound(w[1]) >= margin - 1.5);
        }
        // A deadline already passed gives no taut path.
        assert!(pulled(&valid, &positions(&path), 5.0, margin, Instant::now()).is_none());
    }
}
