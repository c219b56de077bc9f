use fuzzy_macros::fuzzy_controller;

fuzzy_controller!(C = "../../../../tests/ui/tunable_mamdani_output.fz", tunable);

fn main() {}
