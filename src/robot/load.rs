//! Reading a URDF into a checked [`Robot`].
//!
//! Parsing is urdf-rs's; everything it leaves open is checked here: names
//! are unique, every joint names existing links, the links form one tree,
//! numbers are finite, limits are ordered and positive, shapes have positive
//! sizes, and every mesh file exists.
//!
//! Mesh paths are resolved without ROS (urdf-rs's `expand_package_path`
//! shells out to `rospack` and panics without it):
//! * `file://PATH` and plain paths: relative to the URDF's directory;
//! * `package://NAME/REST`: `DIR/REST` if [`LoadOptions::packages`] maps
//!   `NAME` to `DIR`; otherwise `A/NAME/REST` for the URDF's directory and
//!   each of its ancestors `A`, then `URDF_DIR/REST` and `URDF_DIR/../REST`.
//!   The first that exists wins.

use super::{Collision, Joint, JointKind, Limits, Link, Robot, Shape};
use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// Why a URDF could not be loaded (the model layer's errors; kinematics and
/// motion errors are [`RobotError`](crate::RobotError), which wraps these as
/// [`RobotError::Load`](crate::RobotError::Load)).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum LoadError {
    /// The URDF file could not be read.
    #[error("cannot read {path}: {source}")]
    Io {
        /// The file.
        path: std::path::PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The URDF is not well-formed XML or does not follow the URDF schema.
    #[error("malformed URDF {path}: {message}")]
    Parse {
        /// The file (`<string>` when parsed from memory).
        path: std::path::PathBuf,
        /// The parser's message.
        message: String,
    },
    /// Two links or two joints share a name.
    #[error("duplicate {kind} name `{name}`")]
    DuplicateName {
        /// `"link"` or `"joint"`.
        kind: &'static str,
        /// The repeated name.
        name: String,
    },
    /// A link has two parent joints.
    #[error(
        "link `{link}` has two parent joints (`{first}` and `{second}`): the model is not a tree"
    )]
    TwoParents {
        /// The child link.
        link: String,
        /// The first parent joint.
        first: String,
        /// The second parent joint.
        second: String,
    },
    /// The joints form a cycle (no root, or links not connected to the root).
    #[error("the joints form a cycle through link `{link}`")]
    Cycle {
        /// A link on the cycle.
        link: String,
    },
    /// More than one link has no parent, so the model is not one tree.
    #[error("the model has {} root links ({}): it must be one tree", roots.len(), crate::error::short_list(roots))]
    MultipleRoots {
        /// The links without a parent.
        roots: Vec<String>,
    },
    /// A joint's numbers are invalid (non-finite origin, zero axis,
    /// `lower > upper`, non-positive velocity limit, ...).
    #[error("joint `{joint}`: invalid {field} {value}")]
    InvalidJoint {
        /// The joint.
        joint: String,
        /// What is wrong, e.g. `"velocity limit"`.
        field: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A collision shape's size is not positive and finite.
    #[error("link `{link}`: invalid collision geometry ({field} = {value})")]
    InvalidGeometry {
        /// The link.
        link: String,
        /// The offending field.
        field: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A mesh file named by the URDF does not exist.
    #[error("link `{link}`: mesh `{filename}` not found (looked for {})", tried.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().join(", "))]
    MissingMesh {
        /// The link.
        link: String,
        /// The file name as written in the URDF.
        filename: String,
        /// Every path that was tried.
        tried: Vec<std::path::PathBuf>,
    },
    /// The file is xacro (a macro language over URDF), not URDF.
    #[error("{path}: this is a xacro file: expand it first with `xacro FILE > FILE.urdf`, then load the .urdf")]
    Xacro {
        /// The file (`<string>` when parsed from memory).
        path: std::path::PathBuf,
    },
    /// The URDF's XML is nested deeper than the loader reads.
    #[error("{path}: XML nested more than {limit} elements deep")]
    TooDeep {
        /// The file (`<string>` when parsed from memory).
        path: std::path::PathBuf,
        /// The deepest nesting read.
        limit: usize,
    },
    /// A joint names a link that is not in the model.
    #[error("unknown link `{link}` ({context})")]
    UnknownLink {
        /// The name that was not found.
        link: String,
        /// Where it was named.
        context: String,
    },
    /// The file is larger than the loader reads.
    #[error("the URDF file would take {bytes} bytes, above the limit of {limit}; split the model or simplify its geometry")]
    TooLarge {
        /// Its size.
        bytes: u64,
        /// [`MAX_URDF_BYTES`].
        limit: u64,
    },
}

impl LoadError {
    /// A short machine-readable name of the error kind, used in JSON records.
    pub fn kind(&self) -> &'static str {
        match self {
            LoadError::Io { .. } => "io",
            LoadError::Parse { .. } => "parse",
            LoadError::DuplicateName { .. } => "duplicate_name",
            LoadError::TwoParents { .. } => "two_parents",
            LoadError::Cycle { .. } => "cycle",
            LoadError::MultipleRoots { .. } => "multiple_roots",
            LoadError::InvalidJoint { .. } => "invalid_joint",
            LoadError::InvalidGeometry { .. } => "invalid_geometry",
            LoadError::MissingMesh { .. } => "missing_mesh",
            LoadError::Xacro { .. } => "xacro",
            LoadError::TooDeep { .. } => "too_deep",
            LoadError::UnknownLink { .. } => "unknown_link",
            LoadError::TooLarge { .. } => "too_large",
        }
    }
}

/// Something in a model that loads but that the user should know.
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub enum LoadWarning {
    /// A moving joint's `<limit>` wrote `velocity="0"` or `effort="0"`,
    /// which exporters use for "not given": read as no bound.
    LimitNotGiven {
        /// The joint.
        joint: String,
        /// `"velocity"` or `"effort"`.
        field: &'static str,
    },
    /// A revolute or prismatic joint without `lower`/`upper`: URDF's default
    /// range `[0, 0]` locks it.
    RangeNotGiven {
        /// The joint.
        joint: String,
    },
    /// Collision elements whose mesh was not found were dropped
    /// ([`MissingMeshes::Skip`]).
    MeshesSkipped {
        /// How many.
        count: usize,
        /// The first one's file name as written.
        first: String,
    },
}

impl std::fmt::Display for LoadWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LoadWarning::LimitNotGiven { joint, field } => write!(
                f,
                "joint `{joint}`: {field}=\"0\" read as not given (no {field} limit)"
            ),
            LoadWarning::MeshesSkipped { count, first } => write!(
                f,
                "{count} collision element(s) skipped: mesh not found (the first: `{first}`)"
            ),
            LoadWarning::RangeNotGiven { joint } => write!(
                f,
                "joint `{joint}`: no lower/upper limit: URDF's default range [0, 0] locks it"
            ),
        }
    }
}

/// What to do with a collision mesh whose file is not found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum MissingMeshes {
    /// A [`LoadError::MissingMesh`] naming the paths tried (the default).
    #[default]
    Error,
    /// Drop that collision element, with a [`LoadWarning::MeshesSkipped`].
    Skip,
}

/// Options for loading a model.
#[derive(Debug, Clone)]
pub struct LoadOptions {
    /// Directories of ROS packages, by package name, for `package://` paths.
    pub packages: Vec<(String, PathBuf)>,
    /// Check that every mesh file exists (default `true`); `false` keeps an
    /// unresolved path as written, for models used without their geometry.
    pub check_meshes: bool,
    /// What a mesh that is not found does when they are checked.
    pub missing_meshes: MissingMeshes,
}

impl Default for LoadOptions {
    fn default() -> Self {
        LoadOptions {
            packages: Vec::new(),
            check_meshes: true,
            missing_meshes: MissingMeshes::Error,
        }
    }
}

/// Deepest XML nesting read (real URDFs nest about six deep; the XML
/// parser recurses per level, so unbounded depth would overflow the stack).
pub const MAX_XML_DEPTH: usize = 256;

/// Largest URDF file read (bytes). urdf-rs (serde-xml-rs) holds about
/// 4.7 KB per collision element while it parses (measured: 556 MB for a
/// 13 MB file of 117 500 boxes, about 42 times the file), so 16 MiB needs
/// up to about 700 MB. Real robot descriptions are well under 1 MB.
pub const MAX_URDF_BYTES: u64 = 16 << 20;

/// Reads `path` and builds the model.
pub fn from_file(path: &Path, options: &LoadOptions) -> Result<Robot, LoadError> {
    let io = |source| LoadError::Io {
        path: path.to_path_buf(),
        source,
    };
    let size = std::fs::metadata(path).map_err(io)?.len();
    if size > MAX_URDF_BYTES {
        return Err(LoadError::TooLarge {
            bytes: size,
            limit: MAX_URDF_BYTES,
        });
    }
    let text = std::fs::read_to_string(path).map_err(io)?;
    let dir = path.parent().unwrap_or_else(|| Path::new("."));
    from_str(&text, dir, Some(path), options)
}

/// Parses `text`; `base_dir` is where relative mesh paths start.
pub fn from_str(
    text: &str,
    base_dir: &Path,
    source: Option<&Path>,
    options: &LoadOptions,
) -> Result<Robot, LoadError> {
    let shown = source.map_or_else(|| PathBuf::from("<string>"), Path::to_path_buf);
    if is_xacro(text) {
        return Err(LoadError::Xacro { path: shown });
    }
    if xml_depth_exceeds(text, MAX_XML_DEPTH) {
        return Err(LoadError::TooDeep {
            path: shown,
            limit: MAX_XML_DEPTH,
        });
    }
    let urdf = urdf_rs::read_from_string(text).map_err(|e| LoadError::Parse {
        path: shown.clone(),
        message: one_line(&e.to_string()),
    })?;

    let mut warnings = Vec::new();
    let mut skipped: Vec<String> = Vec::new();
    let mut link_index = HashMap::new();
    let mut links = Vec::with_capacity(urdf.links.len());
    for l in &urdf.links {
        if link_index.insert(l.name.clone(), links.len()).is_some() {
            return Err(LoadError::DuplicateName {
                kind: "link",
                name: l.name.clone(),
            });
        }
        let mut collisions = Vec::with_capacity(l.collision.len());
        for c in &l.collision {
            match collision(&l.name, c, base_dir, options)? {
                Ok(c) => collisions.push(c),
                Err(filename) => skipped.push(filename),
            }
        }
        links.push(Link {
            name: l.name.clone(),
            collisions,
        });
    }
    if links.is_empty() {
        return Err(LoadError::Parse {
            path: shown,
            message: "the model has no links".into(),
        });
    }

    if let Some(first) = skipped.first() {
        warnings.push(LoadWarning::MeshesSkipped {
            count: skipped.len(),
            first: first.clone(),
        });
    }
    let mut joint_names = HashMap::new();
    let mut joints = Vec::with_capacity(urdf.joints.len());
    let mut parent_joint: Vec<Option<usize>> = vec![None; links.len()];
    for j in &urdf.joints {
        if joint_names.insert(j.name.clone(), joints.len()).is_some() {
            return Err(LoadError::DuplicateName {
                kind: "joint",
                name: j.name.clone(),
            });
        }
        let find = |name: &str, role: &str| {
            link_index
                .get(name)
                .copied()
                .ok_or_else(|| LoadError::UnknownLink {
                    link: name.to_string(),
                    context: format!("{role} of joint `{}`", j.name),
                })
        };
        let parent = find(&j.parent.link, "parent")?;
        let child = find(&j.child.link, "child")?;
        if let Some(first) = parent_joint[child] {
            return Err(LoadError::TwoParents {
                link: links[child].name.clone(),
                first: urdf.joints[first].name.clone(),
                second: j.name.clone(),
            });
        }
        parent_joint[child] = Some(joints.len());
        joints.push(joint(j, parent, child, &mut warnings)?);
    }

    // One root, and every link reachable from it (else a cycle).
    let roots: Vec<usize> = (0..links.len())
        .filter(|&l| parent_joint[l].is_none())
        .collect();
    let root = match roots.as_slice() {
        [] => {
            return Err(LoadError::Cycle {
                link: links[0].name.clone(),
            })
        }
        [r] => *r,
        _ => {
            return Err(LoadError::MultipleRoots {
                roots: roots.iter().map(|&l| links[l].name.clone()).collect(),
            })
        }
    };
    for start in 0..links.len() {
        let mut l = start;
        let mut steps = 0;
        while let Some(j) = parent_joint[l] {
            l = joints[j].parent;
            steps += 1;
            if steps > links.len() {
                return Err(LoadError::Cycle {
                    link: links[start].name.clone(),
                });
            }
        }
    }

    Ok(Robot {
        name: urdf.name,
        links,
        joints,
        root,
        parent_joint,
        source: source.map(Path::to_path_buf),
        link_index,
        warnings,
    })
}

/// `true` for xacro input: `<xacro:...>` elements, or `$(...)` / `${...}`
/// substitutions, which plain URDF never contains. The `xmlns:xacro`
/// declaration alone is not xacro: xacro keeps it in the URDF it expands
/// (most published URDFs carry it).
fn is_xacro(text: &str) -> bool {
    text.contains("<xacro:") || text.contains("$(") || text.contains("${")
}

/// `true` when elements nest deeper than `limit` in `text` (comments,
/// CDATA, processing instructions, declarations and quoted attribute
/// values are skipped; malformed XML is left to the parser).
fn xml_depth_exceeds(text: &str, limit: usize) -> bool {
    let b = text.as_bytes();
    let (mut i, mut depth) = (0usize, 0usize);
    let skip_to = |from: usize, end: &[u8]| {
        b[from..]
            .windows(end.len())
            .position(|w| w == end)
            .map_or(b.len(), |p| from + p + end.len())
    };
    while i < b.len() {
        if b[i] != b'<' {
            i += 1;
            continue;
        }
        let rest = &b[i..];
        if rest.starts_with(b"<!--") {
            i = skip_to(i + 4, b"-->");
        } else if rest.starts_with(b"<![CDATA[") {
            i = skip_to(i + 9, b"]]>");
        } else if rest.starts_with(b"<?") {
            i = skip_to(i + 2, b"?>");
        } else if rest.starts_with(b"<!") {
            i = skip_to(i + 2, b">");
        } else if rest.starts_with(b"</") {
            depth = depth.saturating_sub(1);
            i = skip_to(i + 2, b">");
        } else {
            // An opening tag: find its end outside quotes.
            let mut j = i + 1;
            let mut quote = None;
            while j < b.len() {
                match (quote, b[j]) {
                    (None, b'"' | b'\'') => quote = Some(b[j]),
                    (Some(q), c) if c == q => quote = None,
                    (None, b'>') => break,
                    _ => {}
                }
                j += 1;
            }
            if !(j > 0 && j < b.len() && b[j - 1] == b'/') {
                depth += 1;
                if depth > limit {
                    return true;
                }
            }
            i = j + 1;
        }
    }
    false
}

fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

fn pose(p: &urdf_rs::Pose) -> Option<Isometry3<f64>> {
    let all = p.xyz.iter().chain(p.rpy.iter());
    if all.clone().any(|v| !v.is_finite()) {
        return None;
    }
    Some(Isometry3::from_parts(
        Translation3::new(p.xyz[0], p.xyz[1], p.xyz[2]),
        UnitQuaternion::from_euler_angles(p.rpy[0], p.rpy[1], p.rpy[2]),
    ))
}

fn first_bad(p: &urdf_rs::Pose) -> f64 {
    p.xyz
        .iter()
        .chain(p.rpy.iter())
        .copied()
        .find(|v| !v.is_finite())
        .unwrap_or(f64::NAN)
}

fn joint(
    j: &urdf_rs::Joint,
    parent: usize,
    child: usize,
    warnings: &mut Vec<LoadWarning>,
) -> Result<Joint, LoadError> {
    let bad = |field: &'static str, value: f64| LoadError::InvalidJoint {
        joint: j.name.clone(),
        field,
        value,
    };
    let kind = match j.joint_type {
        urdf_rs::JointType::Revolute => JointKind::Revolute,
        urdf_rs::JointType::Continuous => JointKind::Continuous,
        urdf_rs::JointType::Prismatic => JointKind::Prismatic,
        urdf_rs::JointType::Fixed => JointKind::Fixed,
        urdf_rs::JointType::Floating => JointKind::Floating,
        urdf_rs::JointType::Planar => JointKind::Planar,
        urdf_rs::JointType::Spherical => JointKind::Spherical,
    };
    let origin = pose(&j.origin).ok_or_else(|| bad("origin", first_bad(&j.origin)))?;
    let moving = matches!(
        kind,
        JointKind::Revolute | JointKind::Continuous | JointKind::Prismatic
    );
    let a = Vector3::from(j.axis.xyz.0);
    let axis = if moving {
        if let Some(v) = a.iter().copied().find(|v| !v.is_finite()) {
            return Err(bad("axis", v));
        }
        let n = a.norm();
        if !(n > 0.0) {
            return Err(bad("axis length", n));
        }
        Unit::new_normalize(a)
    } else {
        Vector3::z_axis()
    };
    let l = &j.limit;
    // Exporters write velocity="0" and effort="0" for "not given" (a
    // missing <limit> reads the same way): no bound, with a warning for a
    // moving joint that wrote it.
    let mut not_given = |field: &'static str, v: f64| {
        if v == 0.0 {
            if moving && j.limit != urdf_rs::JointLimit::default() {
                warnings.push(LoadWarning::LimitNotGiven {
                    joint: j.name.clone(),
                    field,
                });
            }
            f64::INFINITY
        } else {
            v
        }
    };
    let velocity = not_given("velocity", l.velocity);
    let effort = not_given("effort", l.effort);
    let rates = |velocity: f64, effort: f64| -> Result<[f64; 4], LoadError> {
        Ok([
            positive(velocity).ok_or_else(|| bad("velocity limit", l.velocity))?,
            positive(l.acceleration).ok_or_else(|| bad("acceleration limit", l.acceleration))?,
            positive(l.jerk).ok_or_else(|| bad("jerk limit", l.jerk))?,
            nonnegative(effort).ok_or_else(|| bad("effort limit", l.effort))?,
        ])
    };
    let limits = match kind {
        JointKind::Revolute | JointKind::Prismatic => {
            if !l.lower.is_finite() {
                return Err(bad("lower limit", l.lower));
            }
            if !l.upper.is_finite() {
                return Err(bad("upper limit", l.upper));
            }
            if !(l.lower <= l.upper) {
                return Err(bad("range (lower > upper), lower", l.lower));
            }
            if l.lower == 0.0 && l.upper == 0.0 {
                warnings.push(LoadWarning::RangeNotGiven {
                    joint: j.name.clone(),
                });
            }
            let [velocity, acceleration, jerk, effort] = rates(velocity, effort)?;
            Limits {
                lower: l.lower,
                upper: l.upper,
                velocity,
                acceleration,
                jerk,
                effort,
            }
        }
        _ => {
            let [velocity, acceleration, jerk, effort] = rates(velocity, effort)?;
            Limits {
                lower: f64::NEG_INFINITY,
                upper: f64::INFINITY,
                velocity,
                acceleration,
                jerk,
                effort,
            }
        }
    };
    Ok(Joint {
        name: j.name.clone(),
        kind,
        parent,
        child,
        origin,
        axis,
        limits,
        mimic: j.mimic.as_ref().map(|m| m.joint.clone()),
    })
}

/// `v` if it is positive (infinity allowed), else `None`.
fn positive(v: f64) -> Option<f64> {
    (v > 0.0).then_some(v)
}

/// `v` if it is non-negative (infinity allowed), else `None`.
fn nonnegative(v: f64) -> Option<f64> {
    (v >= 0.0).then_some(v)
}

/// One collision element, or (under [`MissingMeshes::Skip`]) the file name
/// of a mesh that was not found.
fn collision(
    link: &str,
    c: &urdf_rs::Collision,
    base_dir: &Path,
    options: &LoadOptions,
) -> Result<Result<Collision, String>, LoadError> {
    let bad = |field: &'static str, value: f64| LoadError::InvalidGeometry {
        link: link.to_string(),
        field,
        value,
    };
    let size = |field: &'static str, v: f64| {
        if v > 0.0 && v.is_finite() {
            Ok(v)
        } else {
            Err(bad(field, v))
        }
    };
    let origin = pose(&c.origin).ok_or_else(|| bad("origin", first_bad(&c.origin)))?;
    let shape = match &c.geometry {
        urdf_rs::Geometry::Box { size: s } => Shape::Box {
            size: Vector3::new(
                size("box size", s[0])?,
                size("box size", s[1])?,
                size("box size", s[2])?,
            ),
        },
        urdf_rs::Geometry::Cylinder { radius, length } => Shape::Cylinder {
            radius: size("radius", *radius)?,
            length: size("length", *length)?,
        },
        urdf_rs::Geometry::Capsule { radius, length } => Shape::Capsule {
            radius: size("radius", *radius)?,
            length: size("length", *length)?,
        },
        urdf_rs::Geometry::Sphere { radius } => Shape::Sphere {
            radius: size("radius", *radius)?,
        },
        urdf_rs::Geometry::Mesh { filename, scale } => {
            // Negative factors mirror the mesh (e.g. a robot's right arm
            // from its left); zero or non-finite ones are errors.
            let s = scale.map_or([1.0; 3], |s| s.0);
            let factor = |v: f64| {
                if v != 0.0 && v.is_finite() {
                    Ok(v)
                } else {
                    Err(bad("mesh scale", v))
                }
            };
            let scale = Vector3::new(factor(s[0])?, factor(s[1])?, factor(s[2])?);
            let path = resolve_mesh(filename, base_dir, options);
            let path = match path {
                Ok(p) => p,
                Err(_) if options.check_meshes && options.missing_meshes == MissingMeshes::Skip => {
                    return Ok(Err(filename.clone()));
                }
                Err(tried) if options.check_meshes => {
                    return Err(LoadError::MissingMesh {
                        link: link.to_string(),
                        filename: filename.clone(),
                        tried,
                    })
                }
                Err(tried) => tried.into_iter().next().unwrap_or_default(),
            };
            Shape::Mesh { path, scale }
        }
    };
    Ok(Ok(Collision { origin, shape }))
}

/// The package name a ROS `package.xml` in `dir` declares, if any.
fn package_name(dir: &Path) -> Option<String> {
    let text = std::fs::read_to_string(dir.join("package.xml")).ok()?;
    let doc = roxmltree::Document::parse(&text).ok()?;
    let name = doc
        .root_element()
        .children()
        .find(|n| n.has_tag_name("name"))?
        .text()?
        .trim()
        .to_string();
    Some(name)
}

/// Resolves a URDF mesh file name to an existing path; on failure returns
/// every candidate that was tried, each once.
pub fn resolve_mesh(
    filename: &str,
    base_dir: &Path,
    options: &LoadOptions,
) -> Result<PathBuf, Vec<PathBuf>> {
    let mut tried = Vec::new();
    if let Some(rest) = filename.strip_prefix("package://") {
        let (name, rel) = rest.split_once('/').unwrap_or((rest, ""));
        for (pkg, dir) in &options.packages {
            if pkg == name {
                tried.push(dir.join(rel));
            }
        }
        // The same however the URDF's path was spelled: from the file's
        // canonical directory up, a directory named NAME or holding a
        // package.xml that names NAME is the package, and NAME beside any
        // ancestor is a candidate; then ROS_PACKAGE_PATH.
        let canonical = base_dir
            .canonicalize()
            .unwrap_or_else(|_| base_dir.to_path_buf());
        for a in canonical.ancestors() {
            if a.file_name().is_some_and(|f| f == name) || package_name(a).as_deref() == Some(name)
            {
                tried.push(a.join(rel));
            }
            tried.push(a.join(name).join(rel));
        }
        if let Some(paths) = std::env::var_os("ROS_PACKAGE_PATH") {
            for d in std::env::split_paths(&paths) {
                if package_name(&d).as_deref() == Some(name) {
                    tried.push(d.join(rel));
                }
                tried.push(d.join(name).join(rel));
            }
        }
        tried.push(base_dir.join(rel));
        tried.push(base_dir.join("..").join(rel));
        let mut seen = std::collections::HashSet::new();
        tried.retain(|p| seen.insert(p.clone()));
    } else if let Some(p) = filename.strip_prefix("file://") {
        tried.push(base_dir.join(p));
    } else if filename.contains("://") {
        // http(s) and other schemes: nothing to look for locally.
        tried.push(PathBuf::from(filename));
        return Err(tried);
    } else {
        tried.push(base_dir.join(filename));
    }
    match tried.iter().find(|p| p.is_file()) {
        Some(p) => Ok(p.clone()),
        None => Err(tried),
    }
}
