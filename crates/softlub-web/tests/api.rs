//! API integration tests: every route in-process (`tower::ServiceExt::oneshot`)
//! and over a real loopback socket (concurrency, a client that goes away).
//!
//! Reference numbers: the closed forms of the library (Eqs. crit, tresh,
//! ssv, ssh) and the library's own solve of the same problem, which the API
//! must pass through unchanged.

use axum::body::Body;
use axum::http::{Request, StatusCode};
use http_body_util::BodyExt;
use serde_json::{json, Value};
use softlub_web::{router, AppState, Limits};
use std::io::{Read, Write};
use std::net::SocketAddr;
use std::time::{Duration, Instant};
use tower::ServiceExt;

fn app_with(limits: Limits) -> axum::Router {
    router(AppState::new(limits))
}

fn app() -> axum::Router {
    app_with(Limits::default())
}

async fn call_raw(
    app: &axum::Router,
    method: &str,
    uri: &str,
    body: Vec<u8>,
) -> (StatusCode, String) {
    let req = Request::builder()
        .method(method)
        .uri(uri)
        .header("content-type", "application/json")
        .body(Body::from(body))
        .unwrap();
    let resp = app.clone().oneshot(req).await.unwrap();
    let status = resp.status();
    let bytes = resp.into_body().collect().await.unwrap().to_bytes();
    (status, String::from_utf8(bytes.to_vec()).unwrap())
}

async fn call(app: &axum::Router, method: &str, uri: &str, body: Value) -> (StatusCode, Value) {
    let b = if body.is_null() {
        Vec::new()
    } else {
        body.to_string().into_bytes()
    };
    let (s, text) = call_raw(app, method, uri, b).await;
    let v = serde_json::from_str(&text).unwrap_or(Value::String(text));
    (s, v)
}

/// The library's own summary of a request body (what `/api/run` must return
/// apart from `samples`).
fn library_summary(body: &Value) -> Value {
    let req = softlub_web::engine::RunRequest::parse(
        body.as_object().unwrap().clone(),
        &Limits::default(),
    )
    .unwrap();
    let mut v = softlub_web::engine::run(&req).unwrap();
    v.as_object_mut().unwrap().remove("samples");
    v
}

fn assert_error(v: &Value, field: Option<&str>, contains: &str) {
    let e = &v["error"];
    assert_eq!(e["field"].as_str(), field, "{v}");
    let m = e["message"].as_str().unwrap();
    assert!(m.contains(contains), "message {m:?} lacks {contains:?}");
}

#[tokio::test]
async fn health_reports_status_and_every_limit() {
    let (s, v) = call(&app(), "GET", "/api/health", Value::Null).await;
    assert_eq!(s, StatusCode::OK);
    assert_eq!(v["status"], "ok");
    assert_eq!(v["limits"], Limits::default().to_json());
    assert_eq!(v["solves_running"], 0);
}

#[tokio::test]
async fn presets_are_the_paper_cases() {
    let (s, v) = call(&app(), "GET", "/api/presets", Value::Null).await;
    assert_eq!(s, StatusCode::OK);
    let list = v["presets"].as_array().unwrap();
    assert_eq!(list.len(), softlub::Preset::ALL.len());
    for (p, item) in softlub::Preset::ALL.iter().zip(list) {
        assert_eq!(item["name"], p.name());
        let c = p.case();
        let cfg = &item["config"];
        assert_eq!(cfg["xi"].as_f64().unwrap(), c.params.xi());
        assert_eq!(cfg["kappa"].as_f64().unwrap(), c.params.kappa());
        assert_eq!(cfg["x_dot0"].as_f64().unwrap(), c.initial.state().x_g_dot);
        assert_eq!(cfg["t_end"].as_f64().unwrap(), c.t_end);
    }
}

#[tokio::test]
async fn run_returns_the_library_summary_and_samples() {
    // Fig. 5 above U_c: captured while sliding at Delta_c1 = (15 kappa xi / 8)^(2/7), Eq. (crit).
    let body = json!({"preset": "fig5-fast", "samples": 301});
    let (s, v) = call(&app(), "POST", "/api/run", body.clone()).await;
    assert_eq!(s, StatusCode::OK, "{v}");
    assert_eq!(v["stop"]["reason"], "singularity");
    assert_eq!(v["stop"]["kind"], "while_sliding");
    let dc1 = (15.0f64 * 0.1 * 1.0 / 8.0).powf(2.0 / 7.0);
    assert!((v["stop"]["height"].as_f64().unwrap() - dc1).abs() < 1e-12);
    let samples = v["samples"].as_object().unwrap();
    let t = samples["t"].as_array().unwrap();
    for col in [
        "delta",
        "x_g",
        "theta",
        "delta_dot",
        "x_g_dot",
        "theta_dot",
        "m_z",
    ] {
        assert_eq!(samples[col].as_array().unwrap().len(), t.len(), "{col}");
    }
    // Samples up to the stop, then the stop itself.
    assert_eq!(t[0], 0.0);
    assert_eq!(t.last().unwrap(), &v["stop"]["t"]);
    assert_eq!(
        samples["delta"].as_array().unwrap().last().unwrap(),
        &v["final"]["delta"]
    );
    let mut summary = v.clone();
    summary.as_object_mut().unwrap().remove("samples");
    assert_eq!(summary, library_summary(&body));
}

#[tokio::test]
async fn run_keys_override_the_preset() {
    let (s, v) = call(
        &app(),
        "POST",
        "/api/run",
        json!({"preset": "fig7", "kappa": 0.0, "t_end": 20.0, "samples": 11}),
    )
    .await;
    assert_eq!(s, StatusCode::OK, "{v}");
    assert_eq!(v["params"]["kappa"], 0.0);
    assert_eq!(v["options"]["t_end"], 20.0);
    assert_eq!(v["samples"]["t"].as_array().unwrap().len(), 11);
    // kappa = 0: no singular height, the run reaches its end time.
    assert_eq!(v["stop"]["reason"], "end_time");
}

#[tokio::test]
async fn run_as_csv_has_the_trajectory_columns() {
    let (s, text) = call_raw(
        &app(),
        "POST",
        "/api/run?format=csv",
        json!({"preset": "fig4", "samples": 21})
            .to_string()
            .into_bytes(),
    )
    .await;
    assert_eq!(s, StatusCode::OK);
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "t,delta,x_g,theta,delta_dot,x_g_dot,theta_dot,m_z,one_minus_3a,deflection_ratio"
    );
    let rows: Vec<&str> = lines.collect();
    // Fig. 4 crashes at T = 0.8185 < t_end = 2: fewer rows than 21, then the stop.
    assert!(rows.len() > 2 && rows.len() < 21, "{}", rows.len());
    assert!(rows.iter().all(|r| r.split(',').count() == 10));
}

#[tokio::test]
async fn full_model_snapshots() {
    let body =
        json!({"preset": "fig2", "model": "full", "t_end": 2.0, "samples": 21, "snapshots": 5});
    let (s, v) = call(&app(), "POST", "/api/run", body).await;
    assert_eq!(s, StatusCode::OK, "{v}");
    assert_eq!(v["model"], "full");
    let snaps = v["snapshots"].as_array().unwrap();
    assert_eq!(snaps.len(), 5);
    let ts: Vec<f64> = snaps.iter().map(|s| s["t"].as_f64().unwrap()).collect();
    assert_eq!(ts, [0.0, 0.5, 1.0, 1.5, 2.0]);
    for sn in snaps {
        let n = sn["s"].as_array().unwrap().len();
        assert_eq!(n, softlub::full::FullOptions::default().n_grid);
        assert_eq!(sn["p"].as_array().unwrap().len(), n);
        assert_eq!(sn["h"].as_array().unwrap().len(), n);
    }
}

#[tokio::test]
async fn predict_gives_the_closed_forms() {
    let (s, v) = call(&app(), "POST", "/api/predict", json!({"preset": "fig7"})).await;
    assert_eq!(s, StatusCode::OK, "{v}");
    let p = softlub::Preset::Fig7.case().params;
    let close = |k: &str, want: f64| {
        let got = v[k].as_f64().unwrap();
        assert!(
            (got - want).abs() <= 1e-12 * want.abs(),
            "{k}: {got} vs {want}"
        );
    };
    close("u_c", softlub::closed_form::u_c(&p));
    close("u_inf", softlub::closed_form::u_inf(&p).unwrap());
    close("delta_inf", softlub::closed_form::delta_inf(&p).unwrap());
    close("delta_c1", (15.0f64 * 0.1 / 8.0).powf(2.0 / 7.0));
}

#[tokio::test]
async fn invalid_values_are_422_naming_field_value_and_range() {
    let app = app();
    let cases = [
        (
            json!({"xi": -1.0}),
            "xi",
            "invalid xi = -1: allowed range is (0, inf)",
        ),
        (json!({"epsilon": 1.5}), "epsilon", "invalid epsilon = 1.5"),
        (json!({"kappa": -0.1}), "kappa", "invalid kappa = -0.1"),
        (
            json!({"alpha_deg": 100.0}),
            "alpha_deg",
            "invalid alpha_deg = 100: allowed range is [0, 90] degrees",
        ),
        (
            json!({"delta0": 0.0}),
            "delta0",
            "invalid delta0 = 0: allowed range is (0, inf)",
        ),
        (json!({"t_end": -1.0}), "t_end", "invalid t_end = -1"),
        (
            json!({"rtol": 2.0}),
            "rtol",
            "invalid rtol = 2: allowed range is [1e-14, 1)",
        ),
        (json!({"samples": 1}), "samples", "invalid samples = 1"),
    ];
    for (body, field, msg) in cases {
        for route in ["/api/run", "/api/predict"] {
            let (s, v) = call(&app, "POST", route, body.clone()).await;
            assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY, "{route} {body}: {v}");
            assert_error(&v, Some(field), msg);
        }
    }
}

#[tokio::test]
async fn malformed_requests_are_refused_with_reasons() {
    let app = app();
    // Unknown key, wrong type, unknown enum value: 422 naming the key.
    let (s, v) = call(&app, "POST", "/api/run", json!({"zeta": 1})).await;
    assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY);
    assert_error(&v, Some("zeta"), "unknown field `zeta`");
    let (s, v) = call(&app, "POST", "/api/run", json!({"xi": "big"})).await;
    assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY);
    assert_error(&v, Some("xi"), "invalid type: string \"big\"");
    let (s, v) = call(&app, "POST", "/api/run", json!({"model": "quantum"})).await;
    assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY);
    assert_error(&v, Some("model"), "unknown variant `quantum`");
    let (s, v) = call(&app, "POST", "/api/run", json!({"preset": "fig99"})).await;
    assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY);
    assert_error(&v, Some("preset"), "unknown preset \"fig99\"");
    let (s, v) = call(
        &app,
        "POST",
        "/api/run",
        json!({"alpha": 0.1, "alpha_deg": 5.0}),
    )
    .await;
    assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY);
    assert_error(&v, None, "not both");
    let (s, v) = call(&app, "POST", "/api/run", json!({"snapshots": 5})).await;
    assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY);
    assert_error(&v, Some("snapshots"), "needs model = full");
    let (s, v) = call(
        &app,
        "POST",
        "/api/run",
        json!({"model": "full", "snapshots": "many"}),
    )
    .await;
    assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY);
    assert_error(&v, Some("snapshots"), "invalid snapshots");
    let (s, v) = call(&app, "POST", "/api/run?format=xml", json!({})).await;
    assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY);
    assert_error(&v, Some("format"), "json, csv");
    // Not JSON: 400; JSON but not an object: 422.
    let (s, text) = call_raw(&app, "POST", "/api/run", b"{xi: 1".to_vec()).await;
    assert_eq!(s, StatusCode::BAD_REQUEST);
    assert!(text.contains("not valid JSON"), "{text}");
    let (s, v) = call(&app, "POST", "/api/run", json!([1, 2])).await;
    assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY);
    assert_error(&v, None, "not an array");
    // Wrong method, unknown route.
    let (s, _) = call(&app, "GET", "/api/run", Value::Null).await;
    assert_eq!(s, StatusCode::METHOD_NOT_ALLOWED);
    let (s, v) = call(&app, "GET", "/api/nothing", Value::Null).await;
    assert_eq!(s, StatusCode::NOT_FOUND);
    assert_error(&v, None, "no such route");
}

#[tokio::test]
async fn oversized_bodies_are_413_naming_the_flag() {
    for (limit, size) in [
        (Limits::default().max_body_bytes, 64 * 1024 + 1),
        (100, 101),
    ] {
        let app = app_with(Limits {
            max_body_bytes: limit,
            ..Limits::default()
        });
        // A valid JSON object padded with spaces to `size` bytes.
        let mut body = b"{\"xi\": 1".to_vec();
        body.resize(size - 1, b' ');
        body.push(b'}');
        for route in ["/api/run", "/api/predict", "/api/sweep"] {
            let (s, text) = call_raw(&app, "POST", route, body.clone()).await;
            assert_eq!(s, StatusCode::PAYLOAD_TOO_LARGE, "{route}");
            let v: Value = serde_json::from_str(&text).unwrap();
            assert_eq!(v["error"]["limit"], "max_body_bytes");
            assert_error(&v, None, "--max-body-bytes");
        }
        // One byte less is accepted.
        body.truncate(size - 2);
        body.push(b'}');
        let (s, text) = call_raw(&app, "POST", "/api/predict", body).await;
        assert_eq!(s, StatusCode::OK, "{text}");
    }
}

#[tokio::test]
async fn requests_over_each_work_limit_name_the_limit_and_flag() {
    let app = app();
    let d = Limits::default();
    let cases = [
        (
            json!({"t_end": d.max_t_end * 1.5}),
            "t_end",
            "max_t_end",
            "--max-t-end",
        ),
        (
            json!({"samples": d.max_samples + 1}),
            "samples",
            "max_samples",
            "--max-samples",
        ),
        (
            json!({"times": vec![0.0; d.max_samples + 1]}),
            "times",
            "max_samples",
            "--max-samples",
        ),
        (
            json!({"model": "full", "n_grid": d.max_n_grid + 2}),
            "n_grid",
            "max_n_grid",
            "--max-n-grid",
        ),
        (
            json!({"model": "full", "snapshots": d.max_snapshots + 1}),
            "snapshots",
            "max_snapshots",
            "--max-snapshots",
        ),
    ];
    for (body, field, limit, flag) in cases {
        let (s, v) = call(&app, "POST", "/api/run", body.clone()).await;
        assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY, "{body}: {v}");
        assert_eq!(v["error"]["limit"], limit);
        assert_error(&v, Some(field), flag);
    }
    // A preset's own t_end is bounded too.
    let small = app_with(Limits {
        max_t_end: 100.0,
        ..Limits::default()
    });
    let (s, v) = call(&small, "POST", "/api/run", json!({"preset": "fig7"})).await;
    assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY);
    assert_error(
        &v,
        Some("t_end"),
        "t_end = 200 is over this server's limit of 100",
    );
    // The step budget.
    let few = app_with(Limits {
        max_steps: 50,
        ..Limits::default()
    });
    let (s, v) = call(&few, "POST", "/api/run", json!({"preset": "fig2"})).await;
    assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY, "{v}");
    assert_eq!(v["error"]["limit"], "max_steps");
    assert_error(&v, Some("max_steps"), "--max-steps");
    // The sweep size.
    let (s, v) = call(
        &app,
        "POST",
        "/api/sweep",
        json!({"base": {"preset": "fig5-fast"}, "axes": [
            {"axis": "x_dot0", "start": 1, "stop": 3, "n": 51},
            {"axis": "kappa", "start": 0.01, "stop": 0.2, "n": 51}]}),
    )
    .await;
    assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY);
    assert_eq!(v["error"]["limit"], "max_sweep_points");
    assert_error(&v, Some("axes"), "the sweep has 2601 points");
    assert_error(&v, Some("axes"), "--max-sweep-points");
}

/// The run takes seconds (`long_run`), so the 1 ms limit passes first however
/// fast the machine and however late the runtime's timer fires (a Fig. 7
/// full-model run of about 3 ms once finished before a starved timer did).
#[tokio::test]
async fn over_the_time_limit_is_503_naming_the_flag() {
    let app = app_with(Limits {
        time_limit: Duration::from_millis(1),
        max_n_grid: LONG_RUN_GRID,
        ..Limits::default()
    });
    let (s, v) = call(&app, "POST", "/api/run", long_run()).await;
    assert_eq!(s, StatusCode::SERVICE_UNAVAILABLE, "{v}");
    assert_eq!(v["error"]["limit"], "time_limit");
    assert_error(&v, None, "--time-limit");
}

/// Server-sent events of a finished response: (event, data).
fn events(text: &str) -> Vec<(String, Value)> {
    text.split("\n\n")
        .filter_map(|chunk| {
            let mut name = None;
            let mut data = String::new();
            for line in chunk.lines() {
                if let Some(n) = line.strip_prefix("event: ").or(line.strip_prefix("event:")) {
                    name = Some(n.trim().to_string());
                } else if let Some(d) = line.strip_prefix("data: ").or(line.strip_prefix("data:")) {
                    data.push_str(d);
                }
            }
            Some((name?, serde_json::from_str(&data).ok()?))
        })
        .collect()
}

#[tokio::test]
async fn a_sweep_streams_rows_in_order_and_classifies_them() {
    // Fig. 5 across U_c = 2.303 (Eq. tresh): a crash below, capture while sliding above.
    let (s, text) = call_raw(
        &app(),
        "POST",
        "/api/sweep",
        json!({"base": {"preset": "fig5-fast"}, "axes": [
            {"axis": "x_dot0", "start": 2.1, "stop": 2.5, "n": 3},
            {"axis": "kappa", "start": 0.05, "stop": 0.1, "n": 2}]})
        .to_string()
        .into_bytes(),
    )
    .await;
    assert_eq!(s, StatusCode::OK, "{text}");
    let ev = events(&text);
    assert_eq!(ev[0].0, "start");
    assert_eq!(ev[0].1["total"], 6);
    assert_eq!(ev[0].1["axes"][0]["values"], json!([2.1, 2.3, 2.5]));
    let rows: Vec<&Value> = ev
        .iter()
        .filter(|(n, _)| n == "row")
        .map(|(_, d)| d)
        .collect();
    assert_eq!(rows.len(), 6);
    for (i, r) in rows.iter().enumerate() {
        assert_eq!(r["i"], i as u64);
        assert_eq!(r["ix"], (i % 3) as u64);
        assert_eq!(r["iy"], (i / 3) as u64);
        assert_eq!(r["done"], (i + 1) as u64);
    }
    // kappa = 0.1 row (iy = 1) is Fig. 5's: below and above U_c.
    assert_eq!(rows[3]["point"]["kappa"], 0.1);
    assert_eq!(rows[3]["record"]["outcome"], "singular_crash");
    assert_eq!(rows[5]["record"]["outcome"], "singular_while_sliding");
    let (name, end) = ev.last().unwrap();
    assert_eq!(name, "end");
    assert_eq!(end["done"], 6);
    assert_eq!(end["cancelled"], false);
}

#[tokio::test]
async fn invalid_sweeps_are_422_naming_the_key() {
    let app = app();
    let axis = |a: &str, start: f64, stop: f64, n: u64| json!({"axis": a, "start": start, "stop": stop, "n": n});
    let cases = [
        (
            json!({"axes": [axis("zeta", 0.0, 1.0, 3)]}),
            "axes[0].axis",
            "unknown sweep axis \"zeta\"",
        ),
        (
            json!({"axes": [axis("xi", 0.0, 1.0, 1)]}),
            "axes[0]",
            "needs n >= 2",
        ),
        (
            json!({"axes": [axis("xi", 2.0, 1.0, 3)]}),
            "axes[0]",
            "reversed or empty range",
        ),
        (
            json!({"axes": [axis("xi", -1.0, 1.0, 3)]}),
            "axes",
            "invalid xi = -1",
        ),
        (json!({"axes": []}), "axes", "one or two axes, not 0"),
        (
            json!({"axes": [axis("xi", 1.0, 2.0, 2), axis("kappa", 0.0, 1.0, 2), axis("epsilon", 0.1, 0.2, 2)]}),
            "axes",
            "not 3",
        ),
        (
            json!({"axes": [axis("xi", 1.0, 2.0, 2)], "base": {"xi": -1.0}}),
            "base.xi",
            "invalid xi = -1",
        ),
        (
            json!({"axes": [axis("xi", 1.0, 2.0, 2)], "base": {"nope": 1}}),
            "base.nope",
            "unknown field",
        ),
        (
            json!({"axes": [{"axis": "xi", "start": 1, "stop": 2}]}),
            "axes[0]",
            "missing field `n`",
        ),
        (
            json!({"axes": [axis("t_end", 1.0, 5000.0, 2)]}),
            "t_end",
            "--max-t-end",
        ),
    ];
    for (body, field, msg) in cases {
        let (s, v) = call(&app, "POST", "/api/sweep", body.clone()).await;
        assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY, "{body}: {v}");
        assert_error(&v, Some(field), msg);
    }
}

#[tokio::test]
async fn a_sweep_over_its_time_limit_ends_with_an_error_event() {
    let app = app_with(Limits {
        sweep_time_limit: Duration::from_millis(50),
        ..Limits::default()
    });
    let (s, text) = call_raw(
        &app,
        "POST",
        "/api/sweep",
        json!({"base": {"preset": "fig2", "model": "full", "t_end": 20}, "axes": [
            {"axis": "x_dot0", "start": 1, "stop": 10, "n": 50}]})
        .to_string()
        .into_bytes(),
    )
    .await;
    assert_eq!(s, StatusCode::OK);
    let ev = events(&text);
    let (name, last) = ev.last().unwrap();
    assert_eq!(name, "error", "{text}");
    assert_eq!(last["error"]["limit"], "sweep_time_limit");
    assert!(ev.iter().filter(|(n, _)| n == "row").count() < 50);
}

#[tokio::test]
async fn the_page_and_its_assets_are_served() {
    let app = app();
    let (s, text) = call_raw(&app, "GET", "/", Vec::new()).await;
    assert_eq!(s, StatusCode::OK);
    assert!(text.contains("<title>softlub explorer</title>"));
    for (name, _, body) in softlub_web::assets::ASSETS {
        let (s, text) = call_raw(&app, "GET", &format!("/assets/{name}"), Vec::new()).await;
        assert_eq!(s, StatusCode::OK, "{name}");
        assert_eq!(text, body);
    }
    let (s, _) = call_raw(&app, "GET", "/assets/nope.js", Vec::new()).await;
    assert_eq!(s, StatusCode::NOT_FOUND);
}

// ------------------------------------------------------------ real sockets

/// Start a server on 127.0.0.1:0 in this runtime; its address.
async fn spawn_server(limits: Limits) -> SocketAddr {
    let (tx, rx) = tokio::sync::oneshot::channel();
    tokio::spawn(softlub_web::serve(
        "127.0.0.1:0".parse().unwrap(),
        limits,
        move |a| {
            tx.send(a).unwrap();
        },
    ));
    rx.await.unwrap()
}

#[tokio::test(flavor = "multi_thread", worker_threads = 4)]
async fn sixty_four_concurrent_runs_are_all_answered_correctly() {
    let limits = Limits {
        max_concurrent: 2,
        ..Limits::default()
    };
    let addr = spawn_server(limits).await;
    let presets = [
        "fig2",
        "fig3",
        "fig4",
        "fig5-slow",
        "fig5-fast",
        "fig6",
        "fig7",
        "fig3-nospin",
    ];
    let expected: Vec<Value> = presets
        .iter()
        .map(|p| library_summary(&json!({"preset": p, "samples": 101})))
        .collect();
    let client = reqwest::Client::new();
    let mut tasks = Vec::new();
    for i in 0..64 {
        let client = client.clone();
        let url = format!("http://{addr}/api/run");
        let k = i % presets.len();
        let body = json!({"preset": presets[k], "samples": 101});
        tasks.push(tokio::spawn(async move {
            let r = client.post(url).json(&body).send().await.unwrap();
            (k, r.status(), r.json::<Value>().await.unwrap())
        }));
    }
    for t in tasks {
        let (k, status, mut v) = t.await.unwrap();
        assert_eq!(status, reqwest::StatusCode::OK, "{v}");
        assert!(v["samples"]["t"].as_array().unwrap().len() <= 101);
        v.as_object_mut().unwrap().remove("samples");
        assert_eq!(v, expected[k], "preset {}", presets[k]);
    }
    let h: Value = client
        .get(format!("http://{addr}/api/health"))
        .send()
        .await
        .unwrap()
        .json()
        .await
        .unwrap();
    assert_eq!(h["requests_completed"], 64);
    let peak = h["solves_running_peak"].as_u64().unwrap();
    assert!(
        (1..=2).contains(&peak),
        "peak {peak} over max_concurrent = 2"
    );
}

async fn health(addr: SocketAddr) -> Value {
    reqwest::get(format!("http://{addr}/api/health"))
        .await
        .unwrap()
        .json()
        .await
        .unwrap()
}

/// Send a sweep over a raw socket and read until the first row arrives.
fn start_sweep(addr: SocketAddr, body: &Value) -> std::net::TcpStream {
    let mut sock = std::net::TcpStream::connect(addr).unwrap();
    let b = body.to_string();
    write!(
        sock,
        "POST /api/sweep HTTP/1.1\r\nHost: {addr}\r\nContent-Type: application/json\r\nContent-Length: {}\r\n\r\n{b}",
        b.len()
    )
    .unwrap();
    sock.set_read_timeout(Some(Duration::from_secs(30)))
        .unwrap();
    let mut seen = Vec::new();
    let mut buf = [0u8; 4096];
    while !String::from_utf8_lossy(&seen).contains("event: row") {
        let n = sock.read(&mut buf).unwrap();
        assert!(n > 0, "connection closed before the first row");
        seen.extend_from_slice(&buf[..n]);
    }
    sock
}

#[tokio::test(flavor = "multi_thread", worker_threads = 4)]
async fn a_client_that_disconnects_mid_sweep_stops_the_work() {
    let addr = spawn_server(Limits::default()).await;
    // 2000 full-model points: minutes of work if it were not stopped.
    let body = json!({"base": {"preset": "fig2", "model": "full", "t_end": 5}, "axes": [
        {"axis": "x_dot0", "start": 1, "stop": 10, "n": 40},
        {"axis": "xi", "start": 0.1, "stop": 1, "n": 50}]});
    let sock = tokio::task::spawn_blocking(move || start_sweep(addr, &body))
        .await
        .unwrap();
    assert_eq!(health(addr).await["sweeps_running"], 1);
    drop(sock);
    let t0 = Instant::now();
    loop {
        let h = health(addr).await;
        if h["sweeps_running"] == 0 && h["solves_running"] == 0 {
            break;
        }
        assert!(
            t0.elapsed() < Duration::from_secs(20),
            "sweep still running: {h}"
        );
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
    let a = health(addr).await["sweep_points_evaluated"]
        .as_u64()
        .unwrap();
    tokio::time::sleep(Duration::from_millis(500)).await;
    let b = health(addr).await["sweep_points_evaluated"]
        .as_u64()
        .unwrap();
    assert_eq!(a, b, "points still being evaluated after the stop");
    assert!(a < 2000, "the whole sweep ran ({a} points)");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 4)]
async fn a_full_queue_is_503_naming_the_flag() {
    // One slot, held by a long sweep; one run may wait, the next is refused.
    let addr = spawn_server(Limits {
        max_concurrent: 1,
        max_queue: 1,
        ..Limits::default()
    })
    .await;
    let body = json!({"base": {"preset": "fig2", "model": "full", "t_end": 5}, "axes": [
        {"axis": "x_dot0", "start": 1, "stop": 10, "n": 1000}]});
    let sock = tokio::task::spawn_blocking(move || start_sweep(addr, &body))
        .await
        .unwrap();
    let client = reqwest::Client::new();
    let url = format!("http://{addr}/api/run");
    let waiting = tokio::spawn({
        let (client, url) = (client.clone(), url.clone());
        async move {
            client
                .post(url)
                .json(&json!({"preset": "fig4"}))
                .send()
                .await
                .unwrap()
                .status()
        }
    });
    let t0 = Instant::now();
    while health(addr).await["solves_queued"] != 1 {
        assert!(t0.elapsed() < Duration::from_secs(10));
        tokio::time::sleep(Duration::from_millis(10)).await;
    }
    let r = client
        .post(&url)
        .json(&json!({"preset": "fig4"}))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), reqwest::StatusCode::SERVICE_UNAVAILABLE);
    let v: Value = r.json().await.unwrap();
    assert_eq!(v["error"]["limit"], "max_queue");
    assert_error(&v, None, "--max-queue");
    // The client goes away: the sweep stops and the waiting run is answered.
    drop(sock);
    assert_eq!(waiting.await.unwrap(), reqwest::StatusCode::OK);
}

const LONG_RUN_GRID: usize = 16001;

/// A full-model run of many seconds (Fig. 2 to T = 1000 on 16001 nodes; 877
/// steps of about 6 ms on half that grid), stopping at each step if cancelled.
fn long_run() -> Value {
    json!({"preset": "fig2", "model": "full", "t_end": 1000,
        "n_grid": LONG_RUN_GRID, "samples": 11})
}

/// Send a run over a raw socket (the answer is never read).
fn start_run(addr: SocketAddr, body: &Value) -> std::net::TcpStream {
    let mut sock = std::net::TcpStream::connect(addr).unwrap();
    let b = body.to_string();
    write!(
        sock,
        "POST /api/run HTTP/1.1\r\nHost: {addr}\r\nContent-Type: application/json\r\nContent-Length: {}\r\n\r\n{b}",
        b.len()
    )
    .unwrap();
    sock
}

#[tokio::test(flavor = "multi_thread", worker_threads = 4)]
async fn a_client_that_disconnects_mid_run_stops_the_solve() {
    let addr = spawn_server(Limits {
        time_limit: Duration::from_secs(600),
        max_n_grid: LONG_RUN_GRID,
        ..Limits::default()
    })
    .await;
    // A full-model run on a fine grid (this server allows one) to the
    // longest end time allowed: about 10 s of CPU time if not stopped, a few
    // milliseconds per integrator step.
    let body = long_run();
    let sock = start_run(addr, &body);
    let t0 = Instant::now();
    while health(addr).await["solves_running"] != 1 {
        assert!(
            t0.elapsed() < Duration::from_secs(10),
            "the run did not start"
        );
        tokio::time::sleep(Duration::from_millis(10)).await;
    }
    // Still running a while later: this run is long.
    tokio::time::sleep(Duration::from_millis(500)).await;
    let h = health(addr).await;
    assert_eq!(h["solves_running"], 1, "{h}");
    assert_eq!(h["solves_cancelled"], 0, "{h}");
    drop(sock);
    let t1 = Instant::now();
    loop {
        let h = health(addr).await;
        if h["solves_running"] == 0 {
            assert_eq!(h["solves_cancelled"], 1, "{h}");
            assert_eq!(h["requests_completed"], 0, "{h}");
            break;
        }
        assert!(
            t1.elapsed() < Duration::from_secs(3),
            "the run kept going after its client left: {h}"
        );
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
    // The slot is free again: a run is answered at once.
    let r = reqwest::Client::new()
        .post(format!("http://{addr}/api/run"))
        .json(&json!({"preset": "fig4"}))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), reqwest::StatusCode::OK);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 4)]
async fn a_run_over_the_time_limit_is_stopped_not_left_running() {
    let addr = spawn_server(Limits {
        time_limit: Duration::from_millis(300),
        max_n_grid: LONG_RUN_GRID,
        ..Limits::default()
    })
    .await;
    let body = long_run();
    let t0 = Instant::now();
    let r = reqwest::Client::new()
        .post(format!("http://{addr}/api/run"))
        .json(&body)
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), reqwest::StatusCode::SERVICE_UNAVAILABLE);
    let v: Value = r.json().await.unwrap();
    assert_eq!(v["error"]["limit"], "time_limit", "{v}");
    loop {
        let h = health(addr).await;
        if h["solves_running"] == 0 {
            assert_eq!(h["solves_cancelled"], 1, "{h}");
            break;
        }
        assert!(
            t0.elapsed() < Duration::from_secs(3),
            "the run kept going past its time limit: {h}"
        );
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
}

/// The wall law is a key of `/api/run` like any other: the full model on
/// a Kelvin-Voigt wall and the asymptotic model on the incompressible layer
/// (whose normal singular height is `((21/8) kappa xi)^(2/9)`,
/// docs/wall-laws.md) give the library's summaries; a law the model does not
/// take is a 422 (well-formed but inconsistent input) naming the mismatch.
#[tokio::test]
async fn run_takes_the_wall_law() {
    let kv = json!({"preset": "fig2", "model": "full", "n_grid": 101, "t_end": 0.5,
        "wall": "kelvin-voigt", "tau": 0.05});
    let (s, v) = call(&app(), "POST", "/api/run", kv.clone()).await;
    assert_eq!(s, StatusCode::OK, "{v}");
    assert_eq!(v["wall"], "kelvin-voigt");
    let mut summary = v.clone();
    summary.as_object_mut().unwrap().remove("samples");
    assert_eq!(summary, library_summary(&kv));
    let inc = json!({"preset": "fig5-fast", "wall": "incompressible"});
    let (s, v) = call(&app(), "POST", "/api/run", inc).await;
    assert_eq!(s, StatusCode::OK, "{v}");
    let normal = v["singular_heights"]
        .as_array()
        .unwrap()
        .iter()
        .find(|h| h["block"] == "normal")
        .unwrap()["height"]
        .as_f64()
        .unwrap();
    assert!(
        (normal - (21.0f64 / 8.0 * 0.1).powf(2.0 / 9.0)).abs() < 1e-12,
        "{normal}"
    );
    let bad = json!({"preset": "fig2", "model": "rigid", "wall": "incompressible"});
    let (s, v) = call(&app(), "POST", "/api/run", bad).await;
    assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY, "{v}");
    assert!(
        v["error"]["message"]
            .as_str()
            .unwrap()
            .contains("needs model = full"),
        "{v}"
    );
}
