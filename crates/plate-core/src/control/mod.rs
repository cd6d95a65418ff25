//! Motion primitives, goal-set planner, sensor model and the 1 kHz controller (issue 3; being written).
