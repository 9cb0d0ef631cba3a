//! The goals one request's candidates must reach ([`Targets`]): the given goal, then
//! each distinct goal read, compiled by the world once per request.

use crate::goal::Goal;
use crate::pddl::ast::Condition;
use crate::pddl::Problem;
use crate::pipeline::world::World;

/// A goal a candidate must reach, compiled once per request.
pub(super) struct Target {
    /// The goal as read (`None`: given with the request).
    pub(super) goal: Option<Goal>,
    /// Its compiled form, or why the world refused it.
    pub(super) compiled: Result<(Condition, Problem), String>,
}

/// The goals of one request: the given one first when there is one, then each distinct
/// goal read, in the order candidates named them.
#[derive(Default)]
pub(super) struct Targets {
    pub(super) list: Vec<Target>,
}

impl Targets {
    pub(super) fn given<W: World>(&mut self, world: &W, initial: &W::State, goal: &Condition) {
        let problem = world.goal_problem(initial, goal);
        self.list.push(Target {
            goal: None,
            compiled: Ok((goal.clone(), problem)),
        });
    }

    /// The index of a read goal, compiling it the first time it is seen.
    pub(super) fn read<W: World>(&mut self, world: &W, initial: &W::State, goal: &Goal) -> usize {
        if let Some(i) = self
            .list
            .iter()
            .position(|t| t.goal.as_ref().is_some_and(|g| g.equivalent(goal)))
        {
            return i;
        }
        let compiled = world
            .compile_goal(goal)
            .map(|c| {
                let p = world.goal_problem(initial, &c);
                (c, p)
            })
            .map_err(|r| r.reason);
        self.list.push(Target {
            goal: Some(goal.clone()),
            compiled,
        });
        self.list.len() - 1
    }

    pub(super) fn problem(&self, i: usize) -> Option<&Problem> {
        self.list.get(i)?.compiled.as_ref().ok().map(|(_, p)| p)
    }

    pub(super) fn condition(&self, i: usize) -> Option<&Condition> {
        self.list.get(i)?.compiled.as_ref().ok().map(|(c, _)| c)
    }

    pub(super) fn goal(&self, i: usize) -> Option<&Goal> {
        self.list.get(i)?.goal.as_ref()
    }
}
