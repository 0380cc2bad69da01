//! A joint trajectory in the JSON layout of ROS's
//! `trajectory_msgs/msg/JointTrajectory`: `header` (zero stamp, the base
//! frame as `frame_id`), `joint_names`, and `points` with `positions`,
//! `velocities`, `accelerations`, an empty `effort` and `time_from_start`
//! as `{"sec", "nanosec"}` (`builtin_interfaces/Duration`), so that a
//! bridge (rosbridge, a Python node) can hand it to a controller as is.

use crate::robot::JointTrajectory;
use serde_json::{json, Value};

/// `t` (s, finite and non-negative) as ROS's `{sec, nanosec}`, nanoseconds
/// rounded to nearest with the carry into seconds.
pub fn duration(t: f64) -> (i64, u32) {
    let mut sec = t.floor();
    let mut nanosec = ((t - sec) * 1e9).round();
    if nanosec >= 1e9 {
        sec += 1.0;
        nanosec -= 1e9;
    }
    (sec as i64, nanosec as u32)
}

/// The trajectory as a `JointTrajectory` message (JSON), in the frame
/// `frame_id`.
pub fn joint_trajectory(traj: &JointTrajectory, frame_id: &str) -> Value {
    let points: Vec<Value> = (0..traj.len())
        .map(|i| {
            let (sec, nanosec) = duration(traj.times[i]);
            json!({
                "positions": traj.q_at(i),
                "velocities": traj.qd_at(i),
                "accelerations": traj.qdd_at(i),
                "effort": [],
                "time_from_start": {"sec": sec, "nanosec": nanosec},
            })
        })
        .collect();
    json!({
        "header": {"stamp": {"sec": 0, "nanosec": 0}, "frame_id": frame_id},
        "joint_names": traj.joint_names,
        "points": points,
    })
}
