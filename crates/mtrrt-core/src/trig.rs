//! sin and cos together, for the hot loops: the Extend takes one pair per control column
//! and the collision sweeps one per arc, and libm's `sin` and `cos` were a tenth of a
//! search's instructions. Within an ulp or two of libm.
//!
//! Cody–Waite reduction by π/2 (exact for the quadrant counts of headings and turns), then
//! fdlibm's kernel polynomials on [−π/4, π/4]. Arguments beyond `REDUCED_MAX` go to libm.

use std::f64::consts::FRAC_PI_4;

/// Largest |x| reduced here: the quadrant count times `PIO2_HI` stays exact.
const REDUCED_MAX: f64 = 1e5;
/// π/2 in two parts: the first 33 bits, and the rest.
const PIO2_HI: f64 = 1.5707963267341256;
const PIO2_LO: f64 = 6.077100506506192e-11;
const TWO_OVER_PI: f64 = std::f64::consts::FRAC_2_PI;

const S: [f64; 6] = [
    -0.16666666666666632,
    0.00833333333332249,
    -0.0001984126982985795,
    2.7557313707070068e-06,
    -2.5050760253406863e-08,
    1.58969099521155e-10,
];
const C: [f64; 6] = [
    0.0416666666666666,
    -0.001388888888887411,
    2.480158728947673e-05,
    -2.7557314351390663e-07,
    2.087572321298175e-09,
    -1.1359647557788195e-11,
];

/// (sin x, cos x).
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    // Turns of one step mostly take this way.
    if x.abs() <= FRAC_PI_4 {
        return kernel(x);
    }
    if x.is_nan() || x.abs() > REDUCED_MAX {
        return x.sin_cos(); // huge or NaN
    }
    // No branch on the quadrant: headings arrive in every one.
    let n = (x * TWO_OVER_PI).round();
    let r = (x - n * PIO2_HI) - n * PIO2_LO;
    let (s, c) = kernel(r);
    let q = (n as i64) & 3;
    let (a, b) = if q & 1 == 0 { (s, c) } else { (c, s) };
    let sin = if q & 2 == 0 { a } else { -a };
    let cos = if (q + 1) & 2 == 0 { b } else { -b };
    (sin, cos)
}

/// (sin x, cos x) for |x| <= π/4 (a little beyond, after reduction).
#[inline(always)]
fn kernel(x: f64) -> (f64, f64) {
    let z = x * x;
    let sp = S[1] + z * (S[2] + z * (S[3] + z * (S[4] + z * S[5])));
    let sin = x + x * z * (S[0] + z * sp);
    let r = z * (C[0] + z * (C[1] + z * (C[2] + z * (C[3] + z * (C[4] + z * C[5])))));
    // 1 − z/2 + z·r, with the rounding of 1 − z/2 carried, as fdlibm's k_cos does.
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    let cos = w + (((1.0 - w) - hz) + z * r);
    (sin, cos)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;
    use std::f64::consts::PI;

    fn worst_error(xs: impl Iterator<Item = f64>) -> f64 {
        xs.map(|x| {
            let (s, c) = sin_cos(x);
            let (ls, lc) = x.sin_cos();
            (s - ls).abs().max((c - lc).abs())
        })
        .fold(0.0, f64::max)
    }

    #[test]
    fn matches_libm_within_a_few_ulps() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        // Turns of one step, headings, sums of headings and turns, and far arguments.
        for (range, tol) in [(1.0, 3e-16), (PI, 5e-16), (4.0 * PI, 5e-16), (1e4, 1e-15)] {
            let worst = worst_error((0..200_000).map(|_| rng.random_range(-range..range)));
            assert!(worst <= tol, "range {range}: worst error {worst:e}");
        }
        // Quadrant edges, where the reduction switches.
        let edges = (-8..=8).flat_map(|k| {
            let x = f64::from(k) * FRAC_PI_4;
            [x, x.next_up(), x.next_down()]
        });
        assert!(worst_error(edges) <= 5e-16);
    }

    #[test]
    fn exact_where_it_must_be_and_libm_beyond_its_range() {
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        assert_eq!(sin_cos(1e9), 1e9f64.sin_cos());
        let (s, c) = sin_cos(f64::NAN);
        assert!(s.is_nan() && c.is_nan());
        let (s, c) = sin_cos(f64::INFINITY);
        assert!(s.is_nan() && c.is_nan());
    }
}
