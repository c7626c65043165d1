//! The robots every kinematics and dynamics bench runs on: the UR5 and the Panda (URDFs of
//! example-robot-data, which `make bench` installs; the built-in UR5 stands in when they are not
//! found) and seeded random serial chains of n = 6, 12, 24, 48 and 96 revolute joints, the same
//! recipe as benches/native.py's (geometry and inertias differ: another generator).

use screwkit::model::{load, Robot};
use std::fmt::Write;

/// The URDF folder of example-robot-data inside the repository's virtual environment.
fn example_robot_data() -> Option<std::path::PathBuf> {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../.venv/lib");
    let python = std::fs::read_dir(root)
        .ok()?
        .flatten()
        .find(|e| e.file_name().to_string_lossy().starts_with("python"))?;
    let dir = python
        .path()
        .join("site-packages/cmeel.prefix/share/example-robot-data/robots");
    dir.is_dir().then_some(dir)
}

/// A serial chain of n revolute joints, seeded: random joint placements and axes, box inertias.
fn random_chain(n: usize, seed: u64) -> Robot {
    let mut state = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    let mut uniform = |lo: f64, hi: f64| {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        lo + (hi - lo) * ((state >> 11) as f64 / (1u64 << 53) as f64)
    };
    let mut urdf = String::from("<robot name=\"chain\"><link name=\"base\"/>");
    for i in 0..n {
        let mass = uniform(0.5, 3.0);
        let (a, b, c) = (uniform(0.05, 0.2), uniform(0.05, 0.2), uniform(0.05, 0.2));
        let (ixx, iyy, izz) = (
            mass / 12.0 * (b * b + c * c),
            mass / 12.0 * (a * a + c * c),
            mass / 12.0 * (a * a + b * b),
        );
        let com = [uniform(-0.05, 0.05), uniform(-0.05, 0.05), uniform(-0.05, 0.05)];
        let xyz = [uniform(-0.2, 0.2), uniform(-0.2, 0.2), uniform(-0.2, 0.2)];
        let pi = std::f64::consts::PI;
        let rpy = [uniform(-pi, pi), uniform(-pi, pi), uniform(-pi, pi)];
        let axis = ["1 0 0", "0 1 0", "0 0 1"][(uniform(0.0, 2.999)) as usize];
        let parent = if i == 0 {
            "base".to_string()
        } else {
            format!("l{}", i - 1)
        };
        write!(
            urdf,
            "<link name=\"l{i}\"><inertial><origin xyz=\"{} {} {}\" rpy=\"0 0 0\"/><mass value=\"{mass}\"/>\
             <inertia ixx=\"{ixx}\" ixy=\"0\" ixz=\"0\" iyy=\"{iyy}\" iyz=\"0\" izz=\"{izz}\"/></inertial></link>\
             <joint name=\"q{i}\" type=\"revolute\"><parent link=\"{parent}\"/><child link=\"l{i}\"/>\
             <origin xyz=\"{} {} {}\" rpy=\"{} {} {}\"/><axis xyz=\"{axis}\"/>\
             <limit lower=\"-3.14\" upper=\"3.14\" effort=\"100\" velocity=\"3\"/></joint>",
            com[0], com[1], com[2], xyz[0], xyz[1], xyz[2], rpy[0], rpy[1], rpy[2]
        )
        .unwrap();
    }
    write!(
        urdf,
        "<link name=\"tip\"/><joint name=\"tip_joint\" type=\"fixed\"><parent link=\"l{}\"/><child link=\"tip\"/>\
         <origin xyz=\"0.1 0 0\" rpy=\"0 0 0\"/></joint></robot>",
        n - 1
    )
    .unwrap();
    Robot::from_urdf(&urdf, None, Some("tip")).unwrap()
}

/// (name, robot) for every bench robot.
pub(crate) fn robots() -> Vec<(String, Robot)> {
    let mut out = Vec::new();
    match example_robot_data() {
        Some(dir) => {
            for (name, file, tip) in [
                ("ur5", "ur_description/urdf/ur5_robot.urdf", "tool0"),
                ("panda", "panda_description/urdf/panda.urdf", "panda_link8"),
            ] {
                let urdf = std::fs::read_to_string(dir.join(file)).unwrap();
                out.push((name.to_string(), Robot::from_urdf(&urdf, None, Some(tip)).unwrap()));
            }
        }
        None => {
            eprintln!("example-robot-data not found in .venv (make bench installs it): the built-in UR5 only");
            out.push(("ur5".to_string(), load("ur5").unwrap()));
        }
    }
    for n in [6, 12, 24, 48, 96] {
        out.push((format!("chain{n}"), random_chain(n, n as u64)));
    }
    out
}

/// A seeded joint vector of n values in [−1, 1].
pub(crate) fn state(n: usize, seed: f64) -> Vec<f64> {
    (0..n).map(|i| ((i as f64 + 1.0) * 0.731 + seed).sin()).collect()
}
