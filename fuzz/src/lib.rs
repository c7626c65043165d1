//! The bodies of screwkit's fuzz targets, shared by `cargo fuzz` (`fuzz/fuzz_targets/*.rs`, on
//! nightly) and the stable regression test `crates/screwkit/tests/fuzz_regressions.rs`, which
//! includes this file and replays every input kept in `fuzz/regressions/<target>/`.
//!
//! Each target turns the fuzzer's bytes into a call of one public entry point of the core and
//! checks its contract: the call returns `Ok` or an `Err` that says what is wrong (never a panic or
//! a hang), and where a result exists, a cheap invariant holds (exp(log R) ≈ R, fk(0) = M, an IK
//! answer inside the limits whose reported error is its true error, ...). A broken contract panics,
//! which libFuzzer reports as a crash and the regression test as a failure.
//!
//! The targets (see `TARGETS`):
//! - [`urdf_bytes`]: `Robot::from_urdf` on arbitrary bytes (read as UTF-8, lossily);
//! - [`urdf_mutate`]: structure-aware mutations of a real URDF carried in the input itself;
//! - [`constructors`]: `Robot::from_dh` and `Robot::new` (the screw-list constructor);
//! - [`rigid_log`]: `So3::log` and `Se3::log` on near-rotations (angles near 0 and π, perturbed);
//! - [`ik`]: `Robot::ik`, `Robot::ik_batch` and `Robot::ik_all` on arbitrary targets.
#![allow(
    clippy::cast_possible_truncation,
    clippy::cast_precision_loss,
    clippy::cast_sign_loss,
    clippy::cast_possible_wrap,
    clippy::missing_panics_doc,
    clippy::must_use_candidate,
    clippy::too_many_lines,
    clippy::float_cmp,
    clippy::unreadable_literal,
    clippy::doc_markdown,
    clippy::many_single_char_names
)]

use nalgebra::{Matrix3, Matrix4, Matrix6, Vector3};
use screwkit::ik::IkOptions;
use screwkit::model::{load, names, DhConvention, DhRow, Frame, JointKind, Robot, RobotDescription, MODEL_TOLERANCE};
use screwkit::rigid::{orthogonality_error, Se3, So3, SpatialInertia, Twist, DEFAULT_TOLERANCE};
use screwkit::Error;

/// What a target did with one input: the entry point answered, refused, or the input was too
/// short to make a call. The regression test uses it to show the replay reached the entry point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    /// The call returned a result, and the invariants held.
    Answered,
    /// The call returned a proper error.
    Refused,
    /// Nothing was called.
    Skipped,
}

/// A target's body: the fuzzer's bytes in, what the entry point did out.
pub type Target = fn(&[u8]) -> Outcome;

/// The targets by name, as `cargo fuzz run <name>` and `fuzz/regressions/<name>/` know them.
pub const TARGETS: &[(&str, Target)] = &[
    ("urdf_bytes", urdf_bytes),
    ("urdf_mutate", urdf_mutate),
    ("constructors", constructors),
    ("rigid_log", rigid_log),
    ("ik", ik),
];

// --- reading the fuzzer's bytes -----------------------------------------------------------------

/// The fuzzer's bytes as a stream of choices; reads past the end give zeros.
#[derive(Debug)]
pub struct Bytes<'a> {
    data: &'a [u8],
    pos: usize,
}

/// Special values a number in a fuzzed input is drawn from (and the small integers and raw bits
/// besides, see [`Bytes::number`]).
pub const SPECIAL: &[f64] = &[
    0.0,
    -0.0,
    1.0,
    -1.0,
    0.5,
    2.0,
    std::f64::consts::PI,
    -std::f64::consts::PI,
    std::f64::consts::FRAC_PI_2,
    std::f64::consts::TAU,
    1e-300,
    5e-324,
    f64::MIN_POSITIVE,
    1e-16,
    1e-12,
    1e-8,
    1e-6,
    1e6,
    1e12,
    1e154,
    1e300,
    1e308,
    -1e308,
    f64::MAX,
    f64::MIN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    f64::NAN,
];

impl<'a> Bytes<'a> {
    /// A reader over `data`.
    pub fn new(data: &'a [u8]) -> Self {
        Bytes { data, pos: 0 }
    }

    /// Whether every byte has been read.
    pub fn is_empty(&self) -> bool {
        self.pos >= self.data.len()
    }

    /// The next byte (0 past the end).
    pub fn u8(&mut self) -> u8 {
        let b = self.data.get(self.pos).copied().unwrap_or(0);
        self.pos += 1;
        b
    }

    /// The next two bytes, little-endian.
    pub fn u16(&mut self) -> u16 {
        u16::from(self.u8()) | (u16::from(self.u8()) << 8)
    }

    /// The next eight bytes, little-endian.
    pub fn u64(&mut self) -> u64 {
        (0..8).fold(0u64, |acc, i| acc | (u64::from(self.u8()) << (8 * i)))
    }

    /// A choice in 0..n (n > 0).
    pub fn below(&mut self, n: usize) -> usize {
        usize::from(self.u16()) % n
    }

    /// Whether the next byte is odd.
    pub fn bool(&mut self) -> bool {
        self.u8() & 1 == 1
    }

    /// A number: a special value, a small multiple of 1/16, or any f64 from raw bits.
    pub fn number(&mut self) -> f64 {
        let tag = self.u8();
        match tag {
            0..=111 => SPECIAL[usize::from(tag) % SPECIAL.len()],
            112..=223 => f64::from(i16::from(self.u8() as i8)) / 16.0,
            _ => f64::from_bits(self.u64()),
        }
    }

    /// A finite number of moderate size (|x| ≤ 8), for geometry that should stay valid.
    pub fn moderate(&mut self) -> f64 {
        f64::from(self.u16() as i16) / 4096.0
    }

    /// The rest of the input.
    pub fn rest(&mut self) -> &'a [u8] {
        let r = self.data.get(self.pos..).unwrap_or(&[]);
        self.pos = self.data.len();
        r
    }
}

// --- shared checks ------------------------------------------------------------------------------

/// An error must say what is wrong: a non-empty message, and for a URDF the element and reason.
fn check_error(e: &Error) {
    let msg = e.to_string();
    assert!(!msg.trim().is_empty(), "an error without a message: {e:?}");
    if let Error::Urdf { element, reason } = e {
        assert!(
            !element.is_empty() && !reason.is_empty(),
            "a URDF error naming nothing: {e:?}"
        );
    }
}

fn finite(m: &Matrix4<f64>) -> bool {
    m.iter().all(|x| x.is_finite())
}

/// Invariants of a robot a constructor accepted: fk at q = 0 is the home pose M (space and body
/// forms), and the link frames, when present, compose to it.
fn check_robot(robot: &Robot) {
    let n = robot.dof();
    assert!(n >= 1, "a robot without joints was accepted");
    assert_eq!(robot.screws_space().len(), n);
    assert_eq!(robot.screws_body().len(), n);
    assert_eq!(robot.lower().len(), n);
    for (lo, hi) in robot.lower().iter().zip(robot.upper()) {
        assert!(lo <= hi, "limits {lo} > {hi} were accepted");
    }
    let home = robot.home().to_matrix();
    assert!(finite(&home), "a home pose that is not finite was accepted: {home}");
    let zero = vec![0.0; n];
    // Rounding grows with the model's lengths: M's, and the axes' distances from the origin
    // (|v| of a unit revolute screw), which the compiled chain multiplies out.
    let lengths = robot
        .screws_space()
        .iter()
        .chain(robot.screws_body())
        .map(|s| s.v.amax())
        .fold(home.abs().max(), f64::max);
    let scale = 1.0 + lengths;
    for (form, t) in [("space", robot.fk(&zero)), ("body", robot.fk_body(&zero))] {
        let t = t.unwrap_or_else(|e| panic!("fk({form}) at q = 0 refused: {e}"));
        let d = (t.to_matrix() - home).abs().max();
        // MODEL_TOLERANCE, as Robot::new: the screws themselves are normalised only to it (a
        // prismatic axis may keep |ω| = 1e-8, which moves fk(0) by 5e-9 in the compiled chain).
        assert!(
            d <= MODEL_TOLERANCE * scale,
            "fk ({form}) at q = 0 differs from M by {d}: M = {:?}, S = {:?}, B = {:?}",
            home.as_slice(),
            robot.screws_space(),
            robot.screws_body()
        );
    }
    if let Some(frames) = robot.link_frames() {
        let product = frames.iter().fold(Se3::identity(), |acc, f| acc * *f).to_matrix();
        let d = (product - home).abs().max();
        let scale = 1.0 + frames.iter().map(|f| f.to_matrix().abs().max()).fold(0.0, f64::max);
        assert!(
            d <= 1e-5 * scale * frames.len() as f64,
            "the link frames compose to M only within {d}"
        );
    }
}

fn outcome(r: screwkit::Result<Robot>) -> Outcome {
    match r {
        Ok(robot) => {
            check_robot(&robot);
            Outcome::Answered
        }
        Err(e) => {
            check_error(&e);
            Outcome::Refused
        }
    }
}

// --- (a) Robot::from_urdf on arbitrary bytes ----------------------------------------------------

/// `Robot::from_urdf` on arbitrary bytes: from the root to the single leaf, and to the last
/// `<link>` of the document as the tip.
pub fn urdf_bytes(data: &[u8]) -> Outcome {
    let text = String::from_utf8_lossy(data);
    let first = outcome(Robot::from_urdf(&text, None, None));
    let last_link = text
        .rfind("<link name=\"")
        .and_then(|i| text[i + 12..].split('"').next().map(str::to_owned));
    match last_link {
        Some(tip) => match outcome(Robot::from_urdf(&text, None, Some(&tip))) {
            Outcome::Answered => Outcome::Answered,
            _ => first,
        },
        None => first,
    }
}

// --- (b) structure-aware mutations of a real URDF -----------------------------------------------

/// An XML element as the mutator edits it: tag, attributes, children (text and comments dropped),
/// or a verbatim fragment.
#[derive(Debug, Clone)]
struct El {
    tag: String,
    attrs: Vec<(String, String)>,
    children: Vec<El>,
    raw: Option<String>,
}

impl El {
    fn new(tag: &str, attrs: &[(&str, &str)]) -> El {
        El {
            tag: tag.to_owned(),
            attrs: attrs.iter().map(|(k, v)| ((*k).to_owned(), (*v).to_owned())).collect(),
            children: Vec::new(),
            raw: None,
        }
    }

    fn of(node: roxmltree::Node) -> El {
        El {
            tag: node.tag_name().name().to_owned(),
            attrs: node
                .attributes()
                .map(|a| (a.name().to_owned(), a.value().to_owned()))
                .collect(),
            children: node
                .children()
                .filter(roxmltree::Node::is_element)
                .map(El::of)
                .collect(),
            raw: None,
        }
    }

    fn attr(&self, key: &str) -> Option<&str> {
        self.attrs.iter().find(|(k, _)| k == key).map(|(_, v)| v.as_str())
    }

    fn set(&mut self, key: &str, value: &str) {
        match self.attrs.iter_mut().find(|(k, _)| k == key) {
            Some(slot) => value.clone_into(&mut slot.1),
            None => self.attrs.push((key.to_owned(), value.to_owned())),
        }
    }

    fn child_mut(&mut self, tag: &str) -> &mut El {
        let i = self.children.iter().position(|c| c.tag == tag).unwrap_or_else(|| {
            self.children.push(El::new(tag, &[]));
            self.children.len() - 1
        });
        &mut self.children[i]
    }

    fn write(&self, out: &mut String) {
        if let Some(raw) = &self.raw {
            out.push_str(raw);
            return;
        }
        out.push('<');
        out.push_str(&self.tag);
        for (k, v) in &self.attrs {
            out.push(' ');
            out.push_str(k);
            out.push_str("=\"");
            for c in v.chars() {
                match c {
                    '"' => out.push_str("&quot;"),
                    '&' => out.push_str("&amp;"),
                    '<' => out.push_str("&lt;"),
                    _ => out.push(c),
                }
            }
            out.push('"');
        }
        if self.children.is_empty() {
            out.push_str("/>");
        } else {
            out.push('>');
            for c in &self.children {
                c.write(out);
            }
            out.push_str("</");
            out.push_str(&self.tag);
            out.push('>');
        }
    }

    fn count(&self) -> usize {
        1 + self.children.iter().map(El::count).sum::<usize>()
    }

    /// The index paths of every element below this one, in document order.
    fn paths(&self, prefix: &mut Vec<usize>, out: &mut Vec<Vec<usize>>) {
        for (i, c) in self.children.iter().enumerate() {
            prefix.push(i);
            out.push(prefix.clone());
            c.paths(prefix, out);
            prefix.pop();
        }
    }

    fn at_mut(&mut self, path: &[usize]) -> &mut El {
        path.iter().fold(self, |el, &i| &mut el.children[i])
    }
}

/// Strings a mutated number or attribute takes.
const BAD_VALUES: &[&str] = &[
    "NaN",
    "nan",
    "inf",
    "-inf",
    "Infinity",
    "1e308",
    "-1e308",
    "1e309",
    "-0",
    "0",
    "",
    "   ",
    "5e-324",
    "1e-320",
    "0x10",
    "1,2",
    "+1",
    "1e",
    "--1",
    ".",
    "1.7976931348623157e308",
    "-2.2250738585072014e-308",
    "1 2",
    "1 2 3 4",
    "0 0 0",
    "1e-300 0 0",
    "nan nan nan",
    "3.14159265358979 0 0",
    "-1",
    "1e154 1e154 1e154",
];

const JOINT_TYPES: &[&str] = &[
    "revolute",
    "continuous",
    "prismatic",
    "fixed",
    "floating",
    "planar",
    "",
    "REVOLUTE",
    "screw",
    "revolute ",
    "ball",
];

const TAGS: &[&str] = &[
    "link", "joint", "origin", "axis", "limit", "inertial", "mass", "inertia", "parent", "child", "mimic", "robot",
    "visual", "foo",
];

/// The most elements a mutated document grows to.
const MAX_ELEMENTS: usize = 40_000;

fn names_of(root: &El, tag: &str) -> Vec<String> {
    root.children
        .iter()
        .filter(|c| c.tag == tag)
        .filter_map(|c| c.attr("name").map(str::to_owned))
        .collect()
}

fn pick<'s>(b: &mut Bytes, v: &'s [String]) -> Option<&'s str> {
    if v.is_empty() {
        None
    } else {
        Some(v[b.below(v.len())].as_str())
    }
}

fn number_text(b: &mut Bytes) -> String {
    if b.bool() {
        BAD_VALUES[b.below(BAD_VALUES.len())].to_owned()
    } else {
        format!("{:e}", b.number())
    }
}

/// Applies one mutation chosen by the next bytes.
fn mutate(root: &mut El, b: &mut Bytes, serial: &mut usize) {
    let mut paths = Vec::new();
    root.paths(&mut Vec::new(), &mut paths);
    let links = names_of(root, "link");
    let joints: Vec<usize> = (0..root.children.len())
        .filter(|&i| root.children[i].tag == "joint")
        .collect();
    let size = root.count();
    let op = b.u8() % 20;
    let any = |b: &mut Bytes| -> Option<Vec<usize>> {
        if paths.is_empty() {
            None
        } else {
            Some(paths[b.below(paths.len())].clone())
        }
    };
    let joint = |b: &mut Bytes| -> Option<usize> {
        if joints.is_empty() {
            None
        } else {
            Some(joints[b.below(joints.len())])
        }
    };
    match op {
        // drop an element
        0 => {
            if let Some(p) = any(b) {
                let (last, parent) = p.split_last().unwrap();
                root.at_mut(parent).children.remove(*last);
            }
        }
        // duplicate an element (in place, so names repeat)
        1 => {
            if let Some(p) = any(b) {
                let el = root.at_mut(&p).clone();
                if size + el.count() <= MAX_ELEMENTS {
                    let (last, parent) = p.split_last().unwrap();
                    root.at_mut(parent).children.insert(*last + 1, el);
                }
            }
        }
        // move an element under another one (XML re-parenting)
        2 => {
            if let (Some(from), Some(to)) = (any(b), any(b)) {
                if !to.starts_with(&from) {
                    let el = root.at_mut(&from).clone();
                    root.at_mut(&to).children.push(el);
                    let (last, parent) = from.split_last().unwrap();
                    // `to` may now sit after `from` in its parent: removing `from` is still right,
                    // as the copy was appended at `to`, which `from` is not a prefix of.
                    root.at_mut(parent).children.remove(*last);
                }
            }
        }
        // kinematic re-parenting: a joint's parent or child link becomes another link
        3 | 4 => {
            if let (Some(j), Some(link)) = (joint(b), pick(b, &links)) {
                let tag = if op == 3 { "parent" } else { "child" };
                root.children[j].child_mut(tag).set("link", link);
            }
        }
        // a number (one entry of a list, or the whole value) replaced
        5 | 6 => {
            if let Some(p) = any(b) {
                let el = root.at_mut(&p);
                if !el.attrs.is_empty() {
                    let k = b.below(el.attrs.len());
                    let value = &mut el.attrs[k].1;
                    let mut tokens: Vec<String> = value.split_whitespace().map(str::to_owned).collect();
                    if op == 5 && !tokens.is_empty() {
                        let t = b.below(tokens.len());
                        tokens[t] = number_text(b);
                        *value = tokens.join(" ");
                    } else {
                        *value = number_text(b);
                    }
                }
            }
        }
        // a joint type garbled
        7 => {
            if let Some(j) = joint(b) {
                let t = JOINT_TYPES[b.below(JOINT_TYPES.len())];
                root.children[j].set("type", t);
            }
        }
        // an attribute removed, or its name garbled
        8 | 9 => {
            if let Some(p) = any(b) {
                let el = root.at_mut(&p);
                if !el.attrs.is_empty() {
                    let k = b.below(el.attrs.len());
                    if op == 8 {
                        el.attrs.remove(k);
                    } else {
                        let key = &mut el.attrs[k].0;
                        *key = match b.u8() % 3 {
                            0 => key.to_uppercase(),
                            1 => format!("{key}x"),
                            _ => key.chars().rev().collect(),
                        };
                    }
                }
            }
        }
        // a very deep chain, or a very wide fan, of new links hung from a link
        10 | 11 => {
            let k = usize::from(b.u16()) % 3000 + 1;
            if let Some(start) = pick(b, &links) {
                if size + 6 * k <= MAX_ELEMENTS {
                    let kind = JOINT_TYPES[b.below(4)];
                    let xyz = format!("{} 0 0", b.moderate());
                    let start = start.to_owned();
                    let mut parent = start.clone();
                    for _ in 0..k {
                        *serial += 1;
                        let name = format!("fz_link{serial}");
                        root.children.push(El::new("link", &[("name", &name)]));
                        let mut j = El::new("joint", &[("name", &format!("fz_joint{serial}")), ("type", kind)]);
                        j.children.push(El::new("parent", &[("link", &parent)]));
                        j.children.push(El::new("child", &[("link", &name)]));
                        j.children.push(El::new("origin", &[("xyz", &xyz), ("rpy", "0 0.1 0")]));
                        j.children.push(El::new("axis", &[("xyz", "0 0 1")]));
                        j.children.push(El::new(
                            "limit",
                            &[("lower", "-1"), ("upper", "1"), ("effort", "1"), ("velocity", "1")],
                        ));
                        root.children.push(j);
                        if op == 10 {
                            parent = name;
                        }
                    }
                }
            }
        }
        // deeply nested XML inside an element
        12 => {
            let depth = usize::from(b.u16()) % 5000 + 1;
            if let Some(p) = any(b) {
                let mut raw = "<a>".repeat(depth);
                raw.push_str(&"</a>".repeat(depth));
                let mut el = El::new("a", &[]);
                el.raw = Some(raw);
                root.at_mut(&p).children.push(el);
            }
        }
        // a name made a duplicate of another link's
        13 => {
            if let (Some(p), Some(link)) = (any(b), pick(b, &links)) {
                root.at_mut(&p).set("name", link);
            }
        }
        // a <mimic> added to a joint
        14 => {
            let joint_names = names_of(root, "joint");
            if let (Some(j), Some(followed)) = (joint(b), pick(b, &joint_names)) {
                let followed = followed.to_owned();
                let m = number_text(b);
                let o = number_text(b);
                let el = root.children[j].child_mut("mimic");
                el.set("joint", &followed);
                el.set("multiplier", &m);
                el.set("offset", &o);
            }
        }
        // an axis, origin or limit of a joint rewritten
        15 => {
            if let Some(j) = joint(b) {
                let (tag, key) = [
                    ("axis", "xyz"),
                    ("origin", "xyz"),
                    ("origin", "rpy"),
                    ("limit", "lower"),
                    ("limit", "upper"),
                    ("limit", "velocity"),
                    ("limit", "effort"),
                ][b.below(7)];
                let v = number_text(b);
                root.children[j].child_mut(tag).set(key, &v);
            }
        }
        // parent and child of a joint swapped
        16 => {
            if let Some(j) = joint(b) {
                let el = &mut root.children[j];
                let parent = el.child_mut("parent").attr("link").map(str::to_owned);
                let child = el.child_mut("child").attr("link").map(str::to_owned);
                if let (Some(p), Some(c)) = (parent, child) {
                    el.child_mut("parent").set("link", &c);
                    el.child_mut("child").set("link", &p);
                }
            }
        }
        // a stray attribute added
        17 => {
            if let Some(p) = any(b) {
                let key = ["type", "name", "link", "xyz", "value", "joint"][b.below(6)];
                let v = number_text(b);
                root.at_mut(&p).set(key, &v);
            }
        }
        // an element's tag changed
        18 => {
            if let Some(p) = any(b) {
                TAGS[b.below(TAGS.len())].clone_into(&mut root.at_mut(&p).tag);
            }
        }
        // a link's inertial rewritten
        _ => {
            let link_idx: Vec<usize> = (0..root.children.len())
                .filter(|&i| root.children[i].tag == "link")
                .collect();
            if !link_idx.is_empty() {
                let l = link_idx[b.below(link_idx.len())];
                let values: Vec<String> = (0..7).map(|_| number_text(b)).collect();
                let inertial = root.children[l].child_mut("inertial");
                inertial.child_mut("mass").set("value", &values[0]);
                let inertia = inertial.child_mut("inertia");
                for (k, v) in ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"].iter().zip(&values[1..]) {
                    inertia.set(k, v);
                }
            }
        }
    }
}

/// Structure-aware mutations of a URDF. The input is `n`, then `n` bytes of mutation choices,
/// then the URDF text (the seeds are example-robot-data's models, each with a few choice bytes in
/// front: see `make fuzz`). Each choice drops, duplicates or moves an element, re-parents a joint,
/// replaces a number by NaN, inf, 1e308, −0, an empty string..., garbles a joint type or an
/// attribute, grows a very deep or very wide tree, nests XML deeply, adds a `<mimic>`, or rewrites
/// an inertia. The mutated document is loaded from its root (or a link the bytes choose) to its
/// single leaf (or a link the bytes choose). Text that is not XML is loaded as it is.
pub fn urdf_mutate(data: &[u8]) -> Outcome {
    let n = usize::from(data.first().copied().unwrap_or(0));
    let (choices, text) = data
        .get(1..)
        .unwrap_or(&[])
        .split_at(n.min(data.len().saturating_sub(1)));
    let text = String::from_utf8_lossy(text);
    let Ok(doc) = roxmltree::Document::parse(&text) else {
        return outcome(Robot::from_urdf(&text, None, None));
    };
    let mut root = El::of(doc.root_element());
    let mut b = Bytes::new(choices);
    let mut serial = 0;
    let ends = b.u8();
    while !b.is_empty() {
        mutate(&mut root, &mut b, &mut serial);
    }
    let mut xml = String::with_capacity(text.len());
    root.write(&mut xml);
    let mut links = names_of(&root, "link");
    links.push(String::new());
    links.push("no_such_link".into());
    let end_bytes = [ends, ends.rotate_left(3), ends.rotate_left(5), ends.rotate_left(7)];
    let mut e = Bytes::new(&end_bytes);
    let base = if ends & 1 == 1 { pick(&mut e, &links) } else { None };
    let tip = if ends & 2 == 2 { pick(&mut e, &links) } else { None };
    outcome(Robot::from_urdf(&xml, base, tip))
}

// --- (c) the DH and screw-list constructors -----------------------------------------------------

fn kind_of(b: &mut Bytes) -> JointKind {
    [JointKind::Revolute, JointKind::Continuous, JointKind::Prismatic][b.below(3)]
}

/// A pose from the bytes: exp of a twist of fuzzed numbers (possibly NaN or huge), or a 4×4 of
/// fuzzed entries if it is a transform.
fn pose(b: &mut Bytes) -> Option<Se3> {
    if b.bool() {
        let t = Twist::new(
            Vector3::new(b.number(), b.number(), b.number()),
            Vector3::new(b.number(), b.number(), b.number()),
        );
        Some(Se3::exp(&t))
    } else {
        let mut m = Matrix4::identity();
        for i in 0..3 {
            for j in 0..4 {
                m[(i, j)] = b.number();
            }
        }
        Se3::from_matrix("T", &m, DEFAULT_TOLERANCE).ok()
    }
}

/// A twist: fuzzed entries, or a unit revolute or prismatic axis through a fuzzed point.
fn screw(b: &mut Bytes) -> Twist {
    match b.u8() % 3 {
        0 => Twist::new(
            Vector3::new(b.number(), b.number(), b.number()),
            Vector3::new(b.number(), b.number(), b.number()),
        ),
        1 => {
            let w = Vector3::new(b.moderate(), b.moderate(), b.moderate());
            let w = w.try_normalize(0.0).unwrap_or_else(Vector3::z);
            let p = Vector3::new(b.number(), b.number(), b.number());
            Twist::new(w, -w.cross(&p))
        }
        _ => {
            let v = Vector3::new(b.moderate(), b.moderate(), b.moderate());
            Twist::new(Vector3::zeros(), v.try_normalize(0.0).unwrap_or_else(Vector3::x))
        }
    }
}

/// A spatial inertia: of the rigid-body form from fuzzed mass properties, or any 6×6 matrix.
fn inertia(b: &mut Bytes) -> Matrix6<f64> {
    if b.bool() {
        let c = Vector3::new(b.number(), b.number(), b.number());
        let i = Matrix3::new(
            b.number(),
            b.number(),
            b.number(),
            b.number(),
            b.number(),
            b.number(),
            b.number(),
            b.number(),
            b.number(),
        );
        SpatialInertia {
            mass: b.number(),
            com: c,
            i_c: (i + i.transpose()) * 0.5,
        }
        .matrix()
    } else {
        Matrix6::from_fn(|_, _| b.number())
    }
}

/// Lengths n, or one off, as a fuzzed length for an option.
fn length(b: &mut Bytes, n: usize) -> usize {
    match b.u8() % 8 {
        0 => n.saturating_sub(1),
        1 => n + 1,
        _ => n,
    }
}

fn numbers(b: &mut Bytes, n: usize) -> Vec<f64> {
    (0..n).map(|_| b.number()).collect()
}

/// `Robot::from_dh` (a table of fuzzed rows, either convention, joint kinds and a tool) or
/// `Robot::new` (fuzzed screw axes in either frame, home pose, link frames, inertias, limits,
/// names and flags). An accepted robot must satisfy fk(0) = M and its link frames compose to M.
pub fn constructors(data: &[u8]) -> Outcome {
    let mut b = Bytes::new(data);
    let which = b.u8();
    let n = usize::from(b.u8() % 9);
    if which & 1 == 0 {
        let rows: Vec<DhRow> = (0..n)
            .map(|_| DhRow {
                a: b.number(),
                alpha: b.number(),
                d: b.number(),
                theta: b.number(),
            })
            .collect();
        let convention = if b.bool() {
            DhConvention::Standard
        } else {
            DhConvention::Modified
        };
        let kinds = if b.bool() {
            let m = length(&mut b, n);
            Some((0..m).map(|_| kind_of(&mut b)).collect())
        } else {
            None
        };
        let tool = if b.bool() { pose(&mut b) } else { None };
        return outcome(Robot::from_dh(&rows, convention, kinds, tool));
    }
    let Some(home) = pose(&mut b) else {
        return Outcome::Skipped;
    };
    let frame = if b.bool() { Frame::Space } else { Frame::Body };
    let screws: Vec<Twist> = (0..n).map(|_| screw(&mut b)).collect();
    let flags = b.u8();
    let link_frames = if flags & 1 == 1 {
        let m = length(&mut b, n + 1);
        let mut frames: Vec<Se3> = (0..m).map(|_| pose(&mut b).unwrap_or_else(Se3::identity)).collect();
        // Usually make them compose to M, as a valid description does.
        if b.bool() {
            if let Some(last) = frames.last_mut() {
                *last = Se3::identity();
                let product = frames.iter().fold(Se3::identity(), |acc, f| acc * *f);
                *frames.last_mut().unwrap() = product.inverse() * home;
            }
        }
        Some(frames)
    } else {
        None
    };
    let inertias = if flags & 2 == 2 {
        let m = length(&mut b, n);
        Some((0..m).map(|_| inertia(&mut b)).collect())
    } else {
        None
    };
    let kinds = if flags & 4 == 4 {
        let m = length(&mut b, n);
        Some((0..m).map(|_| kind_of(&mut b)).collect())
    } else {
        None
    };
    let (lower, upper) = if flags & 8 == 8 {
        let (m1, m2) = (length(&mut b, n), length(&mut b, n));
        (Some(numbers(&mut b, m1)), Some(numbers(&mut b, m2)))
    } else {
        (None, None)
    };
    let (velocity_limits, effort_limits) = if flags & 16 == 16 {
        let (m1, m2) = (length(&mut b, n), length(&mut b, n));
        (Some(numbers(&mut b, m1)), Some(numbers(&mut b, m2)))
    } else {
        (None, None)
    };
    let joint_names = if flags & 32 == 32 {
        let m = length(&mut b, n);
        Some((0..m).map(|i| format!("j{i}")).collect())
    } else {
        None
    };
    outcome(Robot::new(RobotDescription {
        screws,
        link_frames,
        inertias,
        joint_kinds: kinds,
        lower,
        upper,
        velocity_limits,
        effort_limits,
        joint_names,
        allow_unnormalized: flags & 64 == 64,
        allow_general_inertias: flags & 128 == 128,
        ..RobotDescription::new("fuzz", home, frame)
    }))
}

// --- (d) so3 and se3 logarithms on near-rotations -----------------------------------------------

/// A unit axis from the bytes (x̂ when they give a zero vector).
fn axis(b: &mut Bytes) -> Vector3<f64> {
    let w = Vector3::new(b.moderate(), b.moderate(), b.moderate());
    w.try_normalize(1e-300).unwrap_or_else(Vector3::x)
}

/// A rotation angle near 0, near π, near 2π/3 (where `So3::log` changes branch) or anywhere.
fn angle(b: &mut Bytes) -> f64 {
    let pi = std::f64::consts::PI;
    let tiny = 10f64.powf(-f64::from(b.u8() % 160) / 8.0) * f64::from(b.u8()) / 255.0;
    match b.u8() % 6 {
        0 => tiny,
        1 => pi - tiny,
        2 => pi,
        3 => pi + tiny,
        4 => 2.0 * pi / 3.0 + (tiny - 0.5 * tiny.min(1.0)),
        _ => b.moderate(),
    }
}

/// A rotation near exp([ω̂]θ): exactly the exponential, or perturbed by entries of up to 1e-6
/// (within the tolerance of `So3::from_matrix`, or just beyond), or any 3×3 of fuzzed numbers.
fn near_rotation(b: &mut Bytes) -> Matrix3<f64> {
    let mode = b.u8() % 8;
    if mode == 7 {
        return Matrix3::from_fn(|_, _| b.number());
    }
    let w = axis(b) * angle(b);
    let mut r = *So3::exp(&w).matrix();
    if mode >= 2 {
        let scale = 10f64.powf(-f64::from(6 + b.u8() % 12));
        for x in r.iter_mut() {
            *x += scale * f64::from(b.u8() as i8) / 128.0;
        }
    }
    if mode == 6 {
        r = r.transpose();
    }
    r
}

/// `So3::from_matrix`, `So3::log`, `So3::project`, `Se3::from_matrix` and `Se3::log` on a
/// near-rotation. For an accepted R: log R is finite with angle in [0, π], and exp(log R) is R
/// within a few times R's distance from SO(3); for T = (R, p) with moderate p, exp(log T) = T to
/// 1e-9·(1 + |p|). A projection is a rotation.
pub fn rigid_log(data: &[u8]) -> Outcome {
    if data.is_empty() {
        return Outcome::Skipped;
    }
    let mut b = Bytes::new(data);
    let m = near_rotation(&mut b);
    let p = match b.u8() % 3 {
        0 => Vector3::new(b.moderate(), b.moderate(), b.moderate()),
        1 => Vector3::new(b.number(), b.number(), b.number()),
        _ => Vector3::zeros(),
    };
    if let Ok(proj) = So3::project("M", &m) {
        let err = orthogonality_error(proj.matrix());
        assert!(
            err <= 1e-12,
            "So3::project gave a matrix {err} from orthogonal: {} for {m}",
            proj.matrix()
        );
        assert!(proj.matrix().determinant() > 0.0, "So3::project gave det <= 0");
    }
    let r = match So3::from_matrix("R", &m, DEFAULT_TOLERANCE) {
        Ok(r) => r,
        Err(e) => {
            check_error(&e);
            return Outcome::Refused;
        }
    };
    let w = r.log();
    assert!(w.iter().all(|x| x.is_finite()), "So3::log gave {w} for {m}");
    let theta = w.norm();
    assert!(
        theta <= std::f64::consts::PI * (1.0 + 1e-15),
        "So3::log's angle {theta} exceeds π"
    );
    let dist = orthogonality_error(&m);
    let back = So3::exp(&w);
    let d = (back.matrix() - m).norm();
    assert!(
        d <= 10.0 * dist + 1e-13,
        "exp(log R) differs from R by {d} (R is {dist} from orthogonal): {m}"
    );
    let mut t = Matrix4::identity();
    t.fixed_view_mut::<3, 3>(0, 0).copy_from(&m);
    t.fixed_view_mut::<3, 1>(0, 3).copy_from(&p);
    let tse3 = match Se3::from_matrix("T", &t, DEFAULT_TOLERANCE) {
        Ok(x) => x,
        Err(e) => {
            check_error(&e);
            return Outcome::Refused;
        }
    };
    let twist = tse3.log();
    let size = p.norm();
    if size <= 1e6 {
        let v = twist.to_vector();
        assert!(v.iter().all(|x| x.is_finite()), "Se3::log gave {v} for {t}");
        let back = Se3::exp(&twist);
        let dp = (back.translation() - p).norm();
        assert!(
            dp <= 1e-9 * (1.0 + size),
            "exp(log T) moves p by {dp} (|p| = {size}): {t}"
        );
        let dr = (back.rotation().matrix() - m).norm();
        assert!(dr <= 10.0 * dist + 1e-13, "exp(log T)'s rotation differs by {dr}");
    }
    Outcome::Answered
}

// --- (e) Robot::ik on arbitrary targets ---------------------------------------------------------

/// The body-frame error of q against a target, as the solvers measure it: ‖ω_b‖, ‖v_b‖ of
/// log(T_sb(q)⁻¹ T_sd).
fn ik_error(robot: &Robot, q: &[f64], target: &Se3) -> (f64, f64) {
    let t = robot.fk(q).expect("fk of an IK answer");
    let e = (t.inverse() * *target).log();
    (e.w.norm(), e.v.norm())
}

/// `Robot::ik` on a built-in robot chosen by the bytes, with a fuzzed target (a reachable pose,
/// a perturbed one, a random transform of any size), start, rest posture and options (the
/// iterations and restarts bounded, the tolerances free: NaN or negative ones must be refused).
/// Checks: an answer has n finite joint values, inside the limits when asked, and reports its
/// true error, within the tolerances when it says it converged; a batch of two gives each item
/// exactly what the single call gives; for the UR5, `ik_all`'s solutions reach the target.
pub fn ik(data: &[u8]) -> Outcome {
    if data.is_empty() {
        return Outcome::Skipped;
    }
    let mut b = Bytes::new(data);
    let robot = load(names()[b.below(names().len())]).expect("a built-in robot");
    let n = robot.dof();
    let target = match b.u8() % 4 {
        0 | 1 => {
            let q: Vec<f64> = (0..n).map(|_| b.moderate()).collect();
            let t = robot.fk(&q).expect("fk");
            if b.bool() {
                let nudge = Twist::new(
                    Vector3::new(b.moderate(), b.moderate(), b.moderate()) * 1e-3,
                    Vector3::new(b.moderate(), b.moderate(), b.moderate()) * 1e-3,
                );
                t * Se3::exp(&nudge)
            } else {
                t
            }
        }
        2 => Se3::from_parts(
            So3::exp(&(axis(&mut b) * angle(&mut b))),
            Vector3::new(b.number(), b.number(), b.number()),
        ),
        _ => match pose(&mut b) {
            Some(t) => t,
            None => return Outcome::Skipped,
        },
    };
    // IK refuses a target whose entries, or the norm of whose position, are not finite.
    let finite_target = finite(&target.to_matrix()) && target.translation().norm().is_finite();
    let q0 = if b.bool() {
        let m = length(&mut b, n);
        Some(if b.bool() {
            numbers(&mut b, m)
        } else {
            (0..m).map(|_| b.moderate()).collect()
        })
    } else {
        None
    };
    let tol = |b: &mut Bytes| {
        if b.bool() {
            b.number()
        } else {
            [1e-6, 1e-3, 1e-9, 1e-12][b.below(4)]
        }
    };
    let opts = IkOptions {
        tol_omega: tol(&mut b),
        tol_v: tol(&mut b),
        respect_limits: b.bool(),
        max_iterations: usize::from(b.u8() % 120),
        restarts: usize::from(b.u8() % 4),
        seed: b.u64(),
        rest: if b.bool() {
            let m = length(&mut b, n);
            Some((0..m).map(|_| b.moderate()).collect())
        } else {
            None
        },
        rest_gain: if b.bool() { b.number() } else { 0.1 },
    };
    let single = robot.ik(&target, q0.as_deref(), &opts);
    let sol = match single {
        Ok(sol) => sol,
        Err(e) => {
            check_error(&e);
            if opts.max_iterations > 0
                && opts.tol_omega.is_finite()
                && opts.tol_omega > 0.0
                && opts.tol_v.is_finite()
                && opts.tol_v > 0.0
                && (0.0..=1.0).contains(&opts.rest_gain)
                && q0
                    .as_ref()
                    .is_none_or(|q| q.len() == n && q.iter().all(|x| x.is_finite()))
                && opts.rest.as_ref().is_none_or(|q| q.len() == n)
                && finite_target
            {
                panic!("valid IK arguments were refused: {e}");
            }
            return Outcome::Refused;
        }
    };
    assert_eq!(sol.q.len(), n);
    assert!(sol.q.iter().all(|x| x.is_finite()), "IK answered {:?}", sol.q);
    assert!(
        sol.error_omega >= 0.0 && sol.error_v >= 0.0 || !finite_target,
        "negative IK errors: {sol:?} for {:?}",
        target.to_matrix().as_slice()
    );
    if opts.respect_limits {
        for ((x, lo), hi) in sol.q.iter().zip(robot.lower()).zip(robot.upper()) {
            assert!(
                lo <= x && x <= hi,
                "IK answer {x} outside [{lo}, {hi}] with respect_limits"
            );
        }
    }
    if sol.converged {
        assert!(
            sol.error_omega <= opts.tol_omega && sol.error_v <= opts.tol_v,
            "IK says converged with errors {} and {} above {} and {}",
            sol.error_omega,
            sol.error_v,
            opts.tol_omega,
            opts.tol_v
        );
    }
    let size = target.translation().norm();
    if finite_target && size < 1e6 {
        let (ew, ev) = ik_error(&robot, &sol.q, &target);
        assert!(
            (ew - sol.error_omega).abs() <= 1e-9 && (ev - sol.error_v).abs() <= 1e-9 * (1.0 + size),
            "IK reports errors ({}, {}) but its answer's are ({ew}, {ev})",
            sol.error_omega,
            sol.error_v
        );
    }
    if b.bool() {
        let other = robot.fk(&vec![0.3; n]).expect("fk");
        let starts: Vec<Vec<f64>> = q0.iter().cloned().collect();
        let batch = robot
            .ik_batch(&[target, other], &starts, &opts)
            .expect("the batch of a solved single call");
        assert_eq!(batch[0], sol, "ik_batch's first item differs from the single call");
    }
    if robot.name() == "ur5" {
        let tol = if b.bool() { b.number() } else { 1e-9 };
        match robot.ik_all(&target, opts.respect_limits, tol) {
            Ok(sols) => {
                for q in &sols {
                    assert!(
                        q.iter().all(|x| x.is_finite()),
                        "ik_all answered {q:?} for {}",
                        target.to_matrix()
                    );
                    if finite_target && size < 1e6 && tol.is_finite() {
                        // ik_all keeps a solution only if its errors are within tol.
                        let (ew, ev) = ik_error(&robot, q, &target);
                        let slack = 1e-12 * (1.0 + size);
                        assert!(
                            ew <= tol + slack && ev <= tol + slack,
                            "an ik_all solution misses by ({ew}, {ev}), tol {tol}"
                        );
                    }
                }
            }
            Err(e) => check_error(&e),
        }
    }
    Outcome::Answered
}
