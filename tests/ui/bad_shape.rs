// Every error of the file is reported, in one compile_error!.
use fuzzy_macros::fuzzy_controller;

fuzzy_controller!(Fan = "../../../../tests/ui/bad_shape.fz");

fn main() {}
