//! Measurements on sampled trajectories: extrema, time means, envelope decay
//! of oscillations, sign changes and interpolation.
//!
//! Every function takes columns (`t` and the quantity, as in a trajectory's
//! samples or a `Solution`), so it works for any model and any quantity. The
//! closed forms these measurements are compared with (decay time, period,
//! normal-mode roots) live in [`crate::closed_form`].

use serde::Serialize;

/// A local extremum of a sampled quantity.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Extremum {
    /// Time of the extremum.
    pub t: f64,
    /// Value there.
    pub value: f64,
    /// `true` for a maximum, `false` for a minimum.
    pub is_max: bool,
}

/// Local extrema of `y(t)` located from the sign changes of its derivative
/// `dy` (sampled at the same times): the extremum is the vertex of the
/// parabola through the three samples around the sign change (the vertex
/// offset is clamped to one spacing). Sign changes on a non-uniform stretch
/// of samples are skipped (the parabola assumes uniform spacing).
pub fn extrema(t: &[f64], y: &[f64], dy: &[f64]) -> Vec<Extremum> {
    let n = t.len().min(y.len()).min(dy.len());
    let mut out = Vec::new();
    for i in 1..n.saturating_sub(1) {
        let (a, b) = (dy[i - 1], dy[i]);
        if a == 0.0 || b == 0.0 || a.signum() == b.signum() {
            continue;
        }
        let (t0, t1, t2) = (t[i - 1], t[i], t[i + 1]);
        if ((t1 - t0) - (t2 - t1)).abs() > 1e-9 * (t2 - t0) {
            continue;
        }
        let (y0, y1, y2) = (y[i - 1], y[i], y[i + 1]);
        let h = t1 - t0;
        let c2 = (y0 - 2.0 * y1 + y2) / (2.0 * h * h);
        let c1 = (y2 - y0) / (2.0 * h);
        let (tx, yx) = if c2 != 0.0 {
            let u = (-c1 / (2.0 * c2)).clamp(-h, h);
            (t1 + u, y1 + c1 * u + c2 * u * u)
        } else {
            (t1, y1)
        };
        out.push(Extremum {
            t: tx,
            value: yx,
            is_max: a > 0.0,
        });
    }
    out
}

/// Time average of `y(t)` over `[t0, t1]`, by the trapezoid rule on the
/// linear interpolant of the samples. `None` if the samples do not overlap
/// the interval.
pub fn time_mean(t: &[f64], y: &[f64], t0: f64, t1: f64) -> Option<f64> {
    let (mut area, mut len) = (0.0, 0.0);
    for i in 1..t.len().min(y.len()) {
        let (ta, tb) = (t[i - 1], t[i]);
        let (a, b) = (ta.max(t0), tb.min(t1));
        if b <= a || tb <= ta {
            continue;
        }
        let f = |s: f64| y[i - 1] + (s - ta) / (tb - ta) * (y[i] - y[i - 1]);
        area += 0.5 * (f(a) + f(b)) * (b - a);
        len += b - a;
    }
    (len > 0.0).then(|| area / len)
}

/// Least-squares fit of an oscillation's envelope decay.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EnvelopeFit {
    /// Decay time `tau` of `A(T) ∝ exp(-T/tau)`.
    pub tau: f64,
    /// Coefficient of determination of the fit of `ln A` against `T`.
    pub r2: f64,
    /// Number of amplitudes fitted.
    pub n: usize,
}

/// Envelope decay from successive extrema: the half peak-to-peak amplitudes
/// `A_k = |y_(k+1) - y_k| / 2` at the mid times, fitted as `ln A = c - T/tau`.
/// `None` with fewer than three amplitudes or a non-decaying envelope.
pub fn envelope_decay(ext: &[Extremum]) -> Option<EnvelopeFit> {
    let pts: Vec<(f64, f64)> = ext
        .windows(2)
        .map(|w| {
            (
                0.5 * (w[0].t + w[1].t),
                0.5 * (w[1].value - w[0].value).abs(),
            )
        })
        .filter(|(_, a)| *a > 0.0)
        .map(|(t, a)| (t, a.ln()))
        .collect();
    let n = pts.len();
    if n < 3 {
        return None;
    }
    let nf = n as f64;
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / nf;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / nf;
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let syy: f64 = pts.iter().map(|p| (p.1 - my).powi(2)).sum();
    let slope = sxy / sxx;
    if slope >= 0.0 || !slope.is_finite() {
        return None;
    }
    Some(EnvelopeFit {
        tau: -1.0 / slope,
        r2: sxy * sxy / (sxx * syy),
        n,
    })
}

/// Mean spacing of the maxima among `ext` with `t <= until` (an
/// oscillation period); `None` with fewer than two.
pub fn mean_period(ext: &[Extremum], until: f64) -> Option<f64> {
    let m: Vec<f64> = ext
        .iter()
        .filter(|e| e.is_max && e.t <= until)
        .map(|e| e.t)
        .collect();
    (m.len() >= 2).then(|| (m[m.len() - 1] - m[0]) / (m.len() - 1) as f64)
}

/// First time `y` changes sign relative to its first non-zero sample, by
/// linear interpolation between the samples around the change.
pub fn first_sign_change(t: &[f64], y: &[f64]) -> Option<f64> {
    let sign0 = y.iter().copied().find(|v| *v != 0.0)?.signum();
    (1..t.len().min(y.len())).find_map(|i| {
        let (a, b) = (y[i - 1], y[i]);
        (a * sign0 > 0.0 && b * sign0 <= 0.0).then(|| t[i - 1] + (t[i] - t[i - 1]) * a / (a - b))
    })
}

/// `y` at time `at` by linear interpolation; `None` outside the samples.
pub fn value_at(t: &[f64], y: &[f64], at: f64) -> Option<f64> {
    (1..t.len().min(y.len())).find_map(|i| {
        let (ta, tb) = (t[i - 1], t[i]);
        (ta <= at && at <= tb && tb > ta)
            .then(|| y[i - 1] + (at - ta) / (tb - ta) * (y[i] - y[i - 1]))
    })
}

/// Largest value of `y` (`None` if empty or not finite).
pub fn max(y: &[f64]) -> Option<f64> {
    let m = y.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    m.is_finite().then_some(m)
}

/// Largest differences of `Delta` and `X_G'` between two trajectories over
/// their common sample times (`softlub compare`, JSON keys as named).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Difference {
    /// Last common sample time compared.
    pub until_t: f64,
    /// `max |Delta_a - Delta_b|`.
    pub max_abs_delta_difference: f64,
    /// `max |X_G'_a - X_G'_b|`.
    pub max_abs_x_g_dot_difference: f64,
}

/// [`Difference`] of two runs sampled on the same times: columns `(t, Delta,
/// X_G')` of each; the comparison stops at the first sample time that differs
/// (where the shorter run stopped).
pub fn max_difference(a: [&[f64]; 3], b: [&[f64]; 3]) -> Difference {
    let mut d = Difference {
        until_t: 0.0,
        max_abs_delta_difference: 0.0,
        max_abs_x_g_dot_difference: 0.0,
    };
    for i in 0..a[0].len().min(b[0].len()) {
        if a[0][i] != b[0][i] {
            break;
        }
        d.max_abs_delta_difference = d.max_abs_delta_difference.max((a[1][i] - b[1][i]).abs());
        d.max_abs_x_g_dot_difference = d.max_abs_x_g_dot_difference.max((a[2][i] - b[2][i]).abs());
        d.until_t = a[0][i];
    }
    d
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// `y = c + e^(-t/tau) cos(w t)` and its exact derivative on a uniform grid.
    fn damped(tau: f64, w: f64, c: f64, dt: f64, n: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let t: Vec<f64> = (0..n).map(|i| i as f64 * dt).collect();
        let y = t
            .iter()
            .map(|&s| c + (-s / tau).exp() * (w * s).cos())
            .collect();
        let dy = t
            .iter()
            .map(|&s| -(-s / tau).exp() * ((w * s).cos() / tau + w * (w * s).sin()))
            .collect();
        (t, y, dy)
    }

    /// Extrema of a damped cosine: dy = 0 at tan(w t) = -1/(w tau), i.e.
    /// t_k = (k pi - atan(1/(w tau)))/w; the parabolic vertex recovers them
    /// to O(dt^2) and alternates max/min.
    #[test]
    fn extrema_of_a_damped_cosine_are_at_the_closed_form_times() {
        let (tau, w, dt) = (6.4, 1.3, 0.01);
        let (t, y, dy) = damped(tau, w, 0.8, dt, 3000);
        let ext = extrema(&t, &y, &dy);
        let phi = (1.0 / (w * tau)).atan();
        let expected: Vec<f64> = (1..)
            .map(|k| (k as f64 * PI - phi) / w)
            .take_while(|&s| s < t[t.len() - 2])
            .collect();
        assert_eq!(ext.len(), expected.len());
        for (k, (e, te)) in ext.iter().zip(&expected).enumerate() {
            assert!((e.t - te).abs() < 1e-4, "{k}: {} vs {te}", e.t);
            let ye = 0.8 + (-te / tau).exp() * (w * te).cos();
            assert!((e.value - ye).abs() < 1e-6, "{k}");
            // k = 0 is the first minimum (cos starts at a maximum at t = 0).
            assert_eq!(e.is_max, k % 2 == 1);
        }
    }

    /// The envelope fit of the extrema recovers tau (half peak-to-peak of
    /// successive extrema of e^(-t/tau) cos: exactly log-linear up to a
    /// constant when the extrema are a half period apart).
    #[test]
    fn envelope_fit_recovers_the_decay_time() {
        let (tau, w) = (6.4, 1.3);
        let ext: Vec<Extremum> = (0..12)
            .map(|k| {
                let t = k as f64 * PI / w;
                Extremum {
                    t,
                    value: 0.8 + (-t / tau).exp() * (w * t).cos(),
                    is_max: k % 2 == 0,
                }
            })
            .collect();
        let fit = envelope_decay(&ext).unwrap();
        assert_eq!(fit.n, 11);
        assert!((fit.tau - tau).abs() < 1e-9, "{}", fit.tau);
        assert!(fit.r2 > 0.999999);
        // From sampled data the fit is close too.
        let (t, y, dy) = damped(tau, w, 0.8, 0.01, 4000);
        let f2 = envelope_decay(&extrema(&t, &y, &dy)).unwrap();
        assert!((f2.tau - tau).abs() < 0.02 * tau, "{}", f2.tau);
        assert!((mean_period(&extrema(&t, &y, &dy), 40.0).unwrap() - 2.0 * PI / w).abs() < 1e-3);
        // A growing envelope is not a decay.
        let grow: Vec<Extremum> = ext
            .iter()
            .map(|e| Extremum {
                value: 0.8 + (e.t / tau).exp() * (w * e.t).cos(),
                ..*e
            })
            .collect();
        assert!(envelope_decay(&grow).is_none());
        assert!(envelope_decay(&ext[..3]).is_none());
    }

    /// Mean of sin over a full period is 0, of t over [0, 2] is 1 (trapezoid
    /// on a linear function is exact); partial overlap uses the overlap.
    #[test]
    fn time_mean_closed_forms() {
        let t: Vec<f64> = (0..=1000).map(|i| i as f64 * 2.0 * PI / 1000.0).collect();
        let s: Vec<f64> = t.iter().map(|x| x.sin()).collect();
        assert!(time_mean(&t, &s, 0.0, 2.0 * PI).unwrap().abs() < 1e-12);
        let lin: Vec<f64> = t.clone();
        assert!((time_mean(&t, &lin, 0.0, 2.0).unwrap() - 1.0).abs() < 1e-12);
        assert!((time_mean(&t, &lin, 6.0, 10.0).unwrap() - 0.5 * (6.0 + 2.0 * PI)).abs() < 1e-12);
        assert!(time_mean(&t, &lin, 7.0, 8.0).is_none());
    }

    #[test]
    fn sign_change_and_interpolation() {
        let t = [0.0, 1.0, 2.0, 3.0];
        let y = [2.0, 1.0, -1.0, -3.0];
        assert_eq!(first_sign_change(&t, &y), Some(1.5));
        assert_eq!(first_sign_change(&t, &[1.0, 2.0, 3.0, 4.0]), None);
        assert_eq!(value_at(&t, &y, 2.5), Some(-2.0));
        assert_eq!(value_at(&t, &y, 3.5), None);
        assert_eq!(max(&y), Some(2.0));
        assert_eq!(max(&[]), None);
    }

    #[test]
    fn max_difference_stops_where_the_sample_times_part() {
        // b stopped after t = 2 (its last sample is at 2.5, off a's grid).
        let (ta, tb) = ([0.0, 1.0, 2.0, 3.0], [0.0, 1.0, 2.0, 2.5]);
        let a = max_difference(
            [&ta, &[1.0, 0.9, 0.5, 9.0], &[0.0, 1.0, 2.0, 9.0]],
            [&tb, &[1.0, 0.8, 0.7, 0.0], &[0.0, 1.5, 2.0, 0.0]],
        );
        assert_eq!(a.until_t, 2.0);
        assert!((a.max_abs_delta_difference - 0.2).abs() < 1e-15);
        assert_eq!(a.max_abs_x_g_dot_difference, 0.5);
    }
}
