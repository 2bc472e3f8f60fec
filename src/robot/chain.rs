//! Serial chains of revolute joints in modified (Craig) or standard DH form.

use nalgebra::{IsometryMatrix3, Matrix3, Rotation3, Translation3, Vector3};
use serde::{Deserialize, Serialize};

use super::trig;
use crate::names::spelled;

/// A rigid transform with a rotation matrix: cheaper to compose and apply than a quaternion.
pub type Pose = IsometryMatrix3<f64>;

/// Which DH convention the link table follows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Convention {
    /// Craig: `T(i-1,i) = RotX(alpha[i-1]) TransX(a[i-1]) RotZ(theta[i]) TransZ(d[i])`.
    #[default]
    Modified,
    /// Denavit–Hartenberg: `T(i-1,i) = RotZ(theta[i]) TransZ(d[i]) TransX(a[i]) RotX(alpha[i])`.
    Standard,
}

spelled!(
    Convention,
    "convention",
    [Modified = "modified", Standard = "standard"]
);

/// One revolute joint and the link it moves.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Link {
    pub alpha: f64,
    pub a: f64,
    pub d: f64,
    pub offset: f64,
    pub limits: [f64; 2],
}

/// An axis of a link frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Axis {
    X,
    Y,
    Z,
}

spelled!(Axis, "axis", [X = "x", Y = "y", Z = "z"]);

impl Axis {
    pub fn index(self) -> usize {
        match self {
            Axis::X => 0,
            Axis::Y => 1,
            Axis::Z => 2,
        }
    }
}

/// A solid cylinder bounding part of a link, on one axis of a link frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LinkCylinder {
    /// 1-based link frame, as in the seed's table; 0 is the base frame (static: a pedestal or
    /// column that no joint moves).
    pub frame: usize,
    pub axis: Axis,
    pub from: f64,
    pub to: f64,
    pub radius: f64,
}

/// A serial robot: base transform, DH table and its collision cylinders.
#[derive(Debug, Clone, PartialEq)]
pub struct Robot {
    pub name: String,
    pub convention: Convention,
    pub base: Pose,
    pub links: Vec<Link>,
    pub cylinders: Vec<LinkCylinder>,
    /// Cylinder pairs (0-based) never checked against each other; `None`: derived, the pairs
    /// closer than the clearance at q = 0 are allowed.
    pub allowed_pairs: Option<Vec<[usize; 2]>>,
}

/// Base pose from a translation and roll/pitch/yaw (rotation Z(yaw) Y(pitch) X(roll)).
pub fn pose_from_rpy(translation: [f64; 3], rpy: [f64; 3]) -> Pose {
    Pose::from_parts(
        Translation3::new(translation[0], translation[1], translation[2]),
        Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]),
    )
}

/// The one link transform `T(i-1,i)` at joint angle `theta` (offset already added).
pub fn link_transform(convention: Convention, link: &Link, theta: f64) -> Pose {
    link_transform_with_twist(convention, link, link.alpha.sin_cos(), trig::sin_cos(theta))
}

/// [`link_transform`] with `(sin α, cos α)` of the link's twist and `(sin θ, cos θ)` of its
/// joint angle given.
fn link_transform_with_twist(
    convention: Convention,
    link: &Link,
    (sa, ca): (f64, f64),
    (st, ct): (f64, f64),
) -> Pose {
    let (rotation, translation) = match convention {
        Convention::Modified => (
            Matrix3::new(ct, -st, 0.0, st * ca, ct * ca, -sa, st * sa, ct * sa, ca),
            Vector3::new(link.a, -sa * link.d, ca * link.d),
        ),
        Convention::Standard => (
            Matrix3::new(ct, -st * ca, st * sa, st, ct * ca, -ct * sa, 0.0, sa, ca),
            Vector3::new(link.a * ct, link.a * st, link.d),
        ),
    };
    Pose::from_parts(
        Translation3::from(translation),
        Rotation3::from_matrix_unchecked(rotation),
    )
}

impl Robot {
    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.links.len()
    }

    /// Joint limits as `[lo, hi]` per joint.
    pub fn limits(&self) -> Vec<[f64; 2]> {
        self.links.iter().map(|l| l.limits).collect()
    }

    /// World poses T_w_1 .. T_w_n of the link frames, written into `frames` (length n).
    pub fn fk_into(&self, q: &[f64], frames: &mut [Pose]) {
        self.chain_into(q, frames, |_, link| link.alpha.sin_cos());
    }

    /// `(sin α, cos α)` of every link's twist, for [`Self::fk_into_with_twists`]: they only
    /// change with the link table, and were half the sines and cosines of every FK.
    pub fn twist_sin_cos(&self) -> Vec<(f64, f64)> {
        self.links.iter().map(|l| l.alpha.sin_cos()).collect()
    }

    /// [`Self::fk_into`] with the twists' sines and cosines from [`Self::twist_sin_cos`] of
    /// this link table: the same frames, bit for bit.
    pub fn fk_into_with_twists(&self, twists: &[(f64, f64)], q: &[f64], frames: &mut [Pose]) {
        debug_assert_eq!(twists.len(), self.links.len());
        self.chain_into(q, frames, |i, _| twists[i]);
    }

    fn chain_into(
        &self,
        q: &[f64],
        frames: &mut [Pose],
        twist: impl Fn(usize, &Link) -> (f64, f64),
    ) {
        debug_assert_eq!(q.len(), self.links.len());
        let mut current = self.base;
        let chunks = self.links.chunks(trig::LANES).zip(q.chunks(trig::LANES));
        for (chunk, ((links, angles), out)) in
            chunks.zip(frames.chunks_mut(trig::LANES)).enumerate()
        {
            let mut thetas = [0.0; trig::LANES];
            for (theta, (link, qi)) in thetas.iter_mut().zip(links.iter().zip(angles)) {
                *theta = qi + link.offset;
            }
            let (sines, cosines) = trig::sin_cos_lanes(&thetas);
            for (lane, (link, frame)) in links.iter().zip(out).enumerate() {
                let i = chunk * trig::LANES + lane;
                let joint = (sines[lane], cosines[lane]);
                current *= link_transform_with_twist(self.convention, link, twist(i, link), joint);
                *frame = current;
            }
        }
    }

    /// World poses T_w_1 .. T_w_n of the link frames.
    pub fn fk(&self, q: &[f64]) -> Vec<Pose> {
        let mut frames = vec![Pose::identity(); self.links.len()];
        self.fk_into(q, &mut frames);
        frames
    }

    /// World pose of the last frame (the tool point is its origin).
    pub fn tool_pose(&self, q: &[f64]) -> Pose {
        self.links
            .iter()
            .zip(q)
            .fold(self.base, |pose, (link, &qi)| {
                pose * link_transform(self.convention, link, qi + link.offset)
            })
    }

    /// World pose of joint `i`'s rotation axis (0-based): the axis is this frame's z.
    ///
    /// In modified DH joint i turns frame i; in standard DH it turns about frame i-1's z.
    pub fn joint_axis_frame(&self, frames: &[Pose], joint: usize) -> Pose {
        match self.convention {
            Convention::Modified => frames[joint],
            Convention::Standard if joint == 0 => self.base,
            Convention::Standard => frames[joint - 1],
        }
    }

    /// World pose of frame `frame` (1-based; 0 is the base) among the link frames `frames`.
    pub fn frame_pose<'p>(&'p self, frames: &'p [Pose], frame: usize) -> &'p Pose {
        match frame {
            0 => &self.base,
            f => &frames[f - 1],
        }
    }

    /// True when every joint of `q` lies within its limits.
    pub fn within_limits(&self, q: &[f64]) -> bool {
        q.len() == self.links.len()
            && self
                .links
                .iter()
                .zip(q)
                .all(|(l, &v)| v >= l.limits[0] && v <= l.limits[1])
    }
}
