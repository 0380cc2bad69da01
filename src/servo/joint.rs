//! Joint servo.
