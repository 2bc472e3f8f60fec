use std::sync::OnceLock;

use super::*;
use crate::plan::Outcome;
use crate::render::palette;
use crate::scene::{Planned, Scene, builtin_scene};

/// The seed scene and its plan, made once for all tests here.
fn seed() -> &'static (Scene, Planned, Traces) {
    static SEED: OnceLock<(Scene, Planned, Traces)> = OnceLock::new();
    SEED.get_or_init(|| {
        let scene = builtin_scene("seed").expect("built in");
        let planned = scene.plan().expect("the seed scene is solvable");
        let traces = Traces::new(
            &scene.robot,
            Some(&planned.search.log),
            Some(&planned.smoothed),
        );
        (scene, planned, traces)
    })
}

fn timeline() -> Timeline<'static> {
    let (_, planned, traces) = seed();
    Timeline::new(Some(&planned.search.log), Some(&planned.smoothed), traces)
}

#[test]
fn the_trail_runs_from_the_trajectory_start_to_its_end() {
    let (scene, planned, traces) = seed();
    let trajectory = &planned.smoothed.trajectory;
    assert_eq!(traces.trail.len(), TRAIL_POINTS + 1);
    let at = |t: f64| tool_point(&scene.robot, &trajectory.eval(t).q);
    assert_eq!(traces.trail[0], at(0.0));
    assert_eq!(traces.trail[TRAIL_POINTS], at(trajectory.duration()));
    assert_eq!(traces.tree.positions.len(), planned.search.log.node_count());
}

#[test]
fn moments_spread_evenly_over_what_plays() {
    let timeline = timeline();
    let last = timeline.iterations() - 1;
    let tree = timeline.moments(Play::Tree, 5);
    assert_eq!(tree.len(), 5);
    assert_eq!(tree[0], Moment::Tree(0));
    assert_eq!(tree[2], Moment::Tree((last as f64 / 2.0).round() as usize));
    assert_eq!(tree[4], Moment::Tree(last));
    assert_eq!(timeline.moments(Play::Tree, 1), [Moment::Tree(last)]);

    let duration = timeline.duration().expect("a trajectory");
    let motion = timeline.moments(Play::Trajectory, 3);
    assert_eq!(
        motion,
        [
            Moment::Trajectory(0.0),
            Moment::Trajectory(duration / 2.0),
            Moment::Trajectory(duration),
        ]
    );
    let none = Timeline::default();
    assert!(none.moments(Play::Tree, 5).is_empty());
    assert!(none.moments(Play::Trajectory, 5).is_empty());
}

#[test]
fn each_moment_shows_its_own_parts() {
    let (scene, planned, _) = seed();
    let timeline = timeline();
    let last = timeline.iterations() - 1;
    let pose = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6];

    let still = timeline.show(Moment::Pose, &pose);
    assert_eq!(still.q, pose);
    assert!(still.tree.is_none() && still.path.is_none());
    assert_eq!(still.trail.map(<[_]>::len), Some(TRAIL_POINTS + 1));

    let growing = timeline.show(Moment::Tree(3), &pose);
    let step = growing.tree.expect("a tree");
    assert_eq!((step.iteration, step.mark), (3, true));
    assert!(growing.path.is_none(), "no path before the search ends");
    assert!(growing.trail.is_none());
    assert_eq!(growing.q, pose);

    let ended = timeline.show(Moment::Tree(last + 100), &pose);
    assert_eq!(ended.tree.expect("a tree").iteration, last);
    assert_eq!(ended.path, Some(planned.smoothed.waypoints.as_slice()));

    let moving = timeline.show(Moment::Trajectory(0.5), &pose);
    assert_eq!(moving.q, planned.smoothed.trajectory.eval(0.5).q);
    assert!(moving.path.is_some() && moving.trail.is_some() && moving.tree.is_none());

    for moment in [Moment::Pose, Moment::Tree(3), Moment::Trajectory(0.5)] {
        let shown = Timeline::default().show(moment, &scene.start);
        assert_eq!(shown.q, scene.start, "{moment:?}");
        assert!(shown.tree.is_none() && shown.path.is_none() && shown.trail.is_none());
    }
}

#[test]
fn the_outcome_adds_the_whole_tree_and_the_path() {
    let (scene, _, _) = seed();
    let timeline = timeline();
    let last = timeline.iterations() - 1;
    let summary = timeline.with_outcome(timeline.show(Moment::Pose, &scene.start));
    let step = summary.tree.expect("the whole tree");
    assert_eq!((step.iteration, step.mark), (last, false));
    assert!(summary.path.is_some() && summary.trail.is_some());

    let marked = timeline.with_outcome(timeline.show(Moment::Tree(3), &scene.start));
    let step = marked.tree.expect("the step's tree");
    assert_eq!((step.iteration, step.mark), (3, true));
    assert!(marked.path.is_some() && marked.trail.is_none());
}

#[test]
fn a_marked_step_poses_the_arm_at_its_extension() {
    let (scene, planned, _) = seed();
    let log = &planned.search.log;
    let world = scene.collision_world();
    let timeline = timeline();
    let frame_at = |k: usize| {
        let shown = timeline.show(Moment::Tree(k), &scene.start);
        build_frame(&shown.in_scene(scene, &world, default_camera()))
    };
    let tool_axes = |frame: &crate::render::Frame| frame.axes[1].pose.w_axis.truncate();

    let added = log
        .events
        .iter()
        .position(|e| e.outcome == Outcome::Added)
        .expect("the search added a node");
    let marks = timeline
        .show(Moment::Tree(added), &scene.start)
        .tree
        .unwrap()
        .marks();
    let Some(Marks {
        extension: Extension::Added(node),
        ..
    }) = marks
    else {
        panic!("iteration {added} added a node: {marks:?}");
    };
    let frame = frame_at(added);
    assert_eq!(frame.markers.len(), 3, "sample, nearest and new node");
    let at_node = tool_point(&scene.robot, log.node(node));
    assert!((tool_axes(&frame) - at_node).length() < 1e-5);

    let blocked = (0..log.iterations())
        .find(|&k| log.blocked(k).is_some())
        .expect("the seed search was blocked at least once");
    let Some(Marks {
        extension: Extension::Blocked { target, hit, .. },
        near,
        ..
    }) = timeline
        .show(Moment::Tree(blocked), &scene.start)
        .tree
        .unwrap()
        .marks()
    else {
        panic!("iteration {blocked} was blocked");
    };
    // The arm stands where the extension hit: on the edge from the nearest node to the
    // target, and in collision there.
    let s = f64::from(log.blocked(blocked).unwrap().hit);
    assert!(s > 0.0 && s <= 1.0, "hit at {s}");
    for ((h, a), b) in hit.iter().zip(log.node(near)).zip(&target) {
        assert!((h - (a + s * (b - a))).abs() < 1e-12);
    }
    assert!(
        world.check(&hit).collides(),
        "the hit configuration collides"
    );
    let frame = frame_at(blocked);
    assert_eq!(frame.markers.len(), 2, "sample and nearest");
    let at_hit = tool_point(&scene.robot, &hit);
    assert!((tool_axes(&frame) - at_hit).length() < 1e-5);
    let red = frame
        .cylinders
        .iter()
        .filter(|c| c.color == palette::COLLISION)
        .count();
    assert!(red >= 1, "the blocked cylinder is drawn red");
}

#[test]
fn a_slice_cell_is_free_exactly_when_the_full_check_finds_no_collision() {
    let (scene, _, _) = seed();
    let world = scene.collision_world();
    // 13 × 13: not a whole number of the batch's four cells.
    let slice = CSpaceSlice::compute(&world, &scene.start, 1, 2, 13);
    assert_eq!(slice.free.len(), 169);
    let mut seen = [false, false];
    for row in 0..13 {
        for column in 0..13 {
            let mut q = scene.start.clone();
            q[1] = slice.plane.cell_centre(0, column, 13);
            q[2] = slice.plane.cell_centre(1, row, 13);
            let free = !world.check(&q).collides();
            assert_eq!(slice.is_free(row, column), free, "cell ({row}, {column})");
            seen[usize::from(free)] = true;
        }
    }
    assert_eq!(seen, [true, true], "the slice has both kinds of cell");
}

#[test]
fn the_plane_maps_joint_values_to_unit_coordinates_and_back() {
    let (scene, _, _) = seed();
    let plane = SlicePlane::new(&scene.robot, 3, 0);
    let mut q = scene.start.clone();
    q[3] = plane.lo[0] + 0.25 * (plane.hi[0] - plane.lo[0]);
    q[0] = plane.hi[1];
    let u = plane.unit(&q);
    assert!(
        (u[0] - 0.25).abs() < 1e-12 && (u[1] - 1.0).abs() < 1e-12,
        "{u:?}"
    );
    let [q3, q0] = plane.values(u);
    assert!((q3 - q[3]).abs() < 1e-12 && (q0 - q[0]).abs() < 1e-12);
}

#[test]
fn the_default_slice_is_of_the_two_joints_the_path_moves_most() {
    let path = vec![
        vec![0.0, 0.0, 0.0, 0.0],
        vec![0.1, -0.5, 0.0, 0.2],
        vec![0.1, 0.0, 0.0, 0.5],
    ];
    // Travel: 0.1, 1.0, 0, 0.5.
    assert_eq!(most_moved_joints(&path, 4), [1, 3]);
    let still = vec![vec![0.0; 4], vec![0.0, 0.0, 0.3, 0.0]];
    assert_eq!(
        most_moved_joints(&still, 4),
        [0, 1],
        "one moving joint: the default"
    );
}

#[test]
fn the_overlay_projects_every_tree_edge_the_path_and_the_trajectory() {
    let (scene, planned, _) = seed();
    let timeline = timeline();
    let plane = SlicePlane::new(&scene.robot, 1, 2);
    let log = &planned.search.log;
    let last = log.iterations() - 1;
    let shown = timeline.show(Moment::Tree(last), &scene.start);
    let overlay = SliceOverlay::new(&plane, &timeline, &shown, &scene.start, Some(&planned.goal));
    assert_eq!(
        overlay.tree.len(),
        log.node_count() - 1,
        "one edge per non-root node"
    );
    assert_eq!(overlay.path.len(), planned.smoothed.waypoints.len());
    assert_eq!(overlay.path[0], plane.unit(&scene.start));
    assert_eq!(overlay.goal, Some(plane.unit(&planned.goal)));
    assert!(overlay.marks.is_some(), "a tree moment marks its iteration");
    assert!(
        overlay.trajectory.is_empty(),
        "the trail belongs to the trajectory moments"
    );
    let blocked = (0..log.iterations())
        .find(|&k| log.blocked(k).is_some())
        .expect("the seed search was blocked at least once");
    let shown = timeline.show(Moment::Tree(blocked), &scene.start);
    let Some(Extension::Blocked { target, hit, .. }) = shown
        .tree
        .and_then(|step| step.marks())
        .map(|m| m.extension)
    else {
        panic!("iteration {blocked} was blocked");
    };
    let marks = SliceOverlay::new(&plane, &timeline, &shown, &scene.start, None)
        .marks
        .expect("a tree moment marks its iteration");
    assert_eq!(
        (marks.reached, marks.hit),
        (Some(plane.unit(&target)), Some(plane.unit(&hit))),
        "a blocked extension is drawn up to where it hit"
    );
    let playing = timeline.show(Moment::Trajectory(0.5), &scene.start);
    let overlay = SliceOverlay::new(&plane, &timeline, &playing, &scene.start, None);
    assert_eq!(overlay.trajectory.len(), TRAIL_POINTS + 1);
    assert_eq!(overlay.pose, Some(plane.unit(&playing.q)));
}

#[test]
fn ghosts_are_translucent_arms_one_per_solution_coloured_by_collision() {
    let scene = &seed_with_a_blocked_elbow();
    let world = scene.collision_world();
    let pose = scene.goal_pose().expect("the seed has a goal");
    let expected = crate::robot::solve_ik(&scene.robot, &pose, &scene.start);
    let solutions = goal_solutions(scene, &world);
    assert_eq!(
        solutions.iter().map(|s| &s.q).collect::<Vec<_>>(),
        expected.iter().collect::<Vec<_>>()
    );
    let moving = moving_cylinders(&scene.robot);
    let ghosts = solution_ghosts(&world, &solutions, None);
    assert_eq!(
        ghosts.len(),
        solutions.len() * moving,
        "one arm per solution"
    );
    assert!(ghosts.iter().all(|c| c.is_transparent()));
    let rgb = |c: [f32; 4]| [c[0], c[1], c[2]];
    for (solution, arm) in solutions.iter().zip(ghosts.chunks(moving)) {
        let want = if solution.collides() {
            COLLIDING_GHOST
        } else {
            FREE_GHOST
        };
        assert!(arm.iter().all(|c| c.color == want), "{:?}", solution.q);
        assert_eq!(
            rgb(want) == rgb(palette::COLLISION),
            solution.report.collides()
        );
    }
    // The ball at one elbow blocks some solutions, not all: the test sees both colours.
    assert!(solutions.iter().any(|s| s.collides()));
    assert!(solutions.iter().any(|s| !s.collides()));
    // Solution 2's ghost is the arm posed there, cylinder for cylinder (the column left out).
    let shown = Shown {
        q: solutions[1].q.clone(),
        tree: None,
        path: None,
        trail: None,
    };
    let frame = build_frame(&shown.in_scene(scene, &world, default_camera()));
    let posed: Vec<_> = frame
        .cylinders
        .iter()
        .zip(&scene.robot.cylinders)
        .filter(|(_, slot)| slot.frame != 0)
        .map(|(c, _)| (c.p0, c.p1, c.radius))
        .collect();
    let ghost: Vec<_> = ghosts[moving..2 * moving]
        .iter()
        .map(|c| (c.p0, c.p1, c.radius))
        .collect();
    assert_eq!(posed, ghost);
    // A highlighted ghost is more solid, in the same colour.
    let lit = solution_ghosts(&world, &solutions, Some(2));
    let (plain, bright) = (ghosts[2 * moving].color, lit[2 * moving].color);
    assert_eq!(rgb(plain), rgb(bright));
    assert!(bright[3] > plain[3] && bright[3] < 1.0);
    // Configurations of the wrong length draw nothing rather than panic.
    assert!(ghost_cylinders(&world, &[(&[0.0; 3][..], START_GHOST)]).is_empty());
}

/// The seed with a ball where its last IK solution puts the elbow: that branch (with its wrist
/// flipped or not) collides, the others stay free.
fn seed_with_a_blocked_elbow() -> Scene {
    let mut scene = builtin_scene("seed").expect("built in");
    let pose = scene.goal_pose().expect("the seed has a goal");
    let solutions = crate::robot::solve_ik(&scene.robot, &pose, &scene.start);
    let last = solutions.last().expect("the target is reachable");
    let elbow = scene.robot.fk(last)[2].translation.vector;
    scene.obstacles.push(crate::collision::Ball {
        center: [elbow.x, elbow.y, elbow.z],
        radius: 0.05,
    });
    scene
}

#[test]
fn decimation_keeps_the_branch_and_at_most_the_budget_and_fading_dims_old_edges() {
    let (scene, _, _) = seed();
    let world = scene.collision_world();
    let timeline = timeline();
    let k = timeline.iterations() - 1;
    let shown = timeline.show(Moment::Tree(k), &scene.start);
    let frame_with = |display: TreeDisplay| {
        let mut view = shown.in_scene(scene, &world, default_camera());
        view.tree_display = display;
        build_frame(&view)
    };
    let display = |edges, fade_by_age, max_edges| TreeDisplay {
        edges,
        fade_by_age,
        max_edges,
    };
    let hidden = frame_with(display(TreeEdges::Hidden, false, None))
        .lines
        .len();
    let whole = frame_with(display(TreeEdges::All, false, None));
    let branch = frame_with(display(TreeEdges::Branch, false, None));
    let edges = whole.lines.len() - hidden;
    let depth = branch.lines.len() - hidden;
    let budget = 250;
    assert!(
        edges > 2 * budget && depth > 2 && depth < budget,
        "{edges} edges, depth {depth}"
    );
    let decimated = frame_with(display(TreeEdges::All, false, Some(budget)));
    let kept = decimated.lines.len() - hidden;
    assert!(
        kept <= budget && kept > depth,
        "{kept} of {edges} kept, depth {depth}"
    );
    // The tree's lines come first in the frame: the branch's are all among the kept ones.
    for line in &branch.lines[..depth] {
        assert!(
            decimated.lines[..kept]
                .iter()
                .any(|l| (l.a, l.b) == (line.a, line.b)),
            "the branch is kept whole"
        );
    }
    let faded = frame_with(display(TreeEdges::All, true, None));
    let alphas: Vec<f32> = faded.lines[..edges].iter().map(|l| l.color[3]).collect();
    assert!(whole.lines[..edges].iter().all(|l| l.color[3] == 1.0));
    let (faintest, strongest) = alphas
        .iter()
        .fold((1.0f32, 0.0f32), |(lo, hi), &a| (lo.min(a), hi.max(a)));
    assert!(faintest < 0.3 && strongest == 1.0, "{faintest} {strongest}");
}

#[test]
fn a_film_frame_stands_start_and_goal_ghosts_beside_the_arm_when_asked() {
    let (scene, planned, _) = seed();
    let world = scene.collision_world();
    let timeline = timeline();
    let moment = Moment::Trajectory(0.5);
    let plain = film_frame(scene, &world, &timeline, moment, &[]);
    let ends = EndGhosts {
        start: &scene.start,
        goal: Some(&planned.goal),
    };
    let ghosts = ends.cylinders(&world);
    let with = film_frame(scene, &world, &timeline, moment, &ghosts);
    let moving = moving_cylinders(&scene.robot);
    assert_eq!(with.cylinders.len(), plain.cylinders.len() + 2 * moving);
    let start_only = EndGhosts { goal: None, ..ends }.cylinders(&world);
    assert_eq!(
        start_only.len(),
        moving,
        "without a goal, the start's ghost alone"
    );
    assert_eq!(with.cylinders[..plain.cylinders.len()], plain.cylinders[..]);
    let ghosts = &with.cylinders[plain.cylinders.len()..];
    assert!(ghosts[..moving].iter().all(|c| c.color == START_GHOST));
    assert!(ghosts[moving..].iter().all(|c| c.color == GOAL_GHOST));
}

/// The robot's cylinders that joints move (ghosts leave out the base's).
fn moving_cylinders(robot: &crate::robot::Robot) -> usize {
    robot.cylinders.iter().filter(|c| c.frame != 0).count()
}
