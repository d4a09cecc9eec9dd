//! Benchmarks over the paper's figure presets:
//! `cargo bench -p softlub --bench presets`.
//!
//! Every benchmark checks its result inside the timed loop, so a fast wrong
//! answer fails: the stop reason (and, for singular stops, the block and the
//! crash/capture classification), the stop time, and for runs to `t_end` the
//! final state, against reference values.
//!
//! Reference values: SciPy 1.17 `solve_ivp(method="DOP853", rtol=1e-13,
//! atol=1e-15)` on the same equations (`bench/peers/problem.py`), computed on
//! 2026-12-14; for singular stops the arrival time at the singular height,
//! extrapolated from the event window as in `bench/peers/compare.py`. The
//! peer comparison cross-checks them against CVODE (rtol 1e-12) and softlub
//! (rtol 1e-13) to ~1e-10. Closed forms where available: the singular heights
//! are recomputed from (crit) and det M; Fig. 4 rigid has `Delta` decreasing
//! and no tangential motion.
//!
//! The rigid model is benchmarked on every preset except Fig. 2 and Fig. 7,
//! where the rigid-wall gap falls to ~1e-5 and the problem becomes too stiff
//! for an explicit method (softlub's DOP853 hits its step limit; an implicit
//! method is the tool there, see BENCHMARKS.md).
use divan::{black_box, Bencher};
use softlub::model::{Asymptotic, Model, Rigid};
use softlub::solve::{run, Block, Output, SingularKind, SolveOptions, StopReason};
use softlub::{Case, Preset};

fn main() {
    divan::main();
}

/// What a reference run must give.
enum Expect {
    /// Runs to `t_end`; final state `[Delta, X_G, Theta, Delta', X_G', Theta']`.
    End([f64; 6]),
    /// Stops at a singular height at this arrival time.
    Singular(Block, SingularKind, f64),
}

/// SciPy DOP853 rtol 1e-13 references for the asymptotic model, Eq. (tdirect).
fn asymptotic_reference(name: &str) -> Expect {
    use Block::{Normal, Tangential};
    use SingularKind::{Crash, WhileSliding};
    match name {
        "fig2" => Expect::End([
            0.982_439_839_190_284_4,
            1_342.368_747_920_692,
            -0.067_877_723_006_621_1,
            0.001_217_603_453_241_980_7,
            16.299_818_195_016_528,
            -0.000_248_221_903_102_475_15,
        ]),
        "fig3" => Expect::Singular(Normal, Crash, 0.222_479_594_593_024_33),
        "fig3-nospin" => Expect::Singular(Tangential, Crash, 0.397_279_725_257_460_1),
        "fig4" => Expect::Singular(Normal, Crash, 0.818_539_027_337_89),
        "fig4-rigid" => Expect::End(FIG4_RIGID),
        "fig5-slow" => Expect::Singular(Normal, Crash, 1.268_365_295_076_220_8),
        "fig5-fast" | "fig7" => Expect::Singular(Normal, WhileSliding, 6.366_295_963_333_422),
        "fig6" => Expect::Singular(Tangential, Crash, 0.469_575_092_191_314),
        _ => unreachable!("no reference for {name}"),
    }
}

/// Fig. 4, rigid wall (kappa = 0), T = 2.
const FIG4_RIGID: [f64; 6] = [
    0.274_679_762_123_473_34,
    0.0,
    0.0,
    -0.183_927_084_718_746_58,
    0.0,
    0.0,
];

/// SciPy DOP853 rtol 1e-13 references for the rigid model (Appendix A).
fn rigid_reference(name: &str) -> [f64; 6] {
    match name {
        "fig3" => [
            0.445_328_945_249_558_9,
            14.111_348_240_188_903,
            7.273_046_660_609_206,
            -0.029_807_419_135_725_505,
            0.002_448_550_149_811_477_3,
            5.995_397_836_141_792e-7,
        ],
        "fig3-nospin" => [
            0.445_328_945_249_558_13,
            14.111_348_240_188_88,
            0.0,
            -0.029_807_419_135_725_44,
            0.002_448_550_149_811_467,
            0.0,
        ],
        "fig4" | "fig4-rigid" => FIG4_RIGID,
        "fig5-slow" => [
            0.002_866_534_343_620_758,
            27.965_790_257_099_446,
            0.0,
            -0.000_108_523_679_822_199_15,
            0.129_007_281_441_082_48,
            0.0,
        ],
        "fig5-fast" => [
            0.002_866_534_343_620_772,
            30.402_176_096_662_26,
            0.0,
            -0.000_108_523_679_822_235_32,
            0.129_007_281_441_085_03,
            0.0,
        ],
        "fig6" => [
            0.445_328_945_249_557_74,
            1.411_134_824_018_889,
            7.273_046_660_609_213,
            -0.029_807_419_135_725_367,
            0.000_244_855_014_981_146_03,
            5.995_397_836_141_722e-7,
        ],
        _ => unreachable!("no rigid reference for {name}"),
    }
}

const ALL: [&str; 9] = [
    "fig2",
    "fig3",
    "fig3-nospin",
    "fig4",
    "fig4-rigid",
    "fig5-slow",
    "fig5-fast",
    "fig6",
    "fig7",
];
const RIGID: [&str; 7] = [
    "fig3",
    "fig3-nospin",
    "fig4",
    "fig4-rigid",
    "fig5-slow",
    "fig5-fast",
    "fig6",
];

fn case(name: &str) -> Case {
    Preset::from_name(name).expect("preset name").case()
}

fn options(case: &Case, rtol: f64) -> SolveOptions {
    SolveOptions {
        t_end: case.t_end,
        rtol,
        atol: rtol * 1e-2,
        output: Output::EndsOnly,
        ..Default::default()
    }
}

/// Run and check against `expect` within the relative tolerance `tol`
/// (per component `|y - y_ref| <= tol * max(|y_ref|, 1)`; arrival time
/// `|t - t_ref| <= tol * max(t_ref, 1)`). Panics on any mismatch.
fn run_checked<M: Model>(
    name: &str,
    model: &M,
    case: &Case,
    opts: &SolveOptions,
    expect: &Expect,
    tol: f64,
) {
    let r = run(model, case.initial, opts).unwrap_or_else(|e| panic!("{name}: {e}"));
    let stop = &r.trajectory.stop;
    let close = |a: f64, b: f64| (a - b).abs() <= tol * b.abs().max(1.0);
    match (expect, stop.reason) {
        (Expect::End(y_ref), StopReason::EndTime) => {
            let y = stop.state.to_array();
            for i in 0..6 {
                assert!(
                    close(y[i], y_ref[i]),
                    "{name}: y[{i}] = {} vs reference {}",
                    y[i],
                    y_ref[i]
                );
            }
        }
        (
            Expect::Singular(block, kind, t_ref),
            StopReason::Singularity {
                block: b,
                height,
                kind: k,
            },
        ) => {
            assert_eq!(
                (b, k),
                (*block, *kind),
                "{name}: singular stop classified wrongly"
            );
            assert!(
                close(stop.t, *t_ref),
                "{name}: arrival t = {} vs reference {t_ref}",
                stop.t
            );
            // Closed forms: Delta_c1 = (15 kappa xi/8)^(2/7) (crit), and the
            // zero of 1 - 3a, (kappa eps xi/4)^(2/5) (docs/theory.md §3).
            let p = &case.params;
            let h = match block {
                Block::Normal => (15.0 * p.kappa() * p.xi() / 8.0).powf(2.0 / 7.0),
                Block::Tangential => (p.kappa() * p.epsilon() * p.xi() / 4.0).powf(0.4),
            };
            assert!(
                (height - h).abs() <= 1e-12 * h,
                "{name}: singular height {height} vs {h}"
            );
            assert!(
                (stop.state.delta - h).abs() <= 1e-3 * h,
                "{name}: stopped at Delta = {}",
                stop.state.delta
            );
        }
        _ => panic!("{name}: stopped by {:?}", stop.reason),
    }
    black_box(r);
}

/// Asymptotic model, Eq. (tdirect), each preset, rtol 1e-10.
#[divan::bench(args = ALL)]
fn asymptotic(bencher: Bencher, name: &str) {
    let case = case(name);
    let model = Asymptotic::new(case.params);
    let opts = options(&case, 1e-10);
    let expect = asymptotic_reference(name);
    bencher.bench_local(|| run_checked(name, black_box(&model), &case, &opts, &expect, 1e-7));
}

/// Rigid-wall model (Appendix A), rtol 1e-10.
#[divan::bench(args = RIGID)]
fn rigid(bencher: Bencher, name: &str) {
    let case = case(name);
    let model = Rigid::new(case.params);
    let opts = options(&case, 1e-10);
    let expect = Expect::End(rigid_reference(name));
    if name == "fig4-rigid" {
        // Closed form of the setting: normal approach on a rigid wall, no
        // tangential drive (alpha = 0): Delta decreasing, X_G and Theta stay 0.
        let Expect::End(y) = &expect else {
            unreachable!()
        };
        assert!(y[3] < 0.0 && y[0] < 1.0 && y[1] == 0.0 && y[2] == 0.0);
    }
    bencher.bench_local(|| run_checked(name, black_box(&model), &case, &opts, &expect, 1e-7));
}

/// One row of the Fig. 5 sweep as the sweep runs it: fig5-fast to t_end = 50,
/// rtol 1e-8, ends only.
#[divan::bench]
fn fig5_sweep_row(bencher: Bencher) {
    let case = case("fig5-fast");
    let model = Asymptotic::new(case.params);
    let opts = SolveOptions {
        t_end: 50.0,
        ..options(&case, 1e-8)
    };
    let expect = asymptotic_reference("fig5-fast");
    bencher
        .bench_local(|| run_checked("fig5-fast", black_box(&model), &case, &opts, &expect, 1e-6));
}
