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
}
