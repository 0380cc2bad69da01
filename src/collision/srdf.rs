//! SRDF files: the self-collision pairs a robot never needs checked.
//!
//! Only `<disable_collisions link1=".." link2=".." reason=".."/>` is read
//! (groups, end effectors and virtual joints are MoveIt's business and are
//! ignored). [`generate`] writes such pairs the way MoveIt's setup assistant
//! does: a pair is disabled when it is
//! * `Adjacent`: no more than one moving joint between the links (parent and
//!   child with fixed joints folded, or rigidly attached to each other);
//! * `Default`: in contact at the default configuration (every joint at 0,
//!   clamped into its limits);
//! * `Always`: in contact in at least [`SrdfOptions::always_fraction`] of
//!   [`SrdfOptions::samples`] random configurations (uniform within the
//!   limits, continuous joints over one turn, splitmix64 seeded with
//!   [`SrdfOptions::seed`]);
//! * `Never`: in contact in none of them.
//!
//! `Never` is a sampling verdict, as in MoveIt: a pair that collides only in
//! a sliver of joint space thinner than the sampling can see is disabled.
//! Raise the sample count for more certainty.

use super::error::CollisionError;
use super::model::CollisionModel;
use crate::rng::SplitMix64;
use crate::robot::Chain;
use std::fmt::Write as _;
use std::path::Path;

/// One disabled pair.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DisabledPair {
    /// First link.
    pub link1: String,
    /// Second link.
    pub link2: String,
    /// Why (`Adjacent`, `Default`, `Always`, `Never`, or the file's text).
    pub reason: String,
}

/// The collision part of an SRDF.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Srdf {
    /// The robot name the file gives.
    pub robot: String,
    /// The disabled pairs.
    pub disabled: Vec<DisabledPair>,
}

impl Srdf {
    /// Reads an SRDF file.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Srdf, CollisionError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| CollisionError::Srdf {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        Srdf::parse(&text, path)
    }

    /// Parses SRDF text; `path` is only shown in errors.
    pub fn parse(text: &str, path: &Path) -> Result<Srdf, CollisionError> {
        let bad = |message: String| CollisionError::Srdf {
            path: path.to_path_buf(),
            message,
        };
        let doc = roxmltree::Document::parse(text).map_err(|e| bad(e.to_string()))?;
        let root = doc.root_element();
        if root.tag_name().name() != "robot" {
            return Err(bad(format!(
                "the root element is <{}>, not <robot>",
                root.tag_name().name()
            )));
        }
        let mut disabled = Vec::new();
        for node in root
            .children()
            .filter(|n| n.has_tag_name("disable_collisions"))
        {
            let at = |name: &str| {
                node.attribute(name).map(str::to_string).ok_or_else(|| {
                    let pos = doc.text_pos_at(node.range().start);
                    bad(format!(
                        "<disable_collisions> at line {} has no `{name}`",
                        pos.row
                    ))
                })
            };
            disabled.push(DisabledPair {
                link1: at("link1")?,
                link2: at("link2")?,
                reason: node.attribute("reason").unwrap_or("").to_string(),
            });
        }
        Ok(Srdf {
            robot: root.attribute("name").unwrap_or("").to_string(),
            disabled,
        })
    }

    /// The disabled pairs by name.
    pub fn pairs(&self) -> Vec<(String, String)> {
        self.disabled
            .iter()
            .map(|p| (p.link1.clone(), p.link2.clone()))
            .collect()
    }

    /// The file text, with `comments` (one line each) after the XML
    /// declaration.
    pub fn to_xml(&self, comments: &[String]) -> String {
        let esc = |s: &str| {
            s.replace('&', "&amp;")
                .replace('"', "&quot;")
                .replace('<', "&lt;")
                .replace('>', "&gt;")
        };
        let mut out = String::from("<?xml version=\"1.0\"?>\n");
        for c in comments {
            let _ = writeln!(out, "<!-- {} -->", c.replace("--", "- -"));
        }
        let _ = writeln!(out, "<robot name=\"{}\">", esc(&self.robot));
        for p in &self.disabled {
            let _ = writeln!(
                out,
                "  <disable_collisions link1=\"{}\" link2=\"{}\" reason=\"{}\"/>",
                esc(&p.link1),
                esc(&p.link2),
                esc(&p.reason)
            );
        }
        out.push_str("</robot>\n");
        out
    }
}

/// Options of [`generate`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SrdfOptions {
    /// Random configurations sampled.
    pub samples: usize,
    /// Seed of the sampler.
    pub seed: u64,
    /// Share of the samples in contact from which a pair is `Always`
    /// (MoveIt's setup assistant uses 0.95).
    pub always_fraction: f64,
}

impl Default for SrdfOptions {
    fn default() -> Self {
        SrdfOptions {
            samples: 10_000,
            seed: 1,
            always_fraction: 0.95,
        }
    }
}

impl SrdfOptions {
    /// The rule, in words, for the generated file's comments.
    pub fn describe(&self) -> Vec<String> {
        vec![
            "Disabled self-collision pairs, generated by tangent robot srdf.".into(),
            "Adjacent: at most one moving joint between the links (fixed joints folded).".into(),
            "Default: in contact with every joint at 0 (clamped into its limits).".into(),
            format!(
                "Always: in contact in at least {}% of N = {} random configurations within the limits (splitmix64, seed {}).",
                self.always_fraction * 100.0,
                self.samples,
                self.seed
            ),
            format!("Never: in contact in none of those N = {} configurations.", self.samples),
        ]
    }
}

/// The disabled pairs of `model` (built on `chain`), by MoveIt's rules.
pub fn generate(
    robot_name: &str,
    chain: &Chain,
    model: &CollisionModel,
    options: &SrdfOptions,
) -> Result<Srdf, CollisionError> {
    if options.samples == 0 {
        return Err(CollisionError::InvalidValue {
            field: "samples",
            value: 0.0,
        });
    }
    if !(options.always_fraction > 0.0 && options.always_fraction <= 1.0) {
        return Err(CollisionError::InvalidValue {
            field: "always_fraction",
            value: options.always_fraction,
        });
    }
    let bodies = model.bodies();
    let mut disabled = Vec::new();
    let mut open = Vec::new();
    let name = |i: usize| bodies[i].link.clone();
    for a in 0..bodies.len() {
        for b in a + 1..bodies.len() {
            if bodies[a].frame.abs_diff(bodies[b].frame) <= 1 {
                disabled.push(DisabledPair {
                    link1: name(a),
                    link2: name(b),
                    reason: "Adjacent".into(),
                });
            } else {
                open.push((a, b));
            }
        }
    }
    let mut k = chain.kinematics();
    let (mut pa, mut pb) = (Vec::new(), Vec::new());
    let mut touching = |k: &crate::robot::Kinematics, a: usize, b: usize| {
        model.part_poses(k, a, &mut pa);
        model.part_poses(k, b, &mut pb);
        model.pair_intersects(a, &pa, b, &pb)
    };
    let q0: Vec<f64> = chain
        .joints()
        .iter()
        .map(|j| 0.0f64.clamp(j.limits.lower, j.limits.upper))
        .collect();
    chain.kinematics_into(&q0, &mut k);
    open.retain(|&(a, b)| {
        let hit = touching(&k, a, b);
        if hit {
            disabled.push(DisabledPair {
                link1: name(a),
                link2: name(b),
                reason: "Default".into(),
            });
        }
        !hit
    });
    let mut counts = vec![0usize; open.len()];
    let mut rng = SplitMix64::new(options.seed);
    let mut q = vec![0.0; chain.dof()];
    let pi = std::f64::consts::PI;
    for _ in 0..options.samples {
        for (v, j) in q.iter_mut().zip(chain.joints()) {
            *v = rng.uniform(j.limits.lower.max(-pi), j.limits.upper.min(pi));
        }
        chain.kinematics_into(&q, &mut k);
        for (c, &(a, b)) in counts.iter_mut().zip(&open) {
            if touching(&k, a, b) {
                *c += 1;
            }
        }
    }
    for (c, &(a, b)) in counts.iter().zip(&open) {
        let reason = if *c as f64 >= options.always_fraction * options.samples as f64 {
            "Always"
        } else if *c == 0 {
            "Never"
        } else {
            continue;
        };
        disabled.push(DisabledPair {
            link1: name(a),
            link2: name(b),
            reason: reason.into(),
        });
    }
    Ok(Srdf {
        robot: robot_name.to_string(),
        disabled,
    })
}
