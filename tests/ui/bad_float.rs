use fuzzy_macros::fuzzy_controller;

fuzzy_controller!(Pd = "../../../../rules/pd.fz", f16);

fn main() {}
