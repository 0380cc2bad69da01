//! The servo side: what the planner's output feeds.
//!
//! * [`replan`]: open-loop-feedback re-planning, the paper's closing
//!   proposal: re-solve from the measured state at every sample, with a
//!   terminal law where the re-solve would chatter.
//! * [`lqr`]: discrete LQR with every closed-loop pole inside a disk
//!   (Lee & Lee), on a Riccati solver by structure-preserving doubling.
//! * [`joint`]: a joint servo that tracks a planned joint trajectory:
//!   feed-forward of the planned acceleration plus the disk-pole LQR on the
//!   tracking error.
//! * [`fixed_modes`]: decentralized fixed modes of two-agent systems in
//!   differential operator form (Corollary 4.2 of the fixed-modes paper on
//!   the same journal page).

pub mod fixed_modes;
pub mod joint;
pub mod lqr;
pub mod replan;
