//! The Rust side of the Python-overhead benchmark (`bench/python/run`):
//! the same work as `softlub.run(...)` / `softlub.sweep(...)` through the
//! library API, timed in this process.
//!
//! ```text
//! cargo run --release -p softlub --example api_timing -- run fig4 [--min-time 1]
//! ```
//!
//! `run PRESET`: mean wall time of `Problem::from_toml(..).solve()` plus its
//! summary (what `softlub.run(preset=PRESET)` does) over repeated calls
//! lasting at least `--min-time` seconds. Prints one JSON line.
//!
//! `sweep FILE.toml`: wall time of one sweep (parse, resolve, build, run into
//! a fresh folder, read `results.csv` back), what `softlub.sweep(FILE)` does.
use softlub::sweep::exec::{self, SweepOptions};
use softlub::sweep::SweepConfig;
use softlub::{Problem, RunConfig};
use std::hint::black_box;
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let what = args.next().unwrap_or_else(|| "run".into());
    let target = args.next().unwrap_or_else(|| "fig4".into());
    let mut min_time = 1.0;
    while let Some(a) = args.next() {
        match a.as_str() {
            "--min-time" => min_time = args.next().ok_or("--min-time needs a value")?.parse()?,
            other => return Err(format!("unknown argument {other}").into()),
        }
    }
    match what.as_str() {
        "run" => {
            let text = format!("preset = {target:?}\n");
            let mut n = 0u64;
            let t0 = Instant::now();
            while n < 3 || t0.elapsed().as_secs_f64() < min_time {
                let p = Problem::from_toml(black_box(&text))?;
                let s = p.solve()?;
                black_box(s.summary(&p));
                n += 1;
            }
            let per = t0.elapsed().as_secs_f64() / n as f64;
            println!("{{\"what\":\"run\",\"preset\":{target:?},\"calls\":{n},\"seconds_per_call\":{per}}}");
        }
        "sweep" => {
            let t0 = Instant::now();
            let text = std::fs::read_to_string(&target)?;
            let cfg: SweepConfig<RunConfig> = SweepConfig::from_toml(&text)?;
            let spec = cfg.build(cfg.base.resolve()?)?;
            let dir = std::env::temp_dir().join(format!("api-timing-{}", std::process::id()));
            let _ = std::fs::remove_dir_all(&dir);
            let cancel = std::sync::atomic::AtomicBool::new(false);
            let r = exec::run(&spec, &dir, &SweepOptions::default(), &|_| {}, &cancel)?;
            let bytes = std::fs::read(r.results.ok_or("incomplete")?)?;
            let (_, rows) = softlub::sweep::table::read_table(&bytes, "results.csv")?;
            let secs = t0.elapsed().as_secs_f64();
            let _ = std::fs::remove_dir_all(&dir);
            println!(
                "{{\"what\":\"sweep\",\"rows\":{},\"seconds\":{secs}}}",
                rows.len()
            );
        }
        other => return Err(format!("unknown benchmark {other} (expected run or sweep)").into()),
    }
    Ok(())
}
