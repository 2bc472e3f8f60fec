//! Scenes back into the TOML that `Scene::parse` reads, through the reader's own shapes
//! (`file.rs`), so that every key is spelled once. The robot is written inline: the file
//! stands alone.

use super::file::{
    BaseFile, CylinderFile, Exact, GoalFile, LinkFile, ObstacleFile, PlannerFile, PoseFile,
    RobotSection, SceneFile, StartFile, TrajectoryFile, WorldFile, unspanned,
};
use super::{Goal, Scene, TrajectorySettings};
use crate::plan::PlannerConfig;
use crate::robot::Robot;

/// Degrees that convert back to exactly `rad`, so a saved `_deg` key reloads bit for bit.
fn exact_degrees(rad: f64) -> f64 {
    let d = rad.to_degrees();
    [d, d.next_up(), d.next_down()]
        .into_iter()
        .find(|c| c.to_radians() == rad)
        .unwrap_or(d)
}

fn robot_section(robot: &Robot) -> RobotSection {
    let (roll, pitch, yaw) = robot.base.rotation.euler_angles();
    let t = robot.base.translation.vector;
    let links = robot
        .links
        .iter()
        .map(|l| {
            unspanned(LinkFile {
                alpha: unspanned(l.alpha),
                a: unspanned(l.a),
                d: unspanned(l.d),
                offset: Some(unspanned(l.offset)),
                limits: Some(unspanned(Exact(l.limits))),
            })
        })
        .collect();
    let cylinders = robot
        .cylinders
        .iter()
        .map(|c| {
            unspanned(CylinderFile {
                frame: unspanned(c.frame as i64),
                axis: c.axis,
                from: unspanned(c.from),
                to: unspanned(c.to),
                radius: unspanned(c.radius),
            })
        })
        .collect();
    RobotSection {
        file: None,
        limits: None,
        name: Some(robot.name.clone()),
        convention: Some(robot.convention),
        base: Some(unspanned(BaseFile {
            translation: Exact([t.x, t.y, t.z]),
            rpy: Exact([roll, pitch, yaw]),
        })),
        allowed_pairs: robot.allowed_pairs.as_ref().map(|pairs| {
            unspanned(
                pairs
                    .iter()
                    .map(|&[a, b]| Exact([a as i64, b as i64]))
                    .collect(),
            )
        }),
        links: Some(links),
        cylinders: Some(cylinders),
    }
}

fn goal_file(goal: &Goal) -> GoalFile {
    match goal {
        Goal::Joints(q) => GoalFile {
            q: Some(unspanned(q.clone())),
            ..GoalFile::default()
        },
        Goal::Target(k) => GoalFile {
            target: Some(unspanned(*k as i64)),
            ..GoalFile::default()
        },
        Goal::Pose(pose) => {
            let t = pose.translation.vector;
            let m = pose.rotation.matrix();
            GoalFile {
                pose: Some(unspanned(PoseFile {
                    position: Exact([t.x, t.y, t.z]),
                    rotation: Exact(std::array::from_fn(|r| {
                        Exact([m[(r, 0)], m[(r, 1)], m[(r, 2)]])
                    })),
                })),
                ..GoalFile::default()
            }
        }
    }
}

fn planner_file(p: &PlannerConfig) -> PlannerFile {
    PlannerFile {
        algorithm: Some(unspanned(p.algorithm.name().to_string())),
        step_deg: Some(unspanned(exact_degrees(p.step))),
        kp: Some(unspanned(p.kp)),
        max_iterations: Some(unspanned(p.max_iterations as i64)),
        seed: Some(unspanned(p.seed as i64)),
        goal_bias: p.goal_bias.map(unspanned),
        range_deg: Some(unspanned(exact_degrees(p.range))),
        time_budget_ms: p.time_budget_ms.map(unspanned),
    }
}

fn trajectory_file(t: &TrajectorySettings) -> TrajectoryFile {
    TrajectoryFile {
        method: Some(unspanned(t.method.name().to_string())),
        dt: Some(unspanned(t.dt)),
        v_max: Some(unspanned(t.v_max.clone())),
        a_max: Some(unspanned(t.a_max.clone())),
        j_max: t.j_max.clone().map(unspanned),
    }
}

/// The scene as TOML that `Scene::parse` (and so `armviz plan`) reads back to an equal scene,
/// sections in the order of the README's example.
pub fn scene_toml(scene: &Scene) -> Result<String, String> {
    let file = SceneFile {
        name: Some(scene.name.clone()),
        clearance: Some(unspanned(scene.clearance)),
        robot: Some(unspanned(robot_section(&scene.robot))),
        obstacles: scene
            .obstacles
            .iter()
            .map(|b| {
                unspanned(ObstacleFile {
                    center: unspanned(Exact(b.center)),
                    radius: unspanned(b.radius),
                })
            })
            .collect(),
        start: Some(unspanned(StartFile {
            q: unspanned(scene.start.clone()),
        })),
        goal: scene.goal.as_ref().map(|g| {
            unspanned(GoalFile {
                // A joint goal has no solutions to pick among.
                near: match g {
                    Goal::Joints(_) => None,
                    _ => scene.goal_near.clone().map(unspanned),
                },
                ..goal_file(g)
            })
        }),
        planner: Some(planner_file(&scene.planner)),
        trajectory: Some(trajectory_file(&scene.trajectory)),
        world: Some(WorldFile {
            floor: Some(scene.world.floor.is_some()),
            floor_z: scene.world.floor.map(unspanned),
            self_collision: Some(scene.world.self_collision),
        }),
    };
    let text = toml::to_string(&file).map_err(|e| format!("cannot encode the scene: {e}"))?;
    Ok(format!("# Written by armviz.\n{text}"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plan::Algorithm;
    use crate::robot::{Convention, touch_pose};
    use crate::scene::{JointLimit, builtin_scene};
    use crate::traj::Method;

    fn reads_back(scene: &Scene) {
        let text = scene_toml(scene).expect("encodes");
        let back = Scene::parse(&text, "saved.toml", None).expect("reads back");
        assert_eq!(&back, scene, "{text}");
    }

    #[test]
    fn saved_scenes_read_back_equal_for_every_goal_kind() {
        let mut scene = builtin_scene("seed").expect("built in");
        scene.planner.step = 0.37_f64.to_radians();
        scene.planner.goal_bias = Some(0.1);
        scene.planner.time_budget_ms = Some(20_000.0);
        scene.planner.algorithm = Algorithm::RrtStar;
        scene.trajectory.method = Method::BSpline;
        for goal in [
            None,
            Some(Goal::Joints(vec![0.1, -0.2, 0.3, 0.0, 0.5, -0.6])),
            Some(Goal::Pose(touch_pose([0.5, 0.1, 0.6]))),
            Some(Goal::Target(4)),
        ] {
            scene.goal = goal;
            reads_back(&scene);
        }
    }

    #[test]
    fn per_joint_and_jerk_limits_read_back_and_are_checked() {
        let mut scene = builtin_scene("seed").expect("built in");
        scene.trajectory.method = Method::TimeOptimal;
        scene.trajectory.v_max = JointLimit::PerJoint(vec![1.0, 0.8, 1.2, 2.0, 2.0, 3.0]);
        scene.trajectory.j_max = Some(JointLimit::Same(10.0));
        reads_back(&scene);
        let text = scene_toml(&scene).expect("encodes");
        let error = |old: &str, new: &str| {
            let edited = text.replacen(old, new, 1);
            assert_ne!(edited, text, "{old}");
            Scene::parse(&edited, "s.toml", None)
                .expect_err(new)
                .to_string()
        };
        let short = error(
            "v_max = [1.0, 0.8, 1.2, 2.0, 2.0, 3.0]",
            "v_max = [1.0, 0.8]",
        );
        assert!(
            short.ends_with("trajectory.v_max: has 2 values, the robot has 6 joints"),
            "{short}"
        );
        let zero = error("v_max = [1.0, 0.8,", "v_max = [1.0, 0.0,");
        assert!(
            zero.ends_with("trajectory.v_max: joint 2: must be > 0, got 0"),
            "{zero}"
        );
        let jerky = error("method = \"time-optimal\"", "method = \"min-jerk\"");
        assert!(
            jerky.ends_with("trajectory.j_max: limits jerk only with method = \"time-optimal\""),
            "{jerky}"
        );
    }

    #[test]
    fn a_picked_ik_solution_reads_back_and_is_the_goal() {
        let mut scene = builtin_scene("seed").expect("built in");
        let pose = scene.goal_pose().expect("the seed has a goal");
        let solutions = crate::robot::solve_ik(&scene.robot, &pose, &scene.start);
        let world = scene.collision_world();
        let default = scene
            .goal_configuration()
            .expect("the seed's goal resolves");
        assert_eq!(default, solutions[0], "nearest the start without a pick");
        let other = solutions
            .iter()
            .find(|q| **q != default && !world.check(q).collides())
            .expect("the seed's target has another free solution")
            .clone();
        scene.goal_near = Some(other.clone());
        reads_back(&scene);
        assert_eq!(scene.goal_configuration().expect("resolves"), other);
        assert_eq!(
            scene.goal,
            Some(Goal::Target(2)),
            "the target stays the goal"
        );

        // A joint goal has no solutions to pick: not written, and refused when read.
        scene.goal = Some(Goal::Joints(other.clone()));
        let text = scene_toml(&scene).expect("encodes");
        assert!(!text.contains("near"), "{text}");
        let with_near = text.replacen("[goal]\n", "[goal]\nnear = [0, 0, 0, 0, 0, 0]\n", 1);
        assert_ne!(with_near, text);
        let error = Scene::parse(&with_near, "s.toml", None)
            .expect_err("near with q")
            .to_string();
        assert!(
            error.contains("goal.near: picks among the IK solutions"),
            "{error}"
        );
    }

    #[test]
    fn empty_lists_and_the_other_convention_read_back() {
        let mut scene = builtin_scene("seed").expect("built in");
        scene.goal = None;
        scene.obstacles.clear();
        scene.robot.cylinders.clear();
        scene.robot.convention = Convention::Standard;
        reads_back(&scene);
    }

    #[test]
    fn degrees_are_written_to_reload_exactly() {
        for deg in [0.2, 0.37, 45.0, 1e-3, 179.9] {
            let rad = f64::to_radians(deg);
            assert_eq!(exact_degrees(rad).to_radians(), rad, "{deg}");
        }
    }

    #[test]
    fn sections_keep_the_readmes_order() {
        let text = scene_toml(&builtin_scene("seed").expect("built in")).expect("encodes");
        let headers: Vec<&str> = text
            .lines()
            .filter(|l| {
                l.starts_with('[') && !l.starts_with("[[robot") && !l.starts_with("[robot.")
            })
            .fold(Vec::new(), |mut seen, l| {
                if seen.last() != Some(&l) {
                    seen.push(l);
                }
                seen
            });
        assert_eq!(
            headers,
            [
                "[robot]",
                "[[obstacles]]",
                "[start]",
                "[goal]",
                "[planner]",
                "[trajectory]",
                "[world]"
            ],
            "{text}"
        );
        assert!(
            text.starts_with("# Written by armviz.\nname = \"seed\"\nclearance = 0.01\n"),
            "{text}"
        );
        assert!(text.contains("convention = \"modified\"\n"), "{text}");
        assert!(text.contains("axis = \"z\"\n"), "{text}");
        assert!(text.contains("algorithm = \"rrt\"\n"), "{text}");
        assert!(text.contains("method = \"min-jerk\"\n"), "{text}");
    }
}
