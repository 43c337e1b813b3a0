//! Questions asked of a built world: point distances and clearances, the footprint's
//! clearance at a pose, and whether poses, arcs and segments are free.

use super::boxes::box_box_distance;
use super::gap::PlacedPolygon;
use super::{World, CONTACT_EPS};
use crate::robot::{propagate, Robot, State, Turn};
use crate::trig::sin_cos;
use nalgebra::{Isometry2, Point2, Vector2};
use parry2d::query::PointQuery;
use parry2d::shape::Cuboid;

/// Conservative-advancement steps one motion may take before it is declared blocked
/// (only a motion that grazes an obstacle gets near this).
const MAX_ADVANCE_STEPS: usize = 20_000;

impl World {
    /// Distance from (x, y) to the map's outside (0 outside the bounds).
    #[inline]
    fn outside_distance(&self, x: f64, y: f64) -> f64 {
        let b = &self.bounds;
        (x - b[0])
            .min(b[2] - x)
            .min(y - b[1])
            .min(b[3] - y)
            .max(0.0)
    }

    /// The clearance field's spacing: below it, its lower bound is too small to advance by.
    #[inline]
    pub fn field_spacing(&self) -> f64 {
        self.field.spacing
    }

    /// A lower bound of the distance from (x, y) to the nearest obstacle (the field's).
    #[inline]
    pub fn distance_bound(&self, x: f64, y: f64) -> f64 {
        self.field.lower_bound(x, y)
    }

    /// Exact distance from the point (x, y) to the nearest obstacle or the outside
    /// (0 inside one); far from every wall, the field's lower bound.
    #[inline]
    pub fn point_clearance(&self, x: f64, y: f64) -> f64 {
        self.far_clearance(x, y)
            .unwrap_or_else(|| self.point_distance(x, y))
    }

    /// Far from every wall, the field's lower bound (capped by the outside) stands for
    /// the clearance; None nearer.
    #[inline]
    fn far_clearance(&self, x: f64, y: f64) -> Option<f64> {
        let lb = self.field.lower_bound(x, y);
        (lb > 2.0 * self.field.spacing).then(|| lb.min(self.outside_distance(x, y).max(0.0)))
    }

    /// `point_clearance(x, y) > clearance`, the same decision, made by the field alone
    /// where it can: the distance at the cell's centre bounds it from above too,
    /// d(p) ≤ d(centre) + |p − centre|. Free-space sampling's rejections (points in or
    /// near walls, or far out in unknown space) then need no exact query.
    #[inline]
    pub fn point_clears(&self, x: f64, y: f64, clearance: f64) -> bool {
        if let Some(d) = self.far_clearance(x, y) {
            return d > clearance;
        }
        if self.distance_upper_bound(x, y) <= clearance {
            return false;
        }
        self.point_distance(x, y) > clearance
    }

    /// An upper bound of `point_clearance(x, y)` from the field alone: the distance at
    /// the cell's centre bounds it from above too, d(p) ≤ d(centre) + |p − centre|.
    #[inline]
    pub(super) fn distance_upper_bound(&self, x: f64, y: f64) -> f64 {
        let (k, nx, ny) = self.field.cell(x, y);
        let (dx, dy) = (x - nx, y - ny);
        let upper = f64::from(self.field.values[k]) + (dx * dx + dy * dy).sqrt();
        // The slack covers the stored value's round-down to an f32 and the sums, and a
        // raster's transform measuring the outside from the raster's own extent, which
        // may differ from `bounds` by 1e-9 of a coordinate (`check_raster`).
        upper + 1e-6 * upper + 1e-8 * (x.abs() + y.abs() + upper + self.field.spacing)
    }

    /// Exact distance from the point (x, y) to the nearest obstacle or the outside.
    #[inline]
    pub fn point_distance(&self, x: f64, y: f64) -> f64 {
        let d = self.outside_distance(x, y);
        if d <= 0.0 {
            return 0.0;
        }
        if let Some(e) = self.field.exact(x, y) {
            return d.min(e);
        }
        self.searched_point_distance(x, y, d)
    }

    /// `point_distance` without the candidate lists, capped at `cap`.
    fn searched_point_distance(&self, x: f64, y: f64, cap: f64) -> f64 {
        let mut d = cap;
        if let Some(ix) = &self.boxes {
            d = ix.point_distance(x, y, d);
        }
        if let Some(o) = &self.others {
            d = d.min(o.distance_to_point(&Isometry2::identity(), &Point2::new(x, y), true));
        }
        self.outlines.point_distance(x, y, d)
    }

    /// Exact distance from the footprint at `s` to the nearest obstacle or the map's
    /// outside (0 when touching).
    pub fn clearance(&self, robot: &Robot, s: &State) -> f64 {
        self.footprint_distance(robot, s, true)
    }

    /// A lower bound of `clearance`, 0 exactly when the footprint touches something:
    /// what the collision checks need. Boxes are measured by their separating-axis gap
    /// (`gap`), a fraction of parry's exact distance query in cost.
    pub fn clearance_lower_bound(&self, robot: &Robot, s: &State) -> f64 {
        self.footprint_distance(robot, s, false)
    }

    fn footprint_distance(&self, robot: &Robot, s: &State, exact: bool) -> f64 {
        if !(s.x.is_finite() && s.y.is_finite() && s.theta.is_finite()) {
            return 0.0; // no pose at all: contact, conservatively, before a query can loop on a NaN
        }
        if let Some(ball) = robot.shape().as_ball() {
            return (self.point_distance(s.x, s.y) - ball.radius).max(0.0);
        }
        let iso = s.isometry();
        let shape = robot.shape().as_ref();
        let aabb = shape.compute_aabb(&iso);
        let b = &self.bounds;
        let mut d = (aabb.mins.x - b[0])
            .min(b[2] - aabb.maxs.x)
            .min(aabb.mins.y - b[1])
            .min(b[3] - aabb.maxs.y);
        if d <= 0.0 {
            return 0.0;
        }
        let id = Isometry2::identity();
        if let Some(o) = &self.others {
            // A query parry cannot answer counts as contact: conservative.
            d = d.min(parry2d::query::distance(&iso, shape, &id, o).unwrap_or(0.0));
        }
        d = self.outlines.shape_distance(&iso, shape, d);
        if let Some(ix) = &self.boxes {
            // Boxes farther than m from the footprint's bounding box are farther than m from
            // the footprint: search within m (from a lower bound up), widen if none is nearer.
            let lb = self.field.lower_bound(s.x, s.y) - robot.bounding_radius();
            let mut m = lb.max(0.0) + self.field.spacing;
            let mut ids = Vec::new();
            let placed = if exact {
                None
            } else {
                PlacedPolygon::new(robot.shape(), &iso)
            };
            // Each round widens the reach 4x: 64 rounds outgrow any map the checks admit.
            for _ in 0..64 {
                let before = d;
                let reach = m.min(before);
                let near = [
                    aabb.mins.x - reach,
                    aabb.mins.y - reach,
                    aabb.maxs.x + reach,
                    aabb.maxs.y + reach,
                ];
                ix.ids_near([near[0], near[1]], [near[2], near[3]], &mut ids);
                let foot = [aabb.mins.x, aabb.mins.y, aabb.maxs.x, aabb.maxs.y];
                for &k in &ids {
                    let r = &ix.boxes[k as usize];
                    if box_box_distance(&foot, r) >= d {
                        continue;
                    }
                    if let Some(p) = &placed {
                        d = d.min(p.box_gap(r));
                        continue;
                    }
                    let half = Vector2::new(0.5 * (r[2] - r[0]), 0.5 * (r[3] - r[1]));
                    let at = Isometry2::translation(0.5 * (r[0] + r[2]), 0.5 * (r[1] + r[3]));
                    let q = parry2d::query::distance(&iso, shape, &at, &Cuboid::new(half));
                    d = d.min(q.unwrap_or(0.0));
                }
                // Done when the nearest box found is within the searched reach, or the
                // search covered everything nearer than the bound it started from.
                if d <= reach || m >= before {
                    break;
                }
                m *= 4.0;
            }
        }
        d.max(0.0)
    }

    /// Exact distance from (x, y) to the nearest obstacle or the outside, bypassing the
    /// field's candidate lists (for tests and benches).
    pub fn parry_point_distance(&self, x: f64, y: f64) -> f64 {
        let d = self.outside_distance(x, y);
        if d <= 0.0 {
            return 0.0;
        }
        self.searched_point_distance(x, y, d)
    }

    /// True when the footprint at pose `s` touches no obstacle and stays in the map.
    pub fn pose_free(&self, robot: &Robot, s: &State) -> bool {
        if !self.contains(s.x, s.y) || !s.theta.is_finite() {
            return false;
        }
        if self.field.lower_bound(s.x, s.y) - robot.bounding_radius() > CONTACT_EPS {
            return true;
        }
        // The disk of the inscribed radius about the origin lies inside the footprint: when
        // the field shows an obstacle within it, no exact query is needed (the same
        // decision: the exact clearance would be 0). Most poses that planners reject are
        // in or against a wall.
        let inscribed = robot.inscribed_radius();
        if inscribed > 0.0 && self.distance_upper_bound(s.x, s.y) <= inscribed {
            return false;
        }
        self.clearance_lower_bound(robot, s) > CONTACT_EPS
    }

    /// True when holding (v, omega) for `duration` from `s` keeps the footprint free.
    ///
    /// Conservative advancement: every footprint point moves no faster than
    /// |v| + |omega|·R (R the footprint's bounding radius; |v| alone for a disk), so
    /// after a clearance d the robot may advance d / speed in time without touching anything.
    pub fn motion_free(&self, robot: &Robot, s: &State, v: f64, omega: f64, duration: f64) -> bool {
        self.arc_free(robot, s, &propagate(s, v, omega, duration), duration)
    }

    /// `motion_free` for an arc whose end `to` (= propagate(s, to.v, to.omega, duration))
    /// the caller already has, as Extend does.
    pub fn arc_free(&self, robot: &Robot, s: &State, to: &State, duration: f64) -> bool {
        let (v, omega) = (to.v, to.omega);
        if !self.contains(s.x, s.y) {
            return false;
        }
        // Most blocked arcs end inside an obstacle: one pose check rejects them at once.
        if !self.pose_free(robot, to) {
            return false;
        }
        // A centred disk looks the same at every heading: only its centre's speed counts.
        let turning = if robot.shape().as_ball().is_some() {
            0.0
        } else {
            omega.abs() * robot.bounding_radius()
        };
        let (sin0, cos0) = sin_cos(s.theta);
        self.sweep_free(robot, v.abs() + turning, duration, |t| {
            let (dx, dy) = Turn::new(cos0, sin0, omega, t).offset(v);
            State::new(s.x + dx, s.y + dy, s.theta + omega * t, v, omega)
        })
    }

    /// Conservative advancement over `pose_at(t)`, t in [0, duration], no footprint point
    /// moving faster than `speed`: after a clearance d the sweep may advance d / speed.
    #[inline]
    fn sweep_free(
        &self,
        robot: &Robot,
        speed: f64,
        duration: f64,
        pose_at: impl Fn(f64) -> State,
    ) -> bool {
        let radius = robot.bounding_radius();
        let mut t = 0.0;
        for _ in 0..MAX_ADVANCE_STEPS {
            let p = pose_at(t);
            let mut d = self.field.lower_bound(p.x, p.y) - radius;
            if d < self.field.spacing {
                // Too near for the field to vouch for a useful step: the exact distance.
                d = d.max(self.clearance_lower_bound(robot, &p));
                if d <= CONTACT_EPS {
                    return false;
                }
            }
            if speed == 0.0 {
                return true;
            }
            t += d / speed;
            if t >= duration {
                return true;
            }
        }
        false
    }

    /// True when the footprint, facing along the segment either way, sweeps it freely:
    /// geometric trees re-root on merges, so an edge may later be read the other way.
    /// (Disks and rectangles look the same both ways; other polygons are checked twice.)
    pub fn segment_free(&self, robot: &Robot, a: [f64; 2], b: [f64; 2]) -> bool {
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        // Every point of the segment is within half its length of the midpoint: a
        // midpoint that much clearer than the footprint's reach frees the whole sweep,
        // at any heading, in one field lookup.
        let len = (dx * dx + dy * dy).sqrt();
        let (mx, my) = (0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]));
        if self.field.lower_bound(mx, my) - robot.bounding_radius() > 0.5 * len + CONTACT_EPS {
            return true;
        }
        if self.crosses_wall(robot.inscribed_radius(), a, b) {
            return false;
        }
        if robot.shape().as_ball().is_some() {
            // A disk needs no heading: the sweep runs along the segment itself.
            let at = |t: f64| State::new(a[0] + t * dx, a[1] + t * dy, 0.0, 0.0, 0.0);
            return self.contains(a[0], a[1])
                && self.pose_free(robot, &at(1.0))
                && self.sweep_free(robot, len, 1.0, at);
        }
        let s = State::new(a[0], a[1], dy.atan2(dx), 0.0, 0.0);
        if !self.motion_free(robot, &s, len, 0.0, 1.0) {
            return false;
        }
        if matches!(robot.footprint, crate::robot::Footprint::Polygon { .. }) {
            let back = State::new(b[0], b[1], (-dy).atan2(-dx), 0.0, 0.0);
            return self.motion_free(robot, &back, len, 0.0, 1.0);
        }
        true
    }

    /// True when the disk of radius `r` touches an obstacle at one of a few points of the
    /// segment a–b, visited midpoint first. Points 2r apart find every wall the disk's
    /// centre crosses, so on a map of walls a blocked segment shows it after a handful of
    /// point lookups, where the sweep would trace up to the wall first. False says nothing:
    /// the sweep decides. The footprint holds its inscribed disk, so true is exact.
    pub(super) fn crosses_wall(&self, r: f64, a: [f64; 2], b: [f64; 2]) -> bool {
        const MAX_POINTS: usize = 32;
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let len = (dx * dx + dy * dy).sqrt();
        if r <= 0.0 || len <= 2.0 * r {
            return false;
        }
        // Intervals: a power of two, so that each level halves the previous one's.
        let n = ((len / (2.0 * r)).ceil() as usize)
            .next_power_of_two()
            .min(MAX_POINTS);
        let mut step = n / 2;
        while step >= 1 {
            for i in (step..n).step_by(2 * step) {
                let t = i as f64 / n as f64;
                let (x, y) = (a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]));
                if self.field.lower_bound(x, y) < r && self.point_distance(x, y) < r {
                    return true;
                }
            }
            step /= 2;
        }
        false
    }
}
