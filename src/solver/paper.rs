//! The paper's method (reference path): equations (13)-(17), continuation (20).
