use fuzzy_macros::fuzzy_controller;

fuzzy_controller!(pub Pd = "../rules/pd.fz");

fn main() {
    let input = PdInput {
        error: 0.3,
        rate: -0.1,
    };
    println!("command = {}", Pd::eval(&input).command);
}
