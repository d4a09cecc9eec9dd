//! Print how every preset stops, with the asymptotic and the rigid model.
use softlub::model::{Asymptotic, Model, OrderReduced, Rigid};
use softlub::solve::{run, Output, SolveOptions};
use softlub::Preset;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    for p in Preset::ALL {
        let c = p.case();
        let opts = SolveOptions {
            t_end: c.t_end,
            output: Output::EndsOnly,
            ..Default::default()
        };
        let models: Vec<Box<dyn Model>> = vec![
            Box::new(Asymptotic::new(c.params)),
            Box::new(Rigid::new(c.params)),
            Box::new(OrderReduced::new(c.params)),
        ];
        for m in models {
            let r = match run(m.as_ref(), c.initial, &opts) {
                Ok(r) => r,
                Err(e) => {
                    println!("{:12} {:13} ERROR {e}", p.name(), m.kind().name());
                    continue;
                }
            };
            let t = &r.trajectory;
            let f = m.forcing(&t.stop.state.to_array());
            println!(
                "{:12} {:13} stop {:?} t={:.10} D={:.6} D'={:.4e} X'={:.5} Th'={:.5} f={:.3e},{:.3e},{:.3e} steps={} rej={} ext={} rev={:?} w={:?}",
                p.name(),
                m.kind().name(),
                t.stop.reason,
                t.stop.t,
                t.stop.state.delta,
                t.stop.state.delta_dot,
                t.stop.state.x_g_dot,
                t.stop.state.theta_dot,
                f[0], f[1], f[2],
                t.stats.steps,
                t.stats.rejected,
                r.shape.delta_extrema,
                r.shape.reversal_t,
                t.warnings.iter().map(|w| w.code).collect::<Vec<_>>()
            );
        }
    }
    Ok(())
}
