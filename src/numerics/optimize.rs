//! Root bracketing by bisection, and minimisation in two parameters by Nelder-Mead (reflection 1, expansion 2, contraction
//! 1/2, shrink 1/2), for the small least-squares fits (Friedlander pulses, foam envelopes)
//! whose remaining parameters are linear and solved in closed form inside the objective.

/// Minimise `f` from `start`, with initial steps `step`; stops when the simplex's values
/// agree to `rel_tol` or after `max_iter` iterations. Returns (argmin, min).
pub fn nelder_mead_2d(
    f: impl Fn([f64; 2]) -> f64,
    start: [f64; 2],
    step: [f64; 2],
    rel_tol: f64,
    max_iter: usize,
) -> ([f64; 2], f64) {
    let mut simplex = [
        start,
        [start[0] + step[0], start[1]],
        [start[0], start[1] + step[1]],
    ];
    let mut vals = simplex.map(&f);
    for _ in 0..max_iter {
        let mut idx = [0, 1, 2];
        idx.sort_by(|&a, &b| vals[a].total_cmp(&vals[b]));
        simplex = idx.map(|i| simplex[i]);
        vals = idx.map(|i| vals[i]);
        if (vals[2] - vals[0]).abs() <= rel_tol * vals[0].abs().max(1e-300) {
            break;
        }
        let c = [
            (simplex[0][0] + simplex[1][0]) / 2.0,
            (simplex[0][1] + simplex[1][1]) / 2.0,
        ];
        let pt = |t: f64| {
            [
                c[0] + t * (simplex[2][0] - c[0]),
                c[1] + t * (simplex[2][1] - c[1]),
            ]
        };
        let r = pt(-1.0);
        let fr = f(r);
        if fr < vals[0] {
            let e = pt(-2.0);
            let fe = f(e);
            (simplex[2], vals[2]) = if fe < fr { (e, fe) } else { (r, fr) };
        } else if fr < vals[1] {
            (simplex[2], vals[2]) = (r, fr);
        } else {
            let k = pt(0.5);
            let fk = f(k);
            if fk < vals[2] {
                (simplex[2], vals[2]) = (k, fk);
            } else {
                for s in 1..3 {
                    simplex[s] = [
                        (simplex[0][0] + simplex[s][0]) / 2.0,
                        (simplex[0][1] + simplex[s][1]) / 2.0,
                    ];
                    vals[s] = f(simplex[s]);
                }
            }
        }
    }
    let i = (0..3)
        .min_by(|&a, &b| vals[a].total_cmp(&vals[b]))
        .unwrap_or(0);
    (simplex[i], vals[i])
}

/// The root of a decreasing function on (floor, infinity) (the velocity mismatch of an
/// interface, seed Eq 3.35), by the secant method of Sec 3.5.2 from `x0` and the scale
/// `x1` (two starting points), kept inside a bracket: the bracket is grown upwards from the
/// starting points by doubling until f < 0, the floor is the lower end, and a secant step
/// that leaves the bracket is replaced by bisection. Converges to a relative change of
/// 1e-13 of the bracket's scale. A function positive everywhere returns the largest point
/// tried (1e15 above the start), one non-positive at the floor returns the floor.
pub fn interface_root(f: impl Fn(f64) -> f64, floor: f64, x1: f64, x0: f64) -> f64 {
    let scale = x1.abs().max(x0.abs()).max(floor.abs()).max(1e-300);
    let (mut lo, mut flo) = (floor, f64::NAN);
    let mut hi = f64::NAN;
    // start inside (floor, inf)
    let start = |x: f64| if x > floor { x } else { floor + 0.5 * scale };
    let (mut a, mut b) = (start(x0), start(x1));
    if a == b {
        b = a + 1e-6 * scale;
    }
    let (mut fa, mut fb) = (f(a), f(b));
    for (x, fx) in [(a, fa), (b, fb)] {
        if fx > 0.0 {
            if x > lo {
                lo = x;
                flo = fx;
            }
        } else if hi.is_nan() || x < hi {
            hi = x;
        }
    }
    let mut step = scale;
    let mut grow = 0;
    while hi.is_nan() {
        let x = lo.max(a).max(b) + step;
        let fx = f(x);
        if fx > 0.0 {
            lo = x;
            flo = fx;
            step *= 2.0;
        } else {
            hi = x;
        }
        grow += 1;
        if grow > 60 {
            return x;
        }
    }
    if flo.is_nan() {
        let f_floor = f(floor + 1e-12 * scale);
        if f_floor <= 0.0 {
            return floor;
        }
    }
    for _ in 0..200 {
        let mut x = if fb != fa {
            b - fb * (b - a) / (fb - fa)
        } else {
            f64::NAN
        };
        if !(x > lo && x < hi) {
            x = 0.5 * (lo + hi);
        }
        let fx = f(x);
        if fx > 0.0 {
            lo = x;
        } else {
            hi = x;
        }
        (a, fa, b, fb) = (b, fb, x, fx);
        if (b - a).abs() <= 1e-13 * scale.max(x.abs())
            || hi - lo <= 1e-13 * scale.max(x.abs())
            || fx == 0.0
        {
            return x;
        }
    }
    0.5 * (lo + hi)
}

/// The point where `f` changes from positive (at `lo`) to non-positive (at `hi`), bisected to
/// round-off (at most 200 halvings). Callers bracket the root first.
pub fn bisect(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if f(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

#[cfg(test)]
mod tests {
    #[test]
    fn interface_root_finds_decreasing_roots() {
        // a gas-like mismatch: steep near the floor, linear far above it
        for root in [1e3f64, 2e5, 7.5e6, 3e8] {
            let f = |p: f64| (root.sqrt() - p.sqrt()) * 1e-3;
            for (x0, x1) in [(1e5, 1e5), (1.0, 1e9), (root, root * 1.01)] {
                let r = super::interface_root(f, 0.0, x1, x0);
                assert!((r / root - 1.0).abs() < 1e-10, "{r} vs {root}");
            }
        }
        // a floor below zero (tension allowed) and a root there
        let r = super::interface_root(|s: f64| -0.3e5 - s, -1e5, 0.0, 0.0);
        assert!((r + 0.3e5).abs() < 1e-6, "{r}");
    }

    #[test]
    fn bisects_to_round_off() {
        let r = super::bisect(|x| 2.0 - x * x, 0.0, 2.0);
        assert!((r - 2f64.sqrt()).abs() < 4e-16);
    }

    #[test]
    fn finds_the_rosenbrock_minimum() {
        let f = |v: [f64; 2]| (1.0 - v[0]).powi(2) + 100.0 * (v[1] - v[0] * v[0]).powi(2);
        let (x, fx) = super::nelder_mead_2d(f, [-1.2, 1.0], [0.1, 0.1], 1e-15, 5000);
        assert!(
            (x[0] - 1.0).abs() < 1e-5 && (x[1] - 1.0).abs() < 1e-5 && fx < 1e-10,
            "{x:?}"
        );
    }
}
