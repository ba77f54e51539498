//! Reads the subset of URDF that describes the Go1: links with inertials and primitive shapes,
//! revolute leg joints and fixed feet.

use roxmltree::{Document, Node};

use crate::joint::{JointId, JointKind, Leg};
use crate::parts::{Geometry, JointSpec, LegSpec, LinkSpec, Shape};

/// Why a URDF could not be read as a Go1.
#[derive(Debug, thiserror::Error)]
pub enum UrdfError {
    #[error("URDF is not well-formed XML: {0}")]
    Xml(#[from] roxmltree::Error),
    #[error("URDF has no {what} named '{name}'")]
    Missing { what: &'static str, name: String },
    #[error("URDF attribute '{attr}' of <{element}> is missing or not a number list: '{value}'")]
    BadNumber {
        element: String,
        attr: String,
        value: String,
    },
    #[error("URDF is not a valid Go1: {0}")]
    Invalid(String),
}

pub(crate) fn parse_urdf(text: &str) -> Result<(LinkSpec, [LegSpec; 4]), UrdfError> {
    let doc = Document::parse(text)?;
    let root = doc.root_element();
    let trunk = link(root, "trunk")?;
    let mut legs = Vec::with_capacity(4);
    for leg in Leg::ALL {
        let mut links = Vec::with_capacity(3);
        let mut joints = Vec::with_capacity(3);
        for kind in JointKind::ALL {
            let id = JointId::new(leg, kind);
            links.push(link(root, &format!("{leg}_{}", kind.name()))?);
            joints.push(revolute(root, id)?);
        }
        let foot_joint = named(root, "joint", &format!("{leg}_foot_fixed"))?;
        legs.push(LegSpec {
            leg,
            links: links.try_into().expect("three links"),
            joints: joints.try_into().expect("three joints"),
            foot: link(root, &format!("{leg}_foot"))?,
            foot_offset: origin(foot_joint)?.0,
        });
    }
    Ok((trunk, legs.try_into().expect("four legs")))
}

fn named<'a>(root: Node<'a, 'a>, tag: &'static str, name: &str) -> Result<Node<'a, 'a>, UrdfError> {
    root.children()
        .find(|n| n.has_tag_name(tag) && n.attribute("name") == Some(name))
        .ok_or_else(|| UrdfError::Missing {
            what: tag,
            name: name.to_owned(),
        })
}

fn child<'a>(node: Node<'a, 'a>, tag: &str) -> Option<Node<'a, 'a>> {
    node.children().find(|n| n.has_tag_name(tag))
}

fn numbers<const N: usize>(
    node: Node,
    attr: &str,
    default: Option<[f32; N]>,
) -> Result<[f32; N], UrdfError> {
    let bad = |value: &str| UrdfError::BadNumber {
        element: node.tag_name().name().to_owned(),
        attr: attr.to_owned(),
        value: value.to_owned(),
    };
    let Some(text) = node.attribute(attr) else {
        return default.ok_or_else(|| bad(""));
    };
    let values: Vec<f32> = text
        .split_whitespace()
        .map(str::parse)
        .collect::<Result<_, _>>()
        .map_err(|_| bad(text))?;
    let values: [f32; N] = values.try_into().map_err(|_| bad(text))?;
    if values.iter().all(|v| v.is_finite()) {
        Ok(values)
    } else {
        Err(bad(text))
    }
}

/// `(xyz, rpy)` of an element's `<origin>`, zero when absent.
fn origin(node: Node) -> Result<([f32; 3], [f32; 3]), UrdfError> {
    match child(node, "origin") {
        Some(o) => Ok((
            numbers(o, "xyz", Some([0.0; 3]))?,
            numbers(o, "rpy", Some([0.0; 3]))?,
        )),
        None => Ok(([0.0; 3], [0.0; 3])),
    }
}

fn geometry(node: Option<Node>) -> Result<Option<Geometry>, UrdfError> {
    let Some(node) = node else { return Ok(None) };
    let (origin, rpy) = origin(node)?;
    let Some(shape) = child(node, "geometry").and_then(|g| g.children().find(Node::is_element))
    else {
        return Ok(None);
    };
    let shape = match shape.tag_name().name() {
        "box" => Shape::Box {
            size: numbers(shape, "size", None)?,
        },
        "cylinder" => Shape::Cylinder {
            radius: numbers::<1>(shape, "radius", None)?[0],
            length: numbers::<1>(shape, "length", None)?[0],
        },
        "sphere" => Shape::Sphere {
            radius: numbers::<1>(shape, "radius", None)?[0],
        },
        other => return Err(UrdfError::Invalid(format!("unsupported shape <{other}>"))),
    };
    Ok(Some(Geometry { shape, origin, rpy }))
}

fn link(root: Node, name: &str) -> Result<LinkSpec, UrdfError> {
    let node = named(root, "link", name)?;
    let inertial = child(node, "inertial").ok_or_else(|| UrdfError::Missing {
        what: "inertial in link",
        name: name.to_owned(),
    })?;
    let mass = child(inertial, "mass").ok_or_else(|| UrdfError::Missing {
        what: "mass in link",
        name: name.to_owned(),
    })?;
    let inertia = child(inertial, "inertia").ok_or_else(|| UrdfError::Missing {
        what: "inertia in link",
        name: name.to_owned(),
    })?;
    let mass = numbers::<1>(mass, "value", None)?[0];
    let inertia = [
        numbers::<1>(inertia, "ixx", None)?[0],
        numbers::<1>(inertia, "iyy", None)?[0],
        numbers::<1>(inertia, "izz", None)?[0],
    ];
    if mass <= 0.0 || inertia.iter().any(|i| *i <= 0.0) {
        return Err(UrdfError::Invalid(format!(
            "link '{name}' needs positive mass and inertia"
        )));
    }
    Ok(LinkSpec {
        name: name.to_owned(),
        mass,
        com: origin(inertial)?.0,
        inertia,
        visual: geometry(child(node, "visual"))?,
        collision: geometry(child(node, "collision"))?,
    })
}

fn revolute(root: Node, id: JointId) -> Result<JointSpec, UrdfError> {
    let name = id.urdf_name();
    let node = named(root, "joint", &name)?;
    if node.attribute("type") != Some("revolute") {
        return Err(UrdfError::Invalid(format!(
            "joint '{name}' must be revolute"
        )));
    }
    let limit = child(node, "limit").ok_or_else(|| UrdfError::Missing {
        what: "limit in joint",
        name: name.clone(),
    })?;
    let lower = numbers::<1>(limit, "lower", None)?[0];
    let upper = numbers::<1>(limit, "upper", None)?[0];
    if lower >= upper {
        return Err(UrdfError::Invalid(format!(
            "joint '{name}' has lower limit >= upper"
        )));
    }
    let axis = child(node, "axis")
        .map(|a| numbers(a, "xyz", None))
        .transpose()?
        .unwrap_or([1.0, 0.0, 0.0]);
    Ok(JointSpec {
        id,
        origin: origin(node)?.0,
        axis,
        limits: [lower, upper],
        torque_limit: numbers::<1>(limit, "effort", None)?[0],
        velocity_limit: numbers::<1>(limit, "velocity", None)?[0],
    })
}

#[cfg(test)]
mod tests {
    use crate::{GO1_URDF, RobotSpec, UrdfError};

    #[test]
    fn bad_urdf_gives_a_clear_error() {
        let err = RobotSpec::from_urdf("<robot><link").unwrap_err();
        assert!(matches!(err, UrdfError::Xml(_)));
        let no_calf = GO1_URDF.replace("name=\"HR_calf_joint\"", "name=\"HR_knee\"");
        let err = RobotSpec::from_urdf(&no_calf).unwrap_err().to_string();
        assert!(err.contains("HR_calf_joint"), "{err}");
        let bad_mass = GO1_URDF.replacen("<mass value=\"4.8\"/>", "<mass value=\"heavy\"/>", 1);
        let err = RobotSpec::from_urdf(&bad_mass).unwrap_err().to_string();
        assert!(err.contains("heavy"), "{err}");
    }
}
