//! The C ABI from C: `tests/c/plan_ur5e.c` is compiled with the system
//! `cc` against the static library and the checked-in header, run, and its
//! figures compared with the Rust API's; under valgrind too when it is
//! installed (no invalid access, no definite leak). Also the Rust side of
//! the ABI's guarantees: null and freed handles are statuses, a panic never
//! unwinds out.

#![cfg(feature = "ffi")]

use std::path::PathBuf;
use std::process::Command;
use tangent::ffi::*;

fn root(rel: &str) -> String {
    format!("{}/{rel}", env!("CARGO_MANIFEST_DIR"))
}

/// `target/<profile>`, whose `deps/` holds `libtangent.a` for this run.
fn profile_dir() -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    exe.parent().unwrap().parent().unwrap().to_path_buf()
}

fn have(tool: &str) -> bool {
    Command::new(tool)
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success())
}

/// Compiles the C host; `None` when there is no C compiler.
fn build_c_host() -> Option<PathBuf> {
    if !have("cc") {
        eprintln!("no `cc`: the C host is not built");
        return None;
    }
    // `cargo test` builds the static library into deps/ (only `cargo
    // build` copies it up to the profile directory).
    let dir = profile_dir();
    let lib = [dir.join("deps/libtangent.a"), dir.join("libtangent.a")]
        .into_iter()
        .find(|p| p.exists())
        .unwrap_or_else(|| panic!("no libtangent.a under {}", dir.display()));
    let exe = std::env::temp_dir().join(format!("tangent-c-host-{}", std::process::id()));
    let out = Command::new("cc")
        .args(["-std=c11", "-O1", "-g", "-Wall", "-Wextra", "-Werror", "-I"])
        .arg(root("src/ffi"))
        .arg(root("tests/c/plan_ur5e.c"))
        .arg(&lib)
        .args([
            "-lgcc_s",
            "-lutil",
            "-lrt",
            "-lpthread",
            "-lm",
            "-ldl",
            "-lc",
            "-o",
        ])
        .arg(&exe)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "cc failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    Some(exe)
}

fn values(text: &str, key: &str) -> Vec<f64> {
    let line = text
        .lines()
        .find(|l| l.split_whitespace().next() == Some(key))
        .unwrap_or_else(|| panic!("no `{key}` in:\n{text}"));
    line.split_whitespace()
        .skip(1)
        .map(|v| v.parse().unwrap())
        .collect()
}

#[test]
fn a_c_host_plans_samples_and_is_told_of_bad_input() {
    let Some(exe) = build_c_host() else { return };
    let plan_file = root("examples/scenes/ur5e_plan.json");
    let out = Command::new(&exe).arg(&plan_file).output().unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout).to_string();
    assert!(
        out.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(values(&stdout, "failures"), [0.0]);

    // The same figures from the Rust API.
    let file = tangent::format::plan::PlanFile::read(plan_file.as_ref()).unwrap();
    let planner = file.planner().unwrap();
    let result = planner.plan(&file.request).unwrap();
    let path = result.path.unwrap();
    assert_eq!(values(&stdout, "plan_T"), [path.t_final()]);
    // Samples every 1 ms from 0 in the plan's own time, and at T.
    let rows = values(&stdout, "plan_rows")[0] as usize;
    let tf = path.t_final();
    let on_grid = ((tf * 1000.0).floor() / 1000.0 - tf).abs() == 0.0;
    assert_eq!(
        rows,
        (tf * 1000.0).floor() as usize + 1 + usize::from(!on_grid)
    );
    let row = values(&stdout, "plan_row");
    let t = row[1];
    assert_eq!(t, row[0] / 1000.0);
    let mut s = tangent::planner::PathSample::new(6);
    path.at(t, &mut s);
    let rust: Vec<f64> = std::iter::once(t)
        .chain(s.tip.iter().flat_map(|v| v.iter().copied()))
        .chain(s.q.iter().copied())
        .chain(s.qd.iter().copied())
        .chain(s.qdd.iter().copied())
        .collect();
    assert_eq!(&row[1..], &rust[..]);
    // And the joints there put the tip where the plan says.
    let fk = planner.chain().fk(&s.q).unwrap().translation.vector;
    assert!((fk - s.tip[0]).norm() < 1e-9);
    let t = values(&stdout, "solve_T")[0];
    let rust = tangent::solve_slice(&[15.0, 10.0], &[-1.0, 4.0], 1.0).unwrap();
    assert_eq!(t, rust.t_final());
    assert!(values(&stdout, "move_T")[0] > 0.0);

    // Under valgrind, when there is one: no invalid access, no definite
    // leak (thread-locals of the worker pool stay reachable).
    if have("valgrind") {
        let out = Command::new("valgrind")
            .args([
                "--error-exitcode=99",
                "--leak-check=full",
                "--errors-for-leak-kinds=definite",
                "--quiet",
            ])
            .arg(&exe)
            .arg(&plan_file)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "valgrind:\n{}",
            String::from_utf8_lossy(&out.stderr)
        );
    } else {
        eprintln!("no valgrind: the C host ran without it");
    }
    let _ = std::fs::remove_file(&exe);
}

#[test]
fn null_freed_and_foreign_handles_are_statuses() {
    unsafe {
        let mut t = 0.0;
        assert_eq!(
            tangent_solution_duration(std::ptr::null(), &mut t),
            TangentStatus::NullPointer
        );
        let mut sol = std::ptr::null_mut();
        let (w, z) = ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0]);
        assert_eq!(
            tangent_solve(w.as_ptr(), z.as_ptr(), 3, 2.0, &mut sol),
            TangentStatus::Ok
        );
        assert_eq!(tangent_solution_duration(sol, &mut t), TangentStatus::Ok);
        let rust = tangent::solve_slice(&w, &z, 2.0).unwrap();
        assert_eq!(t, rust.t_final());
        // A solution is not a plan.
        assert_eq!(
            tangent_plan_duration(sol.cast(), &mut t),
            TangentStatus::InvalidHandle
        );
        // A pointer this library never made.
        let mut local = 0u64;
        assert_eq!(
            tangent_solution_duration((&mut local as *mut u64).cast(), &mut t),
            TangentStatus::InvalidHandle
        );
        assert_eq!(tangent_solution_free(sol), TangentStatus::Ok);
        assert_eq!(tangent_solution_free(sol), TangentStatus::InvalidHandle);
        assert_eq!(
            tangent_solution_duration(sol, &mut t),
            TangentStatus::InvalidHandle
        );
        let message = std::ffi::CStr::from_ptr(tangent_last_error_message())
            .to_str()
            .unwrap();
        assert!(message.contains("not a live handle"), "{message}");
        // Errors are per thread: another thread sees none.
        let other = std::thread::spawn(|| {
            std::ffi::CStr::from_ptr(tangent_last_error_message())
                .to_str()
                .unwrap()
                .to_string()
        })
        .join()
        .unwrap();
        assert_eq!(other, "");
        // Out-of-range input is a status with the value in the message.
        let nan = [f64::NAN, 0.0, 0.0];
        assert_eq!(
            tangent_solve(nan.as_ptr(), z.as_ptr(), 3, 2.0, &mut sol),
            TangentStatus::InvalidInput
        );
        let message = std::ffi::CStr::from_ptr(tangent_last_error_message())
            .to_str()
            .unwrap();
        assert!(message.starts_with("tangent_solve: "), "{message}");
    }
}
