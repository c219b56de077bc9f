use fuzzy_macros::fuzzy_controller;

fuzzy_controller!(Pd = "../../../../rules/pd.fz" :: pid);

fn main() {}
