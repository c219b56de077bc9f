use fuzzy_macros::fuzzy_controller;

fuzzy_controller!(Fan = "../../../../tests/ui/syntax_error.fz");

fn main() {}
