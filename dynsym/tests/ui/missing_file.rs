#[derive(dynsym::Dynamics)]
#[dynsym(path = "robots/no_such_robot.yaml")]
struct Arm;

fn main() {}
