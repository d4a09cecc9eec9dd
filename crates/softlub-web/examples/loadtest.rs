//! A bounded loopback load test of the web API (a benchmark, not a test).
//!
//! ```sh
//! cargo run --release -p softlub-web --example loadtest            # 400 requests, 16 clients
//! cargo run --release -p softlub-web --example loadtest -- 800 16  # requests, clients
//! ```
//!
//! Starts a server on 127.0.0.1:0 in this process (its own runtime, default
//! limits), then `clients` concurrent HTTP clients send `/api/run` requests
//! for a fixed mix: the eight ODE presets with the asymptotic model (1001
//! samples, as the page asks) and one full-model Fig. 7 run in every ten
//! requests. Each answer is checked (status 200, a stop reason). Prints p50,
//! p99 and max latency per kind and requests per second, then stops.

use serde_json::{json, Value};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

const ASYMPTOTIC: [&str; 8] = [
    "fig2",
    "fig3",
    "fig3-nospin",
    "fig4",
    "fig5-slow",
    "fig5-fast",
    "fig6",
    "fig7",
];

/// Request `i` of the mix: (kind label, body).
fn request(i: usize) -> (String, Value) {
    if i % 10 == 9 {
        (
            "full fig7".into(),
            json!({"preset": "fig7", "model": "full", "samples": 1001}),
        )
    } else {
        let p = ASYMPTOTIC[i % ASYMPTOTIC.len()];
        (
            format!("asymptotic {p}"),
            json!({"preset": p, "model": "asymptotic", "samples": 1001}),
        )
    }
}

fn percentile(sorted: &[Duration], q: f64) -> Duration {
    let k = ((sorted.len() as f64 - 1.0) * q).round() as usize;
    sorted[k]
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

fn main() {
    let args: Vec<usize> = std::env::args()
        .skip(1)
        .map(|a| a.parse().expect("usage: loadtest [requests] [clients]"))
        .collect();
    let total = args.first().copied().unwrap_or(400);
    let clients = args.get(1).copied().unwrap_or(16);

    // The server: its own runtime on its own threads.
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        softlub_web::serve_blocking(
            "127.0.0.1:0".parse().unwrap(),
            softlub_web::Limits::default(),
            move |a| tx.send(a).unwrap(),
        )
        .unwrap();
    });
    let addr = rx.recv().unwrap();
    let url = format!("http://{addr}/api/run");

    let rt = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()
        .unwrap();
    let next = Arc::new(AtomicUsize::new(0));
    let results: Arc<Mutex<Vec<(String, Duration)>>> = Arc::new(Mutex::new(Vec::new()));
    let t0 = Instant::now();
    rt.block_on(async {
        let client = reqwest::Client::new();
        let mut tasks = Vec::new();
        for _ in 0..clients {
            let (client, url, next, results) =
                (client.clone(), url.clone(), next.clone(), results.clone());
            tasks.push(tokio::spawn(async move {
                loop {
                    let i = next.fetch_add(1, Ordering::SeqCst);
                    if i >= total {
                        break;
                    }
                    let (kind, body) = request(i);
                    let t = Instant::now();
                    let r = client.post(&url).json(&body).send().await.unwrap();
                    assert_eq!(r.status(), reqwest::StatusCode::OK, "{kind}");
                    let v: Value = r.json().await.unwrap();
                    let dt = t.elapsed();
                    assert!(v["stop"]["reason"].is_string(), "{kind}: {v}");
                    results.lock().unwrap().push((kind, dt));
                }
            }));
        }
        for t in tasks {
            t.await.unwrap();
        }
    });
    let wall = t0.elapsed();
    let results = results.lock().unwrap();
    println!(
        "{total} requests, {clients} concurrent clients, {} cores: {:.2} s, {:.1} requests/s",
        std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(0),
        wall.as_secs_f64(),
        total as f64 / wall.as_secs_f64()
    );
    println!();
    println!("| kind | n | p50 (ms) | p99 (ms) | max (ms) |");
    println!("|---|---|---|---|---|");
    let mut kinds: Vec<String> = results.iter().map(|(k, _)| k.clone()).collect();
    kinds.sort();
    kinds.dedup();
    let mut groups: Vec<(String, Vec<Duration>)> = kinds
        .into_iter()
        .map(|k| {
            let mut d: Vec<Duration> = results
                .iter()
                .filter(|(kk, _)| *kk == k)
                .map(|(_, d)| *d)
                .collect();
            d.sort();
            (k, d)
        })
        .collect();
    let mut all_asym: Vec<Duration> = groups
        .iter()
        .filter(|(k, _)| k.starts_with("asymptotic"))
        .flat_map(|(_, d)| d.clone())
        .collect();
    all_asym.sort();
    groups.push(("asymptotic, all presets".into(), all_asym));
    for (k, d) in &groups {
        if d.is_empty() {
            continue;
        }
        println!(
            "| {k} | {} | {:.1} | {:.1} | {:.1} |",
            d.len(),
            ms(percentile(d, 0.5)),
            ms(percentile(d, 0.99)),
            ms(*d.last().unwrap())
        );
    }
}
