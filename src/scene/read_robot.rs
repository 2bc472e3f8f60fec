//! Robots from a robot file or a scene's `[robot]`: built from the file's shapes, then checked
//! by `check_robot` as the window checks an edited robot. What only a file can get wrong (a
//! negative frame, `rpy` out of range) is refused while building.

use std::ops::Range;

use toml::Spanned;

use super::check::{MAX_JOINTS, check_limits, check_robot, check_rpy, frame_index};
use super::error::{CylinderField, Field, FieldError, LinkField, RobotField, SceneError, Source};
use super::file::{Exact, RobotFile, RobotKeys, RobotSection};
use crate::robot::{Link, LinkCylinder, Pose, Robot, pose_from_rpy};

/// Default joint limits when a link gives none: the seed samples [-π, π].
const DEFAULT_LIMITS: [f64; 2] = [-std::f64::consts::PI, std::f64::consts::PI];

impl RobotKeys<'_> {
    /// Where in the file `field` is.
    fn span_of(&self, field: RobotField) -> Option<Range<usize>> {
        match field {
            RobotField::Base(_) => self.base.map(Spanned::span),
            RobotField::Links => self
                .links
                .get(MAX_JOINTS)
                .map(Spanned::span)
                .or_else(|| self.section.clone()),
            RobotField::Link(i, field) => {
                let link = self.links.get(i)?.get_ref();
                match field {
                    LinkField::Alpha => Some(link.alpha.span()),
                    LinkField::A => Some(link.a.span()),
                    LinkField::D => Some(link.d.span()),
                    LinkField::Offset => link.offset.as_ref().map(Spanned::span),
                    LinkField::LimitLo | LinkField::LimitHi | LinkField::Limits => {
                        link.limits.as_ref().map(Spanned::span)
                    }
                }
            }
            RobotField::Cylinder(i, field) => {
                let cylinder = self.cylinders.get(i)?.get_ref();
                Some(match field {
                    CylinderField::Frame => cylinder.frame.span(),
                    CylinderField::From => cylinder.from.span(),
                    CylinderField::To | CylinderField::FromTo => cylinder.to.span(),
                    CylinderField::Radius => cylinder.radius.span(),
                })
            }
            RobotField::AllowedPair(_) => self.allowed_pairs.map(Spanned::span),
        }
    }

    /// The robot the keys describe, unchecked but for what the model cannot show.
    fn to_robot(&self) -> Result<Robot, FieldError<RobotField>> {
        let base = match self.base {
            Some(base) => {
                let b = base.get_ref();
                let rpy = check_rpy(b.rpy.0).map_err(|e| e.within(RobotField::Base))?;
                pose_from_rpy(b.translation.0, rpy)
            }
            None => Pose::identity(),
        };
        let links: Vec<Link> = self
            .links
            .iter()
            .map(|link| {
                let l = link.get_ref();
                Link {
                    alpha: *l.alpha.get_ref(),
                    a: *l.a.get_ref(),
                    d: *l.d.get_ref(),
                    offset: l.offset.as_ref().map_or(0.0, |o| *o.get_ref()),
                    limits: l.limits.as_ref().map_or(DEFAULT_LIMITS, |l| l.get_ref().0),
                }
            })
            .collect();
        let dof = links.len();
        let cylinders = self
            .cylinders
            .iter()
            .enumerate()
            .map(|(i, cylinder)| {
                let c = cylinder.get_ref();
                // A negative frame does not fit the model: refused here, in the words
                // `check_robot` uses for a frame past the chain.
                let frame = *c.frame.get_ref();
                let frame = usize::try_from(frame)
                    .or_else(|_| frame_index(frame, dof))
                    .map_err(|message| {
                        FieldError::new(RobotField::Cylinder(i, CylinderField::Frame), message)
                    })?;
                Ok(LinkCylinder {
                    frame,
                    axis: c.axis,
                    from: *c.from.get_ref(),
                    to: *c.to.get_ref(),
                    radius: *c.radius.get_ref(),
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        let allowed_pairs = self
            .allowed_pairs
            .map(|pairs| {
                let count = cylinders.len();
                pairs
                    .get_ref()
                    .iter()
                    .enumerate()
                    .map(
                        |(i, &Exact([a, b]))| match (usize::try_from(a), usize::try_from(b)) {
                            (Ok(a), Ok(b)) => Ok([a, b]),
                            _ => Err(FieldError::new(
                                RobotField::AllowedPair(i),
                                format!(
                                    "[{a}, {b}] must name two different cylinders of 0..{count}"
                                ),
                            )),
                        },
                    )
                    .collect::<Result<Vec<_>, _>>()
            })
            .transpose()?;
        Ok(Robot {
            name: self.name.unwrap_or("robot").to_string(),
            convention: self.convention.unwrap_or_default(),
            base,
            links,
            cylinders,
            allowed_pairs,
        })
    }
}

/// Builds the robot that `keys` describe and checks it.
fn robot_from_keys(src: &Source, keys: &RobotKeys) -> Result<Robot, SceneError> {
    let place = |error: FieldError<RobotField>| {
        src.place(keys.span_of(error.field), error.within(Field::Robot))
    };
    let robot = keys.to_robot().map_err(place)?;
    check_robot(&robot).map_err(place)?;
    Ok(robot)
}

/// Validates a robot file's content.
pub fn robot_from_file(src: &Source, file: &RobotFile) -> Result<Robot, SceneError> {
    robot_from_keys(src, &file.keys())
}

/// Resolves `[robot] file = ...` to the file's name and text.
pub type RobotResolver<'r> = dyn Fn(&str) -> Result<(String, String), String> + 'r;

pub(super) fn robot_from_section(
    src: &Source,
    section: &Spanned<RobotSection>,
    builtin: &Robot,
    resolve: &RobotResolver,
) -> Result<Robot, SceneError> {
    let s = section.get_ref();
    let mut robot = match (&s.file, s.has_inline_robot()) {
        (Some(file), true) => {
            return Err(src.at(
                file,
                Field::RobotFile,
                "give either `file` or the robot's keys inline, not both",
            ));
        }
        (Some(file), false) => {
            let (name, text) =
                resolve(file.get_ref()).map_err(|e| src.at(file, Field::RobotFile, e))?;
            let robot_src = Source {
                name: &name,
                text: &text,
            };
            let parsed: RobotFile = toml::from_str(&text).map_err(|e| robot_src.toml_error(&e))?;
            robot_from_file(&robot_src, &parsed)?
        }
        (None, true) => robot_from_keys(src, &s.keys(section.span()))?,
        (None, false) => builtin.clone(),
    };
    if let Some(limits) = &s.limits {
        if limits.get_ref().len() != robot.dof() {
            return Err(src.at(
                limits,
                Field::RobotLimits,
                format!(
                    "has {} entries, the robot has {} joints",
                    limits.get_ref().len(),
                    robot.dof()
                ),
            ));
        }
        for (i, (lim, link)) in limits
            .get_ref()
            .iter()
            .zip(robot.links.iter_mut())
            .enumerate()
        {
            check_limits(lim.get_ref().0)
                .map_err(|e| src.at(lim, Field::RobotLimit(i), e.message))?;
            link.limits = lim.get_ref().0;
        }
    }
    Ok(robot)
}
