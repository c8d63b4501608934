#[derive(dynsym::Dynamics)]
struct Arm;

fn main() {}
