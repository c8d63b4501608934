use dynsym::Dynamics;
#[derive(Dynamics)]
#[dynsym(path = "../../../../dynsym/tests/ui/negative_mass.yaml", functions = "gravity, mass_matrx")]
struct Robot;
fn main() {}
