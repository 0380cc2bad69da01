//! The servo side's commands: `tangent replan`, `tangent lqr`,
//! `tangent fixed-modes` (records, error records, exit codes).

mod cli_common;
use cli_common::tangent;

use serde_json::Value;

fn lines(out: &str) -> Vec<Value> {
    out.lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

/// A scratch file holding `text`, removed when the first value is dropped,
/// and its path.
fn spec_file(name: &str, text: &str) -> (tempfile::TempPath, String) {
    cli_common::scratch_file("tangent-cli-servo", name, text)
}

#[test]
fn replan_reports_arrival_with_the_documented_fields() {
    let (_file, path) = spec_file(
        "ok.json",
        r#"{"w0": [0.4, -0.2, 0.1], "z0": [0.0, 0.5, 0.0], "rbar": 4.0, "rate_hz": 1000,
            "disturbance": null, "actuator_gain": 1.0,
            "tolerance": {"position": 1e-6, "velocity": 1e-6}}"#,
    );
    let (code, out, err) = tangent(&["replan", &path], "");
    assert_eq!(code, 0, "{err}");
    let r: Value = serde_json::from_str(out.trim()).unwrap();
    for field in [
        "arrived",
        "t_arrival",
        "T_planned",
        "final_error",
        "resolves",
        "ns_per_resolve",
        "max_control_norm",
    ] {
        assert!(r.get(field).is_some(), "{field} missing: {out}");
    }
    assert_eq!(r["arrived"], true);
    let (t, tp) = (
        r["t_arrival"].as_f64().unwrap(),
        r["T_planned"].as_f64().unwrap(),
    );
    assert!(t >= tp && t - tp < 1e-3, "{t} {tp}");
    assert!(r["max_control_norm"].as_f64().unwrap() <= 4.0);
    assert!(r["ns_per_resolve"]["median"].as_f64().unwrap() > 0.0);
}

#[test]
fn replan_with_every_disturbance_arrives() {
    for (name, disturbance, gain) in [
        (
            "pulse.json",
            r#"{"kind": "pulse", "t": 0.1, "duration": 0.05, "acceleration": [1.0, -1.0]}"#,
            1.0,
        ),
        (
            "noise.json",
            r#"{"kind": "noise", "sigma": 1e-4, "seed": 7}"#,
            1.0,
        ),
        ("weak.json", "null", 0.8),
    ] {
        let (_file, path) = spec_file(
            name,
            &format!(
                r#"{{"w0": [0.3, 0.1], "z0": [-0.2, 0.4], "rbar": 3.0, "rate_hz": 500,
                    "disturbance": {disturbance}, "actuator_gain": {gain}}}"#
            ),
        );
        let (code, out, err) = tangent(&["replan", &path], "");
        assert_eq!(code, 0, "{name}: {out} {err}");
        let r: Value = serde_json::from_str(out.trim()).unwrap();
        assert_eq!(r["arrived"], true, "{name}");
        assert!(r["max_control_norm"].as_f64().unwrap() <= 3.0);
    }
}

#[test]
fn replan_that_does_not_arrive_exits_1_and_bad_specs_exit_2() {
    let (_file, path) = spec_file(
        "noisy.json",
        r#"{"w0": [1.0], "z0": [0.0], "rbar": 1.0, "rate_hz": 100,
            "disturbance": {"kind": "noise", "sigma": 1.0, "seed": 1}, "max_time": 4.0}"#,
    );
    let (code, out, _) = tangent(&["replan", &path], "");
    assert_eq!(code, 1);
    let r: Value = serde_json::from_str(out.trim()).unwrap();
    assert_eq!(r["arrived"], false);
    assert_eq!(r["t_arrival"], Value::Null);
    for (name, text, needle) in [
        (
            "neg.json",
            r#"{"w0": [1], "z0": [0], "rbar": -1, "rate_hz": 100}"#,
            "rbar",
        ),
        (
            "zero.json",
            r#"{"w0": [1], "z0": [0], "rbar": 1, "rate_hz": 0}"#,
            "rate_hz",
        ),
        (
            "dims.json",
            r#"{"w0": [1, 2], "z0": [0], "rbar": 1, "rate_hz": 10}"#,
            "z0",
        ),
        (
            "four.json",
            r#"{"w0": [1, 2, 3, 4], "z0": [0, 0, 0, 0], "rbar": 1, "rate_hz": 10}"#,
            "w0",
        ),
        (
            "huge.json",
            r#"{"w0": [1e400], "z0": [0], "rbar": 1, "rate_hz": 10}"#,
            "huge.json",
        ),
        (
            "unknown.json",
            r#"{"w0": [1], "z0": [0], "rbar": 1, "rate_hz": 10, "gain": 2}"#,
            "unknown field",
        ),
        (
            "kind.json",
            r#"{"w0": [1], "z0": [0], "rbar": 1, "rate_hz": 10, "disturbance": {"kind": "wind"}}"#,
            "wind",
        ),
        (
            "missing.json",
            r#"{"w0": [1], "z0": [0], "rate_hz": 10}"#,
            "rbar",
        ),
        ("broken.json", r#"{"w0": [1"#, "broken.json"),
    ] {
        let (_file, path) = spec_file(name, text);
        let (code, out, err) = tangent(&["replan", &path], "");
        assert_eq!(code, 2, "{name}: {out}");
        assert!(out.is_empty());
        assert_eq!(err.lines().count(), 1, "{name}: {err}");
        assert!(err.contains(needle), "{name}: {err}");
    }
    let (code, _, err) = tangent(&["replan", "/nonexistent/spec.json"], "");
    assert_eq!(code, 2);
    assert!(err.contains("/nonexistent/spec.json"));
}

#[test]
fn lqr_lines_give_gains_or_error_records_in_order() {
    let input = concat!(
        r#"{"A":[[1,0.1],[0,1]],"B":[[0.005],[0.1]],"Q":[[1,0],[0,1]],"R":[[1]],"alpha":0.5,"beta":0.2,"id":"a"}"#,
        "\n",
        r#"{"A":[[1,0.1],[0,1]],"B":[[0.005],[0.1]],"Q":[[1,0],[0,1]],"R":[[1]]}"#,
        "\n\n",
        r#"{"A":[[1,0.1],[0,1]],"B":[[0.005],[0.1]],"Q":[[1,0],[0,1]],"R":[[1]],"alpha":0.9,"beta":0.2}"#,
        "\n",
        r#"{"A":[[0.9,0],[0,1.2]],"B":[[1],[0]],"Q":[[1,0],[0,1]],"R":[[1]],"id":7}"#,
        "\n",
        r#"{"A":[[1,0.1],[0,1]],"B":[[0.005],[0.1]],"Q":[[1,0.5],[0,1]],"R":[[1]]}"#,
        "\n",
        r#"{"A":[[1,0.1],[0,1]],"B":[[0.005],[0.1]],"Q":[[1,0],[0,1]],"R":[[1]],"alpha":1e400}"#,
        "\n",
        "[1, 2]\n",
        "{\"A\": \n",
    );
    let (code, out, _) = tangent(&["lqr"], input);
    assert_eq!(code, 1);
    let r = lines(&out);
    assert_eq!(r.len(), 8);
    assert_eq!(r[0]["id"], "a");
    assert_eq!(r[0]["line"], 1);
    for z in r[0]["eigenvalues"].as_array().unwrap() {
        let (re, im) = (z[0].as_f64().unwrap(), z[1].as_f64().unwrap());
        assert!((re - 0.2).hypot(im) < 0.5);
    }
    assert!(r[0]["riccati_residual"].as_f64().unwrap() < 1e-13);
    // The README's figures.
    let k = &r[0]["K"][0];
    assert_eq!(
        format!(
            "{:.2} {:.2}",
            k[0].as_f64().unwrap(),
            k[1].as_f64().unwrap()
        ),
        "24.17 8.62"
    );
    assert_eq!(
        format!("{:.3}", r[0]["eigenvalues"][0][0].as_f64().unwrap()),
        "0.508"
    );
    assert_eq!(r[1]["line"], 2);
    assert!(r[1]["K"].is_array());
    let kinds: Vec<&str> = r[2..]
        .iter()
        .map(|x| x["error"]["kind"].as_str().unwrap())
        .collect();
    assert_eq!(
        kinds,
        [
            "invalid_disk",
            "uncontrollable",
            "not_symmetric",
            "invalid_field",
            "not_an_object",
            "invalid_json"
        ]
    );
    assert_eq!(r[2]["line"], 4);
    assert_eq!(r[3]["id"], 7);
}

#[test]
fn fixed_mode_lines_reproduce_example_20_and_find_a_planted_mode() {
    let input = concat!(
        r#"{"A":[[[1,0,-1],[2]],[[-3],[1,-4]]],"B1":[[1,11]],"B2":[[1,-5]],"id":"(20)"}"#,
        "\n",
        r#"{"A":[[[1,0,-1],[2]],[[-3],[1,-4]]],"B1":[[[1,11]],[[0]]],"B2":[[[0]],[[1,-5]]]}"#,
        "\n",
        r#"{"A":[[[1,-1],[1]],[[0],[1,2]]],"B1":[[1,-1]],"B2":[[1]]}"#,
        "\n",
        r#"{"A":[[[1,0],[1,0]],[[1],[1]]],"B1":[[1]],"B2":[[1]]}"#,
        "\n",
        r#"{"A":[[[1,0],[1]],[[1]]],"B1":[[1]],"B2":[[1]]}"#,
        "\n",
        r#"{"A":[[[1,0]]],"B1":[[1]]}"#,
        "\n",
    );
    let (code, out, _) = tangent(&["fixed-modes"], input);
    assert_eq!(code, 1);
    let r = lines(&out);
    assert_eq!(r.len(), 6);
    for x in &r[..2] {
        assert_eq!(x["fixed_modes"].as_array().unwrap().len(), 0);
        assert_eq!(x["conditions"]["subsystem_1"], true);
        assert_eq!(x["conditions"]["subsystem_2"], true);
        assert_eq!(x["conditions"]["whole"], true);
    }
    assert_eq!(r[0]["id"], "(20)");
    let roots: Vec<String> = r[0]["open_loop"]
        .as_array()
        .unwrap()
        .iter()
        .map(|z| format!("{:.3}", z[0].as_f64().unwrap()))
        .collect();
    assert_eq!(roots, ["-1.449", "2.000", "3.449"]);
    let modes = r[2]["fixed_modes"].as_array().unwrap();
    assert_eq!(modes.len(), 1);
    assert!((modes[0][0].as_f64().unwrap() - 1.0).abs() < 1e-12);
    assert_eq!(r[2]["conditions"]["subsystem_1"], false);
    let kinds: Vec<&str> = r[3..]
        .iter()
        .map(|x| x["error"]["kind"].as_str().unwrap())
        .collect();
    assert_eq!(kinds, ["singular", "invalid_shape", "invalid_field"]);
}

/// Hostile numbers (1e300, 1e-300, zeros) in well-formed records: every
/// line is answered by a result or an error record, nothing panics.
#[test]
fn extreme_values_give_records_never_a_panic() {
    let mut g = tangent::rng::SplitMix64::new(77);
    let mut pick = |g: &mut tangent::rng::SplitMix64| {
        let v = [1e300, -1e300, 1e-300, 0.0, 7.0, -2.5, 1e150, 3.0];
        v[(g.next_u64() % v.len() as u64) as usize]
    };
    let (mut lqr, mut modes) = (String::new(), String::new());
    for _ in 0..300 {
        let n = 1 + (g.next_u64() % 4) as usize;
        let mat = |g: &mut tangent::rng::SplitMix64,
                   r: usize,
                   c: usize,
                   pick: &mut dyn FnMut(&mut tangent::rng::SplitMix64) -> f64| {
            (0..r)
                .map(|_| (0..c).map(|_| pick(g)).collect::<Vec<f64>>())
                .collect::<Vec<_>>()
        };
        let a = mat(&mut g, n, n, &mut pick);
        let b = mat(&mut g, n, 1, &mut pick);
        let q = mat(&mut g, n, n, &mut pick);
        lqr += &format!(
            "{}\n",
            serde_json::json!({"A": a, "B": b, "Q": q, "R": [[pick(&mut g)]], "alpha": 0.5, "beta": 0.1})
        );
        let poly = |g: &mut tangent::rng::SplitMix64,
                    pick: &mut dyn FnMut(&mut tangent::rng::SplitMix64) -> f64| {
            let d = (g.next_u64() % 4) as usize;
            (0..=d).map(|_| pick(g)).collect::<Vec<f64>>()
        };
        let pm = |g: &mut tangent::rng::SplitMix64,
                  r: usize,
                  c: usize,
                  pick: &mut dyn FnMut(&mut tangent::rng::SplitMix64) -> f64| {
            (0..r)
                .map(|_| (0..c).map(|_| poly(g, pick)).collect::<Vec<_>>())
                .collect::<Vec<_>>()
        };
        let n1 = 1 + (g.next_u64() % 2) as usize;
        let pa = pm(&mut g, n1 + 1, n1 + 1, &mut pick);
        let p1 = pm(&mut g, n1, 1, &mut pick);
        let p2 = pm(&mut g, 1, 1, &mut pick);
        modes += &format!("{}\n", serde_json::json!({"A": pa, "B1": p1, "B2": p2}));
    }
    for (command, input) in [("lqr", &lqr), ("fixed-modes", &modes)] {
        let (code, out, err) = tangent(&[command], input);
        assert!(code == 0 || code == 1, "{command}: exit {code}: {err}");
        assert!(!err.contains("panicked"), "{command}: {err}");
        let records = lines(&out);
        assert_eq!(records.len(), 300, "{command}");
        for (i, r) in records.iter().enumerate() {
            assert_eq!(r["line"], i + 1);
            assert!(
                r.get("error").is_some() || r.get("K").is_some() || r.get("fixed_modes").is_some()
            );
        }
    }
}
