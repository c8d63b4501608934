#[derive(dynsym::Dynamics)]
#[dynsym(path = "../../../../dynsym/tests/ui/negative_mass.yaml", fast = true)]
struct Arm;

fn main() {}
