//! The plant socket protocol (to be written).
