//! Named search setups: thin constructors over the two engines.

use super::{EngineKind, SearchConfig};
use crate::search::heuristics::{CostType, HeuristicKind, HeuristicSpec};

impl SearchConfig {
    /// A* with `h`: eager, `f = g + h`, ties on h, re-opening closed states. Optimal with
    /// an admissible heuristic.
    pub fn astar(h: HeuristicSpec) -> Self {
        SearchConfig {
            engine: EngineKind::Eager,
            evaluators: vec![h],
            preferred: Vec::new(),
            g_weight: 1,
            h_weight: 1,
            reopen_closed: true,
            boost: 0,
            cost_type: CostType::Normal,
        }
    }

    /// Eager weighted A* with weight `w` (`f = g + w * h`).
    pub fn eager_wastar(h: HeuristicSpec, w: u64) -> Self {
        SearchConfig {
            h_weight: w,
            ..Self::astar(h)
        }
    }

    /// Lazy weighted A* with weight `w`, preferred operators of `h` when it has them.
    pub fn lazy_wastar(h: HeuristicSpec, w: u64) -> Self {
        SearchConfig {
            engine: EngineKind::Lazy,
            h_weight: w,
            reopen_closed: true,
            boost: 1000,
            ..Self::astar(h)
        }
    }

    /// Eager greedy best-first search on `h`.
    pub fn eager_greedy(h: HeuristicSpec) -> Self {
        SearchConfig {
            engine: EngineKind::Eager,
            evaluators: vec![h],
            preferred: Vec::new(),
            g_weight: 0,
            h_weight: 1,
            reopen_closed: false,
            boost: 0,
            cost_type: CostType::Normal,
        }
    }

    /// Lazy greedy best-first search on `h`.
    pub fn lazy_greedy(h: HeuristicSpec) -> Self {
        SearchConfig {
            engine: EngineKind::Lazy,
            boost: 1000,
            ..Self::eager_greedy(h)
        }
    }

    /// Uses the preferred operators of `h` (boosted queues).
    pub fn with_preferred(mut self, h: HeuristicSpec) -> Self {
        self.preferred.push(h);
        if self.boost == 0 {
            self.boost = 1000;
        }
        self
    }

    /// Lazy greedy search with h^FF under unit costs and its preferred operators: the
    /// first iteration of LAMA, without landmarks. The default.
    pub fn lama_like() -> Self {
        let ff = HeuristicSpec::new(HeuristicKind::Ff).cost_type(CostType::One);
        Self::lazy_greedy(ff).with_preferred(ff)
    }

    /// LAMA's first iteration as Fast Downward's `lama-first` alias runs it: lazy greedy
    /// search alternating h^FF and the landmark count (both under unit costs, each in
    /// its own queue), h^FF's preferred operators in boosted queues, unit-cost g.
    pub fn lama_first() -> Self {
        let ff = HeuristicSpec::new(HeuristicKind::Ff).cost_type(CostType::One);
        let lm = HeuristicSpec::new(HeuristicKind::LmCount).cost_type(CostType::One);
        let mut config = Self::lazy_greedy(ff).with_preferred(ff);
        config.evaluators.push(lm);
        config.cost_type = CostType::One;
        config
    }

    /// Lazy greedy search alternating h^FF, h^add and the landmark count (unit costs,
    /// one queue each), with the preferred operators of h^FF and h^add boosted: LAMA's
    /// scheme with h^add beside its two heuristics. The first stage of
    /// [`Portfolio::satisficing`](crate::search::Portfolio::satisficing), `roblm
    /// solve`'s default: on the IPC sets it solves what either `lama_first` or h^FF with
    /// h^add alone solves in nearly every task (docs/solver.md).
    pub fn ff_add_landmarks() -> Self {
        let ff = HeuristicSpec::new(HeuristicKind::Ff).cost_type(CostType::One);
        let add = HeuristicSpec::new(HeuristicKind::HAdd).cost_type(CostType::One);
        let lm = HeuristicSpec::new(HeuristicKind::LmCount).cost_type(CostType::One);
        let mut config = Self::lazy_greedy(ff).with_preferred(ff).with_preferred(add);
        config.evaluators.extend([add, lm]);
        config
    }
}
