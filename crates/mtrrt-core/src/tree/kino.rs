//! The kinodynamic tree: states joined by constant-control arcs.

use super::{PointIndex, NO_PARENT, SITE_SCAN};
use crate::robot::{wrap_angle, State};
use crate::trig::sin_cos;

/// What every node stores of its state: all but the car's fields.
#[derive(Debug, Clone, Copy)]
struct Core {
    x: f64,
    y: f64,
    theta: f64,
    v: f64,
    omega: f64,
}

impl Core {
    fn position(&self) -> [f64; 2] {
        [self.x, self.y]
    }
}

/// The nodes' positions, for the position index (a borrow of the states alone, so that
/// the index can be borrowed mutably beside it).
fn positions(core: &[Core]) -> impl Fn(u32) -> [f64; 2] + '_ {
    |n| core[n as usize].position()
}

/// The nodes' poses (x, y, rho cos theta, rho sin theta), for the pose index.
fn pose_points(core: &[Core], rho: f64) -> impl Fn(u32) -> [f64; 4] + '_ {
    move |n| {
        let s = &core[n as usize];
        let (sin, cos) = sin_cos(s.theta);
        [s.x, s.y, rho * cos, rho * sin]
    }
}

/// A kinodynamic tree: states reached by constant-control arcs from their parents.
#[derive(Debug, Clone)]
pub struct KinoTree {
    core: Vec<Core>,
    /// Each node's (steering, trailer heading), stored from the first node with either
    /// nonzero on (zeros filled in before it): a unicycle's node keeps 40 bytes of
    /// state, not 56.
    car: Vec<[f64; 2]>,
    pub parent: Vec<u32>,
    /// The iteration (sample count) at which each node was added, saturating at u32::MAX.
    pub born: Vec<u32>,
    /// Failed Extends from each node (saturating), for retiring nodes that keep failing.
    pub failures: Vec<u16>,
    index: PointIndex,
    indexed: usize,
    /// With a heading weight rho: the same nodes by pose (x, y, rho cos theta,
    /// rho sin theta), so that a sample's heading weighs in the choice of node.
    poses: Option<(PointIndex<4>, f64)>,
}

impl KinoTree {
    pub fn new(root: State) -> Self {
        Self::rooted(root, None)
    }

    /// A tree whose nodes are also indexed by pose, the heading weighing `rho` map units
    /// per radian (for small angles): see `nearest_pose`.
    pub fn with_pose_index(root: State, rho: f64) -> Self {
        Self::rooted(root, Some((PointIndex::new(), rho)))
    }

    fn rooted(root: State, poses: Option<(PointIndex<4>, f64)>) -> Self {
        let mut t = KinoTree {
            core: Vec::new(),
            car: Vec::new(),
            parent: Vec::new(),
            born: Vec::new(),
            failures: Vec::new(),
            index: PointIndex::new(),
            indexed: 0,
            poses,
        };
        t.push(root, NO_PARENT, 0);
        t
    }

    pub fn has_pose_index(&self) -> bool {
        self.poses.is_some()
    }

    pub fn len(&self) -> usize {
        self.core.len()
    }

    pub fn is_empty(&self) -> bool {
        self.core.is_empty()
    }

    #[inline]
    pub fn state(&self, i: u32) -> State {
        let c = self.core[i as usize];
        let [steer, trailer] = self.car.get(i as usize).copied().unwrap_or([0.0; 2]);
        State {
            x: c.x,
            y: c.y,
            theta: c.theta,
            v: c.v,
            omega: c.omega,
            steer,
            trailer,
        }
    }

    /// Every node's state, in node order.
    pub fn states(&self) -> impl ExactSizeIterator<Item = State> + '_ {
        (0..self.len() as u32).map(|i| self.state(i))
    }

    pub fn push(&mut self, s: State, parent: u32, born: u64) -> u32 {
        let id = self.core.len() as u32;
        self.core.push(Core {
            x: s.x,
            y: s.y,
            theta: s.theta,
            v: s.v,
            omega: s.omega,
        });
        // Bits, not values: a -0.0 comes back as it went in.
        if !self.car.is_empty() || (s.steer.to_bits() | s.trailer.to_bits()) != 0 {
            self.car.resize(id as usize, [0.0; 2]);
            self.car.push([s.steer, s.trailer]);
        }
        self.parent.push(parent);
        self.born.push(u32::try_from(born).unwrap_or(u32::MAX));
        self.failures.push(0);
        self.index.insert(id, positions(&self.core));
        if let Some((poses, rho)) = &mut self.poses {
            poses.insert(id, pose_points(&self.core, *rho));
        }
        self.indexed += 1;
        id
    }

    /// Takes node `i` out of the nearest-neighbour index (it stays in the tree, so
    /// branches through it remain); the last indexed node is never retired.
    pub fn retire(&mut self, i: u32) -> bool {
        if self.indexed <= 1 {
            return false;
        }
        if self.index.remove(i, positions(&self.core)) {
            if let Some((poses, rho)) = &mut self.poses {
                let removed = poses.remove(i, pose_points(&self.core, *rho));
                debug_assert!(removed, "the two indexes hold the same nodes");
            }
            self.indexed -= 1;
            return true;
        }
        false
    }

    /// The node nearest to the pose (p, theta) by the pose metric, with its distance by
    /// position; by position alone (`nearest`) when the tree has no pose index.
    pub fn nearest_pose(&self, p: [f64; 2], theta: f64) -> (u32, f64) {
        let Some((poses, rho)) = &self.poses else {
            return self.nearest(p);
        };
        let (sin, cos) = sin_cos(theta);
        let (_, site) = poses
            .nearest_site([p[0], p[1], rho * cos, rho * sin])
            .expect("a tree always has its root");
        let n = poses.site_head(site);
        let s = &self.core[n as usize];
        (n, (s.x - p[0]).hypot(s.y - p[1]))
    }

    /// Nodes still in the nearest-neighbour index.
    pub fn indexed(&self) -> usize {
        self.indexed
    }

    /// Nearest node to `p` by position; among nodes on one spot, the one whose
    /// heading points most nearly at `p` (of the `SITE_SCAN` most recent there).
    pub fn nearest(&self, p: [f64; 2]) -> (u32, f64) {
        self.nearest_if(p, |_| true)
            .expect("nearest_if accepts every node here")
    }

    /// The node nearest to `p` by position (as `nearest`) when `sees(its position)`
    /// accepts it, else None.
    pub fn nearest_if(
        &self,
        p: [f64; 2],
        sees: impl FnOnce([f64; 2]) -> bool,
    ) -> Option<(u32, f64)> {
        let (d2, site) = self
            .index
            .nearest_site(p)
            .expect("a tree always has its root");
        let at = self.core[self.index.site_head(site) as usize].position();
        sees(at).then(|| (self.facing_on_site(site, at, p), d2.sqrt()))
    }

    /// The node on `site` (at `at`) whose heading points most nearly at `p` (of the
    /// `SITE_SCAN` most recent there).
    fn facing_on_site(&self, site: u32, at: [f64; 2], p: [f64; 2]) -> u32 {
        let mut nodes = self.index.site_nodes(site);
        let first = nodes.next().expect("a site in the k-d tree has nodes");
        let Some(second) = nodes.next() else {
            return first;
        };
        let mut best = first;
        let mut best_err = f64::INFINITY;
        // The nodes of a site share its position exactly, so they share the bearing to p.
        let bearing = (p[1] - at[1]).atan2(p[0] - at[0]);
        // Only the most recent few: a robot spinning on one spot can leave thousands
        // of nodes there, and weighing them all would make each query linear.
        for n in [first, second].into_iter().chain(nodes).take(SITE_SCAN) {
            let s = &self.core[n as usize];
            let err = wrap_angle(bearing - s.theta).abs();
            if err < best_err {
                best_err = err;
                best = n;
            }
        }
        best
    }

    pub fn index(&self) -> &PointIndex {
        &self.index
    }

    /// States from the root to node `i`.
    pub fn branch(&self, mut i: u32) -> Vec<State> {
        let mut out = Vec::new();
        while i != NO_PARENT {
            out.push(self.state(i));
            i = self.parent[i as usize];
        }
        out.reverse();
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tree::test_uniform;

    #[test]
    fn many_nodes_on_one_spot_do_not_break_the_index() {
        let mut t = KinoTree::new(State::new(1.0, 1.0, 0.0, 0.0, 0.0));
        for k in 0..200 {
            t.push(State::new(1.0, 1.0, 1.0 + 0.01 * k as f64, 0.0, 0.5), 0, 0);
        }
        t.push(State::new(5.0, 1.0, 0.0, 0.0, 0.0), 0, 0);
        // The sample sits at bearing 2.8 from (1, 1): among the 32 most recent headings
        // there (2.68 ..= 2.99) the one nearest 2.8 wins.
        let (n, d) = t.nearest([1.0 + 2.0 * 2.8f64.cos(), 1.0 + 2.0 * 2.8f64.sin()]);
        assert!((d - 2.0).abs() < 1e-12);
        let theta = t.state(n).theta;
        assert!((theta - 2.8).abs() < 0.006, "{theta}");
        assert_eq!(t.nearest([4.0, 1.0]).0, 201);
    }

    #[test]
    fn car_fields_round_trip_and_a_unicycle_tree_stores_none() {
        let mut t = KinoTree::new(State::new(0.0, 0.0, 0.0, 0.0, 0.0));
        t.push(State::new(1.0, 0.0, 0.0, 1.0, 0.0), 0, 0);
        assert!(t.car.is_empty(), "no car fields while every one is zero");
        let mut car = State::new(2.0, 0.0, 0.1, 1.0, 0.2);
        car.steer = -0.0;
        car.trailer = 0.3;
        let id = t.push(car, 1, 0);
        assert_eq!(t.car.len(), t.len());
        assert_eq!(t.state(id).steer.to_bits(), (-0.0f64).to_bits());
        assert_eq!(t.state(id), car);
        assert_eq!(t.state(1), State::new(1.0, 0.0, 0.0, 1.0, 0.0));
        let plain = t.push(State::new(3.0, 0.0, 0.0, 1.0, 0.0), id, 0);
        assert_eq!(t.state(plain).trailer, 0.0);
        assert_eq!(t.states().count(), 4);
    }

    #[test]
    fn nearest_matches_brute_force() {
        let mut t = KinoTree::new(State::new(0.0, 0.0, 0.0, 0.0, 0.0));
        let mut unit = test_uniform(12345);
        let mut rnd = move || unit() * 100.0;
        for _ in 0..2000 {
            let (x, y) = (rnd(), rnd());
            t.push(State::new(x, y, 0.0, 0.0, 0.0), 0, 0);
        }
        for _ in 0..200 {
            let q = [rnd(), rnd()];
            let (_, d) = t.nearest(q);
            let brute = (0..t.len())
                .map(|i| (t.state(i as u32).x - q[0]).hypot(t.state(i as u32).y - q[1]))
                .fold(f64::INFINITY, f64::min);
            assert!((d - brute).abs() < 1e-9);
        }
    }

    #[test]
    fn nearest_pose_matches_brute_force_and_forgets_retired_nodes() {
        use rand::{Rng, SeedableRng};
        let rho = 7.0;
        let mut t = KinoTree::with_pose_index(State::new(0.0, 0.0, 0.0, 0.0, 0.0), rho);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(99);
        let mut rnd = || rng.random::<f64>();
        for _ in 0..2000 {
            let s = State::new(100.0 * rnd(), 100.0 * rnd(), 6.0 * rnd() - 3.0, 0.0, 0.0);
            t.push(s, 0, 0);
        }
        let mut retired = vec![false; t.len()];
        for i in (1..t.len()).step_by(3) {
            assert!(t.retire(i as u32));
            retired[i] = true;
        }
        let pose_d = |s: &State, q: [f64; 2], th: f64| {
            let (dx, dy) = (s.x - q[0], s.y - q[1]);
            let (dc, ds) = (
                rho * (s.theta.cos() - th.cos()),
                rho * (s.theta.sin() - th.sin()),
            );
            (dx * dx + dy * dy + dc * dc + ds * ds).sqrt()
        };
        let mut differs = 0;
        for _ in 0..300 {
            let (q, th) = ([100.0 * rnd(), 100.0 * rnd()], 6.0 * rnd() - 3.0);
            let (n, d) = t.nearest_pose(q, th);
            let brute = (0..t.len())
                .filter(|&i| !retired[i])
                .map(|i| pose_d(&t.state(i as u32), q, th))
                .fold(f64::INFINITY, f64::min);
            let s = t.state(n);
            assert!(!retired[n as usize]);
            assert!((pose_d(&s, q, th) - brute).abs() < 1e-9);
            assert!((d - (s.x - q[0]).hypot(s.y - q[1])).abs() < 1e-12);
            differs += usize::from(n != t.nearest(q).0);
        }
        // The heading changes the choice for most queries at this weight.
        assert!(differs > 100, "{differs}");
    }

    #[test]
    fn retiring_keeps_the_index_consistent() {
        let mut t = KinoTree::new(State::new(0.0, 0.0, 0.0, 0.0, 0.0));
        let mut rnd = test_uniform(7);
        for k in 0..20000u32 {
            // Coarse coordinates: many nodes share a site or an axis value.
            let (x, y) = ((rnd() * 50.0).floor(), (rnd() * 50.0).floor());
            t.push(State::new(x, y, 0.0, 0.0, 0.0), 0, 0);
            if rnd() < 0.5 {
                let victim = (rnd() * (k + 1) as f64) as u32;
                t.retire(victim);
            }
            if k % 97 == 0 {
                let q = [rnd() * 50.0, rnd() * 50.0];
                let _ = t.nearest(q);
            }
        }
        assert_eq!(t.index.kd.size() as usize, t.index.live_sites());
        // Nodes on one spot share its site: at most one site a spot of the 50 x 50.
        assert!(
            t.index.live_sites() <= 2500,
            "{} sites",
            t.index.live_sites()
        );
    }
}
