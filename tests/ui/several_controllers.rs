use fuzzy_macros::fuzzy_controller;

fuzzy_controller!(Any = "../../../../tests/fz/coverage.fz");

fn main() {}
