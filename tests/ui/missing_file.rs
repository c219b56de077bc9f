use fuzzy_macros::fuzzy_controller;

fuzzy_controller!(Missing = "../../../../rules/no-such-file.fz");

fn main() {}
