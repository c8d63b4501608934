#[derive(dynsym::Dynamics)]
#[dynsym(path = "../../../../dynsym/tests/ui/singular_mass_matrix.yaml")]
struct Arm;

fn main() {}
