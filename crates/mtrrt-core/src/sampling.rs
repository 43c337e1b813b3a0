//! Samplers: uniform over the map, goal-biased, and the GMM heuristic (paper eq. 2–3).

use rand::Rng;
use rand_distr::{Distribution, StandardNormal};

/// Uniform position in `[xmin, ymin, xmax, ymax]`.
pub fn uniform<R: Rng>(rng: &mut R, bounds: [f64; 4]) -> [f64; 2] {
    [
        rng.random_range(bounds[0]..bounds[2]),
        rng.random_range(bounds[1]..bounds[3]),
    ]
}

/// Uniform in the goal disk.
pub fn in_disk<R: Rng>(rng: &mut R, centre: [f64; 2], radius: f64) -> [f64; 2] {
    let r = radius * rng.random::<f64>().sqrt();
    let a = rng.random_range(-std::f64::consts::PI..std::f64::consts::PI);
    [centre[0] + r * a.cos(), centre[1] + r * a.sin()]
}

/// The informed set of a path budget: the points `p` with |p - f1| + |p - f2| < `sum`,
/// an ellipse with foci `f1` and `f2` (Gammell et al., Informed RRT*). None when the
/// foci are `sum` or more apart (the set is empty).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ellipse {
    centre: [f64; 2],
    /// Unit vector along the major axis.
    axis: [f64; 2],
    semi_major: f64,
    semi_minor: f64,
}

impl Ellipse {
    pub fn new(f1: [f64; 2], f2: [f64; 2], sum: f64) -> Option<Self> {
        let (dx, dy) = (f2[0] - f1[0], f2[1] - f1[1]);
        let focal = dx.hypot(dy);
        if sum.is_nan() || sum <= focal {
            return None;
        }
        let axis = if focal > 0.0 {
            [dx / focal, dy / focal]
        } else {
            [1.0, 0.0]
        };
        let semi_major = 0.5 * sum;
        Some(Ellipse {
            centre: [0.5 * (f1[0] + f2[0]), 0.5 * (f1[1] + f2[1])],
            axis,
            semi_major,
            semi_minor: (semi_major * semi_major - 0.25 * focal * focal).sqrt(),
        })
    }

    pub fn area(&self) -> f64 {
        std::f64::consts::PI * self.semi_major * self.semi_minor
    }

    /// Uniform inside the ellipse.
    pub fn sample<R: Rng>(&self, rng: &mut R) -> [f64; 2] {
        let [u, v] = in_disk(rng, [0.0, 0.0], 1.0);
        let (a, b) = (u * self.semi_major, v * self.semi_minor);
        let [ex, ey] = self.axis;
        [
            self.centre[0] + a * ex - b * ey,
            self.centre[1] + a * ey + b * ex,
        ]
    }
}

/// Equal-weight Gaussian mixture with one diagonal covariance for all components.
#[derive(Debug, Clone)]
pub struct Gmm {
    pub means: Vec<[f64; 2]>,
    /// Standard deviations (sigma_x, sigma_y).
    pub sigma: [f64; 2],
}

impl Gmm {
    pub fn new(means: Vec<[f64; 2]>, sigma: [f64; 2]) -> Self {
        assert!(!means.is_empty(), "a GMM needs at least one component");
        Gmm { means, sigma }
    }

    pub fn sample<R: Rng>(&self, rng: &mut R) -> [f64; 2] {
        let m = self.means[rng.random_range(0..self.means.len())];
        let zx: f64 = StandardNormal.sample(rng);
        let zy: f64 = StandardNormal.sample(rng);
        [m[0] + self.sigma[0] * zx, m[1] + self.sigma[1] * zy]
    }

    /// The mixture's mean.
    pub fn mean(&self) -> [f64; 2] {
        let n = self.means.len() as f64;
        let sx: f64 = self.means.iter().map(|m| m[0]).sum();
        let sy: f64 = self.means.iter().map(|m| m[1]).sum();
        [sx / n, sy / n]
    }

    /// The mixture's covariance [[xx, xy], [xy, yy]]: the components' spread plus sigma².
    pub fn covariance(&self) -> [[f64; 2]; 2] {
        let [mx, my] = self.mean();
        let n = self.means.len() as f64;
        let mut c = [[0.0; 2]; 2];
        for m in &self.means {
            let (dx, dy) = (m[0] - mx, m[1] - my);
            c[0][0] += dx * dx / n;
            c[0][1] += dx * dy / n;
            c[1][1] += dy * dy / n;
        }
        c[0][0] += self.sigma[0] * self.sigma[0];
        c[1][1] += self.sigma[1] * self.sigma[1];
        c[1][0] = c[0][1];
        c
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn gmm_moments_match_its_components() {
        let g = Gmm::new(
            vec![[0.0, 0.0], [10.0, 4.0], [20.0, -6.0], [5.0, 5.0]],
            [2.0, 3.0],
        );
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let n = 200_000;
        let (mut sx, mut sy, mut sxx, mut syy, mut sxy) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for _ in 0..n {
            let [x, y] = g.sample(&mut rng);
            sx += x;
            sy += y;
            sxx += x * x;
            syy += y * y;
            sxy += x * y;
        }
        let n = n as f64;
        let (mx, my) = (sx / n, sy / n);
        let c = g.covariance();
        let [ex, ey] = g.mean();
        // Standard error of the mean is sqrt(var / n) < 0.02 here; 5 sigma tolerance.
        assert!((mx - ex).abs() < 0.1 && (my - ey).abs() < 0.1, "{mx} {my}");
        // Relative tolerance 3% on the second moments.
        assert!(((sxx / n - mx * mx) - c[0][0]).abs() < 0.03 * c[0][0]);
        assert!(((syy / n - my * my) - c[1][1]).abs() < 0.03 * c[1][1]);
        assert!(((sxy / n - mx * my) - c[0][1]).abs() < 0.03 * c[0][0].max(c[1][1]));
    }

    #[test]
    fn ellipse_samples_fill_the_informed_set_and_nothing_else() {
        let (f1, f2, sum) = ([1.0, 2.0], [7.0, -6.0], 14.0);
        let e = Ellipse::new(f1, f2, sum).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let n = 100_000;
        let d = |p: [f64; 2], f: [f64; 2]| (p[0] - f[0]).hypot(p[1] - f[1]);
        let mut inner = 0;
        for _ in 0..n {
            let p = e.sample(&mut rng);
            assert!(d(p, f1) + d(p, f2) <= sum + 1e-9, "{p:?}");
            // Uniform: the similar ellipse of half the area holds half the samples.
            let (x, y) = (p[0] - e.centre[0], p[1] - e.centre[1]);
            let a = (x * e.axis[0] + y * e.axis[1]) / e.semi_major;
            let b = (-x * e.axis[1] + y * e.axis[0]) / e.semi_minor;
            if a * a + b * b <= 0.5 {
                inner += 1;
            }
        }
        let share = f64::from(inner) / f64::from(n);
        assert!((share - 0.5).abs() < 0.01, "{share}");
        // Semi-axes 7 and sqrt(49 - 25) = sqrt(24).
        assert!((e.area() - std::f64::consts::PI * 7.0 * 24f64.sqrt()).abs() < 1e-9);
        assert!(Ellipse::new(f1, f2, 10.0).is_none());
        assert!(Ellipse::new(f1, f2, f64::NAN).is_none());
    }
}
