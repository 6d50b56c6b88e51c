//! URDF import: revolute, continuous, prismatic and fixed joints of a kinematic tree.
//!
//! The URDF conventions (ROS REP 120 / the urdfdom specification, <http://wiki.ros.org/urdf/XML>):
//! - a joint's `<origin xyz rpy>` places the joint frame in the parent link frame, with
//!   `R = Rz(yaw) Ry(pitch) Rx(roll)` (fixed axes x, y, z); the child link frame is the joint frame
//!   after the joint motion, so a robodyn body frame is the URDF child link frame
//!   (`frame_post` = identity), except for a serial chain of revolute joints, which is rebuilt on
//!   its modified-DH frames (`canonical.rs`) with `frame_post` carrying them to the URDF link frames;
//! - `<axis xyz>` is in the joint frame (default `1 0 0`);
//! - `<inertial>`: COM at `origin xyz`, inertia tensor about the COM in the frame rotated by
//!   `origin rpy`, all in the link frame.
//!
//! Fixed joints are folded into the placements; links attached by fixed joints are merged into the
//! body that carries them (masses, COM and inertia combined with the parallel-axis theorem); the
//! base link and the links rigidly attached to it make the root link (`Model::root_inertia`, in
//! the base frame): it never moves, so only a robot mounting this one (a mobile base) feels it. Bodies are numbered
//! depth-first from the base link, children in document order, so parents come before children.
//!
//! Limits: `<limit lower upper velocity effort>` -> `q_lower`, `q_upper`, `v_max`, `tau_max`
//! (a missing `velocity`/`effort` is unlimited; a value of magnitude >= `f64::MAX` is read as
//! infinite, which is how `Robot.to_urdf` writes "no limit"); continuous joints have no position
//! limits. `<dynamics damping friction>` -> `viscous`, `coulomb`.
//!
//! Errors (`Error::Urdf { line, element, msg }`) name the element and its line: XML syntax, a missing
//! attribute, a bad number, an unsupported joint type (floating, planar), a joint naming a link
//! that does not exist, a link with two parents, a cycle.
use crate::error::{Error, Result};
use crate::model::{Inertia, Joint, JointType, Model};
use crate::math::{rpy, Mat3, Se3, Vec3};
use roxmltree::{Document, Node, ParsingOptions};

/// the kinds of URDF joints robodyn reads
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    Revolute,
    Continuous,
    Prismatic,
    Fixed,
}

/// one `<link>` element
struct ULink<'a> {
    name: &'a str,
    /// byte offset of the element (its line is computed only for an error message)
    pos: usize,
    /// inertia in the link frame
    inertia: Option<Inertia>,
}

/// one `<joint>` element
struct UJoint<'a> {
    name: &'a str,
    /// byte offset of the element
    pos: usize,
    kind: Kind,
    parent: usize,
    child: usize,
    origin: Se3,
    axis: Vec3,
    lower: f64,
    upper: f64,
    velocity: f64,
    effort: f64,
    damping: f64,
    friction: f64,
}

/// most moving joints a URDF model may have (a manipulator has a handful; humanoids ~50)
pub const MAX_MOVING_JOINTS: usize = 1000;

/// line number (1-based) of a node; O(file size), so only for error messages (a line per element
/// up front made a 10,000-link file take a minute)
fn line_of(doc: &Document, node: Node) -> u32 {
    row(doc, node.range().start)
}

/// line number (1-based) of a byte offset
fn row(doc: &Document, pos: usize) -> u32 {
    doc.text_pos_at(pos).row
}

/// a URDF error at a node
fn err_at(doc: &Document, node: Node, msg: String) -> Error {
    Error::Urdf { line: line_of(doc, node), element: element_of(node), msg }
}

/// how a person names a node: its tag and, when it has one, its name ("joint 'elbow'")
fn element_of(node: Node) -> String {
    match node.attribute("name") {
        Some(n) => format!("{} '{n}'", node.tag_name().name()),
        None => format!("<{}>", node.tag_name().name()),
    }
}

/// the first child element called `tag`
fn child<'a, 'i>(node: Node<'a, 'i>, tag: &str) -> Option<Node<'a, 'i>> {
    node.children().find(|c| c.is_element() && c.tag_name().name() == tag)
}

/// a required attribute
fn attr<'a>(doc: &Document, node: Node<'a, '_>, name: &str, what: &str) -> Result<&'a str> {
    node.attribute(name)
        .ok_or_else(|| err_at(doc, node, format!("{what}: <{}> has no '{name}' attribute", node.tag_name().name())))
}

/// parse one number
fn parse_num(doc: &Document, node: Node, name: &str, text: &str, what: &str) -> Result<f64> {
    match text.trim().parse::<f64>() {
        Ok(v) if !v.is_nan() => Ok(v),
        _ => Err(err_at(doc, node, format!("{what}: <{}> {name}=\"{text}\" is not a number", node.tag_name().name()))),
    }
}

/// an optional numeric attribute with a default
fn num_attr(doc: &Document, node: Node, name: &str, default: f64, what: &str) -> Result<f64> {
    match node.attribute(name) {
        None => Ok(default),
        Some(t) => parse_num(doc, node, name, t, what),
    }
}

/// a vector of 3 numbers from an attribute (default when absent)
fn vec3_attr(doc: &Document, node: Node, name: &str, default: Vec3, what: &str) -> Result<Vec3> {
    let Some(text) = node.attribute(name) else { return Ok(default) };
    let parts: Vec<&str> = text.split_whitespace().collect();
    if parts.len() != 3 {
        return Err(err_at(doc, node, format!("{what}: <{}> {name}=\"{text}\": expected 3 numbers, got {}", node.tag_name().name(), parts.len())));
    }
    let mut v = Vec3::zeros();
    for (k, p) in parts.iter().enumerate() {
        v[k] = parse_num(doc, node, name, p, what)?;
        if !v[k].is_finite() {
            return Err(err_at(doc, node, format!("{what}: <{}> {name}=\"{text}\": values must be finite", node.tag_name().name())));
        }
    }
    Ok(v)
}

/// the pose of an `<origin xyz rpy>` child (identity when absent)
fn origin_of(doc: &Document, node: Node, what: &str) -> Result<Se3> {
    match child(node, "origin") {
        None => Ok(Se3::identity()),
        Some(o) => {
            let xyz = vec3_attr(doc, o, "xyz", Vec3::zeros(), what)?;
            let a = vec3_attr(doc, o, "rpy", Vec3::zeros(), what)?;
            Ok(Se3::new(rpy(a.x, a.y, a.z), xyz))
        }
    }
}

/// a limit value: magnitudes >= f64::MAX mean "no limit"
fn unbounded(v: f64) -> f64 {
    if v >= f64::MAX {
        f64::INFINITY
    } else if v <= -f64::MAX {
        f64::NEG_INFINITY
    } else {
        v
    }
}

/// the `<inertial>` of a link, in the link frame
fn read_inertial(doc: &Document, link: Node, what: &str) -> Result<Option<Inertia>> {
    let Some(inl) = child(link, "inertial") else { return Ok(None) };
    let x = origin_of(doc, inl, what)?;
    let m_node = child(inl, "mass").ok_or_else(|| err_at(doc, inl, format!("{what}: <inertial> has no <mass>")))?;
    let mass = parse_num(doc, m_node, "value", attr(doc, m_node, "value", what)?, what)?;
    if !(mass >= 0.0) || !mass.is_finite() {
        return Err(err_at(doc, m_node, format!("{what}: mass must be finite and >= 0, got {mass}")));
    }
    let i_node = child(inl, "inertia").ok_or_else(|| err_at(doc, inl, format!("{what}: <inertial> has no <inertia>")))?;
    let mut c = [0.0; 6];
    for (k, name) in ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"].iter().enumerate() {
        c[k] = parse_num(doc, i_node, name, attr(doc, i_node, name, what)?, what)?;
        if !c[k].is_finite() {
            return Err(err_at(doc, i_node, format!("{what}: <inertia> {name} must be finite")));
        }
    }
    let i = Mat3::new(c[0], c[1], c[2], c[1], c[3], c[4], c[2], c[4], c[5]);
    // the tensor is given in the inertial frame (rotated by rpy) about the COM
    Ok(Some(Inertia { mass, com: x.p, i_com: x.r * i * x.r.transpose() }))
}

/// two bodies' inertias (same frame) as one: parallel-axis theorem about the common COM
pub fn combine_inertia(a: &Inertia, b: &Inertia) -> Inertia {
    let m = a.mass + b.mass;
    if m <= 0.0 {
        return Inertia { mass: 0.0, com: Vec3::zeros(), i_com: a.i_com + b.i_com };
    }
    let c = (a.com * a.mass + b.com * b.mass) / m;
    // each part's inertia about the common COM: I_c + m (d^T d I - d d^T), d = c_part - c
    let shift = |p: &Inertia| {
        let d = p.com - c;
        p.i_com + (Mat3::identity() * d.dot(&d) - d * d.transpose()) * p.mass
    };
    let i = shift(a) + shift(b);
    Inertia { mass: m, com: c, i_com: (i + i.transpose()) * 0.5 }
}

/// parse the `<joint>` elements' contents (links resolved by name)
fn read_joint<'a>(doc: &Document, node: Node<'a, '_>, link_index: &std::collections::HashMap<&str, usize>) -> Result<UJoint<'a>> {
    let name = attr(doc, node, "name", "joint")?;
    let what = format!("joint '{name}'");
    let ty = attr(doc, node, "type", &what)?;
    let kind = match ty {
        "revolute" => Kind::Revolute,
        "continuous" => Kind::Continuous,
        "prismatic" => Kind::Prismatic,
        "fixed" => Kind::Fixed,
        "floating" | "planar" => {
            return Err(err_at(doc, node, format!("{what}: joint type '{ty}' is not supported (robodyn reads revolute, continuous, prismatic and fixed joints; a floating base is not part of a manipulator model)")))
        }
        _ => return Err(err_at(doc, node, format!("{what}: unknown joint type '{ty}' (expected revolute, continuous, prismatic or fixed)"))),
    };
    // parent and child links must exist
    let mut ends = [0usize; 2];
    for (k, tag) in ["parent", "child"].iter().enumerate() {
        let e = child(node, tag).ok_or_else(|| err_at(doc, node, format!("{what}: no <{tag}> element")))?;
        let l = attr(doc, e, "link", &what)?;
        ends[k] = *link_index
            .get(l)
            .ok_or_else(|| err_at(doc, e, format!("{what}: {tag} link '{l}' does not exist (no <link name=\"{l}\">)")))?;
    }
    let origin = origin_of(doc, node, &what)?;
    let mut axis = Vec3::x();
    if kind != Kind::Fixed {
        if let Some(a) = child(node, "axis") {
            axis = vec3_attr(doc, a, "xyz", Vec3::x(), &what)?;
            if !(axis.norm() > 1e-12) {
                return Err(err_at(doc, a, format!("{what}: <axis> xyz must be a non-zero vector")));
            }
            axis /= axis.norm();
        }
    }
    // limits: position (not for continuous), velocity, effort
    let (mut lower, mut upper, mut velocity, mut effort) = (f64::NEG_INFINITY, f64::INFINITY, f64::INFINITY, f64::INFINITY);
    if let Some(l) = child(node, "limit") {
        if matches!(kind, Kind::Revolute | Kind::Prismatic) {
            lower = unbounded(num_attr(doc, l, "lower", 0.0, &what)?);
            upper = unbounded(num_attr(doc, l, "upper", 0.0, &what)?);
            if lower > upper {
                return Err(err_at(doc, l, format!("{what}: <limit> lower {lower} is above upper {upper}")));
            }
        }
        velocity = unbounded(num_attr(doc, l, "velocity", f64::INFINITY, &what)?);
        effort = unbounded(num_attr(doc, l, "effort", f64::INFINITY, &what)?);
        if velocity < 0.0 || effort < 0.0 {
            return Err(err_at(doc, l, format!("{what}: <limit> velocity and effort must be >= 0, got {velocity} and {effort}")));
        }
    }
    // friction: viscous (damping) and Coulomb (friction)
    let (mut damping, mut friction) = (0.0, 0.0);
    if let Some(d) = child(node, "dynamics") {
        damping = num_attr(doc, d, "damping", 0.0, &what)?;
        friction = num_attr(doc, d, "friction", 0.0, &what)?;
        if !(damping >= 0.0 && friction >= 0.0 && damping.is_finite() && friction.is_finite()) {
            return Err(err_at(doc, d, format!("{what}: <dynamics> damping and friction must be finite and >= 0, got {damping} and {friction}")));
        }
    }
    Ok(UJoint { name, pos: node.range().start, kind, parent: ends[0], child: ends[1], origin, axis, lower, upper, velocity, effort, damping, friction })
}

/// a model from a URDF document.
///
/// `base_link`: the link whose frame is the base frame (default: the root link); links above it
/// are ignored. `tip_link`: keep only the chain `base_link .. tip_link` (with whatever is rigidly
/// attached to it) and put the tool at the tip link frame; without it every body below the base is
/// kept and the tool is the deepest link rigidly attached to the last body (for a chain ending in
/// fixed joints, the end of that fixed chain).
pub fn model_from_urdf(xml: &str, base_link: Option<&str>, tip_link: Option<&str>) -> Result<Model> {
    // a serial chain of revolute joints runs on the chain kernels through its modified-DH frames
    model_from_urdf_frames(xml, base_link, tip_link).map(crate::model::canonical::on_fast_kernels)
}

/// `model_from_urdf` on the URDF's own link frames (the general algorithms; for cross-checks)
pub fn model_from_urdf_frames(xml: &str, base_link: Option<&str>, tip_link: Option<&str>) -> Result<Model> {
    let opts = ParsingOptions { allow_dtd: true, ..ParsingOptions::default() };
    let doc = Document::parse_with_options(xml, opts).map_err(|e| Error::Urdf { line: e.pos().row, element: "XML".into(), msg: format!("XML syntax: {e}") })?;
    let robot = doc.root_element();
    if robot.tag_name().name() != "robot" {
        return Err(err_at(&doc, robot, format!("the root element is <{}>, expected <robot>", robot.tag_name().name())));
    }
    let robot_name = robot.attribute("name").unwrap_or("robot");

    // links by name
    let mut links: Vec<ULink> = Vec::new();
    let mut link_index = std::collections::HashMap::new();
    for node in robot.children().filter(|c| c.is_element() && c.tag_name().name() == "link") {
        let name = attr(&doc, node, "name", "link")?;
        let what = format!("link '{name}'");
        if let Some(&k) = link_index.get(name) {
            let first: &ULink = &links[k];
            return Err(err_at(&doc, node, format!("{what} is defined twice (first at line {})", row(&doc, first.pos))));
        }
        let inertia = read_inertial(&doc, node, &what)?;
        link_index.insert(name, links.len());
        links.push(ULink { name, pos: node.range().start, inertia });
    }
    if links.is_empty() {
        return Err(err_at(&doc, robot, "the URDF has no <link>".into()));
    }

    // joints, each link with at most one parent joint
    let mut joints: Vec<UJoint> = Vec::new();
    let mut parent_joint: Vec<Option<usize>> = vec![None; links.len()];
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); links.len()];
    let mut joint_names = std::collections::HashMap::new();
    for node in robot.children().filter(|c| c.is_element() && c.tag_name().name() == "joint") {
        let j = read_joint(&doc, node, &link_index)?;
        if let Some(&first) = joint_names.get(j.name) {
            let line = row(&doc, first);
            return Err(Error::Urdf { line: row(&doc, j.pos), element: format!("joint '{}'", j.name), msg: format!("joint '{}' is defined twice (first at line {line})", j.name) });
        }
        joint_names.insert(j.name, j.pos);
        if let Some(p) = parent_joint[j.child] {
            let other: &UJoint = &joints[p];
            return Err(Error::Urdf {
                line: row(&doc, j.pos),
                element: format!("joint '{}'", j.name),
                msg: format!("link '{}' has two parents: joint '{}' (line {}) and joint '{}' (a URDF is a tree)", links[j.child].name, other.name, row(&doc, other.pos), j.name),
            });
        }
        parent_joint[j.child] = Some(joints.len());
        children[j.parent].push(joints.len());
        joints.push(j);
    }

    // roots, and cycles: links not reachable from any root
    let roots: Vec<usize> = (0..links.len()).filter(|&l| parent_joint[l].is_none()).collect();
    let mut reached = vec![false; links.len()];
    let mut stack = roots.clone();
    while let Some(l) = stack.pop() {
        reached[l] = true;
        stack.extend(children[l].iter().map(|&j| joints[j].child));
    }
    if let Some(start) = (0..links.len()).find(|&l| !reached[l]) {
        // walk up the parents until a link repeats: those joints form the cycle
        let mut seen = vec![false; links.len()];
        let mut l = start;
        while !seen[l] {
            seen[l] = true;
            l = joints[parent_joint[l].unwrap()].parent;
        }
        let first = l;
        let mut cyc = Vec::new();
        loop {
            let j = &joints[parent_joint[l].unwrap()];
            cyc.push(j);
            l = j.parent;
            if l == first {
                break;
            }
        }
        cyc.reverse();
        let names: Vec<String> = cyc.iter().map(|j| format!("'{}' (line {})", j.name, row(&doc, j.pos))).collect();
        return Err(Error::Urdf { line: row(&doc, cyc[0].pos), element: format!("joint '{}'", cyc[0].name), msg: format!("the joints {} form a cycle: link '{}' is its own ancestor", names.join(", "), links[first].name) });
    }

    // the base link
    let base = match base_link {
        Some(b) => *link_index.get(b).ok_or_else(|| Error::Unknown {
            what: "base_link".into(),
            got: b.into(),
            expected: links.iter().map(|l| format!("'{}'", l.name)).collect::<Vec<_>>().join(", "),
        })?,
        None if roots.len() == 1 => roots[0],
        None => {
            let names: Vec<String> = roots.iter().map(|&l| format!("'{}' (line {})", links[l].name, row(&doc, links[l].pos))).collect();
            return Err(err_at(&doc, robot, format!("several root links: {}; pass base_link to choose one", names.join(", "))));
        }
    };

    // with a tip link: the joints of the chain base .. tip
    let mut on_path = vec![true; joints.len()];
    let tip = match tip_link {
        None => None,
        Some(t) => {
            let tip = *link_index.get(t).ok_or_else(|| Error::Unknown {
                what: "tip_link".into(),
                got: t.into(),
                expected: links.iter().map(|l| format!("'{}'", l.name)).collect::<Vec<_>>().join(", "),
            })?;
            on_path = vec![false; joints.len()];
            let mut l = tip;
            while l != base {
                match parent_joint[l] {
                    Some(j) => {
                        on_path[j] = true;
                        l = joints[j].parent;
                    }
                    None => {
                        return Err(Error::Urdf {
                            line: row(&doc, links[tip].pos),
                            element: format!("link '{}'", links[tip].name),
                            msg: format!("tip_link '{}' is not below base_link '{}'", links[tip].name, links[base].name),
                        })
                    }
                }
            }
            Some(tip)
        }
    };

    // depth-first from the base: body index owning each link, link pose in that body's frame
    let mut owner: Vec<Option<usize>> = vec![None; links.len()];
    let mut x_link: Vec<Se3> = vec![Se3::identity(); links.len()];
    let mut fixed_depth: Vec<usize> = vec![0; links.len()];
    let mut visit_order: Vec<usize> = Vec::new();
    let mut bodies: Vec<Joint> = Vec::new();
    let mut has_inertia: Vec<bool> = Vec::new();
    // the root link: the base link and the links welded to it (base-frame inertia)
    let (mut root, mut root_has_inertia) = (Inertia::zero(), false);
    // stack of (link, joint that reaches it)
    let mut stack: Vec<(usize, Option<usize>)> = vec![(base, None)];
    while let Some((l, via)) = stack.pop() {
        if let Some(jk) = via {
            let j = &joints[jk];
            let x = x_link[j.parent].mul(&j.origin);
            if j.kind == Kind::Fixed {
                // a fixed joint only moves the frame
                owner[l] = owner[j.parent];
                x_link[l] = x;
                fixed_depth[l] = fixed_depth[j.parent] + 1;
            } else {
                // a moving joint starts a new body; its frame is the child link frame
                let jt = if j.kind == Kind::Prismatic { JointType::Prismatic } else { JointType::Revolute };
                let mut b = Joint::new(j.name, jt, j.axis, owner[j.parent], x);
                (b.q_lower, b.q_upper) = (j.lower, j.upper);
                (b.v_max, b.tau_max) = (j.velocity, j.effort);
                (b.viscous, b.coulomb) = (j.damping, j.friction);
                owner[l] = Some(bodies.len());
                bodies.push(b);
                has_inertia.push(false);
            }
        }
        visit_order.push(l);
        // this link's mass joins the body carrying it, or the root link when fixed to the base
        if let Some(inr) = links[l].inertia.as_ref() {
            let seen = inr.transformed(&x_link[l]);
            let (part, had) = match owner[l] {
                Some(b) => (&mut bodies[b].inertia, &mut has_inertia[b]),
                None => (&mut root, &mut root_has_inertia),
            };
            // the first part is taken as it is (a massless body keeps its written COM)
            *part = if *had { combine_inertia(part, &seen) } else { seen };
            *had = true;
        }
        // children pushed in reverse so the first child is visited first (depth-first order)
        for &jk in children[l].iter().rev() {
            if on_path[jk] || joints[jk].kind == Kind::Fixed {
                stack.push((joints[jk].child, Some(jk)));
            }
        }
    }
    if bodies.is_empty() {
        return Err(err_at(&doc, robot, format!("no revolute, continuous or prismatic joint below link '{}'", links[base].name)));
    }
    // refuse giant trees: the work buffers hold dense n x n matrices (8 n^2 bytes each)
    if bodies.len() > MAX_MOVING_JOINTS {
        return Err(err_at(&doc, robot, format!("{} moving joints below link '{}': robodyn models arms of at most {MAX_MOVING_JOINTS} \
            (pass base_link/tip_link to pick a chain)", bodies.len(), links[base].name)));
    }

    // the tool: the tip link frame, or the deepest link rigidly attached to the last body
    let (tool_body, tool) = match tip {
        Some(t) => match owner[t] {
            Some(b) => (b, x_link[t]),
            None => {
                return Err(Error::Urdf { line: row(&doc, links[t].pos), element: format!("link '{}'", links[t].name), msg: format!("tip_link '{}' is rigidly attached to base_link '{}': no joint moves it", links[t].name, links[base].name) })
            }
        },
        None => {
            let last = bodies.len() - 1;
            let mut best: Option<usize> = None;
            for &l in visit_order.iter() {
                if owner[l] == Some(last) && best.is_none_or(|b| fixed_depth[l] > fixed_depth[b]) {
                    best = Some(l);
                }
            }
            (last, x_link[best.unwrap()])
        }
    };
    Model::new(robot_name, bodies, Se3::identity(), tool, Some(tool_body))?.with_root_inertia(root)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_root_link_and_what_is_welded_to_it_are_kept_in_the_base_frame() {
        let xml = r#"<robot name="r">
            <link name="foot"><inertial><mass value="4"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
            <link name="plate"><inertial><origin xyz="0 0 0.5"/><mass value="1"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
            <link name="arm"><inertial><mass value="2"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
            <joint name="weld" type="fixed"><origin xyz="0.2 0 0"/><parent link="foot"/><child link="plate"/></joint>
            <joint name="j" type="continuous"><parent link="foot"/><child link="arm"/></joint></robot>"#;
        for m in [model_from_urdf(xml, None, None).unwrap(), model_from_urdf_frames(xml, None, None).unwrap()] {
            let r = m.root_inertia;
            assert_eq!(r.mass, 5.0);
            assert!((r.com - Vec3::new(0.04, 0.0, 0.1)).amax() < 1e-15);
            // foot about the common COM plus the point mass at (0.16, 0, 0.4) from it
            let d = Vec3::new(0.16, 0.0, 0.4);
            let f = Vec3::new(-0.04, 0.0, -0.1);
            let want = Mat3::identity() * 0.1 + (Mat3::identity() * f.dot(&f) - f * f.transpose()) * 4.0 + (Mat3::identity() * d.dot(&d) - d * d.transpose());
            assert!((r.i_com - want).amax() < 1e-15);
            assert_eq!(m.joints[0].inertia.mass, 2.0); // the moving body keeps only its own link
        }
    }
}
