use fuzzy_macros::fuzzy_controller;

fuzzy_controller!(pub Pd "../../../../rules/pd.fz");

fn main() {}
