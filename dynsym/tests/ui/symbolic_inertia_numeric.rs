#[derive(dynsym::Dynamics)]
#[dynsym(path = "../../../../robots/planar_rr.yaml", numeric, symbolic_inertia)]
struct Arm;

fn main() {}
