//! Corrupted URDF text never panics the loader: every result is a model or
//! a typed error. Mutations of the bundled models: deleted, duplicated and
//! replaced spans, and numbers replaced by NaN, infinities, negatives or
//! garbage; nesting far past the parser's depth; files past the size
//! limit.

use proptest::prelude::*;
use std::path::Path;
use tangent::robot::{LoadOptions, Robot};

fn bundled(name: &str) -> String {
    std::fs::read_to_string(format!(
        "{}/robots/{name}/{name}.urdf",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

fn load(text: &str, name: &str) {
    let dir = format!("{}/robots/{name}", env!("CARGO_MANIFEST_DIR"));
    match Robot::from_urdf_str(text, Path::new(&dir), &LoadOptions::default()) {
        Ok(robot) => {
            // A model that loads also yields chains or typed errors.
            let tip = robot.default_tip().map(str::to_string);
            if let Ok(tip) = tip {
                if let Ok(chain) = robot.chain(robot.root_name(), &tip) {
                    let _ = chain.fk(&vec![0.1; chain.dof()]);
                }
            }
        }
        Err(e) => assert!(!e.to_string().is_empty() && !e.kind().is_empty()),
    }
}

const NAMES: [&str; 4] = ["ur5e", "panda", "iiwa14", "planar3r"];
const JUNK: [&str; 8] = ["nan", "inf", "-inf", "-1", "0", "1e400", "x", ""];

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn span_mutations_never_panic(robot in 0..4usize, start in 0.0..1.0f64, len in 0..200usize, op in 0..3u8) {
        let text = bundled(NAMES[robot]);
        let a = ((text.len() as f64 * start) as usize).min(text.len());
        let b = (a + len).min(text.len());
        let (a, b) = (floor_char(&text, a), floor_char(&text, b));
        let mutated = match op {
            0 => format!("{}{}", &text[..a], &text[b..]),
            1 => format!("{}{}{}", &text[..b], &text[a..b], &text[b..]),
            _ => format!("{}<joint name=\"x\" type=\"fixed\">{}", &text[..a], &text[b..]),
        };
        load(&mutated, NAMES[robot]);
    }

    #[test]
    fn number_mutations_never_panic(robot in 0..4usize, which in 0..400usize, junk in 0..8usize) {
        let text = bundled(NAMES[robot]);
        // Replace the which-th number in an attribute by junk.
        let spans: Vec<(usize, usize)> = number_spans(&text);
        prop_assume!(!spans.is_empty());
        let (a, b) = spans[which % spans.len()];
        let mutated = format!("{}{}{}", &text[..a], JUNK[junk], &text[b..]);
        load(&mutated, NAMES[robot]);
    }
}

fn floor_char(s: &str, mut i: usize) -> usize {
    while !s.is_char_boundary(i) {
        i -= 1;
    }
    i
}

/// Byte spans of the numbers inside quoted attribute values.
fn number_spans(text: &str) -> Vec<(usize, usize)> {
    let bytes = text.as_bytes();
    let mut out = Vec::new();
    let mut in_quote = false;
    let mut i = 0;
    while i < bytes.len() {
        let c = bytes[i];
        if c == b'"' {
            in_quote = !in_quote;
            i += 1;
            continue;
        }
        if in_quote && (c.is_ascii_digit() || c == b'-' || c == b'.') {
            let start = i;
            while i < bytes.len() && (bytes[i].is_ascii_digit() || b"-.eE+".contains(&bytes[i])) {
                i += 1;
            }
            out.push((start, i));
            continue;
        }
        i += 1;
    }
    out
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// A bundled model wrapped in `depth` nested elements at a random
    /// place: a model or a typed error (`too_deep` past the limit), never a
    /// stack overflow.
    #[test]
    fn deep_nesting_is_refused_not_overflowed(robot in 0..NAMES.len(), depth in 1usize..40_000, at in 0usize..1_000_000) {
        let text = bundled(NAMES[robot]);
        let cut = floor_char(&text, text.find("<link").unwrap() + at % 200);
        let cut = text[..cut].rfind('>').map_or(cut, |p| p + 1);
        let mutated = format!("{}{}{}{}", &text[..cut], "<x>".repeat(depth), "</x>".repeat(depth), &text[cut..]);
        let result = Robot::from_urdf_str(&mutated, Path::new("."), &LoadOptions { check_meshes: false, ..LoadOptions::default() });
        if depth + 2 > tangent::robot::load::MAX_XML_DEPTH {
            let e = result.expect_err("deeper than the limit");
            prop_assert_eq!(e.kind(), "too_deep");
        } else {
            load(&mutated, NAMES[robot]);
        }
    }
}

#[test]
fn a_urdf_over_the_size_limit_is_refused_before_it_is_parsed() {
    let path = std::env::temp_dir().join(format!("tangent-fuzz-{}-big.urdf", std::process::id()));
    let limit = tangent::robot::load::MAX_URDF_BYTES as usize;
    let mut text = String::from(r#"<robot name="big"><link name="a"/>"#);
    text.push_str(&"<!-- padding -->".repeat(limit / 16 + 1));
    text.push_str("</robot>");
    std::fs::write(&path, &text).unwrap();
    let e = Robot::from_file(&path).unwrap_err();
    std::fs::remove_file(&path).unwrap();
    assert_eq!(e.kind(), "too_large", "{e}");
    assert!(e.to_string().contains(&limit.to_string()), "{e}");
    // Just under the limit, the same padding loads.
    let small = text.replacen(
        &"<!-- padding -->".repeat(limit / 16 + 1),
        "<!-- padding -->",
        1,
    );
    assert!(Robot::from_urdf_str(&small, std::path::Path::new("."), &Default::default()).is_ok());
}
