#[derive(dynsym::Dynamics)]
#[dynsym(path = "../../../../dynsym/tests/ui/negative_mass.yaml")]
struct Arm;

fn main() {}
