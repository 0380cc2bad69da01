//! Decentralized fixed modes.
