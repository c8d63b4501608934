#[derive(dynsym::Dynamics)]
#[dynsym(path = "../../../../dynsym/tests/ui/yaml_syntax.yaml")]
struct Arm;

fn main() {}
