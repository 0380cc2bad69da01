//! The command-line tool: argument definitions and the subcommands. The
//! binary (`src/main.rs`) only parses arguments and reports errors.

mod bench;
pub mod lines;
mod plan;
mod plot;
pub mod robot;
mod servo;
mod solve;
mod trajectory;

use clap::{Parser, Subcommand};
use std::path::PathBuf;

/// Exit status: every line solved.
pub const EXIT_OK: u8 = 0;
/// Exit status: at least one line produced an error record.
pub const EXIT_RECORD_ERRORS: u8 = 1;
/// Exit status: bad arguments, or the input could not be read.
pub const EXIT_USAGE: u8 = 2;

/// Exact minimum-time trajectories under ||a|| <= rbar (Feng & Krogh).
#[derive(Debug, Parser)]
#[command(name = "tangent", version, about, long_about = None, after_help = "Exit status: 0 all lines solved (or the move made), 1 some lines were error records (or the move cannot be made), 2 usage, bad input or I/O error.")]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// Subcommands.
#[derive(Debug, Subcommand)]
#[allow(clippy::large_enum_variant)] // parsed once per process
pub enum Command {
    /// Solve a batch: JSON lines {"w0":[..],"z0":[..],"rbar":r,"id":..} in,
    /// one result or error record a line out, in order.
    Solve {
        /// Input file (default: standard input).
        file: Option<PathBuf>,
        /// Worker threads (1 to 1024; default: all cores).
        #[arg(long)]
        threads: Option<usize>,
    },
    /// Check claimed solutions: JSON lines {"w0":[..],"z0":[..],"rbar":r,"T":t,
    /// "law":{"a":[..],"b":[..]}} in (the records of `tangent solve` are such
    /// lines), {"ok":..,"checks":{..}} out. Exit status 1 if any line fails.
    Verify {
        /// Input file (default: standard input).
        file: Option<PathBuf>,
        /// Worker threads (1 to 1024; default: all cores).
        #[arg(long)]
        threads: Option<usize>,
    },
    /// Solve one problem and print its trajectory as JSON lines.
    Trajectory {
        /// The problem.
        #[command(flatten)]
        problem: ProblemArgs,
        /// Samples per second.
        #[arg(long, default_value_t = 2.0)]
        rate: f64,
    },
    /// Robot model commands.
    Robot {
        /// What to do with the model.
        #[command(subcommand)]
        command: RobotCommand,
    },
    /// Forward kinematics: JSON lines {"q":[..]} in, {"position":[x, y, z],
    /// "orientation":[qx, qy, qz, qw]} out (error records as in `solve`).
    Fk {
        /// The robot and its chain.
        #[command(flatten)]
        chain: ChainArgs,
        /// Input file (default: standard input).
        file: Option<PathBuf>,
        /// Worker threads (1 to 1024; default: all cores).
        #[arg(long)]
        threads: Option<usize>,
    },
    /// Inverse kinematics: JSON lines {"position":[..], "orientation":[qx, qy, qz, qw]
    /// (optional: free if absent), "seed":[..] (optional)} in, {"q":[..],
    /// "status":..} out. Exit status 1 if a line fails or does not converge.
    Ik {
        /// The robot and its chain.
        #[command(flatten)]
        chain: ChainArgs,
        /// Input file (default: standard input).
        file: Option<PathBuf>,
        /// Worker threads (1 to 1024; default: all cores).
        #[arg(long)]
        threads: Option<usize>,
    },
    /// Plan a minimum-time move of the tip from joint configuration q0 to a
    /// Cartesian goal, follow it in joint space and check the joint limits.
    /// Prints a JSON summary; exit status 1 if a joint limit is violated.
    Move {
        /// The robot and its chain.
        #[command(flatten)]
        chain: ChainArgs,
        /// Start joint configuration (rad or m), comma-separated.
        #[arg(
            long,
            value_delimiter = ',',
            allow_hyphen_values = true,
            required = true
        )]
        q0: Vec<f64>,
        /// Goal position of the tip in the base frame (m), comma-separated.
        #[arg(
            long,
            value_delimiter = ',',
            allow_hyphen_values = true,
            required = true
        )]
        goal: Vec<f64>,
        /// Start velocity of the tip (m/s), comma-separated (default: rest).
        #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
        v0: Option<Vec<f64>>,
        /// Acceleration bound (m/s^2), or `auto` for the largest that keeps
        /// every joint within its limits.
        #[arg(long, default_value = "auto", allow_hyphen_values = true)]
        rbar: String,
        /// Joint acceleration limits (rad/s^2, m/s^2 for prismatic joints):
        /// one value for every joint or one per joint, comma-separated;
        /// they replace the URDF's.
        #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
        joint_accel: Option<Vec<f64>>,
        /// With `--rbar auto`: the largest bound chosen (m/s^2); with
        /// `--timing optimal` also the tip's bound when re-timing.
        #[arg(long, allow_hyphen_values = true)]
        rbar_max: Option<f64>,
        /// `optimal`: the fastest timing of the planned path within the
        /// joint limits and the tip bound (reachability analysis); `law`:
        /// the bilinear tangent law's own timing.
        #[arg(long, default_value = "optimal")]
        timing: String,
        /// Samples per second of the joint trajectory.
        #[arg(long, default_value_t = 1000.0)]
        rate: f64,
        /// Let the tip's orientation move freely (default: hold it).
        #[arg(long, conflicts_with = "orientation")]
        free_orientation: bool,
        /// Turn the tip to this orientation (unit quaternion x,y,z,w in the
        /// base frame) over the move (default: hold the start orientation).
        #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
        orientation: Option<Vec<f64>>,
        /// Write the joint trajectory here as CSV (t, q, qd, qdd per joint).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Write the joint trajectory here as JSON in the layout of ROS's
        /// trajectory_msgs/JointTrajectory.
        #[arg(long)]
        ros_json: Option<PathBuf>,
        /// Check the move against this scene file (JSON obstacles) and the
        /// robot itself; exit status 1 on a contact.
        #[arg(long)]
        scene: Option<PathBuf>,
        /// With --scene: anything closer than this (m) is a contact.
        #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
        padding: f64,
    },
    /// Plan a move from a plan file (robot, SRDF, scene, start, goal):
    /// minimum-time solve, joint trajectory, limit and collision checks, and
    /// a detour through via points when the direct move collides. Prints a
    /// JSON report; exit status 0 for a collision-free plan within the
    /// limits, 1 when none was found, 2 for bad input.
    Plan {
        /// The plan file (JSON); with --batch, a file of plan files, one
        /// JSON object a line (with an optional "id"), each answered by a
        /// report line in order.
        file: PathBuf,
        /// Plan every line of FILE on all cores (JSON lines in and out; a
        /// bad line is an error record and the rest go on).
        #[arg(long, conflicts_with_all = ["out", "ros_json"])]
        batch: bool,
        /// Worker threads with --batch (1 to 1024; default: all cores).
        #[arg(long, requires = "batch")]
        threads: Option<usize>,
        /// Write the trajectory here as CSV (t, tip x..az, q, qd, qdd per joint).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Write the joint trajectory here as JSON in the layout of ROS's
        /// trajectory_msgs/JointTrajectory.
        #[arg(long)]
        ros_json: Option<PathBuf>,
    },
    /// Plan a plan file and write its samples as JSON lines as they are
    /// computed ({"t","position","velocity","acceleration","q","qd","qdd"}),
    /// optionally paced to wall-clock time, for driving a servo loop or a
    /// simulator. Exit status 1 (nothing streamed) when the plan is not ok.
    Stream {
        /// The plan file (JSON).
        file: PathBuf,
        /// Samples per second (default: the plan file's `rate_hz`).
        #[arg(long)]
        rate: Option<f64>,
        /// Write each sample at its time from the start (wall clock).
        #[arg(long)]
        realtime: bool,
    },
    /// SVG figures: the paper's Fig. 1 for one solve, or a plan's tip,
    /// joints and clearance against time.
    Plot {
        /// What to plot.
        #[command(subcommand)]
        command: PlotCommand,
    },
    /// Write a plan as one self-contained HTML page (robot, scene, tip
    /// path, time slider and play button; the first contact or the closest
    /// approach marked) to open in a browser.
    View {
        /// The plan file (JSON).
        file: PathBuf,
        /// The page (default: standard output).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Frames over the move (2 to 10000).
        #[arg(long, default_value_t = 240)]
        frames: usize,
    },
    /// Time the solver on seeded random 3-D moves (w0, z0 uniform in [-1, 1]^3,
    /// rbar = 2, splitmix64) and print one JSON object.
    Bench {
        /// Number of cases.
        #[arg(long, default_value_t = 100_000)]
        n: usize,
        /// Seed of the generator.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Time the baseline build of the solver (no AVX2 or FMA) instead
        /// of the one this CPU runs.
        #[arg(long)]
        portable: bool,
    },
    /// Open-loop-feedback re-planning: simulate the double integrator at
    /// rate_hz, re-solving the minimum-time problem from the measured state
    /// at every sample, under a disturbance and a weaker actuator if the
    /// specification says. Prints a JSON report; exit status 1 if it did
    /// not arrive.
    Replan {
        /// The specification (JSON): {"w0":[..],"z0":[..],"rbar":r,"rate_hz":..,
        /// "disturbance":null|{"kind":"pulse",..}|{"kind":"noise",..},
        /// "actuator_gain":..,"tolerance":{"position":..,"velocity":..}}.
        spec: PathBuf,
    },
    /// Disk-pole discrete LQR: JSON lines {"A":[[..]],"B":[[..]],"Q":[[..]],
    /// "R":[[..]],"alpha":a,"beta":b} in, {"K":..,"P":..,"eigenvalues":..,
    /// "riccati_residual":..} or an error record out. Exit status 1 if any
    /// line is an error.
    Lqr {
        /// Input file (default: standard input).
        file: Option<PathBuf>,
        /// Worker threads (1 to 1024; default: all cores).
        #[arg(long)]
        threads: Option<usize>,
    },
    /// Decentralized fixed modes of two-agent systems A(s) x = B1(s) u1 +
    /// B2(s) u2 (Corollary 4.2): JSON lines {"A":[[[coefficients, highest
    /// degree first],..],..],"B1":..,"B2":..} in, {"fixed_modes":[..],
    /// "conditions":{..}} or an error record out. Exit status 1 if any line
    /// is an error.
    FixedModes {
        /// Input file (default: standard input).
        file: Option<PathBuf>,
        /// Worker threads (1 to 1024; default: all cores).
        #[arg(long)]
        threads: Option<usize>,
    },
}

/// `tangent plot` subcommands.
#[derive(Debug, Subcommand)]
pub enum PlotCommand {
    /// The minimum-time path in the plane of the motion with the control's
    /// direction marked (the paper's Fig. 1).
    Solve {
        /// The problem.
        #[command(flatten)]
        problem: ProblemArgs,
        /// Mark the control every this many seconds (default 0.5, as in the
        /// paper).
        #[arg(long, allow_hyphen_values = true, conflicts_with = "marks")]
        every: Option<f64>,
        /// Mark the control at this many instants over [0, T] instead.
        #[arg(long)]
        marks: Option<usize>,
        /// The SVG file (default: standard output).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// A plan file's move: the tip's position, velocity and acceleration
    /// with the bound, the joints as shares of their limits, and the
    /// clearance along the path.
    Plan {
        /// The plan file (JSON).
        file: PathBuf,
        /// The SVG file (default: standard output).
        #[arg(long)]
        out: Option<PathBuf>,
    },
}

/// Robot model subcommands.
#[derive(Debug, Subcommand)]
pub enum RobotCommand {
    /// Print links, joints, limits, the chain and a workspace estimate as JSON.
    Info {
        /// The URDF file.
        urdf: PathBuf,
        /// Base link of the chain (default: the root link).
        #[arg(long)]
        base: Option<String>,
        /// Tip link of the chain (default: the deepest leaf link).
        #[arg(long)]
        tip: Option<String>,
        /// Joint-space samples for the workspace estimate.
        #[arg(long, default_value_t = 1_000_000)]
        samples: usize,
        /// How the URDF's meshes are found.
        #[command(flatten)]
        load: LoadArgs,
    },
    /// Write an SRDF that disables the self-collision pairs never worth
    /// checking (adjacent, in contact at the default pose, always or never in
    /// contact over N random configurations), as MoveIt's setup assistant does.
    Srdf {
        /// The URDF file.
        urdf: PathBuf,
        /// Base link of the chain (default: the root link).
        #[arg(long)]
        base: Option<String>,
        /// Tip link of the chain (default: the deepest leaf link).
        #[arg(long)]
        tip: Option<String>,
        /// Random configurations sampled (N).
        #[arg(long, default_value_t = 10_000)]
        samples: usize,
        /// Seed of the sampler.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Write the SRDF here (default: standard output).
        #[arg(long)]
        out: Option<PathBuf>,
        /// How the URDF's meshes are found.
        #[command(flatten)]
        load: LoadArgs,
    },
}

/// One minimum-time problem (`trajectory`, `plot solve`).
#[derive(Debug, Clone, clap::Args)]
pub struct ProblemArgs {
    /// Initial position relative to the goal, comma-separated (n = 1..3).
    #[arg(
        long,
        value_delimiter = ',',
        allow_hyphen_values = true,
        required = true
    )]
    pub w0: Vec<f64>,
    /// Initial velocity, comma-separated.
    #[arg(
        long,
        value_delimiter = ',',
        allow_hyphen_values = true,
        required = true
    )]
    pub z0: Vec<f64>,
    /// Acceleration bound (> 0).
    #[arg(long, allow_hyphen_values = true)]
    pub rbar: f64,
}

/// The robot and chain options shared by `fk`, `ik` and `move`.
#[derive(Debug, Clone, clap::Args)]
pub struct ChainArgs {
    /// The URDF file.
    #[arg(long)]
    pub robot: PathBuf,
    /// Base link of the chain (default: the root link).
    #[arg(long)]
    pub base: Option<String>,
    /// Tip link of the chain (default: the deepest leaf link).
    #[arg(long)]
    pub tip: Option<String>,
    /// How the URDF's meshes are found.
    #[command(flatten)]
    pub load: LoadArgs,
}

/// How a URDF's `package://` and missing meshes are handled (every command
/// that loads a robot).
#[derive(Debug, Clone, clap::Args)]
pub struct LoadArgs {
    /// The directory of ROS package NAME, for `package://NAME/...` mesh
    /// paths (repeatable; tried before the URDF's ancestors and
    /// ROS_PACKAGE_PATH).
    #[arg(long = "package", value_name = "NAME=DIR")]
    pub packages: Vec<String>,
    /// A collision mesh that is not found: `error` stops, `skip` drops that
    /// collision element and warns with the count.
    #[arg(long, value_enum, default_value_t = MissingMeshesArg::Error)]
    pub missing_meshes: MissingMeshesArg,
}

/// `--missing-meshes` values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum MissingMeshesArg {
    /// Stop with an error naming the paths tried.
    Error,
    /// Drop the collision element and warn.
    Skip,
}

impl LoadArgs {
    /// The library's load options; `--package` values must be `NAME=DIR`
    /// with DIR an existing directory.
    pub fn options(&self) -> Result<crate::robot::LoadOptions, CliError> {
        let packages = self
            .packages
            .iter()
            .map(|p| match p.split_once('=') {
                Some((name, dir)) if !name.is_empty() && !dir.is_empty() => {
                    if std::path::Path::new(dir).is_dir() {
                        Ok((name.to_string(), PathBuf::from(dir)))
                    } else {
                        Err(CliError::Argument(format!(
                            "--package {p}: `{dir}` is not a directory"
                        )))
                    }
                }
                _ => Err(CliError::Argument(format!(
                    "--package needs NAME=DIR, got `{p}`"
                ))),
            })
            .collect::<Result<_, _>>()?;
        Ok(crate::robot::LoadOptions {
            packages,
            missing_meshes: match self.missing_meshes {
                MissingMeshesArg::Error => crate::robot::MissingMeshes::Error,
                MissingMeshesArg::Skip => crate::robot::MissingMeshes::Skip,
            },
            ..crate::robot::LoadOptions::default()
        })
    }
}

/// Errors that end a command (usage or I/O); printed on one line.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CliError {
    /// The input file could not be opened or read.
    #[error("cannot read {path}: {source}")]
    Read {
        /// The path (or `<stdin>`).
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// Output could not be written.
    #[error("cannot write output: {0}")]
    Write(#[from] std::io::Error),
    /// An output file could not be created or written.
    #[error("cannot write {path}: {source}")]
    WriteFile {
        /// The file.
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// A single-problem command could not solve its problem.
    #[error("{0}")]
    Solve(#[from] crate::SolveError),
    /// An argument is out of range.
    #[error("{0}")]
    Argument(String),
    /// The robot model could not be used.
    #[error("{0}")]
    Robot(#[from] crate::RobotError),
    /// The robot model could not be loaded.
    #[error("{0}")]
    Load(#[from] crate::robot::LoadError),
    /// Collision geometry, a scene or an SRDF could not be built.
    #[error("{0}")]
    Collision(#[from] crate::CollisionError),
    /// A scene or plan file could not be used.
    #[error("{0}")]
    File(#[from] crate::format::FileError),
    /// The planner rejected the request.
    #[error("{0}")]
    Planner(#[from] crate::planner::PlannerError),
    /// The re-timing rejected its input.
    #[error("{0}")]
    Timing(#[from] crate::timing::TimingError),
    /// A re-planning specification was rejected.
    #[error("{0}")]
    Replan(#[from] crate::servo::replan::ReplanError),
    /// A figure could not be drawn.
    #[error("{0}")]
    Plot(#[from] crate::plot::PlotError),
    /// A plan's page could not be made.
    #[error("{0}")]
    View(#[from] crate::view::ViewError),
    /// The input is valid but the move cannot be made (an unreachable goal,
    /// no bound within the limits): exit status 1, not 2.
    #[error("the move cannot be made: {0}")]
    Infeasible(String),
}

impl CliError {
    /// The exit status: [`EXIT_RECORD_ERRORS`] for a move that cannot be
    /// made (unreachable goal, a path through a singularity or out of reach,
    /// no bound within the joint limits), [`EXIT_USAGE`] for bad arguments,
    /// bad input and I/O.
    pub fn exit_code(&self) -> u8 {
        use crate::RobotError as R;
        match self {
            CliError::Infeasible(_)
            | CliError::Robot(R::TrackingLost { .. } | R::NoFeasibleRbar { .. }) => {
                EXIT_RECORD_ERRORS
            }
            _ => EXIT_USAGE,
        }
    }
}

/// Fails now, before any work, if `path` cannot be written later (a
/// directory, a missing folder, no permission). The file is not truncated,
/// and is removed again if this check created it.
pub(crate) fn check_writable(path: &std::path::Path) -> Result<(), CliError> {
    let existed = path.exists();
    std::fs::OpenOptions::new()
        .append(true)
        .create(true)
        .open(path)
        .map_err(|source| CliError::WriteFile {
            path: path.display().to_string(),
            source,
        })?;
    if !existed {
        let _ = std::fs::remove_file(path);
    }
    Ok(())
}

/// Writes `traj` as a ROS `JointTrajectory` JSON file in frame `frame`.
pub(crate) fn write_ros_json(
    path: &std::path::Path,
    traj: &crate::robot::JointTrajectory,
    frame: &str,
) -> Result<(), CliError> {
    let value = crate::format::ros::joint_trajectory(traj, frame);
    write_file(path, |w| {
        serde_json::to_writer(&mut *w, &value).map_err(std::io::Error::from)?;
        writeln!(w)
    })
}

/// Writes a CSV file through `write`, buffered.
pub(crate) fn write_file(
    path: &std::path::Path,
    write: impl FnOnce(&mut dyn std::io::Write) -> std::io::Result<()>,
) -> Result<(), CliError> {
    use std::io::Write as _;
    let at = |source| CliError::WriteFile {
        path: path.display().to_string(),
        source,
    };
    let file = std::fs::File::create(path).map_err(at)?;
    let mut w = std::io::BufWriter::new(file);
    write(&mut w).map_err(at)?;
    w.flush().map_err(at)?;
    Ok(())
}

/// Runs a parsed command; returns the exit status.
pub fn run(cli: Cli) -> Result<u8, CliError> {
    match cli.command {
        Command::Solve { file, threads } => solve::run(file.as_deref(), threads),
        Command::Verify { file, threads } => solve::run_verify(file.as_deref(), threads),
        Command::Trajectory { problem: p, rate } => trajectory::run(&p.w0, &p.z0, p.rbar, rate),
        Command::Bench { n, seed, portable } => bench::run(n, seed, portable),
        Command::Plot {
            command:
                PlotCommand::Solve {
                    problem: p,
                    every,
                    marks,
                    out,
                },
        } => {
            let marks = match (every, marks) {
                (_, Some(n)) => crate::plot::Marks::Count(n),
                (every, None) => crate::plot::Marks::Every(every.unwrap_or(0.5)),
            };
            plot::solve(&p.w0, &p.z0, p.rbar, marks, out.as_deref())
        }
        Command::Plot {
            command: PlotCommand::Plan { file, out },
        } => plot::plan(&file, out.as_deref()),
        Command::View { file, out, frames } => plot::view(&file, out.as_deref(), frames),
        Command::Replan { spec } => servo::run_replan(&spec),
        Command::Lqr { file, threads } => {
            servo::run_lines(file.as_deref(), threads, servo::lqr_line)
        }
        Command::FixedModes { file, threads } => {
            servo::run_lines(file.as_deref(), threads, servo::fixed_modes_line)
        }
        Command::Robot {
            command:
                RobotCommand::Info {
                    urdf,
                    base,
                    tip,
                    samples,
                    load,
                },
        } => robot::info(
            &urdf,
            base.as_deref(),
            tip.as_deref(),
            &load.options()?,
            samples,
        ),
        Command::Robot {
            command:
                RobotCommand::Srdf {
                    urdf,
                    base,
                    tip,
                    samples,
                    seed,
                    out,
                    load,
                },
        } => robot::srdf(
            &urdf,
            base.as_deref(),
            tip.as_deref(),
            &load.options()?,
            samples,
            seed,
            out.as_deref(),
        ),
        Command::Plan {
            file,
            batch: true,
            threads,
            ..
        } => plan::batch(&file, threads),
        Command::Plan {
            file,
            out,
            ros_json,
            ..
        } => plan::run(&file, out.as_deref(), ros_json.as_deref()),
        Command::Stream {
            file,
            rate,
            realtime,
        } => plan::stream(&file, rate, realtime),
        Command::Fk {
            chain,
            file,
            threads,
        } => robot::stream_chain(
            &chain.robot,
            chain.base.as_deref(),
            chain.tip.as_deref(),
            &chain.load.options()?,
            file.as_deref(),
            threads,
            robot::fk_line,
        ),
        Command::Ik {
            chain,
            file,
            threads,
        } => robot::stream_chain(
            &chain.robot,
            chain.base.as_deref(),
            chain.tip.as_deref(),
            &chain.load.options()?,
            file.as_deref(),
            threads,
            robot::ik_line,
        ),
        Command::Move {
            chain,
            q0,
            goal,
            v0,
            rbar,
            joint_accel,
            rbar_max,
            timing,
            rate,
            free_orientation,
            orientation,
            out,
            ros_json,
            scene,
            padding,
        } => {
            let timing = crate::timing::TimingMode::parse(&timing).ok_or_else(|| {
                CliError::Argument(format!("--timing must be `law` or `optimal`, got {timing}"))
            })?;
            let rbar = match rbar.as_str() {
                "auto" => None,
                s => Some(s.parse::<f64>().map_err(|_| {
                    CliError::Argument(format!("--rbar must be a number or `auto`, got {s}"))
                })?),
            };
            robot::run_move(&robot::MoveArgs {
                urdf: &chain.robot,
                base: chain.base.as_deref(),
                tip: chain.tip.as_deref(),
                load: chain.load.options()?,
                q0: &q0,
                goal: &goal,
                v0: v0.as_deref(),
                rbar,
                joint_accel: joint_accel.as_deref(),
                rbar_max,
                timing,
                rate,
                free: free_orientation,
                orientation: orientation.as_deref(),
                out: out.as_deref(),
                ros_json: ros_json.as_deref(),
                scene: scene.as_deref(),
                padding,
            })
        }
    }
}
