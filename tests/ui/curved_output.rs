// Curved output terms are not compiled yet: a clear error, not wrong code.
use fuzzy_macros::fuzzy_controller;

fuzzy_controller!(Curved = "../../../../tests/ui/curved_output.fz");

fn main() {}
