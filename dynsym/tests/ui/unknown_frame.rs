use dynsym::Dynamics;
#[derive(Dynamics)]
#[dynsym(path = "../../../../robots/planar_rr.yaml", frame = "gripper")]
struct Robot;
#[derive(Dynamics)]
#[dynsym(path = "../../../../robots/planar_rr.yaml", frame_point = "0.1, 0.2")]
struct Robot2;
#[derive(Dynamics)]
#[dynsym(path = "../../../../robots/planar_rr.yaml", trig = "fast")]
struct Robot3;
fn main() {}
