//! Six-DOF plate motion and the computed Table I (issue 7; being written).
