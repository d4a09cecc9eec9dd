//! The page in a real headless Chromium, driven over WebDriver (Debian's
//! `chromedriver`). Run by `scripts/test-browser`, which builds `softlub`,
//! installs Chromium when allowed and sets:
//!
//! - `SOFTLUB_BIN`: the `softlub` binary (started as `softlub serve --port 0`);
//! - `CHROMEDRIVER` (default `/usr/bin/chromedriver`), `CHROMIUM` (default
//!   `/usr/bin/chromium`);
//! - `SOFTLUB_SCREENSHOTS`: folder for one screenshot per state.
//!
//! Every process it starts is killed when the test ends, passed or failed.

use fantoccini::{Client, ClientBuilder, Locator};
use serde_json::{json, Value};
use std::io::{BufRead, BufReader};
use std::path::PathBuf;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// Kills its process when dropped.
struct Killed(Child);

impl Drop for Killed {
    fn drop(&mut self) {
        self.0.kill().ok();
        self.0.wait().ok();
    }
}

fn env_or(key: &str, default: &str) -> String {
    std::env::var(key).unwrap_or_else(|_| default.to_string())
}

/// `softlub serve --port 0`: the process and its URL (read from its first line).
fn start_server() -> (Killed, String) {
    let bin = std::env::var("SOFTLUB_BIN").expect("SOFTLUB_BIN: path of the softlub binary");
    let mut child = Command::new(&bin)
        .args(["serve", "--host", "127.0.0.1", "--port", "0"])
        .stdout(Stdio::piped())
        .stderr(Stdio::inherit())
        .spawn()
        .unwrap_or_else(|e| panic!("starting {bin}: {e}"));
    let out = child.stdout.take().unwrap();
    let guard = Killed(child);
    let mut line = String::new();
    BufReader::new(out).read_line(&mut line).unwrap();
    let url = line
        .split_whitespace()
        .find(|w| w.starts_with("http://"))
        .unwrap_or_else(|| panic!("no URL in {line:?}"))
        .to_string();
    (guard, url)
}

/// chromedriver on a free loopback port; the process and its URL.
fn start_chromedriver() -> (Killed, String) {
    let port = std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port();
    let bin = env_or("CHROMEDRIVER", "/usr/bin/chromedriver");
    let child = Command::new(&bin)
        .arg(format!("--port={port}"))
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap_or_else(|e| panic!("starting {bin}: {e}"));
    let guard = Killed(child);
    let t0 = Instant::now();
    while std::net::TcpStream::connect(("127.0.0.1", port)).is_err() {
        assert!(
            t0.elapsed() < Duration::from_secs(20),
            "chromedriver did not start"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
    (guard, format!("http://127.0.0.1:{port}"))
}

async fn browser(driver: &str, profile: &std::path::Path) -> Client {
    let mut caps = serde_json::Map::new();
    caps.insert(
        "goog:chromeOptions".into(),
        json!({
            "binary": env_or("CHROMIUM", "/usr/bin/chromium"),
            "args": [
                "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                "--no-first-run", "--disable-background-networking",
                "--disable-component-update", "--disable-sync",
                "--disable-dev-shm-usage", "--window-size=1400,1700",
                format!("--user-data-dir={}", profile.display()),
            ],
        }),
    );
    ClientBuilder::new(hyper_util::client::legacy::connect::HttpConnector::new())
        .capabilities(caps)
        .connect(driver)
        .await
        .expect("WebDriver session")
}

async fn js(c: &Client, script: &str) -> Value {
    c.execute(script, vec![]).await.expect(script)
}

/// How many computations the page has finished.
async fn computes(c: &Client) -> u64 {
    js(
        c,
        "return window.__softlub ? window.__softlub.computes() : 0;",
    )
    .await
    .as_u64()
    .unwrap_or(0)
}

/// Wait until the page has finished a computation after the `before`-th
/// (so a change whose handler runs late, as on back and forward, is not
/// missed), with no request in flight and a stop text shown; then check no
/// JavaScript error was logged.
async fn settle(c: &Client, before: u64) {
    let t0 = Instant::now();
    loop {
        let v = js(
            c,
            &format!(
                "return !!window.__softlub && window.__softlub.computes() > {before} && \
                 document.body.dataset.busy === '0' && \
                 document.getElementById('stop').textContent.length > 0;"
            ),
        )
        .await;
        if v == json!(true) {
            break;
        }
        assert!(
            t0.elapsed() < Duration::from_secs(60),
            "the page did not finish computing"
        );
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
    assert_no_js_errors(c).await;
}

async fn assert_no_js_errors(c: &Client) {
    let errors = js(c, "return window.__errors;").await;
    assert_eq!(errors, json!([]), "JavaScript errors on the page");
    let shown = js(c, "return document.getElementById('error').hidden;").await;
    assert_eq!(
        shown,
        json!(true),
        "the page shows an error: {}",
        text(c, "error").await
    );
}

async fn text(c: &Client, id: &str) -> String {
    c.find(Locator::Id(id)).await.unwrap().text().await.unwrap()
}

async fn digest(c: &Client) -> String {
    js(c, "return window.__softlub.plotDigest();")
        .await
        .as_str()
        .unwrap()
        .to_string()
}

async fn screenshot(c: &Client, dir: &std::path::Path, name: &str) {
    let png = c.screenshot().await.unwrap();
    assert!(png.starts_with(b"\x89PNG"), "{name}: not a PNG");
    std::fs::write(dir.join(format!("{name}.png")), png).unwrap();
}

/// The first number after `key` in `s`.
fn number_after(s: &str, key: &str) -> f64 {
    let rest = &s[s
        .find(key)
        .unwrap_or_else(|| panic!("{key:?} not in {s:?}"))
        + key.len()..];
    let num: String = rest
        .trim_start()
        .chars()
        .take_while(|c| c.is_ascii_digit() || matches!(c, '.' | '-' | 'e'))
        .collect();
    num.parse()
        .unwrap_or_else(|_| panic!("no number after {key:?} in {s:?}"))
}

/// What is missing to run the test, in words with the way to get it.
fn missing_parts() -> Option<String> {
    let chromium = env_or("CHROMIUM", "/usr/bin/chromium");
    let driver = env_or("CHROMEDRIVER", "/usr/bin/chromedriver");
    for (what, path) in [("Chromium", &chromium), ("chromedriver", &driver)] {
        if !std::path::Path::new(path).exists() {
            return Some(format!(
                "{what} is not at {path}: install Debian's chromium and chromium-driver \
                 (sudo apt-get install chromium chromium-driver), or run \
                 SOFTLUB_REQUIRE_ALL=1 scripts/test-browser as root, which installs them"
            ));
        }
    }
    if std::env::var_os("SOFTLUB_BIN").is_none() {
        return Some(
            "SOFTLUB_BIN (the softlub binary to serve the page) is not set: \
             run the test with scripts/test-browser, which builds softlub and sets it"
                .into(),
        );
    }
    None
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
#[ignore = "needs Chromium and chromedriver: run scripts/test-browser"]
async fn explorer_in_headless_chromium() {
    if let Some(why) = missing_parts() {
        assert!(
            std::env::var("SOFTLUB_REQUIRE_ALL").as_deref() != Ok("1"),
            "SOFTLUB_REQUIRE_ALL=1 but {why}"
        );
        eprintln!("browser test SKIPPED: {why}");
        return;
    }
    let shots = PathBuf::from(env_or("SOFTLUB_SCREENSHOTS", "target/browser"));
    std::fs::create_dir_all(&shots).unwrap();
    let profile = std::env::temp_dir().join(format!("softlub-chromium-{}", std::process::id()));
    std::fs::create_dir_all(&profile).unwrap();
    let (_server, url) = start_server();
    let (_driver, driver_url) = start_chromedriver();
    let c = browser(&driver_url, &profile).await;
    // The steps run in a task so that a failed assertion still closes the
    // browser (chromedriver alone being killed would leave Chromium running).
    let task = {
        let c = c.clone();
        tokio::spawn(async move { steps(&c, &url, &shots).await })
    };
    let result = task.await;
    c.close().await.ok();
    std::fs::remove_dir_all(&profile).ok();
    if let Err(e) = result {
        std::panic::resume_unwind(e.into_panic());
    }
}

/// Two label boxes `{x, y, w, h}` (canvas pixels) overlap.
fn boxes_overlap(a: &Value, b: &Value) -> bool {
    let f = |v: &Value, k: &str| v[k].as_f64().unwrap();
    f(a, "x") < f(b, "x") + f(b, "w")
        && f(b, "x") < f(a, "x") + f(a, "w")
        && f(a, "y") < f(b, "y") + f(b, "h")
        && f(b, "y") < f(a, "y") + f(a, "h")
}

/// The reference-line labels of plot `k` as drawn: none overlaps another,
/// and (the case this guards) at least two of the lines lie closer than a
/// label's height, so labels left at their lines would have collided. The
/// placement itself is also run on three labels for lines 1 px apart.
async fn check_ref_labels(c: &Client, k: &str) {
    let drawn = js(c, &format!("return window.__softlub.refLabels('{k}');")).await;
    let b = drawn.as_array().unwrap();
    assert!(b.len() >= 2, "{k}: {drawn}");
    let line = |v: &Value| v["line"].as_f64().unwrap();
    let h = b[0]["h"].as_f64().unwrap();
    assert!(
        b.iter()
            .enumerate()
            .any(|(i, p)| b[i + 1..].iter().any(|q| (line(p) - line(q)).abs() < h)),
        "{k}: no two reference lines are close: {drawn}"
    );
    let synthetic = js(
        c,
        "return window.__softlub.placeRefLabels([{y: 100, w: 150, label: 'a'}, \
         {y: 101, w: 150, label: 'b'}, {y: 102, w: 150, label: 'c'}], 0, 0, 320, 200, 13, 3);",
    )
    .await;
    for set in [&drawn, &synthetic] {
        let v = set.as_array().unwrap();
        for (i, p) in v.iter().enumerate() {
            for q in &v[i + 1..] {
                assert!(!boxes_overlap(p, q), "labels overlap: {p} {q}");
            }
        }
    }
}

async fn steps(c: &Client, url: &str, shots: &std::path::Path) {
    // 1. Load the page: it starts on Fig. 7 with the asymptotic model.
    c.goto(url).await.unwrap();
    settle(c, 0).await;
    assert_eq!(c.title().await.unwrap(), "softlub explorer");
    screenshot(c, shots, "1-loaded").await;

    // 2. Choose another preset, then fig7 from the menu.
    let preset = c.find(Locator::Id("preset")).await.unwrap();
    let n = computes(c).await;
    preset.select_by_value("fig4").await.unwrap();
    settle(c, n).await;
    assert!(text(c, "stop")
        .await
        .contains("crash onto the singular height"));
    let n = computes(c).await;
    preset.select_by_value("fig7").await.unwrap();
    settle(c, n).await;
    let stop = text(c, "stop").await;
    assert!(
        stop.contains("captured while sliding") && stop.contains("singular height"),
        "fig7 stop text: {stop}"
    );
    // The singular height shown is Delta_c1 = (15 kappa xi / 8)^(2/7), Eq. (crit).
    let dc1 = (15.0f64 * 0.1 / 8.0).powf(2.0 / 7.0);
    assert!(
        (number_after(&stop, "singular height \u{394} =") - dc1).abs() < 1e-5,
        "{stop}"
    );
    let pred = text(c, "predictions").await;
    assert!(pred.contains("U_c"), "{pred}");
    check_ref_labels(c, "delta").await;
    screenshot(c, shots, "2-fig7").await;
    let fig7_digest = digest(c).await;

    // 3. The full-model overlay: its terminal speed is shown, as the API gives it.
    let n = computes(c).await;
    c.find(Locator::Id("overlay-on"))
        .await
        .unwrap()
        .click()
        .await
        .unwrap();
    settle(c, n).await;
    let ov = text(c, "overlay-stop").await;
    assert!(ov.starts_with("Full thin-film model"), "{ov}");
    let shown = number_after(&ov, "terminal speed X_G\u{2032} =");
    let api: Value = reqwest::Client::new()
        .post(format!("{url}api/run"))
        .json(&json!({"preset": "fig7", "model": "full", "samples": 11}))
        .send()
        .await
        .unwrap()
        .json()
        .await
        .unwrap();
    let want = api["final"]["x_g_dot"].as_f64().unwrap();
    assert!(
        (shown - want).abs() <= 5e-4 * want.abs(),
        "shown {shown}, API {want}"
    );
    assert!(
        !js(c, "return document.getElementById('snap-section').hidden;")
            .await
            .as_bool()
            .unwrap()
    );
    let with_overlay = digest(c).await;
    assert_ne!(
        with_overlay, fig7_digest,
        "the overlay did not change the plot"
    );
    screenshot(c, shots, "3-overlay").await;
    let stop_fig7 = text(c, "stop").await;

    // 4. kappa = 0: a rigid wall, no singular height; text and plot change.
    let kappa = c.find(Locator::Id("p-kappa")).await.unwrap();
    kappa.clear().await.unwrap();
    let n = computes(c).await;
    kappa.send_keys("0\u{E004}").await.unwrap();
    settle(c, n).await;
    let stop0 = text(c, "stop").await;
    assert_ne!(stop0, stop_fig7);
    assert!(stop0.contains("reached the end time"), "{stop0}");
    let ov0 = text(c, "overlay-stop").await;
    assert!(ov0.starts_with("Full thin-film model"), "{ov0}");
    let digest0 = digest(c).await;
    assert_ne!(digest0, with_overlay, "the plot did not change with kappa");
    screenshot(c, shots, "4-kappa0").await;

    // 5. The URL reproduces the view in a fresh tab.
    let here = c.current_url().await.unwrap().to_string();
    assert!(
        here.contains("kappa=0") && here.contains("overlay=full"),
        "{here}"
    );
    let first = c.window().await.unwrap();
    let tab = c.new_window(true).await.unwrap();
    c.switch_to_window(tab.handle).await.unwrap();
    c.goto(&here).await.unwrap();
    settle(c, 0).await;
    assert_eq!(text(c, "stop").await, stop0);
    assert_eq!(text(c, "overlay-stop").await, ov0);
    assert_eq!(digest(c).await, digest0);
    let k = js(c, "return document.getElementById('p-kappa').value;").await;
    assert_eq!(k, json!("0"));
    screenshot(c, shots, "5-fresh-tab").await;
    c.close_window().await.unwrap();
    c.switch_to_window(first).await.unwrap();

    // 6. Back returns to kappa = 0.1 (captured while sliding), forward to kappa = 0.
    let n = computes(c).await;
    c.back().await.unwrap();
    settle(c, n).await;
    assert_eq!(text(c, "stop").await, stop_fig7);
    screenshot(c, shots, "6-back").await;
    let n = computes(c).await;
    c.forward().await.unwrap();
    settle(c, n).await;
    assert_eq!(text(c, "stop").await, stop0);
    assert_eq!(digest(c).await, digest0);
    screenshot(c, shots, "7-forward").await;

    // 7. Phase diagram: a small sweep on the server, coloured by class.
    let n = computes(c).await;
    c.find(Locator::Id("preset"))
        .await
        .unwrap()
        .select_by_value("fig5-fast")
        .await
        .unwrap();
    settle(c, n).await;
    c.find(Locator::Id("tab-phase"))
        .await
        .unwrap()
        .click()
        .await
        .unwrap();
    js(c, "const s = window.__softlub.state.phase; \
           Object.assign(s.x, {axis: 'x_dot0', start: 1.5, stop: 3, n: 6, log: false}); \
           Object.assign(s.y, {axis: 'kappa', start: 0.05, stop: 0.1, n: 3, log: false}); return 0;")
        .await;
    c.find(Locator::Id("sweep-run"))
        .await
        .unwrap()
        .click()
        .await
        .unwrap();
    let t0 = Instant::now();
    while !text(c, "sweep-progress")
        .await
        .contains("18 / 18 points in")
    {
        assert_no_js_errors(c).await;
        assert!(
            t0.elapsed() < Duration::from_secs(60),
            "sweep: {}",
            text(c, "sweep-progress").await
        );
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
    let legend = text(c, "phase-legend").await;
    // Eq. (tresh): U_c = 2.303 at kappa = 0.1, so both classes appear.
    assert!(
        legend.contains("singular crash") && legend.contains("singular while sliding"),
        "{legend}"
    );
    assert_no_js_errors(c).await;
    screenshot(c, shots, "8-phase").await;
}
